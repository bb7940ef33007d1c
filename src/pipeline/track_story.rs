//! One tracked line's life in words, frame by frame: when it was started
//! and by what, the frames that observed it, the stretches that did not
//! (and what those frames' observations went to instead), its
//! confirmation, the lines merged into it, and how it ended (Yang & Wang
//! Sec. IV, Fig. 7: dropped unseen while tentative, or diverged; Zhu et al.
//! Sec. V, Fig. 18: folded into a mirror that grew over it), with the fused
//! detector's evidence for its verdict. What a user asking "why was this
//! mirror lost?" or "why is it not reported?" reads first; `explain --track`
//! prints it and the viewer's mirror history lists it.

use super::observation_outcome::{Fate, ObservationOutcome};
use super::report::RunReport;
use super::run_story::{evidence_name, short_name, track_fate};
use super::{DetectorKind, MirrorRun, Params, RunMap};
use crate::detect::Evidence;
use crate::geom::{Point2, distance};
use crate::track::{DropReason, KindReason, MirrorTrack, SurfaceEvidence, SurfaceKind};
use crate::words::ordinal;

/// Unseen stretches at least this long get a line of their own; shorter
/// ones are told in the count of frames of the observed stretch around them
/// (a line seen on most frames misses a few as the robot turns).
pub const UNSEEN_TOLD_FRAMES: usize = 5;

/// At most this many other lines are named for an unseen stretch.
const OTHERS_NAMED: usize = 4;

/// What a line of the life tells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LifeKind {
    /// Where it began.
    Started,
    /// A stretch of frames that observed it.
    Observed,
    /// A stretch of frames that did not.
    Unseen,
    /// Something that happened to it (confirmed, another merged in).
    Event,
    /// How it ended, or what it was judged at the end.
    End,
}

/// One line of a tracked line's life.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LifeLine {
    /// The first and last frame it tells of.
    pub frames: (usize, usize),
    /// What it tells.
    pub kind: LifeKind,
    /// The words, without the frames.
    pub words: String,
}

impl LifeLine {
    /// `frame 12` or `frames 12-40`, as the line begins.
    pub fn frames_words(&self) -> String {
        match self.frames {
            (a, b) if a == b => format!("frame {a}"),
            (a, b) => format!("frames {a}-{b}"),
        }
    }
}

impl std::fmt::Display for LifeLine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.frames_words(), self.words)
    }
}

/// The life of line `id` of `run` (whose report is `report`, made with
/// `params`), in frame order; `None` when the run tracked no line `id`.
pub fn track_story(
    run: &MirrorRun,
    report: &RunReport,
    params: &Params,
    id: usize,
) -> Option<Vec<LifeLine>> {
    let k = params.map.min_observations;
    let name = |id: usize| track_fate(run, report, k, id);
    let short = |id: usize| short_name(run, report, id);
    let last_frame = run.frame_us.len().saturating_sub(1);
    let ending = ending(run, id)?;
    let end_frame = match ending {
        Ending::Went { frame, .. } => frame,
        Ending::Standing(_) => last_frame,
    };
    let own: Vec<&ObservationOutcome> = run
        .outcomes
        .iter()
        .filter(|o| matches!(o.fate, Fate::Joined(t) | Fate::Started(t) if t == id))
        .collect();
    let mut lines = Vec::new();
    if let Some(first) = own.first().filter(|o| o.fate == Fate::Started(id)) {
        lines.push(LifeLine {
            frames: (first.frame, first.frame),
            kind: LifeKind::Started,
            words: format!("started by a {}", evidence_name(first.evidence)),
        });
    }
    let stretches = observed_stretches(&own);
    let mut seen_to = None;
    for s in &stretches {
        if let Some(to) = seen_to {
            lines.extend(unseen_told(run, id, to + 1, s.from - 1, &short));
        }
        // A start that is the stretch's one observation is told by its start.
        if !(s.frames == 1 && s.observations() == 1 && lines.len() == 1 && seen_to.is_none()) {
            lines.push(s.line());
        }
        seen_to = Some(s.to);
    }
    // The stretch from the last observation to where it went (or the end).
    if let Some(to) = seen_to.filter(|&to| to < end_frame) {
        let gone_at = matches!(ending, Ending::Went { .. });
        // The frame it went at is told by its end line.
        let until = if gone_at { end_frame - 1 } else { end_frame };
        if until > to && (gone_at || until - to >= UNSEEN_TOLD_FRAMES) {
            lines.extend(unseen_told(run, id, to + 1, until, &short));
        }
    }
    if let Some(f) = run
        .track_states
        .iter()
        .find(|s| s.track == id && s.confirmed)
        .map(|s| s.frame)
    {
        lines.push(LifeLine {
            frames: (f, f),
            kind: LifeKind::Event,
            words: format!("confirmed: its {} observation", ordinal(k)),
        });
    }
    lines.extend(merged_in(run, id));
    lines.extend(lines_where_it_lay(run, id, &short));
    lines.extend(end_lines(run, report, params, id, ending, &name));
    // Stable: a frame's lines keep the order they were told in.
    lines.sort_by_key(|l| (l.frames.0, order(l.kind)));
    Some(lines)
}

