//! What each effect does, checked against geometry and probabilities worked out by hand.

use mirrorscope::geom::Pose2;
use mirrorscope::record::{Material, Segment, World};
use mirrorscope::sim::effects::*;
use mirrorscope::sim::{Effect, ScanGeometry, SensorModel, Tracer, frame_rng, simulate_scan};

fn seg(from: [f64; 2], to: [f64; 2], material: Material) -> Segment {
    Segment::new(from, to, material)
}

/// Walls at x = -5 and x = 5 (long), plus whatever `extra` adds.
fn walls(extra: Vec<Segment>) -> World {
    let mut segments = vec![
        seg([5.0, -50.0], [5.0, 50.0], Material::Wall),
        seg([-5.0, -50.0], [-5.0, 50.0], Material::Wall),
    ];
    segments.extend(extra);
    World {
        sonar: None,
        name: "test".into(),
        segments,
    }
}

/// The default model without range noise (so geometry shows exactly).
fn noiseless() -> SensorModel {
    let mut m = SensorModel::default();
    for e in &mut m.effects {
        if let Effect::RangeNoise(n) = e {
            n.sigma0_m = 0.0;
        }
    }
    m
}

fn with(mut model: SensorModel, e: Effect) -> SensorModel {
    model.effects.push(e);
    model
}

/// A single beam at `angle_deg`.
fn one_beam(angle_deg: f64) -> ScanGeometry {
    ScanGeometry {
        angle_min: angle_deg.to_radians() as f32,
        angle_increment: 1e-4,
        beams: 1,
        ..ScanGeometry::default_laser()
    }
}

fn sweep(
    world: &World,
    model: &SensorModel,
    geometry: &ScanGeometry,
    robot_at: &dyn Fn(i64) -> Option<Pose2>,
    frame: u64,
) -> mirrorscope::record::Scan {
    let tracer = Tracer::new(world);
    let mut rng = frame_rng(42, frame);
    simulate_scan(
        &tracer,
        model,
        geometry,
        0,
        robot_at,
        Pose2::IDENTITY,
        &mut rng,
    )
    .unwrap()
    .scan
}

fn still(_: i64) -> Option<Pose2> {
    Some(Pose2::IDENTITY)
}

/// Fraction of `n` single-beam sweeps that return.
fn return_rate(world: &World, model: &SensorModel, angle_deg: f64, n: u64) -> f64 {
    let tracer = Tracer::new(world);
    let g = one_beam(angle_deg);
    let hits = (0..n)
        .filter(|&k| {
            let mut rng = frame_rng(7, k);
            simulate_scan(&tracer, model, &g, 0, &still, Pose2::IDENTITY, &mut rng)
                .unwrap()
                .scan
                .is_return(0)
        })
        .count();
    hits as f64 / n as f64
}

/// Three standard errors of a rate estimated from n trials.
fn tolerance(p: f64, n: u64) -> f64 {
    3.0 * (p * (1.0 - p) / n as f64).sqrt()
}

#[test]
fn diffuse_intensity_and_mirror_saturation() {
    // Head on at a wall 5 m away: 230 * 0.55 * cos 0 * exp(-0.08 * 5) = 84.80, N(0, 2) noise.
    let n = 2000;
    let mean: f64 = (0..n)
        .map(|k| {
            sweep(&walls(vec![]), &noiseless(), &one_beam(0.0), &still, k).intensities[0] as f64
        })
        .sum::<f64>()
        / n as f64;
    let expected = 230.0 * 0.55 * (-0.08f64 * 5.0).exp();
    assert!(
        (mean - expected).abs() < 3.0 * 2.0 / (n as f64).sqrt(),
        "{mean} vs {expected}"
    );
    // A mirror head on at 2 m: its own range, saturated.
    let world = walls(vec![seg([2.0, -1.0], [2.0, 1.0], Material::Mirror)]);
    let s = sweep(&world, &noiseless(), &one_beam(0.0), &still, 0);
    assert!(
        (s.ranges[0] - 2.0).abs() < 1e-5 && s.intensities[0] >= 251.0,
        "{:?} {:?}",
        s.ranges,
        s.intensities
    );
}

#[test]
fn grazing_dropout_loses_the_expected_fraction() {
    // A beam at 70 deg meets the wall x = 1 at 70 deg incidence (2.9 m away):
    // loss (70 - 60) / (80 - 60) = 0.5.
    let world = World {
        sonar: None,
        name: "near wall".into(),
        segments: vec![seg([1.0, -50.0], [1.0, 50.0], Material::Wall)],
    };
    let model = with(
        SensorModel::default(),
        Effect::GrazingDropout(GrazingDropout {
            onset_deg: 60.0,
            full_deg: 80.0,
        }),
    );
    let n = 4000;
    let rate = return_rate(&world, &model, 70.0, n);
    assert!((rate - 0.5).abs() < tolerance(0.5, n), "{rate}");
    // Below the onset nothing is lost; past full_deg (82 deg, 7.2 m away) everything is.
    assert_eq!(return_rate(&world, &model, 50.0, 500), 1.0);
    assert_eq!(return_rate(&world, &model, 82.0, 500), 0.0);
    assert_eq!(
        return_rate(&world, &SensorModel::default(), 82.0, 500),
        1.0,
        "without the effect it returns"
    );
}

