//! Nearest returns of a sweep, found along the sweep itself.
//!
//! A return on a beam `delta` away from the bearing of a query point `q` lies
//! at least `|q| sin(delta)` from it (at least `|q|` once `delta` passes 90
//! deg). So walking the beams outward from `q`'s bearing, the search can stop
//! as soon as that bound passes the nearest distance found: on the dense
//! surfaces a restored point lands on, after a few beams. No structure is
//! built; the sweep's order is the index.

use crate::geom::{EveryPoint, FAST_ATAN2_MAX_ERROR, NearestPoint, NearestTwo, Point2, fast_atan2};
use crate::record::Scan;

/// A sweep's returns by beam (NaN where a beam did not return).
pub struct BeamIndex<'a> {
    points: &'a [Point2],
    /// The first beam's angle in [0, 2 pi).
    angle0: f64,
    increment: f64,
    /// Beam slots around one turn (see [`BeamIndex::walk`]).
    turn: i64,
}

impl<'a> BeamIndex<'a> {
    /// The index over `points` (one per beam of `scan`, NaN for no return).
    pub fn new(scan: &Scan, points: &'a [Point2]) -> BeamIndex<'a> {
        let increment = scan.angle_increment as f64;
        // Beam slots around one turn; a partial sweep leaves slots n.. empty, a
        // sweep of more than a turn puts several beams in one slot.
        let turn = ((std::f64::consts::TAU / increment.abs()).round() as i64).max(1);
        BeamIndex {
            points,
            angle0: (scan.angle_min as f64).rem_euclid(std::f64::consts::TAU),
            increment,
            turn,
        }
    }
}

/// What a walk collects: the points it is offered, and how far it must still look.
trait Collect {
    fn offer(&mut self, p: Point2, d2: f64);
    /// Squared distance past which no point changes the answer.
    fn reach2(&self) -> f64;
}

/// The nearest point (`.0`) within the squared radius `.1`.
struct Nearest(Option<(Point2, f64)>, f64);

impl Collect for Nearest {
    fn offer(&mut self, p: Point2, d2: f64) {
        // NaN (no return) fails both comparisons.
        if d2 <= self.1 && self.0.is_none_or(|(_, b)| d2 < b) {
            self.0 = Some((p, d2));
        }
    }
    fn reach2(&self) -> f64 {
        self.0.map_or(self.1, |(_, b)| b)
    }
}

impl Collect for NearestTwo {
    fn offer(&mut self, p: Point2, d2: f64) {
        NearestTwo::offer(self, p, d2);
    }
    fn reach2(&self) -> f64 {
        NearestTwo::reach2(self)
    }
}

impl BeamIndex<'_> {
    /// Offers `into` the returns of the beams around `q`'s bearing, walking
    /// outward until no farther beam can hold a point within its reach.
    /// `false` when the sweep is too sparse to walk (the caller looks at every point).
    fn walk<C: Collect>(&self, q: Point2, exclude: &std::ops::Range<usize>, into: &mut C) -> bool {
        let n = self.points.len() as i64;
        let q_range = (q[0] * q[0] + q[1] * q[1]).sqrt();
        let tau = std::f64::consts::TAU;
        let inc = self.increment.abs();
        let turn = self.turn;
        // A sweep covering a small part of the turn (or a degenerate increment)
        // would walk mostly empty slots: looking at its few beams is cheaper.
        if turn > 4 * n {
            return false;
        }
        // q's bearing as a fractional slot, in [0, turn).
        let bearing = fast_atan2(q[1], q[0]);
        // bearing in [-pi, pi], angle0 in [0, 2 pi): two turns at most bring the
        // difference into [0, 2 pi) (no fmod per query).
        let mut from_first = bearing - self.angle0;
        while from_first < 0.0 {
            from_first += tau;
        }
        if from_first >= tau {
            from_first -= tau;
        }
        let turns = from_first / tau;
        let at = if self.increment > 0.0 || turns <= 0.0 {
            turns
        } else {
            1.0 - turns
        };
        // `at` >= 0: adding a half and truncating rounds (no libm call).
        let center = (at * turn as f64 + 0.5) as i64;
        let center = if center >= turn {
            center - turn
        } else {
            center
        };
        // Slots center +- j with j <= turn / 2 wrap at most once: no division per slot.
        // Generic over the collector (not `dyn`), so each offer inlines.
        let consider = |slot: i64, into: &mut C| {
            let mut k = if slot < 0 {
                slot + turn
            } else if slot >= turn {
                slot - turn
            } else {
                slot
            };
            while k < n {
                let p = self.points[k as usize];
                if !exclude.contains(&(k as usize)) {
                    into.offer(p, (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2));
                }
                k += turn;
            }
        };
        // Slots j from the rounded centre are at least j - slack slots from q's
        // bearing: half a slot of rounding, under a slot a turn for rounding
        // 2 pi / inc to whole slots, and the bearing's own error. A return
        // delta from the bearing lies at least |q| sin(delta) from q, and
        // sin(x) >= x - x^3 / 6 for x >= 0 (|q| itself past 90 deg), so the walk
        // stops at the first slot whose bound, squared, passes the reach: no
        // asin, no square root per step.
        let slack = 1.5 + 1e-9 + FAST_ATAN2_MAX_ERROR / inc;
        // Each slot once: center + j for j up to turn / 2, center - j for j up
        // to (turn - 1) / 2 (a slot offered twice would be its own second nearest).
        let (ahead, behind) = (turn / 2, (turn - 1) / 2);
        let bound2 = |j: i64| -> f64 {
            let x = (j as f64 - slack) * inc;
            let s = if x <= 0.0 {
                0.0
            } else if x >= std::f64::consts::FRAC_PI_2 {
                1.0
            } else {
                // Below sin(x) on (0, pi/2]; it dips from 0.943 at sqrt 2 to 0.925,
                // still below sin, so a later slot's bound may be a hair lower: the
                // test below is against the largest bound so far.
                x - x * x * x / 6.0
            };
            q_range * q_range * s * s
        };
        consider(center, into);
        let mut reached: f64 = 0.0;
        let mut j = 1;
        while j <= ahead {
            reached = reached.max(bound2(j));
            if reached > into.reach2() {
                break;
            }
            consider(center + j, into);
            if j <= behind {
                consider(center - j, into);
            }
            j += 1;
        }
        true
    }
}

