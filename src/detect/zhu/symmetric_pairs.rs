//! Zhu et al. 2024, Sec. IV-B (Eq. 6-8): pairs of scan points symmetric about
//! the candidate line: joined perpendicular to it (Eq. 6, see
//! [`ZhuParams::pair_angle_bounds`](super::ZhuParams::pair_angle_bounds)), on
//! opposite sides (Eq. 7), both farther than `d_min` from it (Eq. 8); and, an
//! addition to the paper, about equally far from it.

use super::ZhuParams;
use crate::detect::Line2;
use crate::geom::Point2;

/// A scan point seen from the candidate line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinePoint {
    /// Beam index.
    pub beam: usize,
    /// The point, laser frame.
    pub point: Point2,
    /// Position along the line.
    pub s: f64,
    /// Signed distance from the line (laser side negative).
    pub d: f64,
}

/// The returns of a scan in line coordinates.
pub fn line_points(points: &[(usize, Point2)], line: &Line2) -> Vec<LinePoint> {
    points
        .iter()
        .map(|&(beam, point)| LinePoint {
            beam,
            point,
            s: line.along(point),
            d: line.distance(point),
        })
        .collect()
}

/// Whether `near` (laser side) and `far` form a symmetric pair (Eq. 6-8, and
/// the distance check of [`ZhuParams::max_distance_mismatch`]); `tan_bounds`
/// are the tangents of [`ZhuParams::pair_angle_bounds`].
pub fn is_pair(
    near: &LinePoint,
    far: &LinePoint,
    tan_bounds: (f64, f64),
    params: &ZhuParams,
) -> bool {
    if !(near.d < -params.d_min && far.d > params.d_min) {
        return false;
    }
    if (far.d + near.d).abs() > params.max_distance_mismatch {
        return false;
    }
    // eps = atan2(ds, dd) with dd > 0, so lo < eps < hi is tan(lo) dd < ds < tan(hi) dd.
    let (ds, dd) = (far.s - near.s, far.d - near.d);
    ds > tan_bounds.0 * dd && ds < tan_bounds.1 * dd
}

/// Every symmetric pair `(near, far)` as indices into `points`, sorted.
///
/// Far-side points are sorted by position along the line; for a laser-side
/// point only those within the widest window the angle bounds allow are
/// tested, instead of every point of the scan.
pub fn symmetric_pairs(points: &[LinePoint], params: &ZhuParams) -> Vec<(usize, usize)> {
    let tan_bounds = params.pair_tan_bounds();
    let (tan_lo, tan_hi) = tan_bounds;
    let mut far: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].d > params.d_min)
        .collect();
    far.sort_unstable_by(|&a, &b| points[a].s.total_cmp(&points[b].s));
    let far_s: Vec<f64> = far.iter().map(|&i| points[i].s).collect();
    let max_far_d = far.iter().map(|&i| points[i].d).fold(0.0, f64::max);
    let mut pairs = Vec::new();
    for (ni, near) in points.iter().enumerate() {
        if near.d >= -params.d_min {
            continue;
        }
        // The partner is at most `max_distance_mismatch` farther from the line than `near`.
        let widest = max_far_d.min(-near.d + params.max_distance_mismatch) - near.d;
        let (lo, hi) = (near.s + tan_lo * widest, near.s + tan_hi * widest);
        let start = far_s.partition_point(|&s| s < lo);
        let end = far_s.partition_point(|&s| s <= hi);
        for &fi in &far[start..end] {
            if is_pair(near, &points[fi], tan_bounds, params) {
                pairs.push((ni, fi));
            }
        }
    }
    pairs.sort_unstable();
    pairs
}
