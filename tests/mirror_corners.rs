//! Mirrors that meet in a corner (`tests/data/mirror_corner`): two at a right
//! angle, concave, as the mirrored walls of a lift or a gym meet, and two at
//! 135 degrees. Near a concave corner a beam bounces off both mirrors and
//! returns a phantom reflected twice, which neither paper's symmetry
//! explains; the fused detector restores such beams through both lines
//! (`track::corner`) and grows the two mirrors into their corner. At the
//! obtuse corner, Zhu's reflection points run on past it, behind the other
//! mirror; the tracker cuts what a confirmed mirror hides. A lift with
//! mirrored walls (`tests/data/mirror_lift`) shows its back mirror on past
//! both corners, seen in the side mirrors before they are known.

mod common;

use mirrorscope::correct::CorrectionMode;
use mirrorscope::pipeline::{AfterMethod, DetectorKind, Params, RunReport};
use mirrorscope::record::Recording;

fn scene(name: &str) -> Recording {
    common::test_scene(name)
}

fn mirror_corner() -> Recording {
    scene("mirror_corner")
}

fn params(detector: DetectorKind, corner_reach_m: f64) -> Params {
    let mut p = Params {
        detector,
        ..Params::default()
    };
    p.track.corner_reach_m = corner_reach_m;
    p
}

fn report(rec: &Recording, params: &Params) -> RunReport {
    let label = format!(
        "{} (reach {} m)",
        params.detector.name(),
        params.track.corner_reach_m
    );
    common::printed_report(&label, "mirror_corner", rec, params)
}

/// The share of the phantom cells the offline cut leaves in the corrected map.
fn phantoms_left_percent(rec: &Recording, report: &RunReport, params: &Params) -> f64 {
    let w = common::maps_against_world(rec, report, params);
    let q = w
        .methods
        .iter()
        .find(|q| q.after_method == AfterMethod::Offline && q.correction == CorrectionMode::Cut)
        .expect("the offline cut is measured");
    q.phantom_after_percent_of_before
}

/// The two mirrors of the right-angled corner at (10, 0).
fn is_right_angle_corner(from: [f64; 2], to: [f64; 2]) -> bool {
    [from, to].contains(&[10.0, 0.0])
}

#[test]
fn the_fused_detector_grows_mirrors_meeting_at_a_right_angle_into_their_corner() {
    let rec = mirror_corner();
    let fused = params(DetectorKind::Fused, 1.5);
    assert_eq!(
        fused.track.corner_reach_m,
        Params::default().track.corner_reach_m
    );
    let grown = report(&rec, &fused);
    let e = grown.evaluation.as_ref().unwrap();
    assert_eq!((e.false_mirrors, e.glass_as_mirror), (0, 0));
    for r in &e.true_mirrors {
        // All four reach their corners and stop there: within 3% of the true
        // length and 3 cm of the ends.
        assert!(r.detected_id.is_some(), "{r:?}");
        assert!((0.98..=1.03).contains(&r.length_accuracy), "{r:?}");
        assert!(r.endpoint_error_m.unwrap() < 0.03, "{r:?}");
        assert!(r.angle_error_deg.unwrap() < 0.5, "{r:?}");
    }
    let left = phantoms_left_percent(&rec, &grown, &fused);
    assert!(left <= 5.0, "{left:.1}% of the phantom cells left");

    // Without it, single reflections stop both a good way short of the
    // corner (76% and 66% on this drive), and the corner's phantoms stay.
    let off = params(DetectorKind::Fused, 0.0);
    let short = report(&rec, &off);
    let right_angle: Vec<f64> = short
        .evaluation
        .as_ref()
        .unwrap()
        .true_mirrors
        .iter()
        .filter(|r| is_right_angle_corner(r.from, r.to))
        .map(|r| r.length_accuracy)
        .collect();
    assert_eq!(right_angle.len(), 2);
    assert!(right_angle.iter().all(|&a| a < 0.9), "{right_angle:?}");
    let left_off = phantoms_left_percent(&rec, &short, &off);
    assert!(left_off > 2.0 * left, "{left_off:.1}% against {left:.1}%");
    // The mirrors away from the corner are the same either way.
    for (a, b) in short.mirrors.iter().zip(&grown.mirrors) {
        let at_corner = [a.start, a.end]
            .iter()
            .any(|p| (p[0] - 10.0).abs() < 1.1 && p[1].abs() < 1.1);
        if !at_corner {
            assert_eq!((a.start, a.end), (b.start, b.end));
        }
    }
}

