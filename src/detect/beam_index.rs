//! Nearest returns of a sweep, found along the sweep itself.
//!
//! The returns of beams `a..=b` fill a wedge of the sweep; a point `q` inside
//! that wedge lies at least as far from every other return as from the
//! nearer of the wedge's bounding beams (`|q| sin` of the angle to it, or
//! `|q|` past 90 deg). So looking at the returns of a few beams around `q`'s
//! bearing, all together ([`Looking`]), proves the nearest as soon as it lies
//! nearer than that bound: on the dense surfaces a restored point lands on,
//! within a few beams. No structure is built; the sweep's order is the index.
//! The bound comes from the beams' own directions, so the bearing only says
//! where to look: its error costs time, never the answer.

use crate::geom::{EveryPoint, Looking, NearestPoint, Point2, Survey, Window, fast_atan2};
use crate::record::{Directions, Scan};

/// A sweep's returns by beam (NaN where a beam did not return).
pub struct BeamIndex<'a> {
    points: &'a [Point2],
    /// Each beam's unit direction.
    dirs: Directions,
    /// The first beam's angle in [0, 2 pi).
    angle0: f64,
    increment: f64,
    /// Beam slots around one turn.
    turn: usize,
    /// Beam slots per radian of bearing.
    slots_per_rad: f64,
    /// Whether the beams turn less than a full turn from first to last, so
    /// that bearings outside a window of beams lie outside its wedge and the
    /// window's edge beams bound every other return.
    windows_bound: bool,
}

/// How many beams either side of a query's bearing [`NearestPoint::survey`]
/// looks at first: a restored point on a wall has its nearest return within
/// a few.
const FIRST_WINDOW: usize = 8;

/// How much farther than the radius a survey that finds nothing proves
/// empty, metres: room for the point to move before it is asked again.
const EMPTY_MARGIN_M: f64 = 0.05;

/// Rounding of the bound from the beams' directions (cross products of
/// rounded unit vectors, returns rounded onto their rays), metres.
const BOUND_ROUNDING_M: f64 = 1e-12;

