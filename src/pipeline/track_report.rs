//! Every line a run tracked and what became of it, for `run --tracks`. The
//! run report (../shared/spec/cli.md) lists only the confirmed mirrors and
//! windows; a script asking why a mirror was not reported needs the rest:
//! the tracks never confirmed, dropped as they went (Yang & Wang Sec. IV,
//! Fig. 7: unseen while tentative, or diverged), merged into another, folded
//! into a Zhu mirror that grew over them (Sec. V, Fig. 18), dropped after the
//! last frame as a phantom's line, or confirmed but judged neither mirror nor
//! window (an opaque surface's, say); with each line's state on every frame
//! it changed (the viewer's `tracks` layer) and the steps after the last
//! frame (its `end_of_run` layer).

use std::collections::HashMap;

use serde::Serialize;

use super::end_of_run::{EndOfRunEdit, EndOfRunStep};
use super::mirror_run::{MirrorRun, RunMap, SurfaceKind};
use super::report::{
    ReportMirror, RunReport, TrackEvidence, covariance_rows, track_mirror, zhu_mirror,
};
use super::run_story::track_fate;
use super::track_log::TrackState;
use crate::geom::Point2;
use crate::track::{DropReason, EkfMirrorMap, ZhuMirrorMap};

/// The `--tracks` file: every line the run tracked, by id.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TracksReport {
    /// The recording's file name (as the run report names it).
    pub recording: String,
    /// `zhu`, `yang-wang` or `fused`.
    pub detector: String,
    /// Frames processed.
    pub frames: usize,
    /// Observations that confirm a line (`map.min_observations`).
    pub min_observations: usize,
    /// Every line tracked, by id.
    pub tracks: Vec<TrackLife>,
}

/// What became of a tracked line by the end of the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "fate", rename_all = "snake_case")]
pub enum TrackFate {
    /// Reported as a mirror (the run report's `mirrors`, same id).
    Mirror,
    /// Reported as a window pane (the run report's `windows`, same id).
    Window,
    /// Confirmed, but its beams said neither mirror nor window (fused; an
    /// opaque surface's, say): not reported.
    Neither,
    /// Standing at the end with fewer than `min_observations`: never confirmed.
    Tentative,
    /// Dropped at `frame`, unseen for `max_unseen_frames` before it was confirmed.
    DroppedUnconfirmed {
        /// The frame it was dropped at.
        frame: usize,
    },
    /// Dropped at `frame`: its mean NIS rose above `max_mean_nis`.
    DroppedDiverged {
        /// The frame it was dropped at.
        frame: usize,
    },
    /// Merged at `frame` into line `into` (an EKF track taken into another
    /// on the same line, or a Zhu mirror folded into one that grew over it).
    Merged {
        /// The frame it was merged at.
        frame: usize,
        /// The line it went into (which may have gone on into another).
        into: usize,
    },
    /// Dropped after the last frame (`frame`): most of its observations were
    /// made through mirror `through`, so it is a phantom's line.
    DroppedBehindMirror {
        /// The frame it was dropped at (the last).
        frame: usize,
        /// The confirmed mirror it was seen through.
        through: usize,
    },
}

/// One tracked line: what became of it, where it stood last, and its life.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackLife {
    /// Its id (the run report's, where it is reported).
    pub id: usize,
    /// What became of it.
    #[serde(flatten)]
    pub fate: TrackFate,
    /// The same in words, as the viewer's side panel names it.
    pub words: String,
    /// Where it stood last (map frame, metres): after the steps past the
    /// last frame for a line standing at the end (the run report's ends, for
    /// a reported one), else where it stood when it went.
    pub start: Point2,
    /// Its other end.
    pub end: Point2,
    /// Its line `x cos(alpha) + y sin(alpha) = rho` then: alpha, radians.
    pub alpha: f64,
    /// rho, metres.
    pub rho: f64,
    /// Covariance over (alpha, rho) then.
    pub covariance: [[f64; 2]; 2],
    /// Its observations.
    pub observations: usize,
    /// The first frame that observed it.
    pub first_frame: usize,
    /// The last frame that observed it.
    pub last_frame: usize,
    /// The frame of its `min_observations`-th observation; `null` if it never had them.
    pub confirmed_frame: Option<usize>,
    /// What the EKF detectors saw of it (absent for Zhu's map).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evidence: Option<TrackEvidence>,
    /// What the steps after the last frame did to it, in their order.
    pub end_of_run: Vec<EndOfRunRecord>,
    /// Its state at the end of every frame it changed, and once more on the
    /// frame it went (`gone`), in frame order.
    pub states: Vec<StateRecord>,
}

