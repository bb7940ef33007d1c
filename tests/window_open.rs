//! An office whose glass front opens onto a courtyard
//! (`tests/data/window_open`): nothing stands behind the pane within the
//! laser's range, so no beam through it returns, and the fused detector's
//! see-through crossings (a real surface behind the pane) never come. A beam
//! that meets, at a slant, a line seen head on and returns nothing says the
//! surface there lets light through or sends it away (`track::lost_beams`);
//! with head-on returns below Zhu's threshold, glass's, the track is a window
//! (`track::surface_kind`). The mirror on the side wall loses beams too, where
//! its reflections leave through the pane, and stays a mirror.

mod common;

use std::path::Path;

use mirrorscope::io::{TopicChoice, assemble};
use mirrorscope::pipeline::{DetectorKind, Params, RunReport, run_mirrors, run_report};

fn report() -> RunReport {
    let store = common::test_scene_store("window_open");
    let rec = assemble(
        store,
        Path::new("window_open.mcap"),
        &TopicChoice::default(),
        vec![],
    )
    .unwrap();
    assert!(
        rec.frames.iter().all(|f| f.sonar.is_empty()),
        "a laser-only robot"
    );
    let params = Params {
        detector: DetectorKind::Fused,
        ..Params::default()
    };
    run_report("window_open", &rec, &run_mirrors(&rec, &params), &params)
}

#[test]
fn a_pane_onto_open_space_is_found_as_a_window_and_the_mirror_beside_it_as_a_mirror() {
    let report = report();
    let eval = report.evaluation.as_ref().expect("a world");
    // The mirror on x = 0 from y = 2 to 3.5.
    assert_eq!(eval.true_mirrors.len(), 1);
    let mirror = &eval.true_mirrors[0];
    assert!(
        (0.99..=1.01).contains(&mirror.length_accuracy),
        "{mirror:?}"
    );
    assert_eq!(eval.false_mirrors, 0);
    assert_eq!(eval.glass_as_mirror, 0);
    // The pane on y = 0 from x = 2 to 8, found whole, its ends within 2 cm.
    let windows = eval
        .windows
        .as_ref()
        .expect("the fused detector judges panes");
    assert_eq!(windows.true_windows.len(), 1);
    let pane = &windows.true_windows[0];
    assert!(pane.detected_id.is_some(), "{pane:?}");
    assert!((0.98..=1.02).contains(&pane.length_accuracy), "{pane:?}");
    assert!(pane.endpoint_error_m.unwrap() < 0.02, "{pane:?}");
    assert_eq!(windows.false_windows, 0);
    assert_eq!(report.windows.len(), 1, "{:?}", report.windows);
}

#[test]
fn the_window_was_judged_by_its_lost_beams_and_the_mirror_by_its_reflections() {
    let report = report();
    let window = report.windows[0].evidence.as_ref().unwrap();
    // Nothing behind it: no beam through it came back.
    assert_eq!(window.see_through_frames, 0, "{window:?}");
    assert_eq!(window.reflected_frames, 0, "{window:?}");
    assert!(window.lost_frames >= 20, "{window:?}");
    assert!(
        window.head_on > 0 && window.head_on_saturated == 0,
        "{window:?}"
    );
    // The mirror's head-on returns saturate; its reflections outvote the beams it lost.
    let mirror = report.mirrors[0].evidence.as_ref().unwrap();
    assert!(mirror.head_on_saturated > 0, "{mirror:?}");
    assert!(mirror.reflected_frames > 0, "{mirror:?}");
}
