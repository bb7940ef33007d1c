//! Beams lost through a surface the laser saw square: a pane onto open space.
//!
//! Glass returns the laser only near normal incidence and lets it through
//! elsewhere; where nothing stands behind the pane within range, the beams
//! through it return nothing, so [`super::tally_crossings`] (which scores
//! returns beyond the line) has nothing to count. A beam with no return that
//! meets, at a slant, a part of the line another frame saw head on says the
//! surface there is not opaque: a wall or a retroreflector would have
//! answered. Neither paper has this; it is the fused detector's evidence for
//! a window with nothing behind it (the sensor model's `glass_transmission`
//! into no surface), and for a mirror whose reflections all leave for open
//! space, told apart by their head-on returns ([`super::surface_kind()`]). Like the beams through a pane, the vote counts where
//! the extent seen head on grows over it ([`super::MirrorTrack::lost_frames`]):
//! a laser driving along a pane sees it head on beside itself and its
//! slanting beams meet it ahead.

use crate::detect::Line2;
use crate::geom::Point2;
use crate::record::Scan;

use super::crossings::{BeamsToward, OBLIQUE_DEG};
use super::surface_vote::{BeamVote, SurfaceVote};

/// Beams meeting the line within this distance of the ends are left out (the
/// frame, the wall beside the pane), metres.
const END_MARGIN_M: f64 = 0.05;

/// One sweep's lost beams through one tracked line.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LostBeams {
    /// Beams with no return that met the line between its ends at least
    /// [`OBLIQUE_DEG`] off its normal.
    pub count: usize,
    /// Where they met the line, on average (laser frame; the origin when none did).
    pub mean_crossing: Point2,
}

/// The beams of `beams` in `scan` that returned nothing and would have met
/// `line` (laser frame, [`Line2::facing_away_from_origin`]) between `ends`
/// (laser frame) at least [`OBLIQUE_DEG`] off its normal. Nearer the normal
/// glass returns itself (the sensor model's 3 degrees; real panes a few
/// more), so a lost beam there may be a dropout, not the pane letting it
/// through.
pub fn lost_beams(scan: &Scan, beams: &BeamsToward, line: &Line2, ends: [Point2; 2]) -> LostBeams {
    lost_beams_by_beam(scan, beams, line, ends, &mut |_| {})
}

/// [`lost_beams`], handing each beam it counts to `vote`, in index order.
pub fn lost_beams_by_beam(
    scan: &Scan,
    beams: &BeamsToward,
    line: &Line2,
    ends: [Point2; 2],
    vote: &mut impl FnMut(BeamVote),
) -> LostBeams {
    let (a, b) = (line.along(ends[0]), line.along(ends[1]));
    let (lo, hi) = (a.min(b) + END_MARGIN_M, a.max(b) - END_MARGIN_M);
    if lo >= hi || line.offset <= 0.0 {
        return LostBeams::default();
    }
    let max_cos = OBLIQUE_DEG.to_radians().cos();
    let dirs = scan.directions();
    let (mut count, mut sum) = (0, [0.0, 0.0]);
    let [first, second] = beams.ranges.clone();
    for k in first.chain(second) {
        if k >= scan.len() || scan.is_return(k) {
            continue;
        }
        let d = dirs[k];
        // The cosine of incidence (the direction is a unit vector).
        let cos = line.normal[0] * d[0] + line.normal[1] * d[1];
        if cos <= 0.0 || cos >= max_cos {
            continue;
        }
        let t = line.offset / cos;
        let at = [d[0] * t, d[1] * t];
        let s = line.along(at);
        if s > lo && s < hi {
            count += 1;
            sum = [sum[0] + at[0], sum[1] + at[1]];
            vote(BeamVote {
                beam: k,
                vote: SurfaceVote::Lost,
                at,
            });
        }
    }
    let mean_crossing = if count == 0 {
        [0.0, 0.0]
    } else {
        [sum[0] / count as f64, sum[1] / count as f64]
    };
    LostBeams {
        count,
        mean_crossing,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Beams from -60.5 to 60.5 deg, one per degree (none on a boundary the
    /// tests draw at whole degrees), with ranges `range(angle in degrees)`.
    fn scan_of(range: impl Fn(f64) -> f32) -> Scan {
        Scan {
            angle_min: (-60.5f32).to_radians(),
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 20.0,
            ranges: (0..122).map(|i| range(i as f64 - 60.5)).collect(),
            ..Default::default()
        }
    }

    #[test]
    fn beams_lost_through_a_pane_at_a_slant_by_hand() {
        // A pane on x = 2 seen from y = -1 to 1: the beams at |a| < 26.57 deg meet
        // it. Those within 10 deg of its normal are left out, and the margin of
        // 5 cm those past |a| = 25.41 deg (y = 0.95). Every beam lost
        // (infinity): |a| = 10.5..=24.5, 15 beams each side.
        let line = Line2::through([2.0, 0.0], [1.0, 0.0]);
        let surface = [[2.0, -1.0], [2.0, 1.0]];
        let open = scan_of(|_| f32::INFINITY);
        let lost = lost_beams(&open, &BeamsToward::all(&open), &line, surface);
        assert_eq!(lost.count, 30);
        // Symmetric about the normal: the mean crossing is on it.
        assert!((lost.mean_crossing[0] - 2.0).abs() < 1e-9);
        assert!(lost.mean_crossing[1].abs() < 1e-5, "to f32 angles");
        // Beyond range_max is no return too; NaN as well.
        let far = scan_of(|a| if a < 0.0 { 25.0 } else { f32::NAN });
        assert_eq!(
            lost_beams(&far, &BeamsToward::all(&far), &line, surface).count,
            30
        );
        // Beams that came back (from the pane, or from a room behind it) are not lost.
        let walled = scan_of(|a| if a > 15.0 { 5.0 } else { f32::INFINITY });
        let lost = lost_beams(&walled, &BeamsToward::all(&walled), &line, surface);
        assert_eq!(lost.count, 20, "10.5..=14.5 above, 10.5..=24.5 below");
        assert!(lost.mean_crossing[1] < 0.0);
        // Seen from behind (the line's offset negative), or only over its last
        // 10 cm: nothing is counted.
        let behind = Line2::through([2.0, 0.0], [-1.0, 0.0]);
        assert_eq!(
            lost_beams(&open, &BeamsToward::all(&open), &behind, surface).count,
            0
        );
        let sliver = [[2.0, 0.9], [2.0, 1.0]];
        assert_eq!(
            lost_beams(&open, &BeamsToward::all(&open), &line, sliver).count,
            0
        );
    }

    #[test]
    fn only_the_beams_asked_about_count() {
        // The same pane, asked only about beams 61..81 (0.5 to 19.5 deg): 10.5..=19.5 deg.
        let line = Line2::through([2.0, 0.0], [1.0, 0.0]);
        let open = scan_of(|_| f32::INFINITY);
        let beams = BeamsToward {
            ranges: [61..81, 122..122],
            full_turn: false,
        };
        let lost = lost_beams(&open, &beams, &line, [[2.0, -1.0], [2.0, 1.0]]);
        assert_eq!(lost.count, 10);
        assert!(lost.mean_crossing[1] > 0.0);
    }
}