/// What one step after the last frame did to a line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EndOfRunRecord {
    /// `sightline_cut`, `hidden_dropped`, `cut_where_mirrors_cross` or `joined_at_vertex`.
    pub step: &'static str,
    /// Its ends before the step (map frame).
    pub before: [Point2; 2],
    /// Its ends after it; `null` where the step dropped it.
    pub after: Option<[Point2; 2]>,
    /// The other lines the step names, by id.
    pub others: Vec<usize>,
    /// The same in words.
    pub words: String,
}

/// A line as it stood at the end of a frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StateRecord {
    /// The frame.
    pub frame: usize,
    /// Its line: alpha, radians.
    pub alpha: f64,
    /// rho, metres.
    pub rho: f64,
    /// Covariance over (alpha, rho).
    pub covariance: [[f64; 2]; 2],
    /// Its seen extent (map frame).
    pub start: Point2,
    /// Its other end.
    pub end: Point2,
    /// Its observations by then.
    pub observations: usize,
    /// Whether it had `min_observations` by then.
    pub confirmed: bool,
    /// Whether it went in this frame (dropped or merged): the rest is as it last stood.
    pub gone: bool,
}

impl TrackFate {
    /// Whether the run report lists the line (a mirror or a window).
    pub fn is_reported(self) -> bool {
        matches!(self, TrackFate::Mirror | TrackFate::Window)
    }

    /// Its short name, for a count of the fates.
    pub fn name(self) -> &'static str {
        match self {
            TrackFate::Mirror => "mirror",
            TrackFate::Window => "window",
            TrackFate::Neither => "neither",
            TrackFate::Tentative => "tentative",
            TrackFate::DroppedUnconfirmed { .. } => "dropped unconfirmed",
            TrackFate::DroppedDiverged { .. } => "dropped diverged",
            TrackFate::Merged { .. } => "merged",
            TrackFate::DroppedBehindMirror { .. } => "dropped behind a mirror",
        }
    }
}

impl TracksReport {
    /// Line `id`.
    pub fn find(&self, id: usize) -> Option<&TrackLife> {
        self.tracks.iter().find(|t| t.id == id)
    }

    /// The lines in a line: how many of each fate, in the order they first
    /// come (`9 lines tracked: mirror 2, window 1, ...`).
    pub fn summary(&self) -> String {
        let mut counted: Vec<(&'static str, usize)> = Vec::new();
        for t in &self.tracks {
            let name = t.fate.name();
            match counted.iter_mut().find(|(n, _)| *n == name) {
                Some((_, c)) => *c += 1,
                None => counted.push((name, 1)),
            }
        }
        let each: Vec<String> = counted.iter().map(|(n, c)| format!("{n} {c}")).collect();
        match self.tracks.len() {
            0 => "no line tracked".to_string(),
            1 => format!("1 line tracked: {}", each.join(", ")),
            n => format!("{n} lines tracked: {}", each.join(", ")),
        }
    }
}

impl EndOfRunStep {
    /// The step's name in the `--tracks` file.
    pub fn key(self) -> &'static str {
        match self {
            EndOfRunStep::SightlineCut => "sightline_cut",
            EndOfRunStep::HiddenDropped => "hidden_dropped",
            EndOfRunStep::CutWhereMirrorsCross => "cut_where_mirrors_cross",
            EndOfRunStep::JoinedAtVertex => "joined_at_vertex",
        }
    }
}

fn state_record(s: &TrackState) -> StateRecord {
    StateRecord {
        frame: s.frame,
        alpha: s.line.alpha,
        rho: s.line.rho,
        covariance: covariance_rows(&s.line.covariance),
        start: s.ends[0],
        end: s.ends[1],
        observations: s.observations,
        confirmed: s.confirmed,
        gone: s.gone,
    }
}

