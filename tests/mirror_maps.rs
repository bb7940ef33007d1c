//! Yang & Wang and the fused detector over whole recordings whose mirrors are
//! known, evaluated like the papers' tables: each true mirror found with its
//! length (detected / true) within a tolerance of 100%, no false mirrors, no
//! glass taken for a mirror. What a detector does not meet is run and
//! printed, not held (issue 4's closing note lists it with its numbers). Zhu's
//! detector is held in `zhu_detect.rs`.

mod common;

use std::path::{Path, PathBuf};

use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::pipeline::{DetectorKind, Params, RunReport, run_mirrors, run_report};
use mirrorscope::record::Recording;

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Runs `detector` on `file` and prints its evaluation.
fn run(file: &str, detector: DetectorKind) -> RunReport {
    run_with(
        file,
        &Params {
            detector,
            ..Params::default()
        },
    )
}

/// Runs `params` on `file` and prints its evaluation.
fn run_with(file: &str, params: &Params) -> RunReport {
    let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
    run_on(file, &rec, params)
}

/// Runs `params` on `rec` (named `name`) and prints its evaluation.
fn run_on(name: &str, rec: &Recording, params: &Params) -> RunReport {
    let report = run_report(name, rec, &run_mirrors(rec, params), params);
    let e = report
        .evaluation
        .as_ref()
        .expect("the recording has a world");
    let acc: Vec<String> = e
        .true_mirrors
        .iter()
        .map(|r| format!("{:.1}%", 100.0 * r.length_accuracy))
        .collect();
    eprintln!(
        "{name} {}: length accuracy [{}], {} false, {} glass as mirror, {} windows",
        params.detector.name(),
        acc.join(" "),
        e.false_mirrors,
        e.glass_as_mirror,
        report.windows.len()
    );
    report
}

/// Holds the thresholds on `file`: every true mirror at least 98% of its length
/// (the bound) and at most `over` longer, its line within
/// `max_angle_deg` of the true one, nothing false.
fn hold(file: &str, detector: DetectorKind, over: f64, max_angle_deg: f64) {
    let params = Params {
        detector,
        ..Params::default()
    };
    hold_with(file, &params, over, max_angle_deg);
}

/// [`hold`] with `params`.
fn hold_with(file: &str, params: &Params, over: f64, max_angle_deg: f64) {
    hold_report(file, &run_with(file, params), params, over, max_angle_deg);
}

/// [`hold`] on a report of `params` on `name`.
fn hold_report(name: &str, report: &RunReport, params: &Params, over: f64, max_angle_deg: f64) {
    let detector = params.detector;
    let e = report.evaluation.as_ref().unwrap();
    for r in &e.true_mirrors {
        assert!(
            r.length_accuracy >= 0.98 && r.length_accuracy <= 1.0 + over,
            "{name} {}: mirror {:?}-{:?}: {r:?}",
            detector.name(),
            r.from,
            r.to
        );
        assert!(
            r.angle_error_deg.is_some_and(|a| a <= max_angle_deg),
            "{name} {}: mirror {:?}-{:?}: {r:?}",
            detector.name(),
            r.from,
            r.to
        );
    }
    assert_eq!(e.false_mirrors, 0, "{name} {}", detector.name());
    assert_eq!(e.glass_as_mirror, 0, "{name} {}", detector.name());
}

const HELD: [&str; 8] = [
    "../shared/data/independent/corridor60.mcap",
    "../shared/data/independent/yw_corridor.mcap",
    "../shared/data/independent/hidden_none.mcap",
    "recordings/zhu_corridor.mcap",
    "recordings/zhu_classroom.mcap",
    "recordings/zhu_facing.mcap",
    "recordings/yw_corridor.mcap",
    "recordings/lab.mcap",
];

/// The mirror-clad pillars: four mirrors around a box, with symmetric desks.
const PILLARS: [&str; 2] = [
    "../shared/data/independent/box4.mcap",
    "recordings/zhu_box.mcap",
];

/// hidden_mount_yaw's recorded laser mount is deliberately wrong (finding that
/// is the model-gap workflow's job), so every line lands turned.
const MISCALIBRATED: &str = "../shared/data/independent/hidden_mount_yaw.mcap";

