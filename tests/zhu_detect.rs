//! Zhu et al.'s per-frame detector on recordings whose mirrors are known.

mod common;

use std::path::{Path, PathBuf};

use mirrorscope::detect::zhu::{ZhuParams, detect, reference::detect_reference};
use mirrorscope::io::{TopicChoice, read_recording};

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

#[test]
fn corridor_segments_lie_on_the_true_mirror_and_match_the_reference() {
    for (file, mirror) in [
        (
            "../shared/data/independent/corridor60.mcap",
            ([6.0, 0.0], [6.6, 0.0]),
        ),
        ("recordings/zhu_corridor.mcap", ([6.05, 0.03], [6.65, 0.03])),
    ] {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        let params = ZhuParams::default();
        let (mut frames_with_segment, mut longest) = (0, 0.0f64);
        for (i, f) in rec.frames.iter().enumerate() {
            let fast = detect(&f.scan, &params);
            assert!(
                fast == detect_reference(&f.scan, &params),
                "{file} frame {i}: fast and reference differ"
            );
            let laser = rec.laser_pose(i).unwrap();
            for d in &fast {
                let Some([a, b]) = d.segment_in_map(&laser) else {
                    continue;
                };
                frames_with_segment += 1;
                // On the mirror's line (1 cm noise) and within its extent (plus d_limit).
                for p in [a, b] {
                    assert!((p[1] - mirror.0[1]).abs() < 0.03, "{file} frame {i}: {p:?}");
                    assert!(
                        p[0] > mirror.0[0] - 0.05 && p[0] < mirror.1[0] + 0.05,
                        "{file} frame {i}: {p:?}"
                    );
                }
                longest = longest.max((b[0] - a[0]).hypot(b[1] - a[1]));
            }
        }
        eprintln!(
            "{file}: {frames_with_segment} frames with a segment, longest {longest:.3} m of {:.3}",
            mirror.1[0] - mirror.0[0]
        );
        assert!(frames_with_segment > 5, "{file}");
        assert!(
            longest > 0.5 * (mirror.1[0] - mirror.0[0]),
            "{file}: longest {longest}"
        );
    }
}

/// The Sec. V map over whole recordings, evaluated like the paper's tables:
/// length accuracy (detected length / true length) at least 98% (and at most
/// 3% long) and no false mirrors, on every scene, the mirror box with its
/// symmetric desks and the facing mirrors included. The one mirror held to
/// less is hidden_none's second, which the laser meets head on only from 4.3
/// to 5 m away, where it sees directly few of the things the mirror shows:
/// a far point's partner must be one of them, so Zhu's pairs cover 65-75% of
/// the mirror per frame (seen on frames 84-99). It must be found, on its line
/// and no longer than it. (Its pairs' reflection points lie 4.4 cm apart
/// there, wider than d_limit: before `d_limit_beams` no cluster formed and the
/// mirror was not found at all.)
#[test]
fn the_mirror_map_recovers_the_true_mirrors() {
    use mirrorscope::pipeline::{DetectorKind, Params, run_mirrors, run_report};
    let params = Params {
        detector: DetectorKind::Zhu,
        ..Params::default()
    };
    for (file, only_from_afar) in [
        ("../shared/data/independent/corridor60.mcap", None),
        ("../shared/data/independent/box4.mcap", None),
        ("../shared/data/independent/yw_corridor.mcap", None),
        ("../shared/data/independent/hidden_none.mcap", Some(1)),
        ("recordings/zhu_corridor.mcap", None),
        ("recordings/zhu_classroom.mcap", None),
        ("recordings/zhu_facing.mcap", None),
        ("recordings/zhu_box.mcap", None),
        ("recordings/yw_corridor.mcap", None),
        ("recordings/lab.mcap", None),
    ] {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        let report = run_report(file, &rec, &run_mirrors(&rec, &params), &params);
        let e = report.evaluation.expect("the recording has a world");
        for (k, r) in e.true_mirrors.iter().enumerate() {
            eprintln!(
                "{file}: mirror {:?}-{:?}: length accuracy {:.1}%",
                r.from,
                r.to,
                100.0 * r.length_accuracy
            );
            let least = if only_from_afar == Some(k) {
                0.75
            } else {
                0.98
            };
            assert!(
                r.length_accuracy >= least && r.length_accuracy <= 1.03,
                "{file}: mirror {:?}-{:?}: {r:?}",
                r.from,
                r.to
            );
            // The line is perpendicular to the head-on beam (Eq. 1-5): within
            // 0.35 deg (0.28 at worst, zhu_box's small faces). On yw_corridor
            // the mirror lies at the first beam of the 180-degree sweep as the
            // robot drives along it, so every run of strong beams is cut by
            // the sweep's edge and its middle beam misses the normal: 0.53-0.56
            // deg, the paper's method where the sweep hides the normal (the
            // fused detector leaves those runs out, see tests/mirror_maps.rs).
            let most = if file.contains("yw_corridor") {
                0.75
            } else {
                0.35
            };
            assert!(
                r.angle_error_deg.is_some_and(|a| a <= most),
                "{file}: mirror {:?}-{:?}: {r:?}",
                r.from,
                r.to
            );
        }
        eprintln!(
            "{file}: {} false mirrors, {} panes taken for mirrors",
            e.false_mirrors, e.glass_as_mirror
        );
        assert_eq!((e.false_mirrors, e.glass_as_mirror), (0, 0), "{file}");
    }
}