impl<'a> BeamIndex<'a> {
    /// The index over `points` (one per beam of `scan`, NaN for no return).
    pub fn new(scan: &Scan, points: &'a [Point2]) -> BeamIndex<'a> {
        let increment = scan.angle_increment as f64;
        let inc = increment.abs();
        let n = points.len();
        let turn = ((std::f64::consts::TAU / inc).round() as usize).max(1);
        // Beam n - 1 short of a turn from beam 0: no beam outside a window
        // comes round into its wedge from the other side. A sweep covering a
        // small part of the turn would guess bearings poorly: it has few beams.
        let span = (scan.beam_angle(n.saturating_sub(1)) - scan.beam_angle(0)).abs();
        let windows_bound = n >= 3
            && n == scan.len()
            && inc.is_finite()
            && span < std::f64::consts::TAU
            && turn <= 4 * n;
        BeamIndex {
            points,
            dirs: scan.directions(),
            angle0: (scan.angle_min as f64).rem_euclid(std::f64::consts::TAU),
            increment,
            turn,
            slots_per_rad: turn as f64 / std::f64::consts::TAU,
            windows_bound,
        }
    }

    /// The `2 half + 1` beams centred on the beam nearest `q`'s bearing.
    fn around(&self, q: Point2, half: usize) -> Window {
        let n = self.points.len();
        let slot = self.center_slot(q);
        // A bearing the sweep does not cover: the end nearer to it.
        let center = if slot < n {
            slot
        } else if slot - (n - 1) < self.turn - slot {
            n - 1
        } else {
            0
        };
        let len = (2 * half + 1).min(n);
        let half = half.min(n - 1);
        // No division: center < n and half < n.
        let first = if center >= half {
            center - half
        } else {
            center + n - half
        };
        Window { first, len }
    }

    /// How far every return outside `window` lies from `q` at least: the
    /// distance to the nearer of the rays of the beams just outside it, when
    /// `q` lies in the wedge between them and the wedge is under half a turn.
    fn outside_bound(&self, q: Point2, window: Window) -> Option<f64> {
        let n = self.points.len();
        if window.len + 2 > n {
            return None;
        }
        // The beams before and after it (no division: first < n, len < n).
        let before = if window.first == 0 { n } else { window.first } - 1;
        let after = window.first + window.len;
        let lo = self.dirs[before];
        let hi = self.dirs[if after >= n { after - n } else { after }];
        // Counter-clockwise from lo to hi when the beams turn that way.
        let turning = self.increment.signum();
        let cross = |u: Point2, v: Point2| turning * (u[0] * v[1] - u[1] * v[0]);
        let (from_lo, to_hi) = (cross(lo, q), cross(q, hi));
        if !(cross(lo, hi) > 0.0 && from_lo >= 0.0 && to_hi >= 0.0) {
            return None;
        }
        let norm = (q[0] * q[0] + q[1] * q[1]).sqrt();
        // |q| sin of the angle to a ray, or |q| past 90 deg.
        let side = |u: Point2, sine: f64| {
            if u[0] * q[0] + u[1] * q[1] >= 0.0 {
                sine
            } else {
                norm
            }
        };
        Some((side(lo, from_lo).min(side(hi, to_hi)) - BOUND_ROUNDING_M).max(0.0))
    }

    /// The slot nearest `q`'s bearing, in `0..turn`.
    fn center_slot(&self, q: Point2) -> usize {
        let tau = std::f64::consts::TAU;
        // q's bearing in [0, 2 pi) from the first beam: bearing in [-pi, pi],
        // angle0 in [0, 2 pi), so two turns at most (no fmod per query).
        let mut from_first = fast_atan2(q[1], q[0]) - self.angle0;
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
        let center = (at * self.slots_per_rad + 0.5) as usize;
        if center >= self.turn {
            center - self.turn
        } else {
            center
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
        let (survey, _) = self.survey(q, radius, exclude, None);
        survey.best.filter(|b| b.1 <= radius * radius)
    }

    /// Looks at the returns of `window` (or, without one or when it does not
    /// hold `q`, of the beams around `q`'s bearing) and, when that proves
    /// neither the nearest nor that none lies within `radius`, of a wider
    /// window. See [`Survey`] for what it proves.
    fn survey(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
        window: Option<Window>,
    ) -> (Survey, Window) {
        let n = self.points.len();
        if !(self.windows_bound && q[0].is_finite() && q[1].is_finite()) {
            return EveryPoint(self.points).survey(q, radius, exclude, None);
        }
        let r2 = radius * radius;
        // A window not of this sweep (past its beams) is no hint.
        let mut window = window
            .filter(|w| w.first < n && w.len < n)
            .unwrap_or_else(|| self.around(q, FIRST_WINDOW));
        let mut recentred = false;
        loop {
            let Some(others) = self.outside_bound(q, window) else {
                if recentred || 2 * window.len >= n {
                    break;
                }
                // q left the window's wedge (or it is too wide to bound): look around q.
                window = self.around(q, window.len / 2);
                recentred = true;
                continue;
            };
            let mut looking = Looking::new(q);
            let (a, b) = (window.first, window.first + window.len);
            // The part wrapped past the last beam first, so that the beams come
            // in order and of equally near returns the first is the nearest.
            looking.look_at_except(self.points, 0..b.saturating_sub(n), &exclude);
            looking.look_at_except(self.points, a..b, &exclude);
            let c = looking.finish();
            let others2 = others * others;
            if c.best2 < others2 || (c.best2 > r2 && others > radius) {
                return (Survey::of(c, self.points, others), window);
            }
            // Wider: three times, and at once as wide as proving the radius
            // empty (with room to move) takes when the window holds nothing within it.
            let half = window.len / 2;
            let empty = if c.best2 > r2 {
                let reach = (radius + EMPTY_MARGIN_M) / (q[0] * q[0] + q[1] * q[1]).sqrt();
                if reach >= 1.0 {
                    n
                } else {
                    (reach.asin() * self.slots_per_rad).ceil() as usize + 2
                }
            } else {
                0
            };
            let half = (3 * half).max(empty).max(1);
            if 2 * half + 1 >= n {
                break;
            }
            window = self.around(q, half);
            recentred = true;
        }
        EveryPoint(self.points).survey(q, radius, exclude, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::dist2;
    use proptest::prelude::*;

    /// A full turn of 1-degree beams, every return 2 m away: a circle.
    fn circle() -> (Scan, Vec<Point2>) {
        let scan = Scan {
            angle_min: 0.0,
            angle_increment: 1f32.to_radians(),
            range_min: 0.1,
            range_max: 10.0,
            ranges: vec![2.0; 360],
            ..Default::default()
        };
        let pts = scan.points_by_beam();
        (scan, pts)
    }

    #[test]
    fn a_survey_bounds_the_rest_by_the_beams_beside_its_window_by_hand() {
        let (scan, pts) = circle();
        let index = BeamIndex::new(&scan, &pts);
        // q = (1.9, 0): the window is beams -8..8 around bearing 0, and every
        // other return lies beyond the rays at +-9 degrees, 1.9 sin 9 deg =
        // 0.29723 m away; the nearest, (2, 0), is 0.1 away: proved at once.
        let (s, looked) = index.survey([1.9, 0.0], 0.45, 0..0, None);
        assert_eq!(
            looked,
            Window {
                first: 352,
                len: 17
            }
        );
        // (1e-7: the beams' angles come from a 1-degree f32 increment.)
        assert!(
            (s.others - 1.9 * 9f64.to_radians().sin()).abs() < 1e-7,
            "{s:?}"
        );
        let (m, d2) = s.best.unwrap();
        assert!((m[0] - 2.0).abs() < 1e-9 && m[1].abs() < 1e-9 && (d2 - 0.01).abs() < 1e-9);
        // The runner-up, beam 1 or 359 (a tie, beam 1 first in the input):
        // |(2 cos 1, 2 sin 1) - (1.9, 0)|^2.
        let a = 1f64.to_radians();
        let next2 = (2.0 * a.cos() - 1.9).powi(2) + (2.0 * a.sin()).powi(2);
        assert!((s.next2 - next2).abs() < 1e-7);
        // From the centre of the circle no window proves anything short of
        // the whole turn: every return was looked at, the first is the nearest.
        let (s, looked) = index.survey([1e-3, 0.0], 0.45, 0..0, None);
        assert_eq!((looked.len, s.others), (360, f64::INFINITY));
        // (1, 0) is 1 m from the nearest return: windows of 8, 24 and 72 beams
        // either side bound the rest by 1 sin 9, 25 and 73 deg, all short of
        // it, and the next would pass half the turn: every return is looked
        // at. Within 0.45 m there is nothing, and a window that bounds the
        // rest past the radius proves it.
        let s = index.survey([1.0, 0.0], 2.0, 0..0, None).0;
        assert_eq!(s.others, f64::INFINITY);
        let s = index.survey([1.0, 0.0], 0.45, 0..0, None).0;
        assert!(s.others > 0.45 && s.others < 1.0, "{s:?}");
        assert!(s.best.unwrap().1 > 0.45f64.powi(2));
        // Excluding the beams around the bearing: they are skipped, not bounds.
        let s = index.survey([1.9, 0.0], 0.45, 0..5, None).0;
        let (m, _) = s.best.unwrap();
        assert!(
            m[1] < 0.0,
            "beam 359 is nearest once 0..5 are left out: {m:?}"
        );
    }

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
        /// overlapping sweeps either way round, and proves what its survey claims.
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
            again in (0usize..400, 0usize..60),
        ) {
            let n = ranges.len();
            let inc = if clockwise { -span / n as f32 } else { span / n as f32 };
            let scan = Scan { angle_min, angle_increment: inc, range_min: 0.1, range_max: 10.0, ranges, ..Default::default() };
            let pts: Vec<Point2> = (0..n).map(|k| scan.point(k).unwrap_or([f64::NAN; 2])).collect();
            // Some running past the last beam, as a gap through the seam of a full turn does.
            let exclude = ex.0 % n..ex.0 % n + ex.1.min(n - 1);
            let q = [q.0, q.1];
            let index = BeamIndex::new(&scan, &pts);
            let got = index.nearest_within_excluding(q, r, exclude.clone());
            let want = EveryPoint(&pts).nearest_within_excluding(q, r, exclude.clone());
            prop_assert_eq!(got, want);
            // What a survey claims, from a window around q's bearing and from
            // one of an earlier query anywhere.
            // Any window, even one past the sweep (as a caller could pass).
            let earlier = Window { first: again.0, len: again.1 };
            for window in [None, Some(earlier)] {
                let (survey, looked) = index.survey(q, r, exclude.clone(), window);
                let outside = |k: usize| (k + n - looked.first) % n >= looked.len;
                let d2 = |k: usize| dist2(pts[k], q);
                let kept: Vec<usize> = (0..n)
                    .filter(|&k| !exclude.contains(&k) && !exclude.contains(&(k + n)) && pts[k][0].is_finite())
                    .collect();
                // Every return not looked at lies at least `others` away.
                for &k in kept.iter().filter(|&&k| outside(k)) {
                    prop_assert!(d2(k).sqrt() >= survey.others, "beam {} at {} < {}", k, d2(k).sqrt(), survey.others);
                }
                // The nearest and runner-up of those looked at, the first of equals.
                let mut inside: Vec<(f64, usize)> = kept.iter().filter(|&&k| !outside(k)).map(|&k| (d2(k), k)).collect();
                inside.sort_by(|a, b| a.partial_cmp(b).unwrap());
                prop_assert_eq!(survey.best.map(|b| b.1), inside.first().map(|i| i.0));
                prop_assert_eq!(survey.best.map(|b| b.0), inside.first().map(|i| pts[i.1]));
                prop_assert_eq!(survey.next2, inside.get(1).map_or(f64::INFINITY, |i| i.0));
                // Either the nearest of all, or nothing within the radius.
                let nearest = EveryPoint(&pts).nearest_within_excluding(q, f64::INFINITY, exclude.clone());
                match survey.best {
                    Some((_, b2)) if b2 < survey.others * survey.others => prop_assert_eq!(survey.best, nearest),
                    _ => prop_assert!(want.is_none() && survey.others > r),
                }
            }
        }
    }
}