/// Every line of `run` (whose report is `report`, confirming at
/// `min_observations`) and what became of it, by id.
pub fn tracks_report(run: &MirrorRun, report: &RunReport, min_observations: usize) -> TracksReport {
    let k = min_observations;
    // Each line's states and steps in one pass over the log (a long run
    // logs many lines).
    let mut states: HashMap<usize, Vec<StateRecord>> = HashMap::new();
    for s in &run.track_states {
        states.entry(s.track).or_default().push(state_record(s));
    }
    let mut steps: HashMap<usize, Vec<EndOfRunRecord>> = HashMap::new();
    for e in &run.end_of_run {
        let record = end_of_run_record(e, run, report, k);
        steps.entry(e.track).or_default().push(record);
    }
    let mut tracks = match &run.map {
        RunMap::Tracks(map) => ekf_lives(map, report, k),
        RunMap::Zhu(map) => zhu_lives(map, &states, report, k),
    };
    tracks.sort_by_key(|t| t.id);
    for t in &mut tracks {
        t.words = track_fate(run, report, k, t.id);
        t.states = states.remove(&t.id).unwrap_or_default();
        t.end_of_run = steps.remove(&t.id).unwrap_or_default();
    }
    TracksReport {
        recording: report.recording.clone(),
        detector: report.detector.clone(),
        frames: report.frames,
        min_observations: k,
        tracks,
    }
}

fn end_of_run_record(
    e: &EndOfRunEdit,
    run: &MirrorRun,
    report: &RunReport,
    k: usize,
) -> EndOfRunRecord {
    EndOfRunRecord {
        step: e.step.key(),
        before: e.before,
        after: e.after,
        others: e.others.clone(),
        words: e.words(&|id| track_fate(run, report, k, id)),
    }
}

/// A line's life from what the report (or the tracker) says of it last;
/// its words, states and end-of-run steps are filled in after.
fn life(m: ReportMirror, fate: TrackFate, confirmed: bool) -> TrackLife {
    TrackLife {
        id: m.id,
        fate,
        words: String::new(),
        start: m.start,
        end: m.end,
        alpha: m.alpha,
        rho: m.rho,
        covariance: m.covariance,
        observations: m.observations,
        first_frame: m.first_frame,
        last_frame: m.last_frame,
        confirmed_frame: confirmed.then_some(m.confirmed_frame),
        evidence: m.evidence,
        end_of_run: Vec::new(),
        states: Vec::new(),
    }
}

/// The fate of a line standing at the end: as the report lists it, else
/// confirmed as neither mirror nor window, else tentative.
fn standing_fate(report: &RunReport, id: usize, confirmed: bool) -> TrackFate {
    match report.find(id) {
        Some((_, SurfaceKind::Window)) => TrackFate::Window,
        Some(_) => TrackFate::Mirror,
        None if confirmed => TrackFate::Neither,
        None => TrackFate::Tentative,
    }
}

fn ekf_lives(map: &EkfMirrorMap, report: &RunReport, k: usize) -> Vec<TrackLife> {
    let standing = map
        .tracks
        .iter()
        .map(|t| (t, standing_fate(report, t.id, t.observations() >= k)));
    let dropped = map.dropped.iter().map(|(t, frame, reason)| {
        let frame = *frame;
        let fate = match *reason {
            DropReason::Unconfirmed => TrackFate::DroppedUnconfirmed { frame },
            DropReason::Diverged => TrackFate::DroppedDiverged { frame },
            DropReason::Merged(into) => TrackFate::Merged { frame, into },
            DropReason::BehindMirror(through) => TrackFate::DroppedBehindMirror { frame, through },
        };
        (t, fate)
    });
    // A reported line's numbers are the report's: it lists `track_mirror` too.
    standing
        .chain(dropped)
        .map(|(t, fate)| life(track_mirror(t, k), fate, t.observations() >= k))
        .collect()
}