/// Where a line ended.
#[derive(Debug, Clone, Copy)]
enum Ending<'a> {
    /// Dropped or merged at `frame`.
    Went { frame: usize, why: Went<'a> },
    /// Standing at the end of the run (the EKF's track, for its evidence).
    Standing(Option<&'a MirrorTrack>),
}

#[derive(Debug, Clone, Copy)]
enum Went<'a> {
    /// Dropped from the EKF's map.
    Dropped(&'a MirrorTrack, DropReason),
    /// Folded into a Zhu mirror that grew over it.
    Folded(usize),
}

fn ending(run: &MirrorRun, id: usize) -> Option<Ending<'_>> {
    match &run.map {
        RunMap::Tracks(map) => {
            if let Some(t) = map.tracks.iter().find(|t| t.id == id) {
                return Some(Ending::Standing(Some(t)));
            }
            map.dropped
                .iter()
                .find(|(t, _, _)| t.id == id)
                .map(|(t, frame, reason)| Ending::Went {
                    frame: *frame,
                    why: Went::Dropped(t, *reason),
                })
        }
        RunMap::Zhu(map) => {
            if map.mirrors.iter().any(|m| m.id == id) {
                return Some(Ending::Standing(None));
            }
            map.absorbed
                .iter()
                .find(|a| a.id == id)
                .map(|a| Ending::Went {
                    frame: a.frame,
                    why: Went::Folded(a.into),
                })
        }
    }
}

/// A stretch of frames that observed the line, with no unseen stretch of
/// [`UNSEEN_TOLD_FRAMES`] or more in it.
struct Stretch {
    from: usize,
    to: usize,
    frames: usize,
    /// Observations by what saw them: Zhu segments, gaps, head-on returns.
    by_evidence: [usize; 3],
}

impl Stretch {
    fn observations(&self) -> usize {
        self.by_evidence.iter().sum()
    }

    fn line(&self) -> LifeLine {
        let observations = self.observations();
        let each: Vec<String> = [Evidence::Intensity, Evidence::Gap, Evidence::HeadOn]
            .iter()
            .zip(self.by_evidence)
            .filter(|(_, n)| *n > 0)
            .map(|(e, n)| format!("{}s {n}", evidence_name(*e)))
            .collect();
        let span = self.to - self.from + 1;
        let words = match (observations, self.frames) {
            (1, _) => format!("observed once ({})", each.join(", ")),
            (2, f) if f == span => format!("observed twice ({})", each.join(", ")),
            (n, f) if f == span => format!("observed {n} times ({})", each.join(", ")),
            (n, f) => format!(
                "observed {n} times on {f} of the {span} frames ({})",
                each.join(", ")
            ),
        };
        LifeLine {
            frames: (self.from, self.to),
            kind: LifeKind::Observed,
            words,
        }
    }
}

