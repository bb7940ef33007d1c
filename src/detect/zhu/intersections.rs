//! Zhu et al. 2024, Sec. IV-C: the point of each symmetric pair farther from
//! the laser is joined to the laser origin; where that ray crosses the
//! candidate line is a reflection point on the mirror.

use super::symmetric_pairs::LinePoint;
use crate::detect::Line2;
use crate::geom::Point2;

/// A reflection point on the candidate line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intersection {
    /// The pair it came from (indices into the line points).
    pub pair: (usize, usize),
    /// Position along the line.
    pub s: f64,
    /// The point, laser frame.
    pub point: Point2,
}

/// The reflection points of `pairs`. A pair whose farther point is not behind
/// the line (so the ray from the laser does not cross it) gives none.
///
/// The ray starts at the laser at the stamp, also on a deskewed sweep
/// ([`crate::record::deskewed_scan`]), though its laser stood elsewhere for
/// each beam: the deskew samples the sweep again on rays from the stamp's
/// place, so each point lies on that ray, and a phantom behind a mirror is
/// where it is whatever the viewpoint. Rays from where each point's beam
/// was measured ([`crate::record::Scan::headings`]'s beam) were tried on
/// `motion_distortion` sweeps, deskewed: on `zhu_corridor` 11 reflection
/// points fell over a centimetre past the mirror's end against none, and
/// Zhu's tracked mirrors did not change.
pub fn intersections(
    points: &[LinePoint],
    pairs: &[(usize, usize)],
    line: &Line2,
) -> Vec<Intersection> {
    pairs
        .iter()
        .filter_map(|&(a, b)| {
            let (pa, pb) = (&points[a], &points[b]);
            let r = |p: &LinePoint| p.point[0].hypot(p.point[1]);
            let farther = if r(pa) >= r(pb) { pa } else { pb };
            let lambda = line.crossing([0.0, 0.0], farther.point)?;
            let point = [farther.point[0] * lambda, farther.point[1] * lambda];
            Some(Intersection {
                pair: (a, b),
                s: line.along(point),
                point,
            })
        })
        .collect()
}