#[test]
fn fused_finds_every_mirror_and_nothing_else() {
    // Over: Eq. 12 keeps the farthest ends ever seen, so the noise of the
    // farthest one shows: within 1.5% (zhu_classroom's 30 cm mirrors 101.2%).
    // While Zhu's segments were weighed ten times surer of their offset than
    // the gaps (`segment_sigma_rho_m` 0.02 m), their few lines pulled a track
    // off its mirror by 5 mm, which grazing beams turned into ends 1-2 cm
    // out (zhu_classroom's 104.4%, corridor60's 103.5%); and while a
    // segment's ends were taken on its own line, not crossed with the
    // track's, one frame's offset error put them up to 8 mm out (corridor60
    // 101.9%, box4's faces 101.3% and 101.2%).
    // Angle: within 0.15 deg where a mirror sits in a surface (0.09 at
    // worst), 0.3 deg on the pillars' 40 cm faces (0.24). Before Zhu's runs
    // cut by the sweep's edge were left out, both yw_corridor recordings had
    // their mirror 0.33-0.36 deg off, the bias of those runs.
    for file in HELD {
        hold(file, DetectorKind::Fused, 0.015, 0.15);
    }
    for file in PILLARS {
        hold(file, DetectorKind::Fused, 0.015, 0.3);
    }
    let r = run(MISCALIBRATED, DetectorKind::Fused);
    assert_eq!(r.evaluation.unwrap().glass_as_mirror, 0);
}

#[test]
fn yang_wang_finds_every_mirror_and_nothing_else() {
    // Within 0.2 deg: zhu_classroom's 30 cm mirror 9 m along the room is met
    // by gaps read from their far edge too (obliquely, the line less sure)
    // since the gaps are read both ways round, 0.17 deg off (0.11 when only
    // the anticlockwise reading counted, and a laser sweeping clockwise then
    // missed 38% of the lab's observations).
    for file in HELD {
        hold(file, DetectorKind::YangWang, 0.05, 0.2);
    }
    // The pillars: the faces beside the box's corner pieces (horizontal, 5 cm
    // of wall on their line at each end) are holes in a surface, and found; the
    // side faces have no surface on their line beside them, so no gap is
    // bounded there and Yang & Wang's prediction does not apply. Nothing false
    // either way: the back of a face, 40 cm behind, is another mirror, not
    // this one seen again (a mirror reflects on one side only).
    for file in PILLARS {
        let e = run(file, DetectorKind::YangWang).evaluation.unwrap();
        for r in e.true_mirrors.iter().filter(|r| r.from[1] == r.to[1]) {
            assert!(
                r.length_accuracy >= 0.98 && r.length_accuracy <= 1.05,
                "{file}: {r:?}"
            );
        }
        assert_eq!((e.false_mirrors, e.glass_as_mirror), (0, 0), "{file}");
    }
    let r = run(MISCALIBRATED, DetectorKind::YangWang);
    assert_eq!(r.evaluation.unwrap().glass_as_mirror, 0);
}

/// hidden_mount_yaw's laser is turned 2 deg from its recorded mount (its
/// answer key says so). Uncalibrated, every line lands turned; with the
/// key's turn as the parameters' `[laser]` calibration both track-based
/// detectors meet the thresholds the well-mounted recordings meet, and the
/// fused one finds the pane whole.
#[test]
fn a_miscalibrated_laser_given_its_turn_meets_the_thresholds() {
    let key: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(path(
            "../shared/data/independent/hidden_mount_yaw.truth.json",
        ))
        .unwrap(),
    )
    .unwrap();
    assert_eq!(key["hidden_effect"], "mount_yaw");
    let yaw_deg = key["hidden_params"]["yaw_deg"].as_f64().unwrap();
    let plain = run(MISCALIBRATED, DetectorKind::Fused);
    assert_eq!(plain.laser, None, "no calibration, none reported");
    // Uncalibrated, no mirror is where it is: each lands turned by more than
    // a degree, or so far off its line that it is not found at all (the
    // first mirror, seen mostly by gaps from along the wall: a turned sweep
    // keeps each line's distance from the laser, so a line seen from 2 m
    // along lands 7 cm off there, and one counted false instead).
    let uncalibrated = plain.evaluation.unwrap();
    assert!(
        uncalibrated
            .true_mirrors
            .iter()
            .all(|r| r.detected_id.is_none() || r.angle_error_deg.is_some_and(|a| a > 1.0)),
        "{uncalibrated:?}"
    );
    assert!(
        uncalibrated
            .true_mirrors
            .iter()
            .any(|r| r.detected_id.is_some()),
        "{uncalibrated:?}"
    );
    for detector in [DetectorKind::Fused, DetectorKind::YangWang] {
        let mut params = Params {
            detector,
            ..Params::default()
        };
        params.laser.mount_yaw_deg = yaw_deg;
        hold_with(MISCALIBRATED, &params, 0.05, 0.15);
        let report = run_with(MISCALIBRATED, &params);
        assert_eq!(report.laser, Some(params.laser));
        if detector == DetectorKind::Fused {
            hold_panes_whole(&report);
        }
    }
}

