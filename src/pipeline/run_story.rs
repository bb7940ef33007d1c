//! What the whole-recording run did at one frame, for the viewer's side
//! panel: each observation's fate (Zhu et al. Sec. V: merged, new, or
//! waiting; Yang & Wang Sec. IV: the track it updated or started; or why it
//! never reached the map), named by what that mirror or track became by the
//! end of the run, with the tracks confirmed or dropped at that frame.

use super::observation_outcome::{Fate, outcomes_at};
use super::{CornerTally, EndOfRunEdit, MirrorRun, RunMap, RunReport, SurfaceTally};
use crate::detect::Evidence;
use crate::track::{DropReason, EkfMirrorMap, SonarVerdict, SurfaceVote, ZhuMirrorMap};

/// How many merges a name follows (a merge chain is short; this bounds a cycle).
const MAX_MERGES_FOLLOWED: usize = 16;

/// The lines that tell what `run` (whose report is `report`, confirming at
/// `min_observations`) did with frame `frame`'s observations.
pub fn run_story(
    run: &MirrorRun,
    report: &RunReport,
    min_observations: usize,
    frame: usize,
) -> Vec<String> {
    let names = Names {
        run,
        report,
        k: min_observations,
    };
    let outcomes = outcomes_at(&run.outcomes, frame);
    let mut lines = vec![match outcomes.len() {
        0 => "no observation on this frame".to_string(),
        1 => "1 observation on this frame".to_string(),
        n => format!("{n} observations on this frame"),
    }];
    let zhu = matches!(run.map, RunMap::Zhu(_));
    for o in outcomes {
        let what = match o.fate {
            Fate::Joined(id) if zhu => format!("merged into {}", names.of(id, frame)),
            Fate::Joined(id) => format!("updated {}", names.of(id, frame)),
            Fate::Started(id) => format!("started {}", names.of(id, frame)),
            Fate::Waiting => "waiting: it crosses a mirror on another line, so it is \
                              not processed"
                .to_string(),
            Fate::SeenThrough(id) => format!(
                "left out: it lies behind {}, as the laser sees it (a reflection)",
                names.of(id, frame)
            ),
            Fate::NoPose => "not placed: the frame has no pose".to_string(),
        };
        let cut = if o.cut_run {
            " (its run cut by a wall beside it or the sweep's edge: its angle uncertain)"
        } else {
            ""
        };
        lines.push(format!("{}{cut}: {what}", evidence_name(o.evidence)));
    }
    for t in run.surface_tallies_at(frame) {
        lines.push(format!(
            "{}'s beams: {}",
            short_name(run, report, t.track),
            surface_words(t)
        ));
    }
    lines.extend(sonar_lines(run, &names, frame));
    lines.extend(
        run.corner_tallies_at(frame)
            .iter()
            .map(|c| corner_words(c, &names, frame)),
    );
    for m in report.mirrors.iter().filter(|m| m.confirmed_frame == frame) {
        lines.push(format!("mirror #{} confirmed here", m.id));
    }
    for w in report.windows.iter().filter(|w| w.confirmed_frame == frame) {
        lines.push(format!("window #{} confirmed here", w.id));
    }
    if let RunMap::Tracks(map) = &run.map {
        for (t, _, reason) in map.dropped.iter().filter(|(_, f, _)| *f == frame) {
            lines.push(format!(
                "track #{} dropped here: {}",
                t.id,
                why(reason, &names, frame)
            ));
        }
    }
    if frame + 1 == run.frame_us.len() {
        lines.extend(
            run.end_of_run
                .iter()
                .map(|e| end_of_run_words(e, &names, frame)),
        );
    }
    lines
}

/// What became of track `id` of `run` (whose report is `report`, confirming
/// at `min_observations`) by the end, as the story names it: `track #3 (2 of
/// 3 observations: never confirmed)`, `track #5, merged at frame 121 into
/// mirror #0`, or `mirror #0`.
pub fn track_fate(
    run: &MirrorRun,
    report: &RunReport,
    min_observations: usize,
    id: usize,
) -> String {
    let names = Names {
        run,
        report,
        k: min_observations,
    };
    names.of(id, run.frame_us.len().saturating_sub(1))
}

