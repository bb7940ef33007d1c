//! Simulator speed: rays through a 300-segment world, and a whole scene.
//!
//! `cargo bench --bench simulator`; figures go to BENCHMARKS.md.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use mirrorscope::geom::Pose2;
use mirrorscope::io::{read_trajectory_file, read_world_file};
use mirrorscope::record::{Material, Segment, World};
use mirrorscope::sim::{ScanGeometry, SensorModel, Tracer, simulate_run, trace_scan};

/// A 20 x 20 m room cut into 300 segments: a 100-gon outer wall, 40 pillars of
/// 4 sides, 40 free-standing panels (every 10th a mirror, every 7th glass).
fn world_300() -> World {
    let mut segments = Vec::new();
    let ring = 100;
    for k in 0..ring {
        let a0 = std::f64::consts::TAU * k as f64 / ring as f64;
        let a1 = std::f64::consts::TAU * (k + 1) as f64 / ring as f64;
        segments.push(seg(
            [10.0 * a0.cos(), 10.0 * a0.sin()],
            [10.0 * a1.cos(), 10.0 * a1.sin()],
            Material::Wall,
        ));
    }
    for k in 0..40 {
        let (x, y) = (-7.0 + (k % 8) as f64 * 2.0, -6.0 + (k / 8) as f64 * 3.0);
        let c = [[x, y], [x + 0.3, y], [x + 0.3, y + 0.3], [x, y + 0.3]];
        for i in 0..4 {
            segments.push(seg(c[i], c[(i + 1) % 4], Material::Wall));
        }
    }
    for k in 0..40 {
        let (x, y) = (-7.5 + (k % 8) as f64 * 2.0, -4.5 + (k / 8) as f64 * 3.0);
        let m = if k % 10 == 0 {
            Material::Mirror
        } else if k % 7 == 0 {
            Material::Glass
        } else {
            Material::Metal
        };
        segments.push(seg([x, y], [x + 0.6, y + 0.4], m));
    }
    assert_eq!(segments.len(), 300);
    World {
        name: "bench300".into(),
        segments,
        sonar: None,
    }
}

fn seg(from: [f64; 2], to: [f64; 2], material: Material) -> Segment {
    Segment::new(from, to, material)
}

fn simulator(c: &mut Criterion) {
    let world = world_300();
    let tracer = Tracer::new(&world);
    let model = SensorModel::default();
    let geometry = ScanGeometry::default_laser();
    let poses: Vec<Pose2> = (0..16)
        .map(|k| Pose2::new(-6.0 + 0.8 * k as f64, 0.7 + 0.1 * k as f64, 0.3 * k as f64))
        .collect();

    let mut group = c.benchmark_group("simulator");
    group.throughput(Throughput::Elements((poses.len() * geometry.beams) as u64));
    // Nearest hits only: what the ray casting costs.
    group.bench_function("first_hit_300_segments", |b| {
        b.iter(|| {
            for p in &poses {
                for i in 0..geometry.beams {
                    let a = p.yaw
                        + geometry.angle_min as f64
                        + i as f64 * geometry.angle_increment as f64;
                    black_box(tracer.first_hit([p.x, p.y], [a.cos(), a.sin()], 13.0));
                }
            }
        })
    });
    // Whole beams: bounces and panes followed, as the simulator does.
    group.bench_function("trace_beams_300_segments", |b| {
        b.iter(|| {
            for p in &poses {
                let at = |_| Some(*p);
                black_box(trace_scan(
                    &tracer,
                    &model,
                    &geometry,
                    0,
                    &at,
                    Pose2::IDENTITY,
                ));
            }
        })
    });
    group.finish();

    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let scene = read_world_file(&root.join("assets/worlds/zhu_corridor.toml")).unwrap();
    let trajectory =
        read_trajectory_file(&root.join("assets/trajectories/zhu_corridor.toml")).unwrap();
    let mut group = c.benchmark_group("scene");
    group.sample_size(10);
    group.bench_function("zhu_corridor_508_scans", |b| {
        b.iter(|| black_box(simulate_run(&scene, &model, &trajectory, 1)))
    });
    group.finish();
}

criterion_group!(benches, simulator);
criterion_main!(benches);