/// At the 135-degree corner (0, 6), phantoms of the bottom wall seen in the
/// diagonal mirror pair, within Eq. 6's 2-degree tolerance, with a point of
/// the top wall about x = 0, so Zhu's reflection points run on up x = 0
/// past the corner, behind the diagonal mirror. Zhu's own map keeps them
/// (the paper's method); the fused tracker cuts an observation's end where
/// a confirmed mirror hides it.
#[test]
fn no_mirror_runs_on_behind_the_mirror_it_meets() {
    let rec = mirror_corner();
    let x0 = |detector| {
        let report = report(&rec, &params(detector, 1.5));
        let e = report.evaluation.unwrap();
        let r = e
            .true_mirrors
            .iter()
            .find(|r| r.from == [0.0, 6.0])
            .cloned();
        r.expect("the mirror (0, 6)-(0, 4)")
    };
    let zhu = x0(DetectorKind::Zhu);
    assert!(zhu.length_accuracy > 1.05, "{zhu:?}");
    let fused = x0(DetectorKind::Fused);
    assert!((0.98..=1.03).contains(&fused.length_accuracy), "{fused:?}");
}

/// A lift whose back and side walls are mirrors (`tests/data/mirror_lift`),
/// driven past its door and into it. From the lobby the back mirror is seen
/// on past both corners: a phantom in a side mirror and the same point seen
/// in both mirrors are symmetric about the back mirror's line, so Zhu's
/// reflection points go on along it behind the side mirrors, long before
/// those are found (when the robot is in the door). Once they are, the
/// tracker cuts what was seen of the back mirror only through them.
#[test]
fn a_lifts_back_mirror_stops_at_its_side_mirrors() {
    let rec = scene("mirror_lift");
    let back = |r: &&mirrorscope::pipeline::TrueMirrorResult| r.from == [4.8, 6.5];
    let zhu = report(&rec, &params(DetectorKind::Zhu, 1.5));
    let zhu_back = zhu
        .evaluation
        .unwrap()
        .true_mirrors
        .into_iter()
        .find(|r| back(&r));
    // 1.6 m seen as about 3 m: 0.7 m past each corner.
    assert!(zhu_back.unwrap().length_accuracy > 1.5);
    let fused = report(&rec, &params(DetectorKind::Fused, 1.5));
    let e = fused.evaluation.clone().unwrap();
    assert_eq!((e.false_mirrors, e.glass_as_mirror), (0, 0));
    assert_eq!(e.true_mirrors.len(), 3);
    for r in &e.true_mirrors {
        assert!(r.detected_id.is_some(), "{r:?}");
        assert!((0.98..=1.03).contains(&r.length_accuracy), "{r:?}");
        assert!(r.endpoint_error_m.unwrap() < 0.03, "{r:?}");
    }
    // The phantom rooms behind the cabin's three mirrors go (15.1% were left
    // with the back mirror cut nowhere and the side mirrors short of it).
    let fused_params = params(DetectorKind::Fused, 1.5);
    let left = phantoms_left_percent(&rec, &fused, &fused_params);
    assert!(left <= 5.0, "{left:.1}% of the phantom cells left");
}

/// The right-angled corner with a doorway below its second mirror
/// (`tests/data/mirror_corner_door`: that mirror starts at y = 1.2, and an
/// opening leads into a side room). Beams through the doorway restored
/// through both lines land on nothing: the corner pass grows neither
/// mirror, and the doorway is not taken for a mirror.
#[test]
fn a_doorway_beside_the_corner_is_not_taken_for_a_mirror() {
    let rec = scene("mirror_corner_door");
    let mirrors = |reach| report(&rec, &params(DetectorKind::Fused, reach)).mirrors;
    let grown = mirrors(1.5);
    assert_eq!(grown, mirrors(0.0));
    let side = grown
        .iter()
        .find(|m| (m.start[0] - 10.0).abs() < 0.05 && (m.end[0] - 10.0).abs() < 0.05)
        .expect("the mirror on x = 10");
    let low = side.start[1].min(side.end[1]);
    assert!(low > 1.1, "{side:?}");
}