fn observed_stretches(own: &[&ObservationOutcome]) -> Vec<Stretch> {
    let mut stretches: Vec<Stretch> = Vec::new();
    for o in own {
        let slot = match o.evidence {
            Evidence::Intensity => 0,
            Evidence::Gap => 1,
            Evidence::HeadOn => 2,
        };
        match stretches.last_mut() {
            Some(s) if o.frame < s.to + 1 + UNSEEN_TOLD_FRAMES => {
                if o.frame != s.to {
                    s.frames += 1;
                    s.to = o.frame;
                }
                s.by_evidence[slot] += 1;
            }
            _ => {
                let mut by_evidence = [0; 3];
                by_evidence[slot] = 1;
                stretches.push(Stretch {
                    from: o.frame,
                    to: o.frame,
                    frames: 1,
                    by_evidence,
                });
            }
        }
    }
    stretches
}

/// Frames `from..=to` did not observe line `id`: what they observed
/// instead (`None` for no frames: two stretches that meet).
fn unseen_told(
    run: &MirrorRun,
    id: usize,
    from: usize,
    to: usize,
    name: &dyn Fn(usize) -> String,
) -> Option<LifeLine> {
    if to < from {
        return None;
    }
    let span = to - from + 1;
    let others: Vec<&ObservationOutcome> = run
        .outcomes
        .iter()
        .filter(|o| (from..=to).contains(&o.frame))
        .collect();
    // What the other observations went to, counted, in the order first met.
    let mut went: Vec<(String, usize)> = Vec::new();
    for o in &others {
        let what = match o.fate {
            Fate::Joined(t) if t != id => format!("went to {}", name(t)),
            Fate::Started(t) => format!("started {}", name(t)),
            Fate::Waiting => "waited (it crosses a mirror on another line)".to_string(),
            Fate::SeenThrough(m) => format!("left out behind {}", name(m)),
            Fate::NoPose => "not placed: no pose".to_string(),
            Fate::Joined(_) => continue,
        };
        match went.iter_mut().find(|(w, _)| *w == what) {
            Some((_, n)) => *n += 1,
            None => went.push((what, 1)),
        }
    }
    let frames = if span == 1 {
        "1 frame".to_string()
    } else {
        format!("{span} frames")
    };
    let words = if went.is_empty() {
        format!("not observed ({frames}); nothing was observed on them")
    } else {
        let total: usize = went.iter().map(|(_, n)| n).sum();
        let mut named: Vec<String> = went
            .iter()
            .take(OTHERS_NAMED)
            .map(|(w, n)| format!("{n} {w}"))
            .collect();
        if went.len() > OTHERS_NAMED {
            named.push(format!("{} more elsewhere", went.len() - OTHERS_NAMED));
        }
        format!(
            "not observed ({frames}); {total} observation{} on them: {}",
            if total == 1 { "" } else { "s" },
            named.join("; ")
        )
    };
    Some(LifeLine {
        frames: (from, to),
        kind: LifeKind::Unseen,
        words,
    })
}

/// The lines merged into line `id`, each at the frame it went in.
fn merged_in(run: &MirrorRun, id: usize) -> Vec<LifeLine> {
    let merged: Vec<(usize, usize, usize)> = match &run.map {
        RunMap::Tracks(map) => map
            .dropped
            .iter()
            .filter(|(_, _, r)| *r == DropReason::Merged(id))
            .map(|(t, f, _)| (t.id, *f, t.observations()))
            .collect(),
        RunMap::Zhu(map) => map
            .absorbed
            .iter()
            .filter(|a| a.into == id)
            .map(|a| {
                let seen = run
                    .outcomes
                    .iter()
                    .filter(|o| matches!(o.fate, Fate::Joined(t) | Fate::Started(t) if t == a.id))
                    .count();
                (a.id, a.frame, seen)
            })
            .collect(),
    };
    let what = match run.map {
        RunMap::Tracks(_) => "track",
        RunMap::Zhu(_) => "mirror",
    };
    merged
        .into_iter()
        .map(|(other, frame, n)| LifeLine {
            frames: (frame, frame),
            kind: LifeKind::Event,
            words: format!(
                "{what} #{other} merged into it ({n} observation{})",
                if n == 1 { "" } else { "s" }
            ),
        })
        .collect()
}

