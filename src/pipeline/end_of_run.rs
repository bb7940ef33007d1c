//! The steps a run takes once, after its last frame, over the tracks it
//! confirmed, and what each did to each track. They use what only the whole
//! run knows (every mirror confirmed, every sightline kept), so no frame's
//! picture holds them; the run keeps their edits for the viewer to draw
//! (`end_of_run` layer) and to say in words (the run at the last frame, a
//! mirror's history).

use std::collections::HashMap;

use crate::geom::{Point2, distance as dist};
use crate::record::{Recording, Scan};
use crate::track::{DropReason, EkfMirrorMap, seen_through};

/// One of the steps a run takes after its last frame, in the order it takes them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EndOfRunStep {
    /// A confirmed line cut short where head-on hits were seen through it,
    /// past its end, by the laser sighting another line
    /// ([`EkfMirrorMap::cut_by_sightlines`]).
    SightlineCut,
    /// A track dropped because most of its observations were made through
    /// a confirmed mirror: a phantom's line ([`EkfMirrorMap::drop_hidden`]).
    HiddenDropped,
    /// A mirror cut where another confirmed mirror's segment crosses it, to
    /// what was seen of it not hidden by the other
    /// ([`EkfMirrorMap::cut_where_mirrors_cross`]).
    CutWhereMirrorsCross,
    /// A mirror's end moved to where its line meets another's, the two
    /// meeting end to end ([`EkfMirrorMap::join_at_vertices`]).
    JoinedAtVertex,
}

impl EndOfRunStep {
    /// Every step, in the order the run takes them.
    pub const ALL: [EndOfRunStep; 4] = [
        EndOfRunStep::SightlineCut,
        EndOfRunStep::HiddenDropped,
        EndOfRunStep::CutWhereMirrorsCross,
        EndOfRunStep::JoinedAtVertex,
    ];

    /// What the step did, in a few words, for the side panel and a mirror's history.
    pub fn what(self) -> &'static str {
        match self {
            EndOfRunStep::SightlineCut => "cut short by head-on hits seen through it",
            EndOfRunStep::HiddenDropped => {
                "dropped: seen mostly through a mirror (a phantom's line)"
            }
            EndOfRunStep::CutWhereMirrorsCross => "cut where another mirror crosses it",
            EndOfRunStep::JoinedAtVertex => "joined end to end with another mirror",
        }
    }
}

/// What one end-of-run step did to one track.
#[derive(Debug, Clone, PartialEq)]
pub struct EndOfRunEdit {
    /// The step.
    pub step: EndOfRunStep,
    /// The track's id.
    pub track: usize,
    /// The first frame that saw the track (the viewer draws the edit from then on,
    /// as it draws the mirror).
    pub first_frame: usize,
    /// Its ends before the step (map frame).
    pub before: [Point2; 2],
    /// Its ends after the step, or `None` where the step dropped it.
    pub after: Option<[Point2; 2]>,
    /// The other tracks the step names, by id: whose head-on hits were seen
    /// through it ([`EndOfRunStep::SightlineCut`]), the mirror it was seen
    /// through ([`EndOfRunStep::HiddenDropped`]), the mirrors that cross it
    /// ([`EndOfRunStep::CutWhereMirrorsCross`]), the mirrors it was joined to
    /// ([`EndOfRunStep::JoinedAtVertex`]).
    pub others: Vec<usize>,
}

impl EndOfRunEdit {
    /// What the step did to the track, in words, the other tracks named by
    /// `name`: `cut where mirror #1 and mirror #2 cross it: 3.02 m -> 1.64 m`.
    pub fn words(&self, name: &dyn Fn(usize) -> String) -> String {
        let others = self
            .others
            .iter()
            .map(|&id| name(id))
            .collect::<Vec<_>>()
            .join(" and ");
        let what = match (self.step, self.others.len()) {
            (step, 0) => step.what().to_string(),
            (EndOfRunStep::SightlineCut, _) => {
                format!("cut short by head-on hits on {others} seen through it")
            }
            (EndOfRunStep::HiddenDropped, _) => {
                format!("dropped: seen mostly through {others} (a phantom's line)")
            }
            (EndOfRunStep::CutWhereMirrorsCross, 1) => format!("cut where {others} crosses it"),
            (EndOfRunStep::CutWhereMirrorsCross, _) => format!("cut where {others} cross it"),
            (EndOfRunStep::JoinedAtVertex, _) => format!("joined end to end with {others}"),
        };
        match (self.step, self.after) {
            (_, None) => what,
            (EndOfRunStep::JoinedAtVertex, Some(_)) => {
                format!(
                    "{what}: its ends moved up to {:.0} mm",
                    self.moved_m() * 1e3
                )
            }
            (_, Some(after)) => format!(
                "{what}: {:.2} m -> {:.2} m",
                length(self.before),
                length(after)
            ),
        }
    }

