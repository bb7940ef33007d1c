//! Detector speed per frame on 720-beam scans, against the plain reference.
//!
//! `cargo bench --bench detect`; figures go to BENCHMARKS.md.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use mirrorscope::detect::zhu::{ZhuParams, detect, detect_segments, reference::detect_reference};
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
    group.bench_function("walk_mirror_frames", |b| {
        b.iter(|| {
            with_mirror
                .iter()
                .map(|s| detect_segments(black_box(s), &params).len())
                .sum::<usize>()
        })
    });
    group.bench_function("walk_all_frames", |b| {
        b.iter(|| {
            all.iter()
                .map(|s| detect_segments(black_box(s), &params).len())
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

/// Yang & Wang's and the fused per-frame steps, and a whole 5,000-frame rerun
/// of detection + tracking (what a slider change costs).
fn tracking(c: &mut Criterion) {
    use mirrorscope::detect::yang_wang::{jump_out_fates, predict, reference::predict_reference};
    use mirrorscope::pipeline::{DetectorKind, Params, frame_observations, run_mirrors};
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent/corridor60.mcap");
    let rec = read_recording(&path, &TopicChoice::default(), &|_| {}).unwrap();
    let params = Params::default();
    let all: Vec<_> = rec.frames.iter().map(|f| &f.scan).collect();
    let mut group = c.benchmark_group("per_frame_all_frames");
    group.bench_function("yang_wang", |b| {
        b.iter(|| {
            all.iter()
                .map(|s| predict(black_box(s), &params.yang_wang).len())
                .sum::<usize>()
        })
    });
    group.bench_function("yang_wang_reference", |b| {
        b.iter(|| {
            all.iter()
                .map(|s| predict_reference(black_box(s), &params.yang_wang).len())
                .sum::<usize>()
        })
    });
    // What the viewer adds to the frame it shows: each jump out's fate.
    group.bench_function("jump_out_fates", |b| {
        b.iter(|| {
            all.iter()
                .map(|s| jump_out_fates(black_box(s), &params.yang_wang).len())
                .sum::<usize>()
        })
    });
    group.bench_function("fused", |b| {
        b.iter(|| {
            all.iter()
                .map(|s| {
                    let z = detect_segments(black_box(s), &params.zhu);
                    let y = predict(s, &params.yang_wang);
                    frame_observations(DetectorKind::Fused, s, &z, &y, &params).len()
                })
                .sum::<usize>()
        })
    });
    group.finish();
    // As Zhu's speed-up is taken on the frames that see the mirror head on, the
    // frames where Yang & Wang predict a mirror (what its per-frame step is for).
    let with_mirror: Vec<_> = all
        .iter()
        .copied()
        .filter(|s| predict(s, &params.yang_wang).iter().any(|c| c.is_mirror))
        .collect();
    let mut group = c.benchmark_group("per_frame_mirror_frames");
    group.bench_function("yang_wang", |b| {
        b.iter(|| {
            with_mirror
                .iter()
                .map(|s| predict(black_box(s), &params.yang_wang).len())
                .sum::<usize>()
        })
    });
    group.bench_function("yang_wang_reference", |b| {
        b.iter(|| {
            with_mirror
                .iter()
                .map(|s| predict_reference(black_box(s), &params.yang_wang).len())
                .sum::<usize>()
        })
    });
    group.finish();
    eprintln!(
        "corridor60: {} of {} frames with a Yang & Wang mirror prediction",
        with_mirror.len(),
        all.len()
    );
    // corridor60's frames over and over, 5,000 of them.
    let mut long = rec.clone();
    long.frames = rec.frames.iter().cycle().take(5000).cloned().collect();
    let mut group = c.benchmark_group("rerun_5000_frames");
    group.sample_size(10);
    for detector in DetectorKind::ALL {
        let p = Params {
            detector,
            ..Params::default()
        };
        group.bench_function(detector.name(), |b| {
            b.iter(|| run_mirrors(black_box(&long), &p).detections.len())
        });
    }
    // The same with every sweep deskewed first (`[laser] deskew`).
    let mut p = Params::default();
    p.laser.deskew = true;
    group.bench_function("fused_deskewed", |b| {
        b.iter(|| run_mirrors(black_box(&long), &p).detections.len())
    });
    group.finish();
    // What the GUI's background run adds after it: every line's life (the
    // tracks table, `run --tracks`).
    let p = Params::default();
    let run = run_mirrors(&long, &p);
    let report = mirrorscope::pipeline::run_report("long", &long, &run, &p);
    let mut group = c.benchmark_group("tracks_report_5000_frames");
    group.bench_function("fused", |b| {
        b.iter(|| {
            mirrorscope::pipeline::tracks_report(black_box(&run), &report, 3)
                .tracks
                .len()
        })
    });
    group.finish();
    eprintln!(
        "5,000 frames: {} lines tracked, {} states logged",
        mirrorscope::pipeline::tracks_report(&run, &report, 3)
            .tracks
            .len(),
        run.track_states.len()
    );
    // Deskewing alone: every corridor60 sweep placed by the poses at its beams' moments.
    let deskewed = rec.calibrated(&p.laser);
    assert!(
        all[0].time_increment > 0.0,
        "corridor60's beams have their times"
    );
    let mut group = c.benchmark_group("deskew");
    group.bench_function("corridor60_all_frames", |b| {
        b.iter(|| {
            (0..deskewed.len())
                .map(|i| deskewed.scan(black_box(i)).ranges.len())
                .sum::<usize>()
        })
    });
    group.finish();
    eprintln!("corridor60: {} frames of {} beams", all.len(), all[0].len());
}

/// Yang & Wang's step against its reference on every 720-beam recording at
/// hand: the speed-up depends on the scene (how many restored points a gap
/// holds, and how far from any surface they land).
fn yang_wang_by_recording(c: &mut Criterion) {
    use mirrorscope::detect::yang_wang::{
        YangWangCandidate, YangWangParams, predict, reference::predict_reference,
    };
    type Step = fn(&mirrorscope::record::Scan, &YangWangParams) -> Vec<YangWangCandidate>;
    let params = YangWangParams::default();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut group = c.benchmark_group("yang_wang_by_recording");
    group.sample_size(10);
    for file in [
        "../shared/data/independent/corridor60.mcap",
        "../shared/data/independent/box4.mcap",
        "recordings/lab.mcap",
        "recordings/zhu_box.mcap",
        "recordings/zhu_classroom.mcap",
        "recordings/zhu_corridor.mcap",
        "recordings/zhu_facing.mcap",
    ] {
        let rec = read_recording(&root.join(file), &TopicChoice::default(), &|_| {}).unwrap();
        let scans: Vec<_> = rec.frames.iter().map(|f| &f.scan).collect();
        assert!(scans.iter().all(|s| s.len() == 720), "{file}: 720 beams");
        let name = Path::new(file).file_stem().unwrap().to_string_lossy();
        let steps: [(&str, Step); 2] = [("fast", predict), ("reference", predict_reference)];
        for (kind, step) in steps {
            group.bench_function(format!("{name}/{kind}"), |b| {
                b.iter(|| {
                    scans
                        .iter()
                        .map(|s| step(black_box(s), &params).len())
                        .sum::<usize>()
                })
            });
        }
        eprintln!("{file}: {} frames", scans.len());
    }
    group.finish();
}

/// `tests/data/NAME` simulated with the default model, seed 1.
fn test_scene(name: &str) -> mirrorscope::record::Recording {
    use mirrorscope::io::{assemble, read_trajectory_file, read_world_file, sim_run_to_store};
    use mirrorscope::sim::{SensorModel, simulate_run};
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let world = read_world_file(&dir.join("world.toml")).unwrap();
    let trajectory = read_trajectory_file(&dir.join("trajectory.toml")).unwrap();
    let run = simulate_run(&world, &SensorModel::default(), &trajectory, 1);
    let file = Path::new(name).with_extension("mcap");
    assemble(
        sim_run_to_store(&run),
        &file,
        &TopicChoice::default(),
        vec![],
    )
    .unwrap()
}

/// The fused run over `tests/data/mirror_corner` (mirrors meeting in
/// corners) with the corner pass and without: what growing mirrors into
/// their corner costs where two confirmed mirrors meet near the laser.
fn corners(c: &mut Criterion) {
    use mirrorscope::pipeline::{DetectorKind, Params, run_mirrors};
    let rec = test_scene("mirror_corner");
    let mut group = c.benchmark_group("mirror_corner_fused_run");
    group.sample_size(10);
    for (name, reach) in [("corner_pass", 1.5), ("without", 0.0)] {
        let mut p = Params {
            detector: DetectorKind::Fused,
            ..Params::default()
        };
        p.track.corner_reach_m = reach;
        group.bench_function(name, |b| {
            b.iter(|| run_mirrors(black_box(&rec), &p).detections.len())
        });
    }
    group.finish();
    eprintln!("mirror_corner: {} frames", rec.len());
}

/// The fused run over the test scene `name` with the default parameters, as
/// the benchmark group `NAME_fused_run`.
fn fused_run(c: &mut Criterion, name: &str) {
    use mirrorscope::pipeline::{DetectorKind, Params, run_mirrors};
    let rec = test_scene(name);
    let p = Params {
        detector: DetectorKind::Fused,
        ..Params::default()
    };
    let mut group = c.benchmark_group(format!("{name}_fused_run"));
    group.sample_size(10);
    group.bench_function("fused", |b| {
        b.iter(|| run_mirrors(black_box(&rec), &p).detections.len())
    });
    group.finish();
    eprintln!("{name}: {} frames", rec.len());
}

/// The fused run over `tests/data/mirror_octagon` (a mirror-clad column,
/// whose faces' head-on hits cut the faces that ran on past their corners).
fn column(c: &mut Criterion) {
    fused_run(c, "mirror_octagon");
}

/// The fused run over `tests/data/window_open` (a glass front onto open
/// space, whose beams lost at a slant make it a window).
fn open_space(c: &mut Criterion) {
    fused_run(c, "window_open");
}

/// What the viewer asks of a finished run on each paint while the
/// `surface_votes` or `corner_bounces` layer is on: the frame's tallies
/// recomputed beam by beam, on the frame of `tests/data/window_open` and of
/// `tests/data/mirror_corner` with the most counted beams.
fn frame_votes(c: &mut Criterion) {
    use mirrorscope::pipeline::{Params, corner_beams_at, run_mirrors, surface_beams_at};
    use mirrorscope::track::SurfaceVote;
    let p = Params::default();
    let sigma = p.yang_wang.likelihood_sigma_m;
    let mut group = c.benchmark_group("frame_votes");
    for name in ["window_open", "mirror_corner"] {
        let rec = test_scene(name);
        let run = run_mirrors(&rec, &p);
        let busiest =
            |count: &dyn Fn(usize) -> usize| (0..rec.len()).max_by_key(|&f| count(f)).unwrap_or(0);
        let counted = |f: usize| {
            run.surface_tallies_at(f)
                .iter()
                .map(|t| SurfaceVote::ALL.map(|v| t.beams(v)).iter().sum::<usize>())
                .sum()
        };
        let frame = busiest(&counted);
        group.bench_function(format!("{name}_surface_beams_at"), |b| {
            b.iter(|| surface_beams_at(&run, black_box(&rec), frame, sigma).len())
        });
        eprintln!("{name}: frame {frame}, {} beams counted", counted(frame));
        if !run.corner_tallies.is_empty() {
            let bounced = |f: usize| run.corner_tallies_at(f).iter().map(|t| t.bounces).sum();
            let frame = busiest(&bounced);
            group.bench_function(format!("{name}_corner_beams_at"), |b| {
                b.iter(|| corner_beams_at(&run, black_box(&rec), frame, &p).len())
            });
            eprintln!("{name}: frame {frame}, {} bounces", bounced(frame));
        }
    }
    group.finish();
}

criterion_group!(
    benches,
    detectors,
    tracking,
    yang_wang_by_recording,
    corners,
    column,
    open_space,
    frame_votes
);
criterion_main!(benches);
