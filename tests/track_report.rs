//! Every line a run tracked (`pipeline::tracks_report`, `run --tracks`),
//! on the test scenes simulated from their worlds: each line told once, the
//! reported ones with the report's own numbers, each line's states a life
//! (frames in order, gone only at its end), and the lines merged into
//! others lying on the same true mirror as the line they went into.

mod common;

use common::truth::{to_segment, true_mirror_of, true_mirrors};
use mirrorscope::pipeline::{
    DetectorKind, Params, RunReport, TrackFate, TrackLife, TracksReport, run_mirrors, run_report,
    tracks_report,
};
use mirrorscope::record::Recording;

/// `detector`'s run over the test scene `name`: the scene, its report and its tracks.
fn tracks_on(name: &str, detector: DetectorKind) -> (Recording, RunReport, TracksReport) {
    let rec = common::test_scene(name);
    let params = Params {
        detector,
        ..Params::default()
    };
    let run = run_mirrors(&rec, &params);
    let report = run_report(name, &rec, &run, &params);
    let tracks = tracks_report(&run, &report, params.map.min_observations);
    (rec, report, tracks)
}

fn is_gone(fate: TrackFate) -> bool {
    !matches!(
        fate,
        TrackFate::Mirror | TrackFate::Window | TrackFate::Neither | TrackFate::Tentative
    )
}

/// The line of `tracks` with id `id`.
fn by_id(tracks: &TracksReport, id: usize) -> &TrackLife {
    tracks
        .tracks
        .iter()
        .find(|t| t.id == id)
        .unwrap_or_else(|| panic!("no line #{id}"))
}

/// What must hold of every tracks report against its run report.
fn check_told_once(label: &str, report: &RunReport, tracks: &TracksReport) {
    let ids: Vec<usize> = tracks.tracks.iter().map(|t| t.id).collect();
    assert!(ids.windows(2).all(|w| w[0] < w[1]), "{label}: ids {ids:?}");
    for (fate, listed) in [
        (TrackFate::Mirror, &report.mirrors),
        (TrackFate::Window, &report.windows),
    ] {
        let of_fate: Vec<usize> = tracks
            .tracks
            .iter()
            .filter(|t| t.fate == fate)
            .map(|t| t.id)
            .collect();
        let reported: Vec<usize> = listed.iter().map(|m| m.id).collect();
        assert_eq!(of_fate, reported, "{label}: {fate:?}");
        for m in listed {
            let t = by_id(tracks, m.id);
            assert_eq!(
                (t.start, t.end, t.alpha, t.rho, t.covariance),
                (m.start, m.end, m.alpha, m.rho, m.covariance),
                "{label}: #{}",
                m.id
            );
            assert_eq!(
                (t.observations, t.first_frame, t.last_frame),
                (m.observations, m.first_frame, m.last_frame),
                "{label}: #{}",
                m.id
            );
            assert_eq!(t.confirmed_frame, Some(m.confirmed_frame), "{label}");
            assert_eq!(t.evidence, m.evidence, "{label}: #{}", m.id);
        }
    }
    for t in &tracks.tracks {
        let at = format!("{label}: #{} {:?}", t.id, t.fate);
        let frames: Vec<usize> = t.states.iter().map(|s| s.frame).collect();
        assert!(!frames.is_empty(), "{at}: no states");
        assert!(frames.windows(2).all(|w| w[0] <= w[1]), "{at}: {frames:?}");
        // A line merged into it brings its earlier observations.
        let took_in = tracks
            .tracks
            .iter()
            .any(|o| matches!(o.fate, TrackFate::Merged { into, .. } if into == t.id));
        if took_in {
            assert!(frames[0] >= t.first_frame, "{at}");
        } else {
            assert_eq!(frames[0], t.first_frame, "{at}");
        }
        let gone: Vec<bool> = t.states.iter().map(|s| s.gone).collect();
        assert!(!gone[..gone.len() - 1].contains(&true), "{at}: {gone:?}");
        // A line dropped after the last frame went there, not in a frame's log.
        let gone_in_a_frame =
            is_gone(t.fate) && !matches!(t.fate, TrackFate::DroppedBehindMirror { .. });
        assert_eq!(gone[gone.len() - 1], gone_in_a_frame, "{at}");
        if let TrackFate::DroppedUnconfirmed { frame }
        | TrackFate::DroppedDiverged { frame }
        | TrackFate::Merged { frame, .. } = t.fate
        {
            assert_eq!(frame, frames[frames.len() - 1], "{at}: gone at its drop");
        }
        for s in &t.states {
            assert_eq!(
                s.confirmed,
                s.observations >= tracks.min_observations,
                "{at}: {s:?}"
            );
        }
        let first_confirmed = t.states.iter().find(|s| s.confirmed).map(|s| s.frame);
        assert_eq!(
            t.confirmed_frame.is_some(),
            first_confirmed.is_some(),
            "{at}"
        );
        // Its k-th observation; a merge may bring earlier ones in after it.
        if let (Some(k), Some(logged)) = (t.confirmed_frame, first_confirmed) {
            assert!(k <= logged, "{at}: {k} > {logged}");
        }
        assert_eq!(
            t.fate == TrackFate::Tentative,
            t.confirmed_frame.is_none() && !is_gone(t.fate),
            "{at}"
        );
        // Standing at the end: as the last step after the last frame left it.
        if let Some(last) = t.end_of_run.last()
            && !is_gone(t.fate)
        {
            assert_eq!(last.after, Some([t.start, t.end]), "{at}");
        }
        if let TrackFate::Merged { into, .. } = t.fate {
            by_id(tracks, into);
        }
    }
}

