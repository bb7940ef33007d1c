//! Detector speed per frame on 720-beam scans, against the plain reference.
//!
//! `cargo bench --bench detect`; figures go to BENCHMARKS.md.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mirrorscope::detect::zhu::{ZhuParams, detect, reference::detect_reference};
use mirrorscope::io::{TopicChoice, read_recording};

fn detectors(c: &mut Criterion) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent/corridor60.mcap");
    let rec = read_recording(&path, &TopicChoice::default(), &|_| {}).unwrap();
    let params = ZhuParams::default();
    // The frames where the mirror is seen head on (a detection point exists), and all frames.
    let with_mirror: Vec<_> = rec
        .frames
        .iter()
        .filter(|f| !detect(&f.scan, &params).is_empty())
        .map(|f| &f.scan)
        .collect();
    let all: Vec<_> = rec.frames.iter().map(|f| &f.scan).collect();
    let mut group = c.benchmark_group("zhu_per_frame");
    group.bench_function("fast_mirror_frames", |b| {
        b.iter(|| {
            with_mirror
                .iter()
                .map(|s| detect(black_box(s), &params).len())
                .sum::<usize>()
        })
    });
    group.bench_function("reference_mirror_frames", |b| {
        b.iter(|| {
            with_mirror
                .iter()
                .map(|s| detect_reference(black_box(s), &params).len())
                .sum::<usize>()
        })
    });
    group.bench_function("fast_all_frames", |b| {
        b.iter(|| {
            all.iter()
                .map(|s| detect(black_box(s), &params).len())
                .sum::<usize>()
        })
    });
    group.finish();
    eprintln!(
        "corridor60: {} of {} frames have a detection point",
        with_mirror.len(),
        all.len()
    );
}

criterion_group!(benches, detectors);
criterion_main!(benches);