/// Zhu's classroom simulated with a laser that sweeps while the robot moves
/// (`motion_distortion`: beam i measured at its own moment, 0.1 s a sweep).
/// Placed by the scan's stamp the mirrors smear (113-142% of their length);
/// deskewed (`[laser] deskew`), Zhu's map meets the thresholds of the
/// recordings measured at once. Its lines are perpendicular to the
/// directions the head-on beams were measured along: perpendicular to their
/// bearings seen from the stamp they were off by the parallax of the
/// laser's move (seen: 0.59, 0.21 and 0.42 deg).
#[test]
fn a_laser_sweeping_while_it_moves_is_deskewed_to_the_thresholds() {
    use mirrorscope::pipeline::{DetectorKind, Params, run_mirrors, run_report};
    use mirrorscope::sim::Effect;
    let model = common::default_model_with(Effect::MotionDistortion(Default::default()));
    let rec = common::simulated("zhu_classroom", &model, 1);
    let mut params = Params {
        detector: DetectorKind::Zhu,
        ..Params::default()
    };
    let evaluate = |params: &Params| {
        let report = run_report("sweeping", &rec, &run_mirrors(&rec, params), params);
        report.evaluation.expect("the recording has a world")
    };
    let plain = evaluate(&params);
    assert!(
        plain.true_mirrors.iter().any(|r| r.length_accuracy > 1.1),
        "placed by the stamp, the mirrors should smear: {plain:?}"
    );
    params.laser.deskew = true;
    let e = evaluate(&params);
    assert_eq!(e.true_mirrors.len(), 3);
    for r in &e.true_mirrors {
        eprintln!(
            "mirror {:?}-{:?}: length accuracy {:.1}%, angle {:?} deg",
            r.from,
            r.to,
            100.0 * r.length_accuracy,
            r.angle_error_deg
        );
        assert!(
            (0.98..=1.03).contains(&r.length_accuracy)
                && r.angle_error_deg.is_some_and(|a| a <= 0.15),
            "{r:?}"
        );
    }
    assert_eq!((e.false_mirrors, e.glass_as_mirror), (0, 0));
}