/// How line `id` ended, what the steps after the last frame did to it, and
/// for the fused detector's confirmed lines the evidence for its verdict.
fn end_lines(
    run: &MirrorRun,
    report: &RunReport,
    params: &Params,
    id: usize,
    ending: Ending<'_>,
    name: &dyn Fn(usize) -> String,
) -> Vec<LifeLine> {
    let k = params.map.min_observations;
    let last = run.frame_us.len().saturating_sub(1);
    let at = |frame: usize, words: String| LifeLine {
        frames: (frame, frame),
        kind: LifeKind::End,
        words,
    };
    let mut lines = Vec::new();
    match ending {
        Ending::Went { frame, why } => lines.push(at(frame, went_words(why, params, name))),
        Ending::Standing(track) => {
            let words = match report.surface_name(id) {
                Some(n) => format!("at the end: reported as {n}"),
                None => format!("at the end: {}", name(id)),
            };
            lines.push(at(last, words));
            let fused = run.detector == DetectorKind::Fused;
            if let Some(t) = track.filter(|t| fused && t.observations() >= k) {
                lines.push(at(
                    last,
                    verdict_words(&SurfaceEvidence::of(t, &params.track)),
                ));
            }
        }
    }
    for e in run.end_of_run.iter().filter(|e| e.track == id) {
        lines.push(at(last, format!("after the last frame: {}", e.words(name))));
    }
    lines
}

fn went_words(why: Went<'_>, params: &Params, name: &dyn Fn(usize) -> String) -> String {
    let k = params.map.min_observations;
    let tp = &params.track;
    match why {
        Went::Dropped(t, DropReason::Unconfirmed) => format!(
            "dropped: unseen for max_unseen_frames ({}) with {} of the {k} observations \
             that confirm a line",
            tp.max_unseen_frames,
            t.observations()
        ),
        Went::Dropped(t, DropReason::Diverged) => format!(
            "dropped: diverged, the mean NIS of its last {} updates {:.2} above \
             max_mean_nis {:.2}",
            tp.nis_window,
            t.mean_nis(tp.nis_window),
            tp.max_mean_nis
        ),
        Went::Dropped(_, DropReason::Merged(into)) => format!("merged into {}", name(into)),
        Went::Dropped(_, DropReason::BehindMirror(m)) => format!(
            "dropped after the last frame: most of its observations were made through {}",
            name(m)
        ),
        Went::Folded(into) => format!("joined into {}, which grew over it", name(into)),
    }
}

/// The fused detector's evidence on a confirmed line and its verdict.
fn verdict_words(e: &SurfaceEvidence) -> String {
    let (kind, reason) = e.verdict();
    let verdict = match kind {
        SurfaceKind::Mirror => "a mirror",
        SurfaceKind::Window => "a window",
        SurfaceKind::Unknown => "neither mirror nor window",
    };
    let why = match reason {
        KindReason::SoundPasses => "the sound passed where it is".to_string(),
        KindReason::PhantomOutweighs => {
            "phantom evidence outweighs the seen-through and the solid".to_string()
        }
        KindReason::SeenThrough => format!(
            "seen through most, on at least min_window_frames ({})",
            e.min_window_frames
        ),
        KindReason::SolidOutvotes => "seen solid at a slant as often as anything else".into(),
        KindReason::NeverHeadOn => "seen through most, but never head on".into(),
        KindReason::TooFewSeenThrough => format!(
            "seen through most, but on fewer than min_window_frames ({})",
            e.min_window_frames
        ),
        KindReason::Undecided => "phantom and seen-through evidence tie".into(),
    };
    let mut phantom = vec![
        format!("{} Zhu segments", e.zhu_segments),
        format!("{} gaps", e.gaps),
        format!("{} reflected crossings", e.reflected),
    ];
    if e.sent_away > 0 {
        phantom.push(format!("{} frames of beams sent away", e.sent_away));
    }
    let lost = if e.lost_as_passed > 0 {
        format!(" ({} of them frames of lost beams)", e.lost_as_passed)
    } else {
        String::new()
    };
    let sonar = if e.sonar_echoes + e.sonar_through > 0 {
        format!(
            ", sonar {} echoes and {} through",
            e.sonar_echoes, e.sonar_through
        )
    } else {
        String::new()
    };
    format!(
        "judged {verdict}: {why}. Phantom {} ({}), seen through {}{lost}, solid at a slant {}, \
         head on {} ({} saturated){sonar}",
        e.phantom(),
        phantom.join(", "),
        e.passed,
        e.opaque,
        e.head_on,
        e.saturated_head_on
    )
}