impl NearestPoint for BeamIndex<'_> {
    fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)> {
        if self.points.is_empty() || !(q[0].is_finite() && q[1].is_finite()) {
            return None;
        }
        let mut nearest = Nearest(None, radius * radius);
        if self.walk(q, &exclude, &mut nearest) {
            nearest.0
        } else {
            EveryPoint(self.points).nearest_within_excluding(q, radius, exclude)
        }
    }

    fn nearest_two_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> (Option<(Point2, f64)>, f64) {
        if self.points.is_empty() || !(q[0].is_finite() && q[1].is_finite()) {
            return (None, radius * radius);
        }
        let mut two = NearestTwo::new(radius * radius);
        if self.walk(q, &exclude, &mut two) {
            (two.best, two.second)
        } else {
            EveryPoint(self.points).nearest_two_within_excluding(q, radius, exclude)
        }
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
            let index = BeamIndex::new(&scan, &pts);
            let got = index.nearest_within_excluding(q, r, exclude.clone()).map(|x| x.1);
            let want = EveryPoint(&pts).nearest_within_excluding(q, r, exclude.clone()).map(|x| x.1);
            prop_assert_eq!(got, want);
            // And the second nearest distance.
            let (got, got2) = index.nearest_two_within_excluding(q, r, exclude.clone());
            let (want, want2) = EveryPoint(&pts).nearest_two_within_excluding(q, r, exclude);
            prop_assert_eq!(got.map(|x| x.1), want.map(|x| x.1));
            prop_assert_eq!(got2, want2);
        }
    }
}
