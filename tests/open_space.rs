//! Glass and mirrors onto open space, where no beam through or off them
//! returns.
//!
//! An office whose glass front opens onto a courtyard
//! (`tests/data/window_open`): nothing stands behind the pane within the
//! laser's range, so no beam through it returns, and the fused detector's
//! see-through crossings (a real surface behind the pane) never come. A beam
//! that meets, at a slant, a line seen head on and returns nothing says the
//! surface there lets light through or sends it away (`track::lost_beams`);
//! with head-on returns below Zhu's threshold, glass's, the track is a window
//! (`track::surface_kind`). The mirror on the side wall loses beams too, where
//! its reflections leave through the pane, and stays a mirror.
//!
//! A mirror panel in a building's front on an open plaza
//! (`tests/data/mirror_plaza`): every beam it reflects leaves for open space,
//! so it leaves no phantom, no symmetric pair and no gap to find it by. Its
//! head-on returns saturate, as glass's do not, and its beams are lost at a
//! slant, as a wall's or a retroreflector's are not: a mirror.

mod common;

use mirrorscope::pipeline::{DetectorKind, Params, RunReport, TrueMirrorResult};

/// The fused run's report of the scene `name` driven along `trajectory`.
fn report_of(name: &str, trajectory: &str) -> RunReport {
    let rec = common::test_scene_along(name, trajectory);
    assert!(
        rec.frames.iter().all(|f| f.sonar.is_empty()),
        "a laser-only robot"
    );
    let params = Params {
        detector: DetectorKind::Fused,
        ..Params::default()
    };
    common::printed_report(&format!("{name} along {trajectory}"), name, &rec, &params)
}

fn report() -> RunReport {
    report_of("window_open", "trajectory.toml")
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
    let pane = the_one_pane_found_whole(&report);
    assert!(pane.endpoint_error_m.unwrap() < 0.02, "{pane:?}");
}

/// The scene's one pane, found as the one window, within 2% of its length,
/// with no false window.
fn the_one_pane_found_whole(report: &RunReport) -> &TrueMirrorResult {
    let eval = report.evaluation.as_ref().expect("a world");
    let windows = eval
        .windows
        .as_ref()
        .expect("the fused detector judges panes");
    assert_eq!(windows.true_windows.len(), 1);
    assert_eq!(windows.false_windows, 0);
    assert_eq!(report.windows.len(), 1, "{:?}", report.windows);
    let pane = &windows.true_windows[0];
    assert!(pane.detected_id.is_some(), "{pane:?}");
    assert!((0.98..=1.02).contains(&pane.length_accuracy), "{pane:?}");
    pane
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

#[test]
fn a_pane_met_square_beside_the_wall_it_is_set_in_is_still_one_window() {
    // Driven 3 m from the pane, the laser meets it square near x = 2, where
    // the wall it is set in cuts the run of strong returns: the run's middle
    // beam is up to 3 deg off the normal. Taken as sure as any other run,
    // those lines made the pane's track diverge and be dropped, and the window
    // was lost; a cut run's angle counts for little
    // (`track.cut_run_sigma_alpha_deg`), its hits pin the line.
    let report = report_of("window_open", "trajectory_far.toml");
    let pane = the_one_pane_found_whole(&report);
    assert!(pane.angle_error_deg.unwrap() < 0.1, "{pane:?}");
}

#[test]
fn a_mirror_reflecting_into_open_space_is_found_by_its_saturated_returns_and_lost_beams() {
    let report = report_of("mirror_plaza", "trajectory.toml");
    let eval = report.evaluation.as_ref().unwrap();
    // The panel on y = 0 from x = 0 to 2.
    let mirror = &eval.true_mirrors[0];
    assert!(mirror.detected_id.is_some(), "{mirror:?}");
    assert!(
        (0.98..=1.01).contains(&mirror.length_accuracy),
        "{mirror:?}"
    );
    assert!(mirror.endpoint_error_m.unwrap() < 0.02, "{mirror:?}");
    assert_eq!(eval.false_mirrors, 0);
    assert!(report.windows.is_empty(), "{:?}", report.windows);
    // Nothing but saturated head-on returns and lost beams: no phantom of it anywhere.
    let e = report.mirrors[0].evidence.as_ref().unwrap();
    assert_eq!(
        e.intensity + e.gap + e.reflected_frames + e.see_through_frames,
        0,
        "{e:?}"
    );
    assert!(e.head_on > 0 && e.head_on_saturated == e.head_on, "{e:?}");
    assert!(e.lost_frames >= 20, "{e:?}");
    assert_eq!(e.opaque_frames, 0, "{e:?}");
}
