//! "The nearest point within a radius": the one question the likelihood
//! field, the registration and the crossing tally ask of a sweep.

use super::{ClosestTwo, Looking, Point2};

/// Whoever answers "the nearest point within a radius".
pub trait NearestPoint {
    /// The nearest point to `q` within `radius`, with its squared distance,
    /// ignoring the input points whose positions lie in `exclude`. An
    /// `exclude` running past the last position goes on from the first
    /// (position `k` is left out when `k` or `k + len` lies in it): the beams
    /// of a gap through the seam of a full turn.
    fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)>;

    /// Looks around `q` for its nearest point, first at `window` (what an
    /// earlier survey of a point nearby looked at) when given; see
    /// [`Survey`]. What a caller whose query moves a little needs to reuse
    /// an answer: how far the runner-up and every other point lie.
    fn survey(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
        window: Option<Window>,
    ) -> (Survey, Window);
}

/// The squared distance between `a` and `b`, as every answer of a
/// [`NearestPoint`] gives it: one expression, so that an answer remembered and
/// recomputed elsewhere is the fresh one to the bit.
#[inline(always)]
pub fn dist2(a: Point2, b: Point2) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// The distance between `a` and `b`, metres.
pub fn distance(a: Point2, b: Point2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// What a look around `q` found ([`NearestPoint::survey`]). Either `best` is
/// the nearest point of all (its squared distance below `others^2`), or none
/// lies within the radius asked (`best`, if any, and `others` beyond it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Survey {
    /// The nearest point looked at, with its squared distance; of equally
    /// near points, the one first in the input.
    pub best: Option<(Point2, f64)>,
    /// The squared distance of the runner-up among those looked at (infinite without one).
    pub next2: f64,
    /// Every point not looked at lies at least this far (infinite when all were).
    pub others: f64,
}

impl Survey {
    /// What looking at some of `points` found (`c`), every other lying at
    /// least `others` away.
    pub fn of(c: ClosestTwo, points: &[Point2], others: f64) -> Survey {
        Survey {
            best: c.best2.is_finite().then(|| (points[c.index], c.best2)),
            next2: c.next2,
            others,
        }
    }
}

/// The input positions a survey looked at: `len` of them from `first`,
/// wrapping past the last to the first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Window {
    /// The first position looked at.
    pub first: usize,
    /// How many.
    pub len: usize,
}

/// Whether `exclude` leaves position `k` of `len` out, running on from the
/// first position past the last (see [`NearestPoint::nearest_within_excluding`]).
fn excludes(exclude: &std::ops::Range<usize>, k: usize, len: usize) -> bool {
    exclude.contains(&k) || exclude.contains(&(k + len))
}

/// Every point looked at, as the plain reference implementations do
/// (non-finite points, such as beams without a return, are skipped).
#[derive(Debug, Clone, Copy)]
pub struct EveryPoint<'a>(pub &'a [Point2]);

