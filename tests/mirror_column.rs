//! A mirror-clad octagonal column (`tests/data/mirror_octagon`), the
//! polygonal mirror of Zhu et al.'s Fig. 15, in a room nearly symmetric about
//! one face's line. Past a face's end, real points beside the column pair
//! with other real points about the face's line within Eq. 6's tolerance, so
//! Zhu's reflection points run on past the corner, metres once. The running
//! face then hides the next one: its head-on hits lie behind it. The fused
//! detector asks whether the beam could have come back off the running face
//! (`track::seen_past`): the laser saw straight through the hit's image in
//! it, so the hit is real and the face is cut short of its sightline. At
//! the end neighbouring faces are joined at their corner (`track::vertices`),
//! and the scan correction lets no phantom through between them.

mod common;

use mirrorscope::correct::CorrectionMode;
use mirrorscope::pipeline::{AfterMethod, DetectorKind, Params, RunReport};
use mirrorscope::record::Recording;

fn column() -> Recording {
    common::test_scene("mirror_octagon")
}

fn params(detector: DetectorKind) -> Params {
    Params {
        detector,
        ..Params::default()
    }
}

fn report(rec: &Recording, params: &Params) -> RunReport {
    common::printed_report(params.detector.name(), "mirror_octagon", rec, params)
}

#[test]
fn the_fused_detector_finds_all_eight_faces_of_a_mirror_clad_column_to_their_corners() {
    let rec = column();
    let p = params(DetectorKind::Fused);
    let report = report(&rec, &p);
    let eval = report.evaluation.as_ref().unwrap();
    assert_eq!(eval.true_mirrors.len(), 8);
    assert_eq!(eval.false_mirrors, 0);
    for r in &eval.true_mirrors {
        // Within a centimetre of their corners, where neighbouring faces
        // are joined (`track::vertices`): the corner lies where the two
        // estimated lines meet, a few millimetres off the true one.
        assert!(r.detected_id.is_some(), "{r:?}");
        assert!((0.97..=1.04).contains(&r.length_accuracy), "{r:?}");
        assert!(r.coverage >= 0.97, "{r:?}");
        assert!(r.endpoint_error_m.unwrap() < 0.01, "{r:?}");
    }
    // The diagonal faces were cut short by the next faces' hits, the report says.
    let cut: usize = report
        .mirrors
        .iter()
        .filter_map(|m| m.evidence.as_ref())
        .map(|e| e.sightline_cuts)
        .sum();
    assert!(cut >= 4, "{cut}");
    // The phantoms of the room in the column are cleared from the map.
    let w = common::maps_against_world(&rec, &report, &p);
    let q = w
        .methods
        .iter()
        .find(|q| q.after_method == AfterMethod::Offline && q.correction == CorrectionMode::Cut)
        .unwrap();
    assert!(q.phantom_after_percent_of_before <= 2.0, "{q:?}");
}

#[test]
fn zhus_own_map_runs_the_diagonal_faces_on_past_their_corners() {
    // The paper's Sec. IV-V, as written: the faces along the axes are right,
    // a diagonal face runs on metres toward the room's corner, and the face
    // it then hides is never found.
    let rec = column();
    let report = report(&rec, &params(DetectorKind::Zhu));
    let eval = report.evaluation.as_ref().unwrap();
    let worst = eval
        .true_mirrors
        .iter()
        .map(|r| r.length_accuracy)
        .fold(0.0, f64::max);
    assert!(worst > 3.0, "{worst}");
    assert!(
        eval.true_mirrors.iter().any(|r| r.detected_id.is_none()),
        "{:?}",
        eval.true_mirrors
    );
}
