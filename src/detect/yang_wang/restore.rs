//! Yang & Wang 2008, Sec. III-B (Eq. 6-7): the returns inside a gap are
//! reflected back across the potential mirror line to where the real surfaces
//! are; the restored points are then checked against a likelihood field of the
//! real scan: if they land on surfaces the laser also sees directly, the gap is
//! a mirror.

use super::GapField;
use super::gaps::Gap;
use super::map_field::{MapContext, outside_sweep};
use crate::detect::Line2;
use crate::geom::Point2;
use crate::record::Scan;

/// The line through the gap's edge points `p_i p_j`, normal pointing away from the laser.
pub fn gap_line(gap: &Gap) -> Option<Line2> {
    // The laser (origin) must be on the negative side.
    Line2::through_points(gap.p_i, gap.p_j).map(Line2::facing_away_from_origin)
}

/// The gap's returns mirrored across its line (Eq. 6-7), with their beams;
/// `points` are the sweep's end points by beam ([`crate::record::Scan::points_by_beam`], NaN
/// where a beam did not return).
pub fn restore(points: &[Point2], gap: &Gap, line: &Line2) -> Vec<(usize, Point2)> {
    gap.beams(points.len())
        .filter_map(|k| returned(points, k).map(|p| (k, line.reflect(p))))
        .collect()
}

/// Beam `k`'s end point, if it returned.
pub(crate) fn returned(points: &[Point2], k: usize) -> Option<Point2> {
    points.get(k).copied().filter(|p| p[0].is_finite())
}

/// How far the likelihood field reaches, in sigmas: beyond 4 sigma a point
/// would score below exp(-8) = 3e-4, so it scores 0.
pub const FIELD_REACH_SIGMAS: f64 = 4.0;

/// Mean likelihood of `points` (restored points with their beams) under the
/// likelihood field of `real` (the scan's returns without the gap's own):
/// each point scores `exp(-dist^2 / (2 sigma^2))` for the distance to its nearest
/// real point, 0 beyond [`FIELD_REACH_SIGMAS`] sigmas.
pub fn likelihood(points: &[(usize, Point2)], real: &GapField, sigma: f64) -> f64 {
    likelihood_with_map(points, real, None, sigma).1
}

/// Sec. III-B with the map built so far: [`likelihood`] where a point outside
/// what the sweep `map.2` covers ([`outside_sweep`]) may find its nearest real
/// point among the cells of the map (earlier sweeps, on the laser's side of
/// `map.1`, the gap's potential mirror in the laser frame). Gives
/// `(scan alone, scan and map)`; both the same without a map.
pub fn likelihood_with_map(
    points: &[(usize, Point2)],
    real: &GapField,
    map: Option<(&MapContext, &Line2, &Scan)>,
    sigma: f64,
) -> (f64, f64) {
    if points.is_empty() {
        return (0.0, 0.0);
    }
    let two_s2 = 2.0 * sigma * sigma;
    let reach = FIELD_REACH_SIGMAS * sigma;
    let side = map.map(|(ctx, line, scan)| (ctx, ctx.line_in_map(line), scan));
    let (mut scan_sum, mut sum) = (0.0, 0.0);
    for (k, p) in points {
        let scan = real.nearest(*k, *p, reach).map(|(_, d2)| d2);
        let scan_score = scan.map_or(0.0, |d2| (-d2 / two_s2).exp());
        scan_sum += scan_score;
        // Only a map cell nearer than the scan's nearest return can raise the score.
        let from_map = side.as_ref().and_then(|(ctx, side, sweep)| {
            if !outside_sweep(sweep, *p) {
                return None;
            }
            let radius = scan.map_or(reach, f64::sqrt);
            let q = ctx.laser.transform_point(*p);
            ctx.field.nearest2(q, radius, ctx.before, side)
        });
        sum += match from_map {
            Some(d2) => scan_score.max((-d2 / two_s2).exp()),
            None => scan_score,
        };
    }
    let n = points.len() as f64;
    (scan_sum / n, sum / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::EveryPoint;

    #[test]
    fn restored_points_land_on_the_real_wall_by_hand() {
        // Mirror edges at (2, -0.5) and (2, 0.5): the line x = 2, normal +x.
        let gap = Gap {
            i: 0,
            j: 4,
            p_i: [2.0, -0.5],
            p_j: [2.0, 0.5],
        };
        let line = gap_line(&gap).unwrap();
        assert_eq!(line.normal, [1.0, 0.0]);
        assert_eq!(line.offset, 2.0);
        // A phantom at (3, 0.2) restores to (1, 0.2).
        assert_eq!(line.reflect([3.0, 0.2]), [1.0, 0.2]);
        // Restored points right on real points score 1; 0.1 m off (one sigma) score exp(-1/2).
        let restored = [(1, [1.0, 0.2]), (2, [1.0, 0.3])];
        let real = EveryPoint(&[[1.0, 0.2], [1.1, 0.3], [1.0, 0.3]]);
        // Without the third point (excluded, as a gap's own returns are).
        let l = likelihood(&restored, &GapField::plain(&real, 2..3), 0.1);
        assert!((l - (1.0 + (-0.5f64).exp()) / 2.0).abs() < 1e-12, "{l}");
        let all = GapField::plain(&real, 0..0);
        assert_eq!(likelihood(&restored, &all, 0.1), 1.0);
        assert_eq!(likelihood(&[], &all, 0.1), 0.0);
        // Beyond 4 sigma a point scores nothing.
        assert_eq!(likelihood(&[(0, [1.0, 0.75])], &all, 0.1), 0.0);
    }
}
