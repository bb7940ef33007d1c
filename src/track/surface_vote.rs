//! What a beam, or one sweep's beams together, say of a tracked surface:
//! the votes [`super::tally_crossings`] and [`super::lost_beams()`] count,
//! named one by one so the viewer can draw each beam with its verdict.

use crate::geom::Point2;

/// One beam's verdict on a tracked surface it met (or, for a frame, the
/// vote its beams cast together; see `MirrorTrack`'s evidence).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SurfaceVote {
    /// It crossed the line and returned from beyond it, and that return,
    /// reflected back across the line, lands on a surface the laser sees
    /// directly: the phantom of a mirror (Yang & Wang Sec. III-B).
    Reflected,
    /// It crossed the line and returned from beyond it, and the reflected
    /// return lands on nothing: a real surface seen through glass (or an opening).
    Passed,
    /// It met the middle of the surface at least [`super::OBLIQUE_DEG`] off
    /// its normal and returned from the line itself: what neither glass nor a
    /// mirror does (a metal face, a painted wall).
    Opaque,
    /// It met the line at least [`super::OBLIQUE_DEG`] off its normal and
    /// returned nothing: glass onto open space, or a mirror reflecting into it.
    Lost,
}

impl SurfaceVote {
    /// Every vote: reflected, passed, opaque, lost.
    pub const ALL: [SurfaceVote; 4] = [
        SurfaceVote::Reflected,
        SurfaceVote::Passed,
        SurfaceVote::Opaque,
        SurfaceVote::Lost,
    ];

    /// A word for it, as the mirror history and the frame's story print it.
    pub fn name(self) -> &'static str {
        match self {
            SurfaceVote::Reflected => "reflected",
            SurfaceVote::Passed => "passed",
            SurfaceVote::Opaque => "opaque",
            SurfaceVote::Lost => "lost",
        }
    }
}

/// One beam that voted: its index in the sweep, its verdict, and where it
/// met the tracked line (laser frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamVote {
    /// The beam's index in the sweep.
    pub beam: usize,
    /// What it says.
    pub vote: SurfaceVote,
    /// Where its direction meets the line (laser frame).
    pub at: Point2,
}