#[test]
fn random_dropout_loses_its_probability() {
    let model = with(
        SensorModel::default(),
        Effect::RandomDropout(RandomDropout { prob: 0.2 }),
    );
    let n = 4000;
    let rate = return_rate(&walls(vec![]), &model, 0.0, n);
    assert!((rate - 0.8).abs() < tolerance(0.8, n), "{rate}");
}

#[test]
fn low_reflectivity_dropout_cuts_dark_surfaces_beyond_its_range() {
    let model = with(
        SensorModel::default(),
        Effect::LowReflectivityDropout(LowReflectivityDropout {
            max_range_dark_m: 4.0,
        }),
    );
    let near = walls(vec![seg([3.0, -1.0], [3.0, 1.0], Material::Dark)]);
    let far = World {
        sonar: None,
        name: "far".into(),
        segments: vec![seg([4.5, -1.0], [4.5, 1.0], Material::Dark)],
    };
    assert_eq!(
        return_rate(&near, &model, 0.0, 200),
        1.0,
        "dark at 3 m returns"
    );
    assert_eq!(
        return_rate(&far, &model, 0.0, 200),
        0.0,
        "dark at 4.5 m does not"
    );
    assert_eq!(
        return_rate(&far, &SensorModel::default(), 0.0, 200),
        1.0,
        "without the effect it does"
    );
}

#[test]
fn range_bias_and_scale_shift_every_return() {
    let g = ScanGeometry::default_laser();
    let plain = sweep(&walls(vec![]), &noiseless(), &g, &still, 0);
    let biased = sweep(
        &walls(vec![]),
        &with(noiseless(), Effect::RangeBias(RangeBias { bias_m: 0.1 })),
        &g,
        &still,
        0,
    );
    let scaled = sweep(
        &walls(vec![]),
        &with(noiseless(), Effect::RangeScale(RangeScale { scale: 1.02 })),
        &g,
        &still,
        0,
    );
    let mut compared = 0;
    for i in 0..g.beams {
        if plain.is_return(i) && biased.is_return(i) && scaled.is_return(i) {
            assert!((biased.ranges[i] - plain.ranges[i] - 0.1).abs() < 1e-5);
            assert!((scaled.ranges[i] - plain.ranges[i] * 1.02).abs() < 1e-5);
            compared += 1;
        }
    }
    assert!(compared > 100, "{compared}");
}

#[test]
fn mount_yaw_rotates_the_scan_by_exactly_the_angle() {
    // 2 degrees is 4 beams of 0.5 degrees: beam i now sees what beam i + 4 saw.
    let g = ScanGeometry::default_laser();
    let world = walls(vec![
        seg([1.0, 2.0], [3.0, 2.5], Material::Wall),
        seg([-2.0, -3.0], [0.5, -1.0], Material::Metal),
    ]);
    let plain = sweep(&world, &noiseless(), &g, &still, 0);
    let turned = sweep(
        &world,
        &with(noiseless(), Effect::MountYaw(MountYaw { yaw_deg: 2.0 })),
        &g,
        &still,
        0,
    );
    for i in 0..g.beams - 4 {
        assert_eq!(plain.is_return(i + 4), turned.is_return(i), "beam {i}");
        if turned.is_return(i) {
            assert!(
                (turned.ranges[i] - plain.ranges[i + 4]).abs() < 1e-4,
                "beam {i}: {} vs {}",
                turned.ranges[i],
                plain.ranges[i + 4]
            );
        }
    }
}

