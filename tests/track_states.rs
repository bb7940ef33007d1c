//! The fused run's tracks as they stood frame by frame
//! (`pipeline::tracks_at`), on the lift (`tests/data/mirror_lift`): its back
//! mirror, y = 6.5 between the cabin's corners x = 3.2 and 4.8, is seen on
//! past both corners in the side mirrors' images long before the side
//! mirrors are tracked (from frame 275, when the robot stands in the door).

mod common;

use mirrorscope::pipeline::{
    DetectorKind, MirrorRun, Params, RunMap, TrackState, run_mirrors, tracks_at,
};
use mirrorscope::record::Recording;
use mirrorscope::track::DropReason;

/// `detector`'s run, default parameters otherwise, over the test scene `name`, and the scene.
fn run_on(name: &str, detector: DetectorKind) -> (MirrorRun, Recording) {
    let rec = common::test_scene(name);
    let params = Params {
        detector,
        ..Params::default()
    };
    (run_mirrors(&rec, &params), rec)
}

/// The track on the back mirror's line among `tracks`.
fn back(tracks: &[TrackState]) -> Option<&TrackState> {
    tracks
        .iter()
        .find(|t| t.ends.iter().all(|p| (p[1] - 6.5).abs() < 0.05))
}

/// Sigma rho about the middle of the track's extent, metres (the band's half width over 2).
fn sigma_rho(t: &TrackState) -> f64 {
    let mid = [
        (t.ends[0][0] + t.ends[1][0]) / 2.0,
        (t.ends[0][1] + t.ends[1][1]) / 2.0,
    ];
    t.line.about(mid).covariance[(1, 1)].sqrt()
}

#[test]
fn the_lifts_back_mirror_stood_past_its_corners_until_the_run_ended() {
    let (run, _) = run_on("mirror_lift", DetectorKind::Fused);
    let first = run
        .track_states
        .iter()
        .find(|s| s.ends.iter().all(|p| (p[1] - 6.5).abs() < 0.05))
        .copied()
        .expect("the back mirror tracked");
    // Tentative when it starts, confirmed later, and tracked to the end.
    assert!(!first.confirmed && first.observations == 1, "{first:?}");
    let confirmed_at = run
        .track_states
        .iter()
        .find(|s| s.track == first.track && s.confirmed)
        .map(|s| s.frame)
        .expect("confirmed");
    let before_sides = tracks_at(&run, 274);
    let b = back(&before_sides).expect("the back mirror at frame 274");
    assert!(b.confirmed);
    let xs = b.ends.map(|p| p[0]);
    assert!(
        xs[0].min(xs[1]) < 2.7 && xs[0].max(xs[1]) > 5.3,
        "seen on past both corners: {b:?}"
    );
    // No side mirror (x = 3.2 or 4.8, y from 5 to 6.5) yet.
    let side = |t: &TrackState, x: f64| t.ends.iter().all(|p| (p[0] - x).abs() < 0.05);
    assert!(
        before_sides.iter().all(|t| !side(t, 3.2) && !side(t, 4.8)),
        "{before_sides:?}"
    );
    let last = tracks_at(&run, run.frame_us.len() - 1);
    assert!(last.iter().any(|t| side(t, 3.2)) && last.iter().any(|t| side(t, 4.8)));
    // Fig. 6: the estimate settles as observations come in.
    let at_confirmation = back(&tracks_at(&run, confirmed_at)).copied().unwrap();
    let at_end = back(&last).copied().unwrap();
    assert!(at_end.observations > at_confirmation.observations);
    assert!(
        sigma_rho(&at_end) < sigma_rho(&at_confirmation),
        "{} {}",
        sigma_rho(&at_end),
        sigma_rho(&at_confirmation)
    );
    // As it stood at the end of the last frame, each live track is the
    // map's line; only the steps after the last frame changed ends.
    let RunMap::Tracks(map) = &run.map else {
        panic!("the fused run tracks")
    };
    for t in &map.tracks {
        let s = last
            .iter()
            .find(|s| s.track == t.id)
            .expect("live to the end");
        assert_eq!((s.line, s.observations), (t.state, t.observations()));
        let edited = run.end_of_run.iter().any(|e| e.track == t.id);
        assert!(edited || s.ends == t.ends, "{s:?} {t:?}");
    }
}

#[test]
fn a_dropped_or_merged_track_stands_until_the_frame_that_ends_it() {
    // The corner room (`tests/data/mirror_corner`): a tentative track goes
    // unconfirmed, and parts of one mirror merge once an observation
    // bridges them.
    let (run, _) = run_on("mirror_corner", DetectorKind::Fused);
    let RunMap::Tracks(map) = &run.map else {
        panic!("the fused run tracks")
    };
    let (mut merged, mut unconfirmed) = (0, 0);
    for (t, at, reason) in &map.dropped {
        assert!(tracks_at(&run, *at).iter().all(|s| s.track != t.id));
        let stood = tracks_at(&run, at - 1);
        let s = stood.iter().find(|s| s.track == t.id);
        let s = s.unwrap_or_else(|| panic!("#{} stood the frame before it was dropped", t.id));
        assert_eq!(s.observations, t.observations(), "{s:?}");
        match reason {
            DropReason::Merged(into) => {
                merged += 1;
                // What it merged into stands on, with its observations too.
                let now = tracks_at(&run, *at);
                let into = now.iter().find(|s| s.track == *into).expect("its target");
                let before = stood.iter().find(|p| p.track == into.track).unwrap();
                assert!(into.observations >= before.observations + t.observations());
            }
            DropReason::Unconfirmed => {
                unconfirmed += 1;
                assert!(!s.confirmed);
            }
            _ => {}
        }
    }
    assert!(merged > 0 && unconfirmed > 0, "{:?}", map.dropped.len());
}

#[test]
fn zhus_map_stands_frame_by_frame_as_its_mirrors_grow() {
    // Zhu's map on the lift: the back mirror's reflection points run on
    // past both corners (1.6 m seen as about 3 m), and its mirrors stand at
    // the last frame as the map holds them.
    let (run, rec) = run_on("mirror_lift", DetectorKind::Zhu);
    let RunMap::Zhu(map) = &run.map else {
        panic!("Zhu's map")
    };
    let last = tracks_at(&run, rec.len() - 1);
    let stood: Vec<_> = last
        .iter()
        .map(|s| (s.track, s.ends, s.observations))
        .collect();
    let held: Vec<_> = map
        .mirrors
        .iter()
        .map(|m| (m.id, m.ends, m.observations))
        .collect();
    assert_eq!(stood, held);
    let b = back(&last).expect("the back mirror");
    assert!(b.confirmed);
    let length = (b.ends[1][0] - b.ends[0][0]).hypot(b.ends[1][1] - b.ends[0][1]);
    assert!(length > 2.5, "{b:?}");
    // It grew: shorter when it was first confirmed.
    let confirmed = run
        .track_states
        .iter()
        .find(|s| s.track == b.track && s.confirmed)
        .unwrap();
    let first_length = (confirmed.ends[1][0] - confirmed.ends[0][0])
        .hypot(confirmed.ends[1][1] - confirmed.ends[0][1]);
    assert!(first_length < length, "{confirmed:?}");
    // Every mirror merged away stands no more.
    for s in run.track_states.iter().filter(|s| s.gone) {
        assert!(map.mirrors.iter().all(|m| m.id != s.track), "{s:?}");
    }
}