/// The lab run simulated with the default model and a laser that scales
/// its ranges by 1.01 and then adds 5 cm (hidden, as hidden_mount_yaw hides
/// its turn). Uncalibrated, the mirrors are missed; with that calibration
/// as the parameters' `[laser]`, the fused detector meets the thresholds of
/// the well-calibrated recordings.
#[test]
fn ranges_offset_and_scaled_given_their_calibration_meet_the_thresholds() {
    use mirrorscope::sim::effects::{RangeBias, RangeScale};
    use mirrorscope::sim::{Effect, SensorModel};
    let mut model = SensorModel::default();
    model
        .effects
        .push(Effect::RangeScale(RangeScale { scale: 1.01 }));
    model
        .effects
        .push(Effect::RangeBias(RangeBias { bias_m: 0.05 }));
    let rec = common::simulated("lab", &model, 11);
    let mut params = Params::default();
    let plain = run_on("lab-ranges", &rec, &params);
    // Uncalibrated (seen: both mirrors placed 7-8 cm off their lines, so
    // neither counts as found and both count as false).
    assert!(
        !meets_the_thresholds("lab-ranges, uncalibrated", &plain),
        "uncalibrated, the run should miss"
    );
    params.laser.range_scale = 1.01;
    params.laser.range_bias_m = 0.05;
    let fixed = run_on("lab-ranges", &rec, &params);
    hold_report("lab-ranges", &fixed, &params, 0.05, 0.15);
    hold_panes_whole(&fixed);
}

/// Whether every true mirror of `report` was found at 98-105% of its length,
/// within 5 cm and 0.15 deg of its line, with no false mirror (what
/// [`hold_report`] asks, as a yes or no); prints what was found under `name`.
fn meets_the_thresholds(name: &str, report: &RunReport) -> bool {
    let e = report.evaluation.as_ref().unwrap();
    let found: Vec<String> = e
        .true_mirrors
        .iter()
        .map(|r| {
            format!(
                "{:.1}% at {:?} m, {:?} deg",
                100.0 * r.length_accuracy,
                r.offset_error_m,
                r.angle_error_deg
            )
        })
        .collect();
    println!("{name}: {found:?}, {} false mirrors", e.false_mirrors);
    e.true_mirrors.iter().all(|r| {
        (0.98..=1.05).contains(&r.length_accuracy)
            && r.offset_error_m < Some(0.05)
            && r.angle_error_deg < Some(0.15)
    }) && e.false_mirrors == 0
}

/// The lab run simulated with its laser sitting 10 cm behind and 6 cm to
/// the left of where `/tf_static` puts it (`mount_offset`, hidden). The
/// robot turns, so the error moves every return by a different amount: the
/// mirrors' lines smear (seen: neither mirror found, 3 false mirrors, the
/// pane missed and a false window). Given the offset as the parameters' `[laser]
/// mount_x_m` and `mount_y_m`, the fused detector meets the thresholds of
/// the well-mounted recordings.
#[test]
fn a_laser_off_its_mount_given_its_calibration_meets_the_thresholds() {
    use mirrorscope::sim::Effect;
    use mirrorscope::sim::effects::MountOffset;
    let offset = MountOffset {
        x_m: -0.1,
        y_m: 0.06,
    };
    let model = common::default_model_with(Effect::MountOffset(offset.clone()));
    let rec = common::simulated("lab", &model, 11);
    let mut params = Params::default();
    let plain = run_on("lab-offset", &rec, &params);
    assert!(
        !meets_the_thresholds("lab-offset, uncalibrated", &plain),
        "uncalibrated, the run should miss"
    );
    params.laser.mount_x_m = offset.x_m;
    params.laser.mount_y_m = offset.y_m;
    let fixed = run_on("lab-offset", &rec, &params);
    hold_report("lab-offset", &fixed, &params, 0.05, 0.15);
    hold_panes_whole(&fixed);
    assert_eq!(fixed.laser, Some(params.laser));
}

