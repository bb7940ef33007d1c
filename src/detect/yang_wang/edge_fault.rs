//! Why a gap's edges failed the edge check ([`super::edges_on_line`]): the
//! return beside an edge farthest off the line through the edges, an edge
//! with no return beside it, or edges that meet. What a user asking why a
//! jump out over d opened no candidate reads.

use super::restore::returned;
use super::{Gap, edge_sides, gap_line};
use crate::geom::Point2;

/// What kept a gap's edges from reading as a hole in one surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EdgeFault {
    /// The return of `beam` beside an edge lies `off_m` off the edge line:
    /// the farthest of those beside the edges, and farther than the tolerance.
    Off {
        /// The beam.
        beam: usize,
        /// Its distance from the edge line, metres.
        off_m: f64,
    },
    /// No beam beside the edge returns: before `i` (`before`) or after `j`.
    NoReturnBeside {
        /// Whether it is the edge `i`'s side.
        before: bool,
    },
    /// The edges are one point: no line runs through them.
    EdgesMeet,
}

/// Why `gap`'s edges fail the edge check at `tolerance` metres, or `None`
/// when they pass it ([`super::edges_on_line`] says true exactly then).
/// `points` are the sweep's end points by beam; `ring`, whether it is a full
/// turn.
pub fn edge_fault(points: &[Point2], ring: bool, gap: &Gap, tolerance: f64) -> Option<EdgeFault> {
    let Some(line) = gap_line(gap) else {
        return Some(EdgeFault::EdgesMeet);
    };
    if tolerance.is_infinite() {
        return None;
    }
    let beams = points.len();
    let mut worst: Option<(usize, f64)> = None;
    for (side, before) in edge_sides(beams, ring, gap).into_iter().zip([true, false]) {
        let mut seen = false;
        for k in side.map(|k| k % beams) {
            if let Some(p) = returned(points, k) {
                seen = true;
                let off = line.distance(p).abs();
                if worst.is_none_or(|(_, w)| off > w) {
                    worst = Some((k, off));
                }
            }
        }
        if !seen {
            return Some(EdgeFault::NoReturnBeside { before });
        }
    }
    worst
        .filter(|&(_, off)| off > tolerance)
        .map(|(beam, off_m)| EdgeFault::Off { beam, off_m })
}

#[cfg(test)]
mod tests {
    use super::super::edges_on_line;
    use super::*;
    use crate::record::Scan;
    use proptest::prelude::*;

    /// Beams one degree apart from 0 deg.
    fn points(ranges: &[f32]) -> Vec<Point2> {
        Scan {
            angle_min: 0.0,
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 12.0,
            ranges: ranges.to_vec(),
            ..Scan::default()
        }
        .points_by_beam()
    }

    fn gap(points: &[Point2], i: usize, j: usize) -> Gap {
        Gap {
            i,
            j,
            p_i: points[i],
            p_j: points[j % points.len()],
        }
    }

    #[test]
    fn each_fault_by_hand() {
        // A wall at x = 2 m (range 2 / cos), the gap's edges beams 3 and 7.
        let wall = |k: usize| (2.0 / (k as f64).to_radians().cos()) as f32;
        let mut r: Vec<f32> = (0..11).map(wall).collect();
        r[4..7].fill(6.0);
        let p = points(&r);
        assert_eq!(edge_fault(&p, false, &gap(&p, 3, 7), 0.05), None);
        // Beam 9 bent 0.5 m back along its beam: 0.5 cos(9 deg) off the wall's
        // line, the farthest; beam 10 0.2 m back.
        let mut bent = r.clone();
        bent[9] += 0.5;
        bent[10] += 0.2;
        let p = points(&bent);
        match edge_fault(&p, false, &gap(&p, 3, 7), 0.05) {
            Some(EdgeFault::Off { beam, off_m }) => {
                assert_eq!(beam, 9);
                let expected = 0.5 * 9f64.to_radians().cos();
                assert!((off_m - expected).abs() < 1e-5, "{off_m} vs {expected}");
            }
            other => panic!("{other:?}"),
        }
        // Nothing returns before beam 3.
        let mut blind = r.clone();
        blind[..3].fill(f32::INFINITY);
        let p = points(&blind);
        assert_eq!(
            edge_fault(&p, false, &gap(&p, 3, 7), 0.05),
            Some(EdgeFault::NoReturnBeside { before: true })
        );
        // Both edges one point.
        let p = points(&r);
        let mut one = gap(&p, 3, 7);
        one.p_j = one.p_i;
        assert_eq!(
            edge_fault(&p, false, &one, 0.05),
            Some(EdgeFault::EdgesMeet)
        );
    }

    proptest! {
        /// The fault is told exactly when the edge check fails.
        #[test]
        fn a_fault_exactly_when_the_edge_check_fails(
            ranges in prop::collection::vec(prop_oneof![Just(f32::INFINITY), 0.5f32..8.0], 8..40),
            i in 0usize..40,
            span in 2usize..20,
            tolerance in prop_oneof![Just(f64::INFINITY), 0.01f64..1.0],
            ring in any::<bool>(),
        ) {
            let p = points(&ranges);
            let n = p.len();
            let i = i % n;
            let j = if ring { i + span } else { (i + span).min(n - 1) };
            prop_assume!(j > i && p[i][0].is_finite() && p[j % n][0].is_finite());
            let g = gap(&p, i, j);
            let passes = gap_line(&g)
                .is_some_and(|line| edges_on_line(&p, ring, &g, &line, tolerance));
            prop_assert_eq!(edge_fault(&p, ring, &g, tolerance).is_none(), passes);
        }
    }
}
