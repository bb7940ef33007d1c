//! One sweep's corner pass over a pair of confirmed mirrors meeting in a
//! concave corner (`track::corner`): the beams that bounced off both, each
//! restored through both lines and verified or not, and how far each mirror
//! grew toward the corner. The whole-recording run keeps what each frame's
//! pass found (`mirror_run`); the viewer asks for a frame's passes bounce by
//! bounce ([`corner_beams_at`]), recomputed from the same inputs.

use super::surface_tally::{MIN_CROSSING_BEAMS, SweepIndex, with_sweep_of};
use super::{MirrorRun, Params};
use crate::detect::Line2;
use crate::geom::{Point2, Pose2};
use crate::record::Recording;
use crate::track::{
    CornerBounce, CornerMirror, beams_toward_corner, corner_bounces, corner_growth, corner_point,
};

/// What one frame's corner pass found for one pair of mirrors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerTally {
    /// The frame.
    pub frame: usize,
    /// The two mirrors' track ids.
    pub mirrors: [usize; 2],
    /// Their seen extents at that frame (map frame).
    pub ends: [[Point2; 2]; 2],
    /// Where their lines meet (map frame).
    pub corner: Point2,
    /// Beams that bounced off both.
    pub bounces: usize,
    /// Of those, the ones whose return, restored through both, lands on a real return.
    pub verified: usize,
    /// How far each mirror grew toward the corner (map frame), when it did.
    pub grown: [Option<Point2>; 2],
}

/// A frame's [`CornerTally`] with its bounces (map frame).
#[derive(Debug, Clone, PartialEq)]
pub struct CornerBeams {
    /// The tally, as the run kept it.
    pub tally: CornerTally,
    /// Each bounce: where the beam met the first mirror and the second, and
    /// its return restored through both (map frame).
    pub bounces: Vec<CornerBounce>,
    /// The laser's position (map frame).
    pub laser: Point2,
}

/// The corner pass of the sweep `sweep` (laser at `laser`) over two mirrors
/// seen over `ends` (map frame): `None` when their lines do not meet within
/// `reach` of both (`track::corner_point`), else the corner (laser frame),
/// the bounces (laser frame) and how far each grows (laser frame).
pub(super) fn corner_pass(
    sweep: &SweepIndex<'_>,
    laser: &Pose2,
    ends: [[Point2; 2]; 2],
    reach: f64,
    sigma: f64,
) -> Option<(Point2, Vec<CornerBounce>, [Option<Point2>; 2])> {
    let inv = laser.inverse();
    let mirror = |e: [Point2; 2]| {
        let ends = e.map(|p| inv.transform_point(p));
        let line = Line2::through_points(ends[0], ends[1])?.facing_away_from_origin();
        Some(CornerMirror { line, ends })
    };
    let (a, b) = (mirror(ends[0])?, mirror(ends[1])?);
    let corner = corner_point(&a, &b, reach)?;
    let pair = [&a, &b];
    let scan = sweep.scan;
    let beams = beams_toward_corner(scan, pair, corner);
    let (points, real) = (sweep.points(), sweep.index());
    let full_turn = scan.covers_full_turn();
    let bounces = corner_bounces(points, beams, pair, corner, real, sigma, full_turn);
    let grown = corner_growth(&bounces, pair, MIN_CROSSING_BEAMS);
    Some((corner, bounces, grown))
}

/// The corner passes `run` kept for frame `frame` of `recording` (the
/// recording it ran over, calibrated as it was, with `params`), bounce by
/// bounce: each recomputed from the pass's own inputs.
pub fn corner_beams_at(
    run: &MirrorRun,
    recording: &Recording,
    frame: usize,
    params: &Params,
) -> Vec<CornerBeams> {
    let tallies = run.corner_tallies_at(frame);
    if tallies.is_empty() {
        return Vec::new();
    }
    let (reach, sigma) = (
        params.track.corner_reach_m,
        params.yang_wang.likelihood_sigma_m,
    );
    with_sweep_of(recording, frame, |sweep, laser| {
        let at = |p: Point2| laser.transform_point(p);
        let beams_of = |t: &CornerTally| {
            let bounces = corner_pass(sweep, &laser, t.ends, reach, sigma)
                .map(|(_, bounces, _)| bounces)
                .unwrap_or_default()
                .into_iter()
                .map(|b| CornerBounce {
                    hits: b.hits.map(at),
                    restored: at(b.restored),
                    ..b
                })
                .collect();
            CornerBeams {
                tally: *t,
                bounces,
                laser: [laser.x, laser.y],
            }
        };
        tallies.iter().map(beams_of).collect()
    })
    .unwrap_or_default()
}