/// Two lines lie in one place when they are within this angle...
const SAME_PLACE_DEG: f64 = 5.0;
/// ...and the middle of one lies within this distance of the other, metres
/// (the tracker's default `max_end_gap_m`).
const SAME_PLACE_M: f64 = 0.3;

/// The other lines the run tracked where line `id` lay (each as it stood
/// last): the same mirror lost and found again as a new line, or seen
/// twice at once. Told at the frame the other was first seen.
fn lines_where_it_lay(run: &MirrorRun, id: usize, name: &dyn Fn(usize) -> String) -> Vec<LifeLine> {
    // Each line's last standing state and its first frame.
    let mut last: Vec<(usize, usize, [Point2; 2])> = Vec::new();
    for s in &run.track_states {
        match last.iter_mut().find(|(t, _, _)| *t == s.track) {
            Some(entry) if !s.gone => entry.2 = s.ends,
            Some(_) => {}
            None => last.push((s.track, s.frame, s.ends)),
        }
    }
    let Some(&(_, _, here)) = last.iter().find(|(t, _, _)| *t == id) else {
        return Vec::new();
    };
    last.iter()
        .filter(|(t, _, ends)| *t != id && same_place(here, *ends))
        .map(|&(t, first, _)| LifeLine {
            frames: (first, first),
            kind: LifeKind::Event,
            words: format!("{} first seen, where it lies", name(t)),
        })
        .collect()
}

/// Whether segments `a` and `b` lie in one place ([`SAME_PLACE_DEG`],
/// [`SAME_PLACE_M`]).
pub(super) fn same_place(a: [Point2; 2], b: [Point2; 2]) -> bool {
    let dir = |s: [Point2; 2]| [s[1][0] - s[0][0], s[1][1] - s[0][1]];
    let (da, db) = (dir(a), dir(b));
    let (la, lb) = (da[0].hypot(da[1]), db[0].hypot(db[1]));
    if la == 0.0 || lb == 0.0 {
        return false;
    }
    let sin = (da[0] * db[1] - da[1] * db[0]).abs() / (la * lb);
    let middle = |s: [Point2; 2]| [(s[0][0] + s[1][0]) / 2.0, (s[0][1] + s[1][1]) / 2.0];
    sin <= SAME_PLACE_DEG.to_radians().sin()
        && (to_segment(middle(a), b) <= SAME_PLACE_M || to_segment(middle(b), a) <= SAME_PLACE_M)
}

/// The distance from `p` to segment `s`.
fn to_segment(p: Point2, s: [Point2; 2]) -> f64 {
    let d = [s[1][0] - s[0][0], s[1][1] - s[0][1]];
    let t = (((p[0] - s[0][0]) * d[0] + (p[1] - s[0][1]) * d[1]) / (d[0] * d[0] + d[1] * d[1]))
        .clamp(0.0, 1.0);
    distance(p, [s[0][0] + t * d[0], s[0][1] + t * d[1]])
}