/// The lab run simulated with a laser whose driver stamps each sweep 60 ms
/// after it was measured (`latency`, hidden): placed by the pose at the
/// stamp, every sweep is off by the robot's move and turn in that time
/// (seen: the mirrors 139% and 152% of their length, 0.19 and 0.42 deg off,
/// two false windows). Given the latency as the parameters' `[laser] latency_s`, the fused
/// detector meets the thresholds of the recordings stamped on time.
#[test]
fn a_laser_stamped_late_given_its_latency_meets_the_thresholds() {
    use mirrorscope::sim::Effect;
    use mirrorscope::sim::effects::Latency;
    let model = common::default_model_with(Effect::Latency(Latency { latency_s: 0.06 }));
    let rec = common::simulated("lab", &model, 11);
    let mut params = Params::default();
    let plain = run_on("lab-late", &rec, &params);
    assert!(
        !meets_the_thresholds("lab-late, placed by the stamp", &plain),
        "placed by the stamp, the run should miss"
    );
    params.laser.latency_s = 0.06;
    let fixed = run_on("lab-late", &rec, &params);
    hold_report("lab-late", &fixed, &params, 0.05, 0.15);
    hold_panes_whole(&fixed);
    assert_eq!(fixed.laser, Some(params.laser));
}

/// The lab run simulated with the default model and a laser that sweeps
/// while the robot moves (`motion_distortion`: beam i measured at its own
/// moment, 0.1 s a sweep, turns at up to 60 deg/s). Placed by the scan's
/// stamp, the mirrors come out 115-120% of their length and a false window
/// shows; with `[laser] deskew` the fused detector meets the thresholds of
/// the recordings measured at once.
#[test]
fn a_laser_sweeping_while_it_moves_meets_the_thresholds_once_deskewed() {
    use mirrorscope::sim::Effect;
    let model = common::default_model_with(Effect::MotionDistortion(Default::default()));
    let rec = common::simulated("lab", &model, 11);
    let mut params = Params::default();
    let plain = run_on("lab-sweeping", &rec, &params);
    let e = plain.evaluation.as_ref().unwrap();
    assert!(
        e.true_mirrors.iter().any(|r| r.length_accuracy > 1.1),
        "placed by the stamp, the mirrors should smear: {e:?}"
    );
    params.laser.deskew = true;
    let fixed = run_on("lab-sweeping", &rec, &params);
    // Angle: within the 0.15 deg of a sweep measured at once. Zhu's line is
    // perpendicular to the direction the head-on beams were measured along
    // (the deskewed sweep's headings); perpendicular to their bearing seen
    // from the stamp, it is off by the parallax of the laser's move (seen:
    // 0.18 deg here, and 0.46 on zhu_classroom).
    hold_report("lab-sweeping", &fixed, &params, 0.05, 0.15);
    hold_panes_whole(&fixed);
    assert_eq!(fixed.laser, Some(params.laser));
}

/// Every pane of a fused run's recording found as a window within 2% of its
/// length, and no window where there is no pane.
fn hold_panes_whole(report: &RunReport) {
    let w = report
        .evaluation
        .as_ref()
        .unwrap()
        .windows
        .as_ref()
        .unwrap();
    assert!(
        w.false_windows == 0
            && !w.true_windows.is_empty()
            && w.true_windows
                .iter()
                .all(|r| (r.length_accuracy - 1.0).abs() <= 0.02),
        "{w:?}"
    );
}

