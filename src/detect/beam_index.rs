//! Nearest returns of a sweep, found along the sweep itself.
//!
//! A return on a beam `delta` away from the bearing of a query point `q` lies
//! at least `|q| sin(delta)` from it (at least `|q|` once `delta` passes 90
//! deg). So walking the beams outward from `q`'s bearing, the search can stop
//! as soon as that bound passes the nearest distance found: on the dense
//! surfaces a restored point lands on, after a few beams. No structure is
//! built; the sweep's order is the index.

use crate::geom::{EveryPoint, NearestPoint, Point2};
use crate::record::Scan;

/// A sweep's returns by beam (NaN where a beam did not return).
pub struct BeamIndex<'a> {
    points: &'a [Point2],
    angle_min: f64,
    increment: f64,
}

impl<'a> BeamIndex<'a> {
    /// The index over `points` (one per beam of `scan`, NaN for no return).
    pub fn new(scan: &Scan, points: &'a [Point2]) -> BeamIndex<'a> {
        BeamIndex {
            points,
            angle_min: scan.angle_min as f64,
            increment: scan.angle_increment as f64,
        }
    }
}

impl NearestPoint for BeamIndex<'_> {
    fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)> {
        let n = self.points.len() as i64;
        if n == 0 || !(q[0].is_finite() && q[1].is_finite()) {
            return None;
        }
        let q_range = (q[0] * q[0] + q[1] * q[1]).sqrt();
        let tau = std::f64::consts::TAU;
        let inc = self.increment.abs();
        // Beam slots around one turn; a partial sweep leaves slots n.. empty, a
        // sweep of more than a turn puts several beams in one slot.
        let turn = ((tau / inc).round() as i64).max(1);
        // A sweep covering a small part of the turn (or a degenerate increment)
        // would walk mostly empty slots: looking at its few beams is cheaper.
        if turn > 4 * n {
            return EveryPoint(self.points).nearest_within_excluding(q, radius, exclude);
        }
        // q's bearing as a fractional slot, in [0, turn).
        let turns = (q[1].atan2(q[0]) - self.angle_min).rem_euclid(tau) / tau;
        let at = if self.increment > 0.0 {
            turns
        } else {
            (1.0 - turns).rem_euclid(1.0)
        };
        let center = (at * turn as f64).round() as i64;
        let mut best: Option<(Point2, f64)> = None;
        let limit = radius * radius;
        let consider = |slot: i64, best: &mut Option<(Point2, f64)>| {
            let mut k = slot.rem_euclid(turn);
            while k < n {
                let p = self.points[k as usize];
                if !exclude.contains(&(k as usize)) {
                    let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                    // NaN (no return) fails both comparisons.
                    if d2 <= limit && best.is_none_or(|(_, b)| d2 < b) {
                        *best = Some((p, d2));
                    }
                }
                k += turn;
            }
        };
        // The first slot distance whose bound passes `reach`: slots j from the
        // rounded centre are at least j - 3/2 slots from q's bearing (rounding
        // 2 pi / inc to whole slots errs by under a slot a turn), and a return
        // delta from the bearing lies at least |q| sin(delta) from q.
        let last_slot = |reach: f64| -> i64 {
            if reach >= q_range {
                turn / 2 + 1
            } else {
                ((reach / q_range).asin() / inc + 1.5).ceil() as i64
            }
        };
        consider(center, &mut best);
        let mut last = last_slot(best.map_or(radius, |(_, b)| b.sqrt()));
        let mut j = 1;
        while j <= last.min(turn / 2 + 1) {
            let before = best.map(|(_, b)| b);
            consider(center + j, &mut best);
            consider(center - j, &mut best);
            if let Some((_, b)) = best
                && before != Some(b)
            {
                last = last_slot(b.sqrt());
            }
            j += 1;
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_sweep_with_a_vanishing_increment_is_answered_at_once() {
        let scan = Scan {
            angle_increment: 1e-12,
            range_min: 0.1,
            range_max: 10.0,
            ranges: vec![1.0, 2.0],
            ..Default::default()
        };
        let pts: Vec<Point2> = (0..2).map(|k| scan.point(k).unwrap()).collect();
        let got = BeamIndex::new(&scan, &pts).nearest_within_excluding([0.0, 0.0], 5.0, 0..0);
        assert_eq!(got.map(|x| x.0), Some([1.0, 0.0]));
    }

    proptest! {
        /// Finds what looking at every return finds, on full and partial sweeps
        /// either way round.
        #[test]
        fn matches_looking_at_every_return(
            ranges in prop::collection::vec(prop_oneof![0.2f32..6.0, Just(f32::NAN)], 10..200),
            angle_min in -4.0f32..4.0,
            full in any::<bool>(),
            clockwise in any::<bool>(),
            q in (-7.0f64..7.0, -7.0f64..7.0),
            r in 0.05f64..3.0,
            ex in (0usize..200, 0usize..20),
        ) {
            let n = ranges.len();
            let span = if full { std::f32::consts::TAU } else { 3.0 };
            let inc = if clockwise { -span / n as f32 } else { span / n as f32 };
            let scan = Scan { angle_min, angle_increment: inc, range_min: 0.1, range_max: 10.0, ranges, ..Default::default() };
            let pts: Vec<Point2> = (0..n).map(|k| scan.point(k).unwrap_or([f64::NAN; 2])).collect();
            let exclude = ex.0.min(n)..(ex.0 + ex.1).min(n);
            let q = [q.0, q.1];
            let got = BeamIndex::new(&scan, &pts).nearest_within_excluding(q, r, exclude.clone()).map(|x| x.1);
            let want = EveryPoint(&pts).nearest_within_excluding(q, r, exclude).map(|x| x.1);
            prop_assert_eq!(got, want);
        }
    }
}
