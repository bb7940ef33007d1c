//! Nearest returns of a sweep, found along the sweep itself.
//!
//! A return on a beam `delta` away from the bearing of a query point `q` lies
//! at least `|q| sin(delta)` from it (at least `|q|` once `delta` passes 90
//! deg). So walking the beams outward from `q`'s bearing, the search can stop
//! as soon as that bound passes the nearest distance found: on the dense
//! surfaces a restored point lands on, after a few beams. No structure is
//! built; the sweep's order is the index.

use crate::geom::{
    EveryPoint, FAST_ATAN2_MAX_ERROR, NearestFew, NearestPoint, Point2, dist2, fast_atan2,
};
use crate::record::Scan;

/// A sweep's returns by beam (NaN where a beam did not return).
pub struct BeamIndex<'a> {
    points: &'a [Point2],
    /// The first beam's angle in [0, 2 pi).
    angle0: f64,
    increment: f64,
    /// Beam slots around one turn (see [`BeamIndex::walk`]).
    turn: i64,
    /// Beam slots per radian of bearing.
    slots_per_rad: f64,
    /// How far (in slots) the rounded centre slot may lie from a query's bearing.
    slack: f64,
    /// The walk's stopping bounds by slot (see [`stopping_bounds`]).
    bounds: [f64; TABULATED_SLOTS + 1],
}

/// How many slots from the centre [`stopping_bounds`] tabulates: more than
/// nearly every walk takes on a surface; past them the walk computes its bound.
const TABULATED_SLOTS: usize = 16;

/// The stopping bounds of a walk over slots `rad_per_slot` apart, `slack` slots
/// of rounding and bearing error: entry `j` times `|q|^2` is at most the
/// squared distance from `q` to a return `j` slots (or more) from the
/// rounded centre (the largest bound so far, see [`sine_bound`]), so a walk
/// whose entry passes its reach may stop.
fn stopping_bounds(rad_per_slot: f64, slack: f64) -> [f64; TABULATED_SLOTS + 1] {
    let mut reached: f64 = 0.0;
    std::array::from_fn(|j| {
        reached = reached.max(sine_bound(j as f64, rad_per_slot, slack).powi(2));
        reached
    })
}

/// A lower bound on `sin` of the angle `j - slack` slots of `rad_per_slot` radians
/// (at least 0; 1 past 90 deg, where the distance is at least `|q|` itself).
fn sine_bound(j: f64, rad_per_slot: f64, slack: f64) -> f64 {
    let x = (j - slack) * rad_per_slot;
    if x <= 0.0 {
        0.0
    } else if x >= std::f64::consts::FRAC_PI_2 {
        1.0
    } else {
        // Below sin(x) on (0, pi/2]; it dips from 0.943 at sqrt 2 to 0.925,
        // still below sin, so a later slot's bound may be a hair lower: the
        // walk tests against the largest bound so far.
        x - x * x * x * (1.0 / 6.0)
    }
}