#[test]
fn mount_offset_moves_the_laser_between_the_walls() {
    // Walls at x = -5 and 5, the robot at the origin facing +x. A laser 0.3 m
    // ahead of its mount and 0.2 m to its left reads 4.7 m ahead (beam at 0
    // deg) and 5.3 m behind; beam k off the axis meets x = 5 at 4.7 / cos.
    let offset = Effect::MountOffset(MountOffset { x_m: 0.3, y_m: 0.2 });
    let model = with(noiseless(), offset);
    let range_at = |deg: f64| {
        let s = sweep(&walls(vec![]), &model, &one_beam(deg), &still, 0);
        s.ranges[0] as f64
    };
    assert!((range_at(0.0) - 4.7).abs() < 1e-4, "{}", range_at(0.0));
    assert!((range_at(179.9) - 5.3 / 179.9f64.to_radians().cos().abs()).abs() < 1e-4);
    assert!((range_at(30.0) - 4.7 / 30f64.to_radians().cos()).abs() < 1e-4);
    // Off to the left it sees a wall at y = 1 at 0.8 m, not 1 m.
    let side = walls(vec![seg([-4.0, 1.0], [4.0, 1.0], Material::Wall)]);
    let s = sweep(&side, &model, &one_beam(90.0), &still, 0);
    assert!((s.ranges[0] - 0.8).abs() < 1e-4, "{}", s.ranges[0]);
    // With a turn as well, the turn is about the moved laser: 90 deg + 90 deg
    // faces -x, from x = 0.3: 5.3 m to the wall at x = -5.
    let turned = with(model.clone(), Effect::MountYaw(MountYaw { yaw_deg: 90.0 }));
    let s = sweep(&walls(vec![]), &turned, &one_beam(90.0), &still, 0);
    assert!((s.ranges[0] - 5.3).abs() < 1e-4, "{}", s.ranges[0]);
}

#[test]
fn latency_measures_the_sweep_from_where_the_robot_stood_before_its_stamp() {
    // The robot drives +x at 1 m/s, stamped at 2 s: without latency it
    // stands at x = 2, 3 m from the wall at x = 5; measured 0.25 s before,
    // at x = 1.75, 3.25 m from it (and 6.75 m from the wall behind).
    let moving = |t: i64| Some(Pose2::new(t as f64 * 1e-9, 0.0, 0.0));
    let late = with(noiseless(), Effect::Latency(Latency { latency_s: 0.25 }));
    let range = |model: &SensorModel, deg: f64| {
        let tracer = Tracer::new(&walls(vec![]));
        let mut rng = frame_rng(42, 0);
        let s = simulate_scan(
            &tracer,
            model,
            &one_beam(deg),
            2_000_000_000,
            &moving,
            Pose2::IDENTITY,
            &mut rng,
        )
        .unwrap();
        s.scan.ranges[0] as f64
    };
    assert!((range(&noiseless(), 0.0) - 3.0).abs() < 1e-4);
    assert!(
        (range(&late, 0.0) - 3.25).abs() < 1e-4,
        "{}",
        range(&late, 0.0)
    );
    assert!((range(&late, 179.99) - 6.75).abs() < 1e-3);
}

#[test]
fn motion_distortion_shifts_the_last_beam_by_the_motion_in_scan_time() {
    // The robot drives +x at 1 m/s; the sweep takes 0.1 s over 720 beams.
    let moving = |t: i64| Some(Pose2::new(t as f64 * 1e-9, 0.0, 0.0));
    let g = ScanGeometry::default_laser();
    let plain = sweep(&walls(vec![]), &noiseless(), &g, &moving, 0);
    let distorted = sweep(
        &walls(vec![]),
        &with(noiseless(), Effect::MotionDistortion(MotionDistortion {})),
        &g,
        &moving,
        0,
    );
    // Beam 0 is measured at the stamp: unchanged.
    assert!((distorted.ranges[0] - plain.ranges[0]).abs() < 1e-5);
    // The last beam (179.5 deg, towards the wall x = -5) is measured 719/720 of 0.1 s later,
    // 0.0999 m farther from that wall: its range grows by 0.0999 / cos(0.5 deg).
    let last = g.beams - 1;
    let expected = 0.1 * 719.0 / 720.0 / 0.5f64.to_radians().cos();
    assert!(
        ((distorted.ranges[last] - plain.ranges[last]) as f64 - expected).abs() < 1e-4,
        "{} vs {}",
        distorted.ranges[last],
        plain.ranges[last]
    );
    // Beam 360 (0 deg, towards x = 5) is measured half a sweep later: 0.05 m nearer.
    assert!(((plain.ranges[360] - distorted.ranges[360]) as f64 - 0.05).abs() < 1e-4);
}

#[test]
fn mixed_pixels_fall_between_foreground_and_background() {
    // A post at x = 2 covering y in [-0.3, 0.3] in front of the wall at x = 5: its edge
    // beams have neighbours 3 m farther; with prob 1 those far beams report a range in between.
    let world = walls(vec![seg([2.0, -0.3], [2.0, 0.3], Material::Wall)]);
    let model = with(
        noiseless(),
        Effect::MixedPixels(MixedPixels {
            jump_m: 0.3,
            prob: 1.0,
        }),
    );
    let g = ScanGeometry::default_laser();
    let plain = sweep(&world, &noiseless(), &g, &still, 0);
    let mixed = sweep(&world, &model, &g, &still, 0);
    let mut edges = 0;
    for i in 1..g.beams - 1 {
        let far_side = plain.is_return(i)
            && [i - 1, i + 1]
                .iter()
                .any(|&j| plain.is_return(j) && plain.ranges[i] - plain.ranges[j] > 0.3);
        if far_side {
            edges += 1;
            assert!(
                mixed.ranges[i] < plain.ranges[i] && mixed.ranges[i] > 2.0,
                "beam {i}: {}",
                mixed.ranges[i]
            );
        } else if plain.is_return(i) {
            assert!(
                (mixed.ranges[i] - plain.ranges[i]).abs() < 1e-6,
                "beam {i} is not at an edge"
            );
        }
    }
    assert_eq!(edges, 2, "one far-side beam at each edge of the post");
}