/// The fused detector reports each glass pane as a window (head-on returns
/// near normal incidence, see-through beams elsewhere) and nothing else as one.
#[test]
fn fused_reports_every_pane_as_a_window_and_nothing_else() {
    for file in [
        "../shared/data/independent/yw_corridor.mcap",
        "../shared/data/independent/hidden_none.mcap",
        "recordings/yw_corridor.mcap",
        "recordings/lab.mcap",
    ] {
        let report = run(file, DetectorKind::Fused);
        let w = report.evaluation.unwrap().windows.unwrap();
        assert!(!w.true_windows.is_empty(), "{file}");
        for r in &w.true_windows {
            assert!(
                (r.length_accuracy - 1.0).abs() <= 0.02,
                "{file}: pane {:?}-{:?}: {r:?}",
                r.from,
                r.to
            );
            // Along the pane: the runs a SICK's sweep edge cuts, driving along
            // the corridor's pane, once tilted it by 0.5 deg (0.9 deg in the
            // independent corridor); their angle now counts for little
            // (`track.cut_run_sigma_alpha_deg`).
            let angle = r.angle_error_deg.unwrap();
            assert!(angle <= 0.35, "{file}: pane {:?}: {angle} deg", r.from);
            assert!(r.endpoint_error_m.unwrap() <= 0.015, "{file}: {r:?}");
        }
        assert_eq!(w.false_windows, 0, "{file}");
        // Where there are sonars (Yang & Wang's corridor), they echo from the pane
        // and the mirror alike and never answer from beyond them.
        if file.contains("yw_corridor") {
            for m in report.mirrors.iter().chain(&report.windows) {
                let e = m.evidence.as_ref().unwrap();
                assert!(e.sonar_echoes > 10 && e.sonar_through == 0, "{file}: {e:?}");
            }
        }
    }
    // Scenes without glass report no windows.
    for file in HELD
        .iter()
        .chain(&PILLARS)
        .filter(|f| !f.contains("yw_corridor") && !f.contains("hidden_none") && !f.contains("lab"))
    {
        assert!(run(file, DetectorKind::Fused).windows.is_empty(), "{file}");
    }
}

/// Sweeps no reader would let through unchecked still never panic a detector:
/// empty, one beam, all NaN or infinite, saturated intensities on no returns,
/// mismatched intensities, a missing pose, a sonar with NaN range.
#[test]
fn degenerate_sweeps_give_no_mirrors_and_no_panic() {
    use mirrorscope::geom::Pose2;
    use mirrorscope::record::{Frame, Recording, Scan, SonarReading};
    let scan = |ranges: Vec<f32>, intensities: Vec<f32>| Scan {
        angle_min: -1.0,
        angle_increment: 0.01,
        range_min: 0.1,
        range_max: 10.0,
        ranges,
        intensities,
        ..Default::default()
    };
    let sweeps = [
        scan(vec![], vec![]),
        scan(vec![2.0], vec![255.0]),
        scan(vec![f32::NAN; 200], vec![255.0; 200]),
        scan(vec![f32::INFINITY; 200], vec![]),
        scan(
            (0..200)
                .map(|i| if i % 2 == 0 { f32::NAN } else { 3.0 })
                .collect(),
            vec![255.0; 200],
        ),
        scan(vec![1.0; 200], vec![255.0; 3]),
        scan(vec![1e30; 200], vec![255.0; 200]),
    ];
    let mut rec = Recording::default();
    for (i, s) in sweeps.into_iter().enumerate() {
        rec.frames.push(Frame {
            stamp_ns: i as i64,
            scan: s,
            pose: (i != 3).then(|| Pose2::new(0.0, 0.0, 0.0)),
            sonar: vec![SonarReading {
                topic: "/sonar/0".into(),
                frame_id: "sonar_0".into(),
                stamp_ns: i as i64,
                field_of_view: 0.4,
                min_range: 0.1,
                max_range: 5.0,
                range: f32::NAN,
            }],
        });
    }
    for detector in DetectorKind::ALL {
        let params = Params {
            detector,
            ..Params::default()
        };
        let run = run_mirrors(&rec, &params);
        let report = run_report("degenerate", &rec, &run, &params);
        assert!(report.mirrors.is_empty(), "{}", detector.name());
        assert_eq!(run.detect_us.len(), rec.len());
    }
}