#[test]
fn every_line_is_told_once_and_the_reported_ones_as_the_report_lists_them() {
    let mut fates = std::collections::BTreeSet::new();
    let mut steps = 0;
    for name in ["mirror_corner", "mirror_lift", "window_open"] {
        for detector in [
            DetectorKind::Fused,
            DetectorKind::YangWang,
            DetectorKind::Zhu,
        ] {
            let (_, report, tracks) = tracks_on(name, detector);
            let label = format!("{name} {detector:?}");
            assert_eq!(tracks.frames, report.frames, "{label}");
            check_told_once(&label, &report, &tracks);
            for t in &tracks.tracks {
                fates.insert(
                    format!("{:?}", t.fate)
                        .split([' ', '{'])
                        .next()
                        .map(String::from),
                );
                steps += t.end_of_run.len();
            }
        }
    }
    // The scenes hold each kind of line the checks are about.
    for fate in ["Mirror", "Window", "Merged", "DroppedUnconfirmed"] {
        assert!(fates.contains(&Some(fate.to_string())), "{fates:?}");
    }
    assert!(steps > 0, "no step after the last frame");
}

#[test]
fn a_merged_line_lies_on_the_true_mirror_of_the_line_it_went_into() {
    // The corner's mirrors are seen apart before they are known as one:
    // the fused tracker merges its tracks, Zhu's map folds its mirrors.
    for detector in [DetectorKind::Fused, DetectorKind::Zhu] {
        let (rec, _, tracks) = tracks_on("mirror_corner", detector);
        let truth = true_mirrors(&rec);
        let mut merged = 0;
        for t in &tracks.tracks {
            let TrackFate::Merged { mut into, .. } = t.fate else {
                continue;
            };
            merged += 1;
            // The line it went into may have gone on into another.
            let mut end = by_id(&tracks, into);
            while let TrackFate::Merged { into: next, .. } = end.fate {
                into = next;
                end = by_id(&tracks, into);
            }
            assert!(
                matches!(end.fate, TrackFate::Mirror),
                "{detector:?}: #{} into #{into} ({:?})",
                t.id,
                end.fate
            );
            let mirror = true_mirror_of([t.start, t.end], &truth);
            assert_eq!(
                mirror,
                true_mirror_of([end.start, end.end], &truth),
                "{detector:?}: #{} and #{into} on one mirror",
                t.id
            );
            for p in [t.start, t.end] {
                let off = to_segment(p, mirror);
                assert!(off < 0.05, "{detector:?}: #{} end {p:?} {off} m off", t.id);
            }
        }
        assert!(merged > 0, "{detector:?}: nothing merged in the corner");
    }
}