/// `mirror #1`, `window #2` where the report lists line `id`, else
/// `track #id` (`mirror #id` in Zhu's map): for a line that names a line
/// as a possessive, or many at once.
pub(super) fn short_name(run: &MirrorRun, report: &RunReport, id: usize) -> String {
    report.surface_name(id).unwrap_or_else(|| match run.map {
        RunMap::Tracks(_) => format!("track #{id}"),
        RunMap::Zhu(_) => format!("mirror #{id}"),
    })
}

/// What a step after the last frame did to a track, told at the last frame.
fn end_of_run_words(e: &EndOfRunEdit, names: &Names<'_>, frame: usize) -> String {
    let name = |id: usize| names.of(id, frame);
    let words = e.words(&name);
    match e.after {
        // A dropped track has no name at the end but its drop, said here.
        None => format!("after the last frame, track #{} {words}", e.track),
        Some(_) => format!("after the last frame, {} {words}", name(e.track)),
    }
}

/// A line per track frame `frame`'s sonar readings met: how many echoed
/// from it and how many were answered from beyond it.
fn sonar_lines(run: &MirrorRun, names: &Names<'_>, frame: usize) -> Vec<String> {
    let sonar = run.sonar_tallies_at(frame);
    let mut tracks: Vec<usize> = sonar.iter().map(|t| t.track).collect();
    tracks.sort_unstable();
    tracks.dedup();
    tracks
        .into_iter()
        .map(|id| {
            let count = |v: SonarVerdict| {
                sonar
                    .iter()
                    .filter(|t| t.track == id && t.verdict == v)
                    .count()
            };
            let (echo, through) = (count(SonarVerdict::Echo), count(SonarVerdict::Through));
            let mut said = Vec::new();
            if echo > 0 {
                said.push(format!("{echo} echoed from it (a surface)"));
            }
            if through > 0 {
                said.push(format!("{through} answered from beyond it (an opening)"));
            }
            format!(
                "{}'s sonar: {}",
                short_name(names.run, names.report, id),
                said.join(", ")
            )
        })
        .collect()
}

/// What a corner pass found, and which of its mirrors grew.
fn corner_words(c: &CornerTally, names: &Names<'_>, frame: usize) -> String {
    let [a, b] = c.mirrors.map(|id| names.of(id, frame));
    let grows: Vec<&str> = [&a, &b]
        .iter()
        .zip(c.grown)
        .filter(|(_, g)| g.is_some())
        .map(|(n, _)| n.as_str())
        .collect();
    let outcome = match grows.as_slice() {
        [] => "neither grows".to_string(),
        [one] => format!("{one} grows toward it"),
        _ => "both grow toward it".to_string(),
    };
    format!(
        "{a} and {b} meet in a corner at ({:.2}, {:.2}): {} beams bounced off both, \
         {} onto a real surface: {outcome}",
        c.corner[0], c.corner[1], c.bounces, c.verified
    )
}

/// What a frame's beams said of a track, and the vote they cast.
fn surface_words(t: &SurfaceTally) -> String {
    let c = &t.crossing;
    let counts = [
        (c.reflected, "reflected"),
        (c.passed, "passed through"),
        (c.opaque, "returned at a slant"),
        (t.lost, "lost at a slant"),
    ];
    let said: Vec<String> = counts
        .iter()
        .filter(|(n, _)| *n > 0)
        .map(|(n, what)| format!("{n} {what}"))
        .collect();
    let vote = match t.vote {
        Some(SurfaceVote::Reflected) => "a vote for a mirror",
        Some(SurfaceVote::Passed) => "a vote for glass (a real surface behind it)",
        Some(SurfaceVote::Opaque) => "a vote for an opaque surface",
        Some(SurfaceVote::Lost) => "a vote for glass or a mirror onto open space",
        None => "too few to vote",
    };
    format!("{}: {vote}", said.join(", "))
}