/// The tracker's walk gives the reference's segments on every frame of
/// recordings with straight, facing, boxed and grazing mirrors.
#[test]
fn the_cluster_walk_gives_the_references_segments() {
    use mirrorscope::detect::zhu::detect_segments;
    for file in [
        "../shared/data/independent/corridor60.mcap",
        "../shared/data/independent/box4.mcap",
        "../shared/data/independent/hidden_none.mcap",
        "recordings/zhu_facing.mcap",
        "recordings/zhu_box.mcap",
        "recordings/lab.mcap",
    ] {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        let params = ZhuParams::default();
        let mut segments = 0;
        for (i, f) in rec.frames.iter().enumerate() {
            let walk = detect_segments(&f.scan, &params);
            let reference = detect_reference(&f.scan, &params);
            assert_eq!(walk.len(), reference.len(), "{file} frame {i}");
            for (w, r) in walk.iter().zip(&reference) {
                assert_eq!(w.detection, r.detection, "{file} frame {i}");
                assert_eq!(w.segment, r.segment, "{file} frame {i}");
                segments += w.segment.is_some() as usize;
                // Every reflection point the walk used is one of the reference's, in the cluster.
                for (x, _) in &w.intersections {
                    assert!(
                        r.intersections
                            .iter()
                            .any(|(y, inside)| *inside && y.s == x.s),
                        "{file} frame {i}: {x:?}"
                    );
                }
            }
        }
        eprintln!("{file}: {segments} segments agree");
        assert!(segments > 0, "{file}");
    }
}

/// The same on deskewed sweeps, whose lines are perpendicular to the head-on
/// beams' headings rather than to their bearings: Zhu's classroom simulated
/// with a laser that sweeps while the robot moves.
#[test]
fn the_cluster_walk_gives_the_references_segments_on_deskewed_sweeps() {
    use mirrorscope::detect::zhu::detect_segments;
    use mirrorscope::sim::Effect;
    let model = common::default_model_with(Effect::MotionDistortion(Default::default()));
    let mut rec = common::simulated("zhu_classroom", &model, 1);
    rec.laser_calibration.deskew = true;
    let params = ZhuParams::default();
    let (mut segments, mut turned) = (0, 0);
    for i in 0..rec.len() {
        let scan = rec.scan(i);
        let walk = detect_segments(&scan, &params);
        let reference = detect_reference(&scan, &params);
        assert_eq!(walk.len(), reference.len(), "frame {i}");
        for (w, r) in walk.iter().zip(&reference) {
            assert_eq!(w.detection, r.detection, "frame {i}");
            assert_eq!(w.segment, r.segment, "frame {i}");
            segments += w.segment.is_some() as usize;
            // The line is not the one perpendicular to the beam's bearing.
            let p = w.detection.point;
            let range = p[0].hypot(p[1]);
            let bearing = [p[0] / range, p[1] / range];
            let off = (w.line.normal[0] - bearing[0]).hypot(w.line.normal[1] - bearing[1]);
            turned += (off > 1e-4) as usize;
        }
    }
    eprintln!("{segments} segments agree, {turned} lines off their bearings");
    assert!(segments > 30 && turned > 30, "{segments} {turned}");
}

/// The same on partial sweeps turned so that they cross the +-pi seam, and on
/// sweeps running clockwise (negative angle increment).
#[test]
fn the_cluster_walk_holds_on_partial_turned_and_clockwise_sweeps() {
    use mirrorscope::detect::zhu::detect_segments;
    let rec = read_recording(
        &path("../shared/data/independent/corridor60.mcap"),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let params = ZhuParams::default();
    let mut segments = 0;
    for f in &rec.frames {
        for (offset, beams, clockwise) in [
            (0.0f32, 540, false),
            (3.0, 540, false),
            (-2.0, 720, false),
            (1.0, 720, true),
            (2.5, 500, true),
        ] {
            let mut s = f.scan.clone();
            s.angle_min += offset;
            s.ranges.truncate(beams);
            s.intensities.truncate(beams);
            if clockwise {
                // The same sweep listed the other way round.
                let last = s.angle_min + s.angle_increment * (beams - 1) as f32;
                s.ranges.reverse();
                s.intensities.reverse();
                s.angle_min = last;
                s.angle_increment = -s.angle_increment;
            }
            let walk = detect_segments(&s, &params);
            let reference = detect_reference(&s, &params);
            assert_eq!(walk.len(), reference.len());
            for (w, r) in walk.iter().zip(&reference) {
                assert_eq!(
                    w.segment, r.segment,
                    "offset {offset}, {beams} beams, clockwise {clockwise}"
                );
                segments += w.segment.is_some() as usize;
            }
        }
    }
    assert!(segments > 50, "{segments}");
}