/// The lab driven for several laps (the bundled recording is one): hundreds of
/// observations make head-on tracks certain, so the free-standing metal cabinet
/// and the bright free wall, whose lines the beams past their ends cross, must
/// not become windows or mirrors as the see-through and reflected votes of
/// those beams pile up; the frames that see them solid at a slant outvote them.
/// (Before that vote: 4 laps, 7 false windows; 8 laps, 9 false windows and 2 false mirrors.)
#[test]
fn laps_of_the_lab_grow_no_false_windows_or_mirrors() {
    use mirrorscope::io::{assemble, read_trajectory_file, read_world_file, sim_run_to_store};
    use mirrorscope::sim::{SensorModel, simulate_run};
    let world = read_world_file(&path("assets/worlds/lab.toml")).unwrap();
    let mut trajectory = read_trajectory_file(&path("assets/trajectories/lab.toml")).unwrap();
    trajectory.laps = 4;
    let sim = simulate_run(&world, &SensorModel::default(), &trajectory, 1);
    let store = sim_run_to_store(&sim);
    let rec = assemble(store, Path::new("lab x4"), &TopicChoice::default(), vec![]).unwrap();
    assert!(rec.len() > 2000, "{}", rec.len());
    let params = Params::default();
    let report = run_report("lab x4", &rec, &run_mirrors(&rec, &params), &params);
    let e = report.evaluation.unwrap();
    for r in &e.true_mirrors {
        assert!(
            r.length_accuracy >= 0.98 && r.length_accuracy <= 1.05,
            "{r:?}"
        );
    }
    assert_eq!((e.false_mirrors, e.glass_as_mirror), (0, 0));
    let w = e.windows.unwrap();
    assert_eq!(w.true_windows.len(), 1);
    assert!(
        (w.true_windows[0].length_accuracy - 1.0).abs() <= 0.02,
        "{w:?}"
    );
    assert_eq!(w.false_windows, 0, "{:?}", report.windows);
}

/// `rec` moved by `(dx, dy)`: its poses and its world (the scans are in the laser frame).
fn moved(rec: &Recording, dx: f64, dy: f64) -> Recording {
    let mut m = rec.clone();
    for f in &mut m.frames {
        if let Some(p) = &mut f.pose {
            p.x += dx;
            p.y += dy;
        }
    }
    // The frames carry every scan's pose; the stream between them only serves deskewing.
    m.poses = mirrorscope::record::PoseTrack::new(Vec::new());
    if let Some(w) = &mut m.world {
        for s in &mut w.segments {
            s.from = [s.from[0] + dx, s.from[1] + dy];
            s.to = [s.to[0] + dx, s.to[1] + dy];
        }
    }
    m
}

#[test]
fn a_building_in_utm_coordinates_meets_the_thresholds_as_at_the_origin() {
    // A UTM easting and northing: the lab 5,000 km from the map's origin.
    // Before the EKF fused its lines about the mirror, yang-wang found 6
    // mirrors there for 2 (1 cm off already at 100 m, 6 cm at 1 km).
    let rec = read_recording(
        &path("recordings/lab.mcap"),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let (dx, dy) = (500_123.4, 5_000_321.7);
    let far = moved(&rec, dx, dy);
    for detector in [DetectorKind::YangWang, DetectorKind::Fused] {
        let params = Params {
            detector,
            ..Params::default()
        };
        let report = run_on("lab in UTM", &far, &params);
        hold_report("lab in UTM", &report, &params, 0.05, 0.15);
        // The same mirrors as at the origin, moved.
        let near = run_on("lab", &moved(&rec, 0.0, 0.0), &params);
        assert_eq!(
            report.mirrors.len(),
            near.mirrors.len(),
            "{}",
            detector.name()
        );
        for (a, b) in report.mirrors.iter().zip(&near.mirrors) {
            for (p, q) in [(a.start, b.start), (a.end, b.end)] {
                assert!(
                    (p[0] - dx - q[0]).hypot(p[1] - dy - q[1]) < 1e-4,
                    "{}: {p:?} vs {q:?}",
                    detector.name()
                );
            }
        }
    }
}