#[test]
fn a_run_does_not_depend_on_the_thread_count() {
    use mirrorscope::sim::{Trajectory, simulate_run};
    let world = walls(vec![
        seg([1.0, -1.0], [1.0, 1.0], Material::Mirror),
        seg([-2.0, 2.0], [2.0, 2.5], Material::Glass),
    ]);
    let t = Trajectory::from_toml_str(
        "waypoints = [[0.0, 0.0], [3.0, 1.0], [-3.0, -1.0]]\nspeed = 1.0\n",
    )
    .unwrap();
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| simulate_run(&world, &SensorModel::default(), &t, 5))
    };
    let (one, four) = (run(1), run(4));
    assert!(one.frames.len() > 50);
    for (a, b) in one.frames.iter().zip(&four.frames) {
        assert_eq!(
            (a.stamp_ns, &a.scan, a.truth, a.odom),
            (b.stamp_ns, &b.scan, b.truth, b.odom)
        );
    }
    // And another seed gives another run.
    let other = simulate_run(&world, &SensorModel::default(), &t, 6);
    assert_ne!(other.frames[10].scan.ranges, one.frames[10].scan.ranges);
}

#[test]
fn range_noise_has_the_spec_sigma() {
    // sigma = sigma0 + sigma1 * range: 0.02 + 0.01 * 5 = 0.07 m on the wall 5 m ahead.
    let mut model = SensorModel::default();
    for e in &mut model.effects {
        if let Effect::RangeNoise(n) = e {
            n.sigma0_m = 0.02;
            n.sigma1 = 0.01;
        }
    }
    let n = 4000;
    let r: Vec<f64> = (0..n)
        .map(|k| sweep(&walls(vec![]), &model, &one_beam(0.0), &still, k).ranges[0] as f64)
        .collect();
    let mean = r.iter().sum::<f64>() / n as f64;
    let sd = (r.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    assert!(
        (mean - 5.0).abs() < 3.0 * 0.07 / (n as f64).sqrt(),
        "{mean}"
    );
    // The standard error of a sample sd is sigma / sqrt(2 (n - 1)).
    assert!(
        (sd - 0.07).abs() < 3.0 * 0.07 / (2.0 * (n - 1) as f64).sqrt(),
        "{sd}"
    );
}

#[test]
fn the_facing_mirror_scene_has_multiple_reflections() {
    use mirrorscope::io::read_world_file;
    use mirrorscope::sim::trace_scan;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let world = read_world_file(&root.join("assets/worlds/zhu_facing.toml")).unwrap();
    let tracer = Tracer::new(&world);
    // Between the 80 cm and 40 cm mirrors facing each other across the corridor.
    let at = |_| Some(Pose2::new(3.4, 1.5, 0.0));
    let traces = trace_scan(
        &tracer,
        &SensorModel::default(),
        &ScanGeometry::default_laser(),
        0,
        &at,
        Pose2::IDENTITY,
    )
    .unwrap();
    let multi = traces.iter().filter(|t| t.bounces >= 2).count();
    assert!(multi > 0, "no beam bounces twice");
}

#[test]
fn models_save_and_load_through_files() {
    use mirrorscope::io::{read_model_file, write_model_file};
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("model.toml");
    let model = with(
        SensorModel::default(),
        Effect::GrazingDropout(GrazingDropout {
            onset_deg: 55.0,
            full_deg: 85.0,
        }),
    );
    write_model_file(&model, &path).unwrap();
    assert_eq!(read_model_file(&path).unwrap(), model);
    std::fs::write(&path, "[[effects]]\nname = \"range_scale\"\nscale = 7.0\n").unwrap();
    let e = read_model_file(&path).unwrap_err().to_string();
    assert!(e.contains("model.toml") && e.contains("scale"), "{e}");
    // A world file's errors name the file and the segment.
    let world = dir.path().join("w.toml");
    std::fs::write(
        &world,
        "[[segments]]\nfrom = [0.0, 0.0]\nto = [0.0, 0.0]\nmaterial = \"wall\"\n",
    )
    .unwrap();
    let e = mirrorscope::io::read_world_file(&world)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("w.toml") && e.contains("segments[0] (the 1st segment)"),
        "{e}"
    );
}
