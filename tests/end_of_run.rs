//! What the fused run does after its last frame (`pipeline::EndOfRunEdit`),
//! checked against the worlds the scenes were simulated from: the lift
//! (`tests/data/mirror_lift`), whose back mirror is seen on past its corners
//! in its side mirrors until they are known, and the octagonal column
//! (`tests/data/mirror_octagon`), whose faces run on past their vertices.
//! What a step cut off must lie beyond the true mirror it was cut from; a
//! joined end must land on a true vertex; and the map at the end must be the
//! tracks as the last step left them.

mod common;

use common::truth::{along_and_off, dist, true_mirror_of, true_mirrors};

use mirrorscope::geom::Point2;
use mirrorscope::pipeline::{
    DetectorKind, EndOfRunEdit, EndOfRunStep, MirrorRun, Params, RunMap, run_mirrors, run_report,
    run_story,
};
use mirrorscope::track::EkfMirrorMap;

fn fused() -> Params {
    Params {
        detector: DetectorKind::Fused,
        ..Params::default()
    }
}

/// The ends after `e`'s step that lie farther than `tol_m` from every end
/// before it: where the step moved the line's ends to.
fn ends_moved(e: &EndOfRunEdit, tol_m: f64) -> Vec<Point2> {
    let after = e.after.expect("the step kept the line");
    after
        .into_iter()
        .filter(|&a| e.before.iter().all(|&b| dist(a, b) > tol_m))
        .collect()
}

/// Checks a cut: where the line now ends lies on its true mirror's line
/// (within `on_m`), at one of the mirror's ends (within `on_m`) or at most
/// `overrun_m` past it, never inside it (a cut takes only what was seen past
/// the mirror); and each end it lost lies on that line beyond the mirror.
fn check_cut(e: &EndOfRunEdit, truth: &[[Point2; 2]], on_m: f64, overrun_m: f64) {
    let after = e.after.expect("a cut keeps the line");
    let face = true_mirror_of(after, truth);
    let length = dist(face[0], face[1]);
    for p in ends_moved(e, 1e-3) {
        let (t, off) = along_and_off(p, face);
        let at_an_end =
            (-overrun_m..=on_m).contains(&t) || (length - on_m..=length + overrun_m).contains(&t);
        assert!(
            off < on_m && at_an_end,
            "{e:?}: {p:?} ({t:.3} along) off {face:?}"
        );
    }
    let lost: Vec<Point2> = e
        .before
        .into_iter()
        .filter(|&b| after.iter().all(|&a| dist(a, b) > 1e-3))
        .collect();
    assert!(!lost.is_empty(), "{e:?} cut nothing");
    for b in lost {
        let (t, off) = along_and_off(b, face);
        assert!(
            t < -0.01 || t > length + 0.01,
            "{e:?}: the lost end {b:?} was on {face:?}"
        );
        assert!(off < on_m, "{e:?}: the lost end {b:?} is off the line");
    }
}

/// Checks a join: each end it moved lands within `on_m` of a true mirror's
/// end (the vertex two faces share).
fn check_join(e: &EndOfRunEdit, truth: &[[Point2; 2]], on_m: f64) {
    let moved = ends_moved(e, 1e-4);
    assert!(!moved.is_empty(), "{e:?} moved nothing");
    for p in moved {
        let nearest = truth
            .iter()
            .flatten()
            .map(|&v| dist(p, v))
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < on_m,
            "{e:?}: {p:?} is {nearest:.3} m from a vertex"
        );
    }
}

/// Checks that a join names the mirrors its moved ends met: each moved end
/// lies on the line of one of them (within 1 mm), and each lies on a line
/// through a moved end.
fn check_joined_to(e: &EndOfRunEdit, map: &EkfMirrorMap) {
    let moved = ends_moved(e, 1e-4);
    let on = |p: Point2, id: usize| {
        let ends = map.find(id).expect("a track").ends;
        along_and_off(p, ends).1 < 1e-3
    };
    assert!(!e.others.is_empty(), "{e:?}");
    for &p in &moved {
        assert!(e.others.iter().any(|&id| on(p, id)), "{e:?}: {p:?}");
    }
    for &id in &e.others {
        assert!(moved.iter().any(|&p| on(p, id)), "{e:?}: #{id}");
    }
}

/// The map's tracks at the end are as each edited track's last edit left them.
fn check_map_is_after_edits(run: &MirrorRun) {
    let RunMap::Tracks(map) = &run.map else {
        panic!("the fused run tracks")
    };
    for e in &run.end_of_run {
        let last = run
            .end_of_run
            .iter()
            .rfind(|f| f.track == e.track)
            .expect("itself");
        let live = map.tracks.iter().find(|t| t.id == e.track);
        match last.after {
            Some(ends) => assert_eq!(live.map(|t| t.ends), Some(ends), "{last:?}"),
            None => assert!(live.is_none(), "{last:?} dropped it"),
        }
    }
}

