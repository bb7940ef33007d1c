//! "The nearest point within a radius": the one question the likelihood
//! field, the registration and the crossing tally ask of a sweep.

use super::Point2;

/// Whoever answers "the nearest point within a radius".
pub trait NearestPoint {
    /// The nearest point to `q` within `radius`, with its squared distance,
    /// ignoring the input points whose positions lie in `exclude`.
    fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)>;

    /// Like [`NearestPoint::nearest_within_excluding`], and the squared
    /// distance of the second nearest point within `radius` (`radius^2` when
    /// there is none): every other point lies at least that far from `q`, which
    /// is what lets a caller whose query moves a little reuse the answer.
    fn nearest_two_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> (Option<(Point2, f64)>, f64);
}

/// Keeps the nearest and the second nearest squared distance of the points
/// offered to it, within `limit` (the squared radius).
#[derive(Debug, Clone, Copy)]
pub struct NearestTwo {
    /// The nearest so far, with its squared distance.
    pub best: Option<(Point2, f64)>,
    /// The second nearest squared distance so far (`limit` while there is none).
    pub second: f64,
    limit: f64,
}

impl NearestTwo {
    /// Nothing offered yet, within the squared radius `limit`.
    pub fn new(limit: f64) -> Self {
        NearestTwo {
            best: None,
            second: limit,
            limit,
        }
    }

    /// Offers `p` at squared distance `d2` (NaN fails every comparison, so a
    /// point without a return changes nothing).
    pub fn offer(&mut self, p: Point2, d2: f64) {
        if d2 > self.limit || d2.is_nan() {
            return;
        }
        match self.best {
            Some((_, b)) if d2 >= b => self.second = self.second.min(d2),
            Some((_, b)) => {
                self.second = b;
                self.best = Some((p, d2));
            }
            None => self.best = Some((p, d2)),
        }
    }

    /// The distance past which no point can change the answer: the second
    /// nearest's (or the radius).
    pub fn reach2(&self) -> f64 {
        self.second
    }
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
            if exclude.contains(&i) || !(p[0].is_finite() && p[1].is_finite()) {
                continue;
            }
            let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
            if d2 <= radius * radius && best.is_none_or(|(_, b)| d2 < b) {
                best = Some((*p, d2));
            }
        }
        best
    }

    fn nearest_two_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> (Option<(Point2, f64)>, f64) {
        let mut two = NearestTwo::new(radius * radius);
        for (i, p) in self.0.iter().enumerate() {
            if exclude.contains(&i) || !(p[0].is_finite() && p[1].is_finite()) {
                continue;
            }
            two.offer(*p, (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2));
        }
        (two.best, two.second)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_two_by_hand() {
        let pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.05], [1.2, 0.0]];
        let g = EveryPoint(&pts);
        // From (0.9, 0.1): (1, 0) at 0.02, then (1.2, 0) at 0.1, within 0.5.
        let (best, second) = g.nearest_two_within_excluding([0.9, 0.1], 0.5, 0..0);
        assert_eq!(best.map(|b| b.0), Some([1.0, 0.0]));
        assert!((second - 0.1).abs() < 1e-12, "{second}");
        // Alone within the radius: the second is the radius itself.
        let (best, second) = g.nearest_two_within_excluding([-0.1, 0.0], 0.5, 0..0);
        assert_eq!(best.map(|b| b.0), Some([0.0, 0.0]));
        assert_eq!(second, 0.25);
        // Nothing within it.
        assert_eq!(
            g.nearest_two_within_excluding([5.0, 5.0], 0.5, 0..0),
            (None, 0.25)
        );
        // A tie: the second is as near as the first.
        let (best, second) = EveryPoint(&[[1.0, 0.0], [-1.0, 0.0]]).nearest_two_within_excluding(
            [0.0, 0.0],
            2.0,
            0..0,
        );
        assert_eq!((best.map(|b| b.1), second), (Some(1.0), 1.0));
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
    }
}