fn zhu_lives(
    map: &ZhuMirrorMap,
    states: &HashMap<usize, Vec<StateRecord>>,
    report: &RunReport,
    k: usize,
) -> Vec<TrackLife> {
    let standing = map.mirrors.iter().map(|m| {
        let confirmed = m.observations >= k;
        let fate = standing_fate(report, m.id, confirmed);
        life(zhu_mirror(m, k), fate, confirmed)
    });
    // A folded mirror stood last as the log has it on the frame it went; the
    // log has a line on the frames its observations changed.
    let folded = map.absorbed.iter().filter_map(|a| {
        let states = states.get(&a.id)?;
        let first = states.first()?;
        let last = states.iter().rev().find(|s| !s.gone).unwrap_or(first);
        Some(TrackLife {
            id: a.id,
            fate: TrackFate::Merged {
                frame: a.frame,
                into: a.into,
            },
            words: String::new(),
            start: last.start,
            end: last.end,
            alpha: last.alpha,
            rho: last.rho,
            covariance: last.covariance,
            observations: last.observations,
            first_frame: first.frame,
            last_frame: last.frame,
            confirmed_frame: states.iter().find(|s| s.confirmed).map(|s| s.frame),
            evidence: None,
            end_of_run: Vec::new(),
            states: Vec::new(),
        })
    });
    standing.chain(folded).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;
    use crate::pipeline::story_scene::{mirror_room, without_mirror};
    use crate::pipeline::{DetectorKind, Params, run_mirrors, run_report};
    use crate::record::Recording;

    fn tracks_of(rec: &Recording, detector: DetectorKind) -> TracksReport {
        let params = Params {
            detector,
            ..Params::default()
        };
        let run = run_mirrors(rec, &params);
        let report = run_report("mirror_room", rec, &run, &params);
        tracks_report(&run, &report, params.map.min_observations)
    }

    /// The room's mirror, the 1 m on x = 2 between y = -0.5 and 0.5: `t`
    /// lies on it to within `tol` metres.
    fn on_the_mirror(t: &TrackLife, tol: f64) -> bool {
        let x_on = (t.rho.abs() - 2.0).abs() < tol && t.alpha.sin().abs() < tol;
        x_on && [t.start, t.end]
            .iter()
            .all(|p| (p[0] - 2.0).abs() < tol && p[1].abs() < 0.5 + tol)
    }

    #[test]
    fn a_track_seen_once_is_dropped_unconfirmed_at_max_unseen_frames() {
        // Seen at frame 0 only (two gaps either side of the head-on beams:
        // two observations), then a round room: dropped 30 frames later.
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 32]);
        without_mirror(&mut rec, 1..);
        let report = tracks_of(&rec, DetectorKind::YangWang);
        assert_eq!(report.tracks.len(), 1, "{report:?}");
        let t = &report.tracks[0];
        assert_eq!(t.fate, TrackFate::DroppedUnconfirmed { frame: 30 });
        assert_eq!(
            (
                t.observations,
                t.first_frame,
                t.last_frame,
                t.confirmed_frame
            ),
            (2, 0, 0, None)
        );
        assert!(on_the_mirror(t, 0.02), "{t:?}");
        let frames: Vec<(usize, usize, bool, bool)> = t
            .states
            .iter()
            .map(|s| (s.frame, s.observations, s.confirmed, s.gone))
            .collect();
        assert_eq!(frames, [(0, 2, false, false), (30, 2, false, true)]);
        assert_eq!(
            t.words,
            "track #0, dropped at frame 30: unseen before it was confirmed"
        );
        let json = serde_json::to_value(t).expect("serialises");
        assert_eq!(json["fate"], "dropped_unconfirmed");
        assert_eq!(json["frame"], 30);
        assert!(json["confirmed_frame"].is_null());
        assert!(json["evidence"]["gap"] == 2, "{json}");
    }

    #[test]
    fn zhus_mirror_seen_on_four_frames_is_confirmed_at_its_third() {
        let rec = mirror_room(&[Some(Pose2::IDENTITY); 4]);
        let report = tracks_of(&rec, DetectorKind::Zhu);
        assert_eq!((report.detector.as_str(), report.frames), ("zhu", 4));
        assert_eq!(report.tracks.len(), 1, "{report:?}");
        let t = &report.tracks[0];
        assert_eq!(t.fate, TrackFate::Mirror);
        assert_eq!(t.words, "mirror #0");
        assert_eq!((t.observations, t.confirmed_frame), (4, Some(2)));
        let grown: Vec<(usize, usize, bool)> = t
            .states
            .iter()
            .map(|s| (s.frame, s.observations, s.confirmed))
            .collect();
        assert_eq!(
            grown,
            [(0, 1, false), (1, 2, false), (2, 3, true), (3, 4, true)]
        );
        assert!(t.evidence.is_none() && t.end_of_run.is_empty());
        let json = serde_json::to_value(t).expect("serialises");
        assert_eq!(json["fate"], "mirror");
        assert!(json.get("frame").is_none() && json.get("evidence").is_none());
    }

    #[test]
    fn a_line_dropped_behind_a_mirror_names_the_mirror_it_was_seen_through() {
        use crate::detect::Evidence;
        use crate::pipeline::{MirrorRun, RunMap};
        use crate::track::{DropReason, EkfMirrorMap, MapLine, MirrorTrack};
        use nalgebra::Matrix2;
        // Mirror #0 on x = 2; line #1 on x = 5, behind it, dropped after the
        // last frame (9) as seen through it. Confirmed at one observation.
        let on_x = |id: usize, x: f64| {
            let line = MapLine {
                alpha: 0.0,
                rho: x,
                covariance: Matrix2::identity() * 1e-4,
            };
            MirrorTrack::new(id, id, line, [[x, -0.5], [x, 0.5]], Evidence::Gap)
        };
        let mut map = EkfMirrorMap::default();
        map.tracks.push(on_x(0, 2.0));
        map.dropped
            .push((on_x(1, 5.0), 9, DropReason::BehindMirror(0)));
        let run = MirrorRun {
            detector: DetectorKind::YangWang,
            map: RunMap::Tracks(map),
            detect_us: vec![0.0; 10],
            frame_us: vec![0.0; 10],
            detections: vec![0; 10],
            outcomes: Vec::new(),
            map_field: None,
            surface_tallies: Vec::new(),
            corner_tallies: Vec::new(),
            sonar_tallies: Vec::new(),
            end_of_run: Vec::new(),
            track_states: Vec::new(),
        };
        let mut params = Params {
            detector: DetectorKind::YangWang,
            ..Params::default()
        };
        params.map.min_observations = 1;
        let report = run_report("room", &Recording::default(), &run, &params);
        let tracks = tracks_report(&run, &report, 1);
        let fates: Vec<(usize, TrackFate)> = tracks.tracks.iter().map(|t| (t.id, t.fate)).collect();
        assert_eq!(
            fates,
            [
                (0, TrackFate::Mirror),
                (
                    1,
                    TrackFate::DroppedBehindMirror {
                        frame: 9,
                        through: 0
                    }
                )
            ]
        );
        let behind = &tracks.tracks[1];
        assert_eq!((behind.start, behind.end), ([5.0, -0.5], [5.0, 0.5]));
        assert_eq!(behind.confirmed_frame, Some(1));
        assert!(
            behind
                .words
                .contains("most of its observations were made through mirror #0"),
            "{}",
            behind.words
        );
        let json = serde_json::to_value(behind).expect("serialises");
        assert_eq!(
            (&json["fate"], &json["frame"], &json["through"]),
            (
                &serde_json::json!("dropped_behind_mirror"),
                &serde_json::json!(9),
                &serde_json::json!(0)
            )
        );
    }

    #[test]
    fn zhus_mirror_seen_once_stays_tentative() {
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 3]);
        without_mirror(&mut rec, 1..);
        let report = tracks_of(&rec, DetectorKind::Zhu);
        let t = &report.tracks[0];
        assert_eq!(
            (t.fate, t.observations, t.confirmed_frame),
            (TrackFate::Tentative, 1, None)
        );
        assert!(on_the_mirror(t, 0.03), "{t:?}");
        assert_eq!(t.words, "mirror #0 (1 of 3 observations: not reported)");
    }
}