impl NearestPoint for EveryPoint<'_> {
    fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)> {
        let mut best: Option<(Point2, f64)> = None;
        for (i, p) in self.0.iter().enumerate() {
            if excludes(&exclude, i, self.0.len()) || !(p[0].is_finite() && p[1].is_finite()) {
                continue;
            }
            let d2 = dist2(*p, q);
            if d2 <= radius * radius && best.is_none_or(|(_, b)| d2 < b) {
                best = Some((*p, d2));
            }
        }
        best
    }

    /// Looks at every point ([`Survey::others`] is infinite): the nearest,
    /// its squared distance and the runner-up's, all as [`dist2`] gives them.
    fn survey(
        &self,
        q: Point2,
        _radius: f64,
        exclude: std::ops::Range<usize>,
        _window: Option<Window>,
    ) -> (Survey, Window) {
        // A query not finite is at an infinite (or NaN) distance from every point: none is nearest.
        let mut looking = Looking::new(q);
        looking.look_at_except(self.0, 0..self.0.len(), &exclude);
        let c = looking.finish();
        let all = Window {
            first: 0,
            len: self.0.len(),
        };
        (Survey::of(c, self.0, f64::INFINITY), all)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_survey_of_every_point_by_hand() {
        // From the origin: 0.3 (excluded), 0.1, NaN, 0.2 and 0.1 again (a tie, later).
        let pts = [
            [0.3, 0.0],
            [0.0, 0.1],
            [f64::NAN, 0.0],
            [-0.2, 0.0],
            [0.0, -0.1],
        ];
        let (s, w) = EveryPoint(&pts).survey([0.0, 0.0], 0.05, 0..1, None);
        assert_eq!(s.best, Some(([0.0, 0.1], 0.1f64.powi(2))));
        assert_eq!((s.next2, s.others), (0.1f64.powi(2), f64::INFINITY));
        assert_eq!(w, Window { first: 0, len: 5 });
        // Without the tie, the runner-up is 0.2 away; excluding all, nothing.
        let (s, _) = EveryPoint(&pts[..4]).survey([0.0, 0.0], 0.5, 0..1, None);
        assert_eq!(s.next2, 0.2f64.powi(2));
        let (s, _) = EveryPoint(&pts).survey([0.0, 0.0], 0.5, 0..5, None);
        assert_eq!((s.best, s.next2), (None, f64::INFINITY));
    }

    #[test]
    fn nearest_by_hand() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.05]];
        let g = EveryPoint(&pts);
        let (p, d2) = g.nearest_within_excluding([0.9, 0.1], 0.5, 0..0).unwrap();
        assert_eq!(p, [1.0, 0.0]);
        assert!((d2 - 0.02).abs() < 1e-12);
        assert_eq!(g.nearest_within_excluding([0.5, 0.6], 0.5, 0..0), None);
        assert_eq!(
            g.nearest_within_excluding([-0.3, 0.0], 0.5, 0..0)
                .map(|x| x.0),
            Some([0.0, 0.0])
        );
        assert_eq!(g.nearest_within_excluding([9.0, 9.0], 0.5, 0..0), None);
        assert_eq!(
            EveryPoint(&[]).nearest_within_excluding([0.0, 0.0], 0.5, 0..0),
            None
        );
        // Non-finite points are left out, non-finite queries find nothing.
        let h = [[f64::NAN, 0.0], [0.0, 0.0]];
        assert_eq!(
            EveryPoint(&h).nearest_within_excluding([f64::INFINITY, 0.0], 0.5, 0..0),
            None
        );
        assert!(
            EveryPoint(&h)
                .nearest_within_excluding([0.1, 0.0], 0.5, 0..0)
                .is_some()
        );
        // (1, 0.45) is nearest to (1, 0); excluding input positions 0..2 leaves (1, 1.05).
        let q = [1.0, 0.45];
        assert_eq!(
            g.nearest_within_excluding(q, 1.0, 0..0).map(|x| x.0),
            Some([1.0, 0.0])
        );
        assert_eq!(
            g.nearest_within_excluding(q, 1.0, 0..2).map(|x| x.0),
            Some([1.0, 1.05])
        );
        // Past the last position the range goes on from the first: 2..4 of
        // three points leaves out 2 and 0, so (-0.3, 0) finds (1, 0), 1.3 away.
        assert!(excludes(&(2..4), 0, 3) && !excludes(&(2..4), 1, 3));
        assert_eq!(g.nearest_within_excluding([-0.3, 0.0], 1.0, 2..4), None);
        assert_eq!(
            g.nearest_within_excluding([-0.3, 0.0], 2.0, 2..4)
                .map(|x| x.0),
            Some([1.0, 0.0])
        );
        // Starting at the last position past it: 3..4 leaves out only 0.
        let (s, _) = g.survey([-0.3, 0.0], 2.0, 3..4, None);
        assert_eq!(s.best.map(|b| b.0), Some([1.0, 0.0]));
        assert!((s.next2 - (1.3f64.powi(2) + 1.05f64.powi(2))).abs() < 1e-12);
    }
}