/// A frame's lines in the order things happen on it.
fn order(kind: LifeKind) -> u8 {
    match kind {
        LifeKind::Started => 0,
        LifeKind::Observed => 1,
        LifeKind::Unseen => 2,
        LifeKind::Event => 3,
        LifeKind::End => 4,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;
    use crate::pipeline::story_scene::{mirror_room, without_mirror};
    use crate::pipeline::{run_mirrors, run_report};
    use crate::record::Recording;

    fn life_of(rec: &Recording, detector: DetectorKind, id: usize) -> Option<Vec<String>> {
        let params = Params {
            detector,
            ..Params::default()
        };
        let run = run_mirrors(rec, &params);
        let report = run_report("mirror_room", rec, &run, &params);
        let life = track_story(&run, &report, &params, id)?;
        Some(life.iter().map(|l| l.to_string()).collect())
    }

    #[test]
    fn a_line_seen_on_one_frame_is_told_unseen_until_it_is_dropped() {
        // The mirror on frame 0 only: Yang & Wang's two gaps (the head-on
        // beams split the phantom) start and update track #0, which is
        // dropped at frame 30 (max_unseen_frames) with 2 of 3 observations.
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 32]);
        without_mirror(&mut rec, 1..);
        assert_eq!(
            life_of(&rec, DetectorKind::YangWang, 0).unwrap(),
            [
                "frame 0: started by a Yang & Wang gap",
                "frame 0: observed twice (Yang & Wang gaps 2)",
                "frames 1-29: not observed (29 frames); nothing was observed on them",
                "frame 30: dropped: unseen for max_unseen_frames (30) with 2 of the 3 \
                 observations that confirm a line",
            ]
        );
        assert_eq!(life_of(&rec, DetectorKind::YangWang, 1), None, "no line #1");
    }

    #[test]
    fn zhus_mirror_hidden_for_a_while_is_told_in_stretches() {
        // Seen on frames 0-2 (confirmed at the third), hidden on 3-9 (7
        // frames, told), seen on 10-11; then hidden on 12-14 (3 frames, folded
        // into the stretch around them) and seen on 15.
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 16]);
        without_mirror(&mut rec, 3..10);
        without_mirror(&mut rec, 12..15);
        assert_eq!(
            life_of(&rec, DetectorKind::Zhu, 0).unwrap(),
            [
                "frame 0: started by a Zhu segment",
                "frames 0-2: observed 3 times (Zhu segments 3)",
                "frame 2: confirmed: its 3rd observation",
                "frames 3-9: not observed (7 frames); nothing was observed on them",
                "frames 10-15: observed 3 times on 3 of the 6 frames (Zhu segments 3)",
                "frame 15: at the end: reported as mirror #0",
            ]
        );
    }

    #[test]
    fn a_mirror_lost_and_found_again_names_the_line_where_it_lay() {
        // Yang & Wang's track #0 seen on frame 0 and dropped at 30; the same
        // mirror again from frame 40 is track #1, confirmed at 41 (its two
        // gaps a frame).
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 43]);
        without_mirror(&mut rec, 1..40);
        let first = life_of(&rec, DetectorKind::YangWang, 0).unwrap();
        assert_eq!(
            first.last().unwrap(),
            "frame 40: mirror #1 first seen, where it lies"
        );
        let second = life_of(&rec, DetectorKind::YangWang, 1).unwrap();
        assert_eq!(
            second,
            [
                "frame 0: track #0 first seen, where it lies",
                "frame 40: started by a Yang & Wang gap",
                "frames 40-42: observed 6 times (Yang & Wang gaps 6)",
                "frame 41: confirmed: its 3rd observation",
                "frame 42: at the end: reported as mirror #1",
            ]
        );
    }

    #[test]
    fn the_fused_verdict_gives_its_evidence() {
        let rec = mirror_room(&[Some(Pose2::IDENTITY); 4]);
        let life = life_of(&rec, DetectorKind::Fused, 0).unwrap();
        let verdict = life.last().unwrap();
        assert!(
            verdict.starts_with(
                "frame 3: judged a mirror: phantom evidence outweighs the seen-through and the \
                 solid. Phantom "
            ),
            "{life:?}"
        );
        assert!(
            verdict.contains(", seen through 0, solid at a slant 0, head on "),
            "{verdict}"
        );
    }

    #[test]
    fn same_place_by_hand() {
        let a = [[0.0, 0.0], [2.0, 0.0]];
        // Collinear, overlapping or meeting end to end 0.3 m on.
        assert!(same_place(a, [[1.0, 0.0], [3.0, 0.0]]));
        assert!(same_place(a, [[-1.0, 0.1], [1.0, 0.1]]));
        // Parallel 0.4 m off; 10 deg round its middle.
        assert!(!same_place(a, [[0.0, 0.4], [2.0, 0.4]]));
        let (c, s) = (10f64.to_radians().cos(), 10f64.to_radians().sin());
        assert!(!same_place(a, [[1.0 - c, -s], [1.0 + c, s]]));
        // A short one whose middle lies 0.2 m past the other's end is in its
        // place; a long one past its end, whose middle lies 1.35 m on, is not.
        assert!(same_place(a, [[1.9, 0.0], [2.5, 0.0]]));
        assert!(!same_place(a, [[2.7, 0.0], [4.0, 0.0]]));
        // A point is no line.
        assert!(!same_place(a, [[1.0, 0.0], [1.0, 0.0]]));
    }
}