#[test]
fn the_lifts_back_mirror_loses_what_was_seen_of_it_through_the_side_mirrors() {
    let rec = common::test_scene("mirror_lift");
    let truth = true_mirrors(&rec);
    let params = fused();
    let run = run_mirrors(&rec, &params);
    check_map_is_after_edits(&run);
    let cuts: Vec<&EndOfRunEdit> = run
        .end_of_run
        .iter()
        .filter(|e| e.step == EndOfRunStep::CutWhereMirrorsCross)
        .collect();
    let [back] = cuts[..] else {
        panic!("one cut where mirrors cross: {cuts:?}")
    };
    // Cut by the two side mirrors, x = 3.2 and x = 4.8.
    let RunMap::Tracks(map) = &run.map else {
        panic!("the fused run tracks")
    };
    let ends_of = |id: usize| map.find(id).expect("a track").ends;
    let mut sides: Vec<f64> = back.others.iter().map(|&id| ends_of(id)[0][0]).collect();
    sides.sort_by(f64::total_cmp);
    assert!(
        sides.len() == 2 && (sides[0] - 3.2).abs() < 0.02 && (sides[1] - 4.8).abs() < 0.02,
        "{back:?} {sides:?}"
    );
    // The back mirror y = 6.5 was seen from x = 3.2 - 0.5 to 4.8 + 0.5 or
    // more (the side mirrors' images), and keeps its 1.6 m.
    let xs = back.before.map(|p| p[0]);
    assert!(xs[0].min(xs[1]) < 2.7 && xs[0].max(xs[1]) > 5.3, "{back:?}");
    check_cut(back, &truth, 0.03, 0.03);
    assert!(back.shortened_m() > 1.0, "{back:?}");
    let joins: Vec<&EndOfRunEdit> = run
        .end_of_run
        .iter()
        .filter(|e| e.step == EndOfRunStep::JoinedAtVertex)
        .collect();
    // The back mirror at both its corners, each side mirror at one.
    assert_eq!(joins.len(), 3, "{joins:?}");
    for j in &joins {
        check_join(j, &truth, 0.01);
        check_joined_to(j, map);
    }
    // Said at the last frame, and only there.
    let report = run_report("mirror_lift", &rec, &run, &params);
    let k = params.map.min_observations;
    let last = run_story(&run, &report, k, rec.len() - 1);
    let said = format!(
        "after the last frame, mirror #{} cut where mirror #{} and mirror #{} cross it: ",
        back.track, back.others[0], back.others[1]
    );
    assert!(last.iter().any(|l| l.starts_with(&said)), "{last:#?}");
    let before = run_story(&run, &report, k, rec.len() - 2);
    assert!(
        before
            .iter()
            .all(|l| !l.starts_with("after the last frame"))
    );
}

#[test]
fn the_columns_faces_are_cut_at_their_sightlines_and_joined_at_their_vertices() {
    let rec = common::test_scene("mirror_octagon");
    let truth = true_mirrors(&rec);
    let run = run_mirrors(&rec, &fused());
    check_map_is_after_edits(&run);
    let of =
        |step| -> Vec<&EndOfRunEdit> { run.end_of_run.iter().filter(|e| e.step == step).collect() };
    let cuts = of(EndOfRunStep::SightlineCut);
    assert!(!cuts.is_empty());
    // A sightline cuts a face short of the hits seen past it, which may
    // lie a little past its vertex: the join brings it back from as far as
    // VERTEX_OVERRUN_M (15 cm).
    for c in &cuts {
        check_cut(c, &truth, 0.03, 0.15);
    }
    // The face whose line runs into the room's corner ran on a metre.
    assert!(cuts.iter().any(|c| c.shortened_m() > 0.9), "{cuts:?}");
    let joins = of(EndOfRunStep::JoinedAtVertex);
    assert!(joins.len() >= 6, "{joins:?}");
    let RunMap::Tracks(map) = &run.map else {
        panic!("the fused run tracks")
    };
    for j in joins {
        check_join(j, &truth, 0.03);
        check_joined_to(j, map);
    }
    // Each sightline cut names the face whose head-on hits were seen through it.
    for c in &cuts {
        assert!(
            !c.others.is_empty() && !c.others.contains(&c.track),
            "{c:?}"
        );
    }
    assert!(of(EndOfRunStep::HiddenDropped).is_empty());
}

#[test]
fn the_papers_own_detectors_keep_no_end_of_run_edits_where_they_take_no_steps() {
    // Zhu's map takes none of the steps; Yang & Wang's tracker takes them,
    // and on a lift it confirms no pair of mirrors that cross.
    let rec = common::test_scene("mirror_lift");
    for detector in [DetectorKind::Zhu, DetectorKind::YangWang] {
        let run = run_mirrors(
            &rec,
            &Params {
                detector,
                ..Params::default()
            },
        );
        assert!(run.end_of_run.is_empty(), "{}", detector.name());
    }
}