#[test]
fn the_papers_own_detectors_are_left_as_they_are() {
    // The corner pass is the fused detector's: Zhu's and Yang & Wang's maps
    // do not change with its reach (the cut at a hiding mirror is the
    // tracker's, Yang & Wang's too, and needs no reach).
    let rec = mirror_corner();
    for detector in [DetectorKind::Zhu, DetectorKind::YangWang] {
        let mirrors = |reach| report(&rec, &params(detector, reach)).mirrors;
        assert_eq!(mirrors(0.0), mirrors(1.5), "{}", detector.name());
    }
}

/// The distance from `p` to the segment `a`-`b`.
fn to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (d, w) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let t = ((w[0] * d[0] + w[1] * d[1]) / (d[0] * d[0] + d[1] * d[1])).clamp(0.0, 1.0);
    (w[0] - t * d[0]).hypot(w[1] - t * d[1])
}

/// The distance from `p` to the line through `ends`.
fn to_line(p: [f64; 2], [a, b]: [[f64; 2]; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    ((p[0] - a[0]) * d[1] - (p[1] - a[1]) * d[0]).abs() / d[0].hypot(d[1])
}

#[test]
fn the_corner_pass_is_kept_frame_by_frame_and_drawn_bounce_by_bounce() {
    use mirrorscope::pipeline::{corner_beams_at, run_mirrors, run_report, run_story};
    let rec = mirror_corner();
    let params = params(DetectorKind::Fused, Params::default().track.corner_reach_m);
    let run = run_mirrors(&rec, &params);
    let report = run_report("mirror_corner", &rec, &run, &params);
    let world = rec.world.as_ref().expect("a world");
    assert!(
        run.corner_tallies.len() >= 20,
        "{}",
        run.corner_tallies.len()
    );
    // The right-angle corner of the mirrors y = 0 and x = 10, and the
    // 135-degree one of x = 0 and the mirror from (0, 6) to (2, 8).
    let corners = [[10.0, 0.0], [0.0, 6.0]];
    let (mut bounces, mut verified, mut grew_at) = (0, 0, None);
    for t in &run.corner_tallies {
        assert!(
            corners
                .iter()
                .any(|c| (t.corner[0] - c[0]).hypot(t.corner[1] - c[1]) < 0.02),
            "{t:?}"
        );
        if grew_at.is_none() && t.grown.iter().any(|g| g.is_some()) {
            grew_at = Some(t.frame);
        }
    }
    let mut frames: Vec<usize> = run.corner_tallies.iter().map(|t| t.frame).collect();
    frames.dedup();
    for &frame in &frames {
        for pass in corner_beams_at(&run, &rec, frame, &params) {
            let t = &pass.tally;
            // Given back bounce by bounce, each pass counts what the run counted.
            let good = pass.bounces.iter().filter(|b| b.verified).count();
            assert_eq!(
                (pass.bounces.len(), good),
                (t.bounces, t.verified),
                "frame {frame}"
            );
            for b in &pass.bounces {
                // It met the first mirror, then the other, on their lines...
                assert!(to_line(b.hits[0], t.ends[b.first]) < 1e-6, "{b:?}");
                assert!(to_line(b.hits[1], t.ends[1 - b.first]) < 1e-6, "{b:?}");
                // ... and where it was verified, its return restored through
                // both lies on a surface of the world (within 2 sigma, 0.2 m,
                // of a return, itself within the range noise of the surface).
                if b.verified {
                    let off = world
                        .segments
                        .iter()
                        .map(|s| to_segment(b.restored, s.from, s.to))
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        off < 0.25,
                        "frame {frame}: {b:?} lies {off} m from every surface"
                    );
                }
            }
            bounces += t.bounces;
            verified += t.verified;
        }
    }
    eprintln!(
        "{} corner passes on {} frames: {bounces} bounces, {verified} verified",
        run.corner_tallies.len(),
        frames.len()
    );
    assert!(verified * 100 >= bounces * 85, "{verified} of {bounces}");
    // The frame the right-angle pair first grew says so in its story.
    let frame = grew_at.expect("a pass that grew a mirror");
    let story = run_story(&run, &report, params.map.min_observations, frame);
    let line = story
        .iter()
        .find(|l| l.contains(" meet in a corner at (10.00, 0.00): "))
        .unwrap_or_else(|| panic!("{story:?}"));
    assert!(line.contains("grow"), "{line}");
    eprintln!("frame {frame}: {line}");
}
