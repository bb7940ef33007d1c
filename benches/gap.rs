//! The whole model-gap workflow on an 800-frame, 720-beam recording (the
//! independent `hidden_mount_yaw`: 816 frames, the mount turned 2 degrees),
//! both cores. Target: under 60 s.
//!
//! `cargo bench --bench gap`; figures go to BENCHMARKS.md.

use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use mirrorscope::gap::{GapOptions, run_gap};
use mirrorscope::io::{TopicChoice, read_recording, read_world_file};
use mirrorscope::sim::SensorModel;

fn workflow(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent");
    let mut group = c.benchmark_group("gap_workflow");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(60));
    for name in ["hidden_mount_yaw", "hidden_none"] {
        let rec = read_recording(
            &dir.join(format!("{name}.mcap")),
            &TopicChoice::default(),
            &|_| {},
        )
        .unwrap();
        let world = read_world_file(&dir.join(format!("{name}.world.toml"))).unwrap();
        // `cargo test --all-targets` runs each benchmark once: a quarter of the frames there.
        let opts = GapOptions {
            max_frames: if std::env::args().any(|a| a == "--bench") {
                0
            } else {
                200
            },
            ..GapOptions::default()
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                run_gap(&rec, &world, &SensorModel::default(), &opts, &|_| {})
                    .unwrap()
                    .report
                    .found
                    .len()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, workflow);
criterion_main!(benches);