/// What saw an observation, as the stories name it: `Zhu segment`, `Yang &
/// Wang gap`, `head-on return`.
pub(super) fn evidence_name(e: Evidence) -> &'static str {
    match e {
        Evidence::Intensity => "Zhu segment",
        Evidence::Gap => "Yang & Wang gap",
        Evidence::HeadOn => "head-on return",
    }
}

fn why(reason: &DropReason, names: &Names<'_>, frame: usize) -> String {
    match reason {
        DropReason::Unconfirmed => {
            "unseen for max_unseen_frames before it was confirmed".to_string()
        }
        DropReason::Diverged => "diverged (its mean NIS rose above max_mean_nis)".to_string(),
        DropReason::Merged(into) => format!("merged into {}", names.of(*into, frame)),
        DropReason::BehindMirror(m) => format!(
            "most of its observations were made through {}",
            names.of(*m, frame)
        ),
    }
}

/// Names a mirror or track by what it is at the end of the run.
struct Names<'a> {
    run: &'a MirrorRun,
    report: &'a RunReport,
    k: usize,
}

impl Names<'_> {
    /// Mirror, window or track `id`, whose observation at `frame` is named.
    fn of(&self, id: usize, frame: usize) -> String {
        self.followed(id, frame, MAX_MERGES_FOLLOWED)
    }

    fn followed(&self, id: usize, frame: usize, merges_left: usize) -> String {
        if let Some(name) = self.report.surface_name(id) {
            return name;
        }
        match &self.run.map {
            RunMap::Tracks(map) => self.track(map, id, frame, merges_left),
            RunMap::Zhu(map) => self.zhu_mirror(map, id, frame, merges_left),
        }
    }

    fn track(&self, map: &EkfMirrorMap, id: usize, frame: usize, merges_left: usize) -> String {
        if let Some(t) = map.tracks.iter().find(|t| t.id == id) {
            let n = t.observations();
            return if n >= self.k {
                format!("track #{id} (confirmed, but its beams say neither mirror nor window)")
            } else {
                format!(
                    "track #{id} ({n} of {} observations: never confirmed)",
                    self.k
                )
            };
        }
        let Some((_, at, reason)) = map.dropped.iter().find(|(t, _, _)| t.id == id) else {
            return format!("track #{id}");
        };
        match reason {
            DropReason::Merged(into) if merges_left > 0 => format!(
                "track #{id}, merged at frame {at} into {}",
                self.followed(*into, frame, merges_left - 1)
            ),
            DropReason::Merged(into) => format!("track #{id}, merged into track #{into}"),
            DropReason::Unconfirmed => {
                format!("track #{id}, dropped at frame {at}: unseen before it was confirmed")
            }
            DropReason::Diverged => format!("track #{id}, dropped at frame {at}: diverged"),
            DropReason::BehindMirror(m) => format!(
                "track #{id}, dropped at the end: most of its observations were made \
                 through mirror #{m}"
            ),
        }
    }

    fn zhu_mirror(
        &self,
        map: &ZhuMirrorMap,
        id: usize,
        frame: usize,
        merges_left: usize,
    ) -> String {
        if let Some(m) = map.mirrors.iter().find(|m| m.id == id) {
            return format!(
                "mirror #{id} ({} of {} observations: not reported)",
                m.observations, self.k
            );
        }
        // Folded into a mirror that grew over it.
        match map.absorbed.iter().find(|a| a.id == id) {
            Some(a) if merges_left > 0 => format!(
                "mirror #{id}, later joined into {}",
                self.followed(a.into, frame, merges_left - 1)
            ),
            _ => format!("mirror #{id}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;
    use crate::pipeline::story_scene::{mirror_room, without_mirror};
    use crate::pipeline::{DetectorKind, Params, run_mirrors, run_report};
    use crate::record::Recording;

    fn story_of(rec: &Recording, detector: DetectorKind) -> Vec<Vec<String>> {
        let params = Params {
            detector,
            ..Params::default()
        };
        let run = run_mirrors(rec, &params);
        let report = run_report("mirror_room", rec, &run, &params);
        (0..rec.len())
            .map(|f| run_story(&run, &report, params.map.min_observations, f))
            .collect()
    }

    #[test]
    fn zhus_map_merges_the_same_mirror_and_confirms_it_at_its_third_observation() {
        let rec = mirror_room(&[Some(Pose2::IDENTITY); 4]);
        let s = story_of(&rec, DetectorKind::Zhu);
        assert_eq!(
            s[0],
            [
                "1 observation on this frame",
                "Zhu segment: started mirror #0"
            ]
        );
        assert_eq!(
            s[1],
            [
                "1 observation on this frame",
                "Zhu segment: merged into mirror #0"
            ]
        );
        assert_eq!(
            s[2],
            [
                "1 observation on this frame",
                "Zhu segment: merged into mirror #0",
                "mirror #0 confirmed here"
            ]
        );
    }

    #[test]
    fn the_fused_story_tells_what_each_frames_beams_said_of_the_mirror() {
        // The room's 44 phantom beams (2 to 12.5 deg each side; see
        // `surface_tally`'s tests) each frame; then none, lost behind it.
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 5]);
        for f in &mut rec.frames[3..] {
            f.scan
                .ranges
                .iter_mut()
                .filter(|r| **r > 4.0)
                .for_each(|r| *r = f32::INFINITY);
        }
        let s = story_of(&rec, DetectorKind::Fused);
        let said = |frame: usize| -> Vec<&String> {
            s[frame]
                .iter()
                .filter(|l| l.contains("'s beams: "))
                .collect()
        };
        for frame in 0..3 {
            assert_eq!(
                said(frame),
                ["mirror #0's beams: 44 reflected: a vote for a mirror"],
                "frame {frame}"
            );
        }
        for frame in 3..5 {
            assert_eq!(
                said(frame),
                [
                    "mirror #0's beams: 10 lost at a slant: a vote for glass or a mirror onto open space"
                ],
                "frame {frame}"
            );
        }
    }

    #[test]
    fn a_frame_without_a_pose_places_nothing() {
        let rec = mirror_room(&[Some(Pose2::IDENTITY), None]);
        let zhu = Params {
            detector: DetectorKind::Zhu,
            ..Params::default()
        };
        assert_eq!(
            run_mirrors(&rec, &zhu).detections,
            [1, 0],
            "segments placed"
        );
        for detector in [DetectorKind::Zhu, DetectorKind::YangWang] {
            let s = story_of(&rec, detector);
            assert!(s[1].len() >= 2, "{detector:?}: {:?}", s[1]);
            for line in &s[1][1..] {
                assert!(
                    line.ends_with(": not placed: the frame has no pose"),
                    "{line}"
                );
            }
        }
    }

    #[test]
    fn a_track_seen_once_is_named_by_its_drop() {
        // Seen at frame 0 only: unconfirmed, it is dropped 30 frames later
        // (max_unseen_frames).
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 32]);
        without_mirror(&mut rec, 1..);
        let s = story_of(&rec, DetectorKind::YangWang);
        // The head-on beams split the mirror's phantom in two gaps, one either
        // side: the first starts the track, the second updates it.
        let dropped = ", dropped at frame 30: unseen before it was confirmed";
        assert_eq!(
            s[0],
            [
                "2 observations on this frame".to_string(),
                format!("Yang & Wang gap: started track #0{dropped}"),
                format!("Yang & Wang gap: updated track #0{dropped}"),
            ]
        );
        assert_eq!(s[1], ["no observation on this frame"]);
        assert_eq!(
            s[30],
            [
                "no observation on this frame",
                "track #0 dropped here: unseen for max_unseen_frames before it was confirmed"
            ]
        );
        // Zhu's map never drops: the mirror stays, unreported.
        let z = story_of(&rec, DetectorKind::Zhu);
        assert_eq!(
            z[0][1],
            "Zhu segment: started mirror #0 (1 of 3 observations: not reported)"
        );
    }
}
