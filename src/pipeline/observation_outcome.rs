//! What a whole-recording run did with each observation it was given, frame
//! by frame: the tracker's answer at the time (Zhu et al. Sec. V's merge /
//! new / wait, Yang & Wang Sec. IV's update or new track), or why the
//! observation never reached the map. The map at the end keeps only what
//! survived; this is what a user stepping through frames needs to see why a
//! frame's detection came to nothing.

use crate::detect::Evidence;

/// The tracker's answer to one observation, when it was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fate {
    /// It updated this track (EKF) or was merged into this mirror (Zhu's map).
    Joined(usize),
    /// It started this track or mirror.
    Started(usize),
    /// Zhu et al. Sec. V: it crosses a mirror on another line, so it is not
    /// processed ("wait").
    Waiting,
    /// It lies behind this confirmed mirror, as seen from the laser: a
    /// reflection of it, left out.
    SeenThrough(usize),
    /// The frame has no pose: nothing can be placed in the map.
    NoPose,
}

/// One observation of one frame and what became of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ObservationOutcome {
    /// The frame.
    pub frame: usize,
    /// What saw it.
    pub evidence: Evidence,
    /// A head-on run cut by a wall in the surface's plane or the sweep's
    /// edge ([`crate::detect::LineObservation::cut_run`]).
    pub cut_run: bool,
    /// The tracker's answer.
    pub fate: Fate,
}

/// The outcomes of frame `frame` in `outcomes` (in frame order).
pub fn outcomes_at(outcomes: &[ObservationOutcome], frame: usize) -> &[ObservationOutcome] {
    of_frame(outcomes, frame, |o| o.frame)
}

/// The items of `list` (in frame order by `frame_of`) of frame `frame`: what
/// a run keeps frame by frame (outcomes, tallies), looked up by frame.
pub(super) fn of_frame<T>(list: &[T], frame: usize, frame_of: impl Fn(&T) -> usize) -> &[T] {
    let from = list.partition_point(|t| frame_of(t) < frame);
    let to = list.partition_point(|t| frame_of(t) <= frame);
    &list[from..to]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(frame: usize) -> ObservationOutcome {
        ObservationOutcome {
            frame,
            evidence: Evidence::Gap,
            cut_run: false,
            fate: Fate::Started(frame),
        }
    }

    #[test]
    fn outcomes_at_picks_one_frames_run() {
        let all = [at(1), at(3), at(3), at(7)];
        assert_eq!(outcomes_at(&all, 3), &all[1..3]);
        assert_eq!(outcomes_at(&all, 7), &all[3..]);
        assert!(outcomes_at(&all, 0).is_empty());
        assert!(outcomes_at(&all, 5).is_empty());
        assert!(outcomes_at(&all, 9).is_empty());
    }
}