    /// How much shorter (positive) or longer the step left the track, metres;
    /// its whole length where it was dropped.
    pub fn shortened_m(&self) -> f64 {
        length(self.before) - self.after.map_or(0.0, length)
    }

    /// Each end before the step with the end it became (the pairing that
    /// moves them least: a cut sets the ends in the line's order, which may
    /// swap them); `None` for a drop.
    pub fn moved_ends(&self) -> Option<[(Point2, Point2); 2]> {
        let after = self.after?;
        let [b0, b1] = self.before;
        let kept = dist(b0, after[0]).max(dist(b1, after[1]));
        let swapped = dist(b0, after[1]).max(dist(b1, after[0]));
        Some(if kept <= swapped {
            [(b0, after[0]), (b1, after[1])]
        } else {
            [(b0, after[1]), (b1, after[0])]
        })
    }

    /// The farthest either end moved, metres (0 for a drop).
    pub fn moved_m(&self) -> f64 {
        self.moved_ends().map_or(0.0, |m| {
            m.iter().map(|&(a, b)| dist(a, b)).fold(0.0, f64::max)
        })
    }
}

fn length(e: [Point2; 2]) -> f64 {
    dist(e[0], e[1])
}

/// Takes the end-of-run steps over `tracks` (tracks with at least
/// `min_observations` observations are confirmed), in their order, and
/// returns what each did, step by step and track by track in creation
/// order. `anchor_sweeps` holds the sweeps, by frame, in which head-on hits
/// were seen; `recording` gives the laser's poses.
pub fn finish_tracks(
    tracks: &mut EkfMirrorMap,
    recording: &Recording,
    anchor_sweeps: &HashMap<usize, Scan>,
    min_observations: usize,
) -> Vec<EndOfRunEdit> {
    let mut edits = Vec::new();
    if tracks.tracks.is_empty() {
        return edits;
    }
    let k = min_observations;
    let seen_through_at = |frame: usize, image: Point2| {
        let (Some(scan), Some(l)) = (anchor_sweeps.get(&frame), recording.laser_pose(frame)) else {
            return false;
        };
        seen_through(scan, l.inverse().transform_point(image))
    };
    for step in EndOfRunStep::ALL {
        let before: Vec<(usize, usize, [Point2; 2])> = tracks
            .tracks
            .iter()
            .map(|t| (t.id, t.frames().0, t.ends))
            .collect();
        // Each (track, other track) the step names: whose hits cut it, the
        // mirror it was seen through, the mirror that crosses it, the mirror
        // it was joined to.
        let others = match step {
            EndOfRunStep::SightlineCut => tracks.cut_by_sightlines(k, &seen_through_at),
            EndOfRunStep::HiddenDropped => {
                let dropped = tracks.dropped.len();
                tracks.drop_hidden(&|f| recording.laser_pose(f), recording.len(), k);
                tracks.dropped[dropped..]
                    .iter()
                    .filter_map(|(t, _, r)| match r {
                        DropReason::BehindMirror(by) => Some((t.id, *by)),
                        _ => None,
                    })
                    .collect()
            }
            EndOfRunStep::CutWhereMirrorsCross => tracks.cut_where_mirrors_cross(k),
            EndOfRunStep::JoinedAtVertex => tracks.join_at_vertices(k),
        };
        edits.extend(edits_of(step, &before, tracks, &others));
    }
    edits
}

