//! How the detectors scale: per-frame time against beams per scan (360 to
//! 4,000), mirror count and clutter, and a whole rerun of detection + tracking
//! against recording length.
//!
//! `cargo bench --bench scaling`, then `python3 scripts/scaling-plots.py`
//! draws docs/bench/*.svg from criterion's estimates (BENCHMARKS.md).

use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mirrorscope::detect::yang_wang::predict;
use mirrorscope::detect::zhu::detect_segments;
use mirrorscope::geom::Pose2;
use mirrorscope::io::{read_trajectory_file, read_world_file};
use mirrorscope::pipeline::{DetectorKind, Params, frame_observations, run_mirrors};
use mirrorscope::record::{Frame, Material, Recording, Scan, Segment, World};
use mirrorscope::sim::{
    LASER_MOUNT, ScanGeometry, SensorModel, Tracer, frame_rng, simulate_run, simulate_scan,
};

/// Sweeps per configuration.
const SWEEPS: usize = 40;

fn seg(from: [f64; 2], to: [f64; 2], material: Material) -> Segment {
    Segment::new(from, to, material)
}

/// A 12 x 8 m room with `mirrors` mirrors 1 m long set into its walls and
/// `clutter` boxes of 30 cm scattered off the robot's loop.
fn room(mirrors: usize, clutter: usize) -> World {
    let (w, h) = (12.0, 8.0);
    // Mirror slots along the walls, in the order they are used.
    let slots: [([f64; 2], [f64; 2]); 8] = [
        ([2.0, 0.0], [3.0, 0.0]),
        ([9.0, h], [8.0, h]),
        ([w, 2.0], [w, 3.0]),
        ([0.0, 6.0], [0.0, 5.0]),
        ([7.0, 0.0], [8.0, 0.0]),
        ([4.0, h], [3.0, h]),
        ([w, 5.5], [w, 6.5]),
        ([0.0, 2.5], [0.0, 1.5]),
    ];
    let used = &slots[..mirrors.min(slots.len())];
    let mut segments = Vec::new();
    // Each wall from corner to corner, cut around the mirrors on it.
    let corners = [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
    for k in 0..4 {
        let (a, b) = (corners[k], corners[(k + 1) % 4]);
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        let along = |p: [f64; 2]| ((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len;
        let on_wall = |p: [f64; 2]| ((p[0] - a[0]) * d[1] - (p[1] - a[1]) * d[0]).abs() < 1e-9;
        let mut cuts: Vec<(f64, f64)> = used
            .iter()
            .filter(|(p, q)| on_wall(*p) && on_wall(*q))
            .map(|(p, q)| {
                let (s, t) = (along(*p), along(*q));
                (s.min(t), s.max(t))
            })
            .collect();
        cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
        let at = |s: f64| [a[0] + d[0] * s / len, a[1] + d[1] * s / len];
        let mut from = 0.0;
        for (s, t) in cuts {
            segments.push(seg(at(from), at(s), Material::Wall));
            segments.push(seg(at(s), at(t), Material::Mirror));
            from = t;
        }
        segments.push(seg(at(from), at(len), Material::Wall));
    }
    // Boxes on a scrambled grid, kept off the loop (an ellipse 3.5 x 2 m about the centre).
    let mut placed = 0;
    let mut k = 0u64;
    while placed < clutter && k < 10_000 {
        k += 1;
        let hx = (k.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40) as f64 / (1u64 << 24) as f64;
        let hy = (k.wrapping_mul(0xBF58_476D_1CE4_E5B9) >> 40) as f64 / (1u64 << 24) as f64;
        let (x, y) = (0.5 + hx * (w - 1.3), 0.5 + hy * (h - 1.3));
        let e = ((x + 0.15 - 6.0) / 3.5).powi(2) + ((y + 0.15 - 4.0) / 2.0).powi(2);
        if (0.6..1.6).contains(&e) {
            continue;
        }
        let c = [[x, y], [x + 0.3, y], [x + 0.3, y + 0.3], [x, y + 0.3]];
        for i in 0..4 {
            segments.push(seg(c[i], c[(i + 1) % 4], Material::Wall));
        }
        placed += 1;
    }
    World {
        name: format!("room_{mirrors}m_{clutter}c"),
        segments,
        sonar: None,
    }
}

/// `SWEEPS` sweeps of `beams` beams over a full turn, around the room's loop.
fn sweeps(world: &World, beams: usize) -> Vec<Scan> {
    let tracer = Tracer::new(world);
    let model = SensorModel::default();
    let geometry = ScanGeometry {
        angle_min: -std::f32::consts::PI,
        angle_increment: std::f32::consts::TAU / beams as f32,
        beams,
        ..ScanGeometry::default_laser()
    };
    (0..SWEEPS)
        .filter_map(|k| {
            let t = std::f64::consts::TAU * k as f64 / SWEEPS as f64;
            let pose = Pose2::new(
                6.0 + 3.5 * t.cos(),
                4.0 + 2.0 * t.sin(),
                t + std::f64::consts::FRAC_PI_2,
            );
            let at = |_| Some(pose);
            let mut rng = frame_rng(1, k as u64);
            simulate_scan(
                &tracer,
                &model,
                &geometry,
                0,
                &at,
                Pose2::IDENTITY,
                &mut rng,
            )
            .map(|s| s.scan)
        })
        .collect()
}

/// One detector's per-frame step over `scans`; returns what it found (kept alive).
fn step(detector: DetectorKind, scans: &[Scan], params: &Params) -> usize {
    scans
        .iter()
        .map(|s| match detector {
            DetectorKind::Zhu => detect_segments(black_box(s), &params.zhu).len(),
            DetectorKind::YangWang => predict(black_box(s), &params.yang_wang).len(),
            DetectorKind::Fused => {
                let z = detect_segments(black_box(s), &params.zhu);
                let y = predict(s, &params.yang_wang);
                frame_observations(DetectorKind::Fused, s, &z, &y, params).len()
            }
        })
        .sum()
}

/// One group: each detector's per-frame step on each configuration.
fn per_frame_group(c: &mut Criterion, name: &str, configs: &[(usize, Vec<Scan>)]) {
    let params = Params::default();
    let mut group = c.benchmark_group(name);
    group.sample_size(20);
    for (x, scans) in configs {
        group.throughput(Throughput::Elements(scans.len() as u64));
        for d in DetectorKind::ALL {
            group.bench_with_input(BenchmarkId::new(d.name(), x), scans, |b, scans| {
                b.iter(|| step(d, scans, &params))
            });
        }
    }
    group.finish();
}

fn beams(c: &mut Criterion) {
    let world = room(2, 8);
    let configs: Vec<_> = [360, 720, 1440, 2880, 4000]
        .into_iter()
        .map(|b| (b, sweeps(&world, b)))
        .collect();
    per_frame_group(c, "scaling_beams", &configs);
}

fn mirrors(c: &mut Criterion) {
    let configs: Vec<_> = [0, 1, 2, 4, 8]
        .into_iter()
        .map(|m| (m, sweeps(&room(m, 8), 720)))
        .collect();
    per_frame_group(c, "scaling_mirrors", &configs);
}

fn clutter(c: &mut Criterion) {
    let configs: Vec<_> = [0, 8, 32, 64, 128]
        .into_iter()
        .map(|n| (n, sweeps(&room(2, n), 720)))
        .collect();
    per_frame_group(c, "scaling_clutter", &configs);
}

/// The lab driven for `laps` laps, as a recording.
fn lab(laps: u32) -> Arc<Recording> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let world = read_world_file(&root.join("worlds/lab.toml")).unwrap();
    let mut trajectory = read_trajectory_file(&root.join("trajectories/lab.toml")).unwrap();
    trajectory.laps = laps;
    let run = simulate_run(&world, &SensorModel::default(), &trajectory, 1);
    let frames = run
        .frames
        .into_iter()
        .map(|f| Frame {
            stamp_ns: f.stamp_ns,
            scan: f.scan,
            pose: Some(f.truth),
            sonar: Vec::new(),
        })
        .collect();
    Arc::new(Recording {
        frames,
        laser_mount: LASER_MOUNT,
        ..Default::default()
    })
}

fn length(c: &mut Criterion) {
    let mut group = c.benchmark_group("scaling_length");
    group.sample_size(10);
    for laps in [2, 4, 8, 16] {
        let rec = lab(laps);
        group.throughput(Throughput::Elements(rec.len() as u64));
        for d in DetectorKind::ALL {
            let params = Params {
                detector: d,
                ..Params::default()
            };
            group.bench_with_input(BenchmarkId::new(d.name(), rec.len()), &rec, |b, rec| {
                b.iter(|| run_mirrors(rec, &params).detections.len())
            });
        }
    }
    group.finish();
}

criterion_group!(benches, beams, mirrors, clutter, length);
criterion_main!(benches);