impl<'a> BeamIndex<'a> {
    /// The index over `points` (one per beam of `scan`, NaN for no return).
    pub fn new(scan: &Scan, points: &'a [Point2]) -> BeamIndex<'a> {
        let increment = scan.angle_increment as f64;
        let inc = increment.abs();
        // Beam slots around one turn; a partial sweep leaves slots n.. empty, a
        // sweep of more than a turn puts several beams in one slot.
        let turn = ((std::f64::consts::TAU / inc).round() as i64).max(1);
        let slots_per_rad = turn as f64 / std::f64::consts::TAU;
        // A return j slots from the rounded centre lies at least j - slack
        // slots of bearing from q: half a slot for rounding the centre, the
        // bearing's own error, and how far beam k's bearing drifts from slot k
        // (beam k at k inc, slot k at 2 pi k / turn: at most n |inc turn / 2 pi - 1|
        // slots over the sweep, under a slot for sweeps of more than one turn).
        // The 1e-9 slot covers the rounding of angles and bearings (~1e-15 rad).
        let drift = scan.len() as f64 * (inc * slots_per_rad - 1.0).abs();
        let slack = 0.5 + drift + FAST_ATAN2_MAX_ERROR * slots_per_rad + 1e-9;
        BeamIndex {
            points,
            angle0: (scan.angle_min as f64).rem_euclid(std::f64::consts::TAU),
            increment,
            turn,
            slots_per_rad,
            slack,
            bounds: stopping_bounds(1.0 / slots_per_rad, slack),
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

impl Collect for NearestFew {
    fn offer(&mut self, p: Point2, d2: f64) {
        NearestFew::offer(self, p, d2);
    }
    fn reach2(&self) -> f64 {
        NearestFew::reach2(self)
    }
}

impl BeamIndex<'_> {
    /// Offers `into` the returns of the beams around `q`'s bearing, walking
    /// outward until no farther beam can hold a point within its reach.
    /// `false` when the sweep is too sparse to walk (the caller looks at every point).
    fn walk<C: Collect>(&self, q: Point2, exclude: &std::ops::Range<usize>, into: &mut C) -> bool {
        let n = self.points.len() as i64;
        let tau = std::f64::consts::TAU;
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
        // Slots counted the way the beams turn.
        let at = if self.increment > 0.0 || from_first <= 0.0 {
            from_first
        } else {
            tau - from_first
        };
        // `at` >= 0: adding a half and truncating rounds (no libm call).
        let center = (at * self.slots_per_rad + 0.5) as i64;
        let center = if center >= turn {
            center - turn
        } else {
            center
        };
        let consider = |slot: i64, into: &mut C| self.offer_slot(slot, q, exclude, into);
        // A return delta from the bearing lies at least |q| sin(delta) from q,
        // so the walk stops at the first slot whose bound, squared, passes the
        // reach (see [`stopping_bounds`]): no asin, no square root per step.
        let q2 = q[0] * q[0] + q[1] * q[1];
        // Each slot once: center + j for j up to turn / 2, center - j for j up
        // to (turn - 1) / 2 (a slot offered twice would be held twice among the few nearest).
        let (ahead, behind) = (turn / 2, (turn - 1) / 2);
        consider(center, into);
        let mut reached: f64 = 0.0;
        for j in 1..=ahead {
            reached = match self.bounds.get(j as usize) {
                Some(&bound) => bound,
                // Past the table (a sparse neighbourhood), the bound slot by slot.
                None => reached.max(sine_bound(j as f64, self.rad_per_slot(), self.slack).powi(2)),
            };
            if q2 * reached > into.reach2() {
                break;
            }
            consider(center + j, into);
            if j <= behind {
                consider(center - j, into);
            }
        }
        true
    }

    /// Radians of bearing per beam slot.
    fn rad_per_slot(&self) -> f64 {
        1.0 / self.slots_per_rad
    }

    /// Offers `into` the returns of beam slot `slot` (in `-turn..2 turn`: slots
    /// centre +- j with j <= turn / 2 wrap at most once, so no division).
    /// Generic over the collector (not `dyn`) and inlined into the walk, so
    /// each offer is a few instructions.
    #[inline(always)]
    fn offer_slot<C: Collect>(
        &self,
        slot: i64,
        q: Point2,
        exclude: &std::ops::Range<usize>,
        into: &mut C,
    ) {
        let turn = self.turn;
        let mut k = if slot < 0 {
            slot + turn
        } else if slot >= turn {
            slot - turn
        } else {
            slot
        };
        let n = self.points.len() as i64;
        // One beam per slot in a sweep of at most one turn, more in a longer one.
        while k < n {
            let p = self.points[k as usize];
            if !exclude.contains(&(k as usize)) {
                into.offer(p, dist2(p, q));
            }
            k += turn;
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

    fn nearest_few_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> NearestFew {
        let mut few = NearestFew::new(radius * radius);
        if self.points.is_empty() || !(q[0].is_finite() && q[1].is_finite()) {
            return few;
        }
        if self.walk(q, &exclude, &mut few) {
            few
        } else {
            EveryPoint(self.points).nearest_few_within_excluding(q, radius, exclude)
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
        /// Finds what looking at every return finds, on full, partial and
        /// overlapping sweeps either way round.
        #[test]
        fn matches_looking_at_every_return(
            ranges in prop::collection::vec(prop_oneof![0.2f32..6.0, Just(f32::NAN)], 10..200),
            angle_min in -4.0f32..4.0,
            span in prop_oneof![
                Just(std::f32::consts::TAU),
                Just(3.0f32),
                // Sweeps a little short of or past a turn, where beam k's
                // bearing drifts off slot k, and more than a turn.
                0.97f32 * std::f32::consts::TAU..1.03 * std::f32::consts::TAU,
                Just(1.4f32 * std::f32::consts::TAU),
            ],
            clockwise in any::<bool>(),
            q in (-7.0f64..7.0, -7.0f64..7.0),
            r in 0.05f64..3.0,
            ex in (0usize..200, 0usize..20),
        ) {
            let n = ranges.len();
            let inc = if clockwise { -span / n as f32 } else { span / n as f32 };
            let scan = Scan { angle_min, angle_increment: inc, range_min: 0.1, range_max: 10.0, ranges, ..Default::default() };
            let pts: Vec<Point2> = (0..n).map(|k| scan.point(k).unwrap_or([f64::NAN; 2])).collect();
            let exclude = ex.0.min(n)..(ex.0 + ex.1).min(n);
            let q = [q.0, q.1];
            let index = BeamIndex::new(&scan, &pts);
            let got = index.nearest_within_excluding(q, r, exclude.clone()).map(|x| x.1);
            let want = EveryPoint(&pts).nearest_within_excluding(q, r, exclude.clone()).map(|x| x.1);
            prop_assert_eq!(got, want);
            // And the few nearest distances, with the bound on every other point.
            let got = index.nearest_few_within_excluding(q, r, exclude.clone());
            let want = EveryPoint(&pts).nearest_few_within_excluding(q, r, exclude);
            let d2 = |f: &NearestFew| f.held().iter().map(|h| h.1).collect::<Vec<_>>();
            prop_assert_eq!(d2(&got), d2(&want));
            prop_assert_eq!(got.reach2(), want.reach2());
        }
    }
}