/// What `step` did to each track of `before` (id, first frame, ends), as
/// `map` now holds it, with the other tracks `others` names for each (track,
/// other track).
fn edits_of(
    step: EndOfRunStep,
    before: &[(usize, usize, [Point2; 2])],
    map: &EkfMirrorMap,
    others: &[(usize, usize)],
) -> Vec<EndOfRunEdit> {
    before
        .iter()
        .filter_map(|&(track, first_frame, ends)| {
            let after = match map.tracks.iter().find(|t| t.id == track) {
                Some(t) if t.ends == ends => return None,
                Some(t) => Some(t.ends),
                None => None,
            };
            Some(EndOfRunEdit {
                step,
                track,
                first_frame,
                before: ends,
                after,
                others: others
                    .iter()
                    .filter(|(t, _)| *t == track)
                    .map(|&(_, o)| o)
                    .collect(),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::Evidence;
    use crate::track::{MapLine, MirrorTrack};
    use nalgebra::Matrix2;

    /// A track on y = 1 (alpha 90 deg, rho 1) from `ends`, first seen at `frame`.
    fn on_y1(id: usize, frame: usize, ends: [Point2; 2]) -> MirrorTrack {
        let line = MapLine {
            alpha: std::f64::consts::FRAC_PI_2,
            rho: 1.0,
            covariance: Matrix2::identity() * 1e-4,
        };
        MirrorTrack::new(id, frame, line, ends, Evidence::Gap)
    }

    #[test]
    fn a_step_edits_the_tracks_it_changed_or_dropped_and_no_other() {
        // Three tracks on y = 1. A cut leaves track 0 as it was and takes
        // 0.5 m off track 1's right end; then track 2 is dropped as seen
        // through mirror 0.
        let mut map = EkfMirrorMap::default();
        map.tracks.push(on_y1(0, 3, [[0.0, 1.0], [1.0, 1.0]]));
        map.tracks.push(on_y1(1, 5, [[2.0, 1.0], [4.0, 1.0]]));
        map.tracks.push(on_y1(2, 7, [[5.0, 1.0], [6.0, 1.0]]));
        let before_of = |map: &EkfMirrorMap| -> Vec<_> {
            map.tracks
                .iter()
                .map(|t| (t.id, t.frames().0, t.ends))
                .collect()
        };
        let before = before_of(&map);
        map.tracks[1].ends = [[2.0, 1.0], [3.5, 1.0]];
        let edits = edits_of(EndOfRunStep::CutWhereMirrorsCross, &before, &map, &[(1, 0)]);
        let [cut] = &edits[..] else {
            panic!("one track cut: {edits:?}")
        };
        assert_eq!((cut.track, cut.first_frame), (1, 5));
        assert_eq!(cut.after, Some([[2.0, 1.0], [3.5, 1.0]]));
        assert!((cut.shortened_m() - 0.5).abs() < 1e-12 && (cut.moved_m() - 0.5).abs() < 1e-12);
        let name = |id: usize| format!("mirror #{id}");
        assert_eq!(cut.others, [0]);
        assert_eq!(
            cut.words(&name),
            "cut where mirror #0 crosses it: 2.00 m -> 1.50 m"
        );
        let before = before_of(&map);
        let hidden = map.tracks.remove(2);
        map.dropped.push((hidden, 99, DropReason::BehindMirror(0)));
        let edits = edits_of(EndOfRunStep::HiddenDropped, &before, &map, &[(2, 0)]);
        let [dropped] = &edits[..] else {
            panic!("one track dropped: {edits:?}")
        };
        assert_eq!((dropped.track, dropped.after), (2, None));
        assert_eq!(dropped.others, [0]);
        assert!((dropped.shortened_m() - 1.0).abs() < 1e-12 && dropped.moved_m() == 0.0);
        assert_eq!(
            dropped.words(&name),
            "dropped: seen mostly through mirror #0 (a phantom's line)"
        );
    }

    #[test]
    fn a_join_says_how_far_it_moved_the_ends_whichever_way_round_they_are() {
        // The face (0, 0)-(1.07, 0) joined at its vertex (1, 0), its ends
        // left in the other order: the far end moved 7 cm, the near none.
        let e = EndOfRunEdit {
            step: EndOfRunStep::JoinedAtVertex,
            track: 4,
            first_frame: 0,
            before: [[0.0, 0.0], [1.07, 0.0]],
            after: Some([[1.0, 0.0], [0.0, 0.0]]),
            others: vec![5, 6],
        };
        assert!((e.moved_m() - 0.07).abs() < 1e-12);
        assert!((e.shortened_m() - 0.07).abs() < 1e-12);
        let name = |id: usize| format!("mirror #{id}");
        assert_eq!(
            e.words(&name),
            "joined end to end with mirror #5 and mirror #6: its ends moved up to 70 mm"
        );
        let alone = EndOfRunEdit {
            others: Vec::new(),
            ..e
        };
        assert_eq!(
            alone.words(&name),
            "joined end to end with another mirror: its ends moved up to 70 mm"
        );
    }
}
