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

    /// The [`FEW`] nearest points to `q` within `radius` and how far every
    /// other point lies (see [`NearestFew`]): what lets a caller whose query
    /// moves a little reuse the answer.
    fn nearest_few_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> NearestFew;
}

/// The squared distance between `a` and `b`, as every answer of a
/// [`NearestPoint`] gives it: one expression, so that an answer remembered and
/// recomputed elsewhere is the fresh one to the bit.
#[inline(always)]
pub fn dist2(a: Point2, b: Point2) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

/// How many nearest points [`NearestFew`] holds.
pub const FEW: usize = 4;

/// Keeps the [`FEW`] nearest of the points offered to it within `limit` (the
/// squared radius), nearest first; of equally near points, the one offered
/// first comes first.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearestFew {
    held: [(Point2, f64); FEW],
    len: usize,
    limit: f64,
}

impl NearestFew {
    /// Nothing offered yet, within the squared radius `limit`.
    pub fn new(limit: f64) -> Self {
        NearestFew {
            held: [([0.0; 2], 0.0); FEW],
            len: 0,
            limit,
        }
    }

    /// Offers `p` at squared distance `d2` (NaN fails every comparison, so a
    /// point without a return changes nothing).
    #[inline]
    pub fn offer(&mut self, p: Point2, d2: f64) {
        // Full, a point no nearer than the last held changes nothing.
        if !(d2 < self.reach2() || (self.len < FEW && d2 <= self.limit)) {
            return;
        }
        self.len = (self.len + 1).min(FEW);
        let mut k = self.len - 1;
        while k > 0 && self.held[k - 1].1 > d2 {
            self.held[k] = self.held[k - 1];
            k -= 1;
        }
        self.held[k] = (p, d2);
    }

    /// The points held with their squared distances, nearest first.
    pub fn held(&self) -> &[(Point2, f64)] {
        &self.held[..self.len]
    }

    /// The nearest point held.
    pub fn best(&self) -> Option<(Point2, f64)> {
        self.held().first().copied()
    }

    /// Every point not held lies at least this far (squared): the last held
    /// one's distance once [`FEW`] are held, else the squared radius. Past it
    /// no point can change what is held.
    pub fn reach2(&self) -> f64 {
        if self.len == FEW {
            self.held[FEW - 1].1
        } else {
            self.limit
        }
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
            let d2 = dist2(*p, q);
            if d2 <= radius * radius && best.is_none_or(|(_, b)| d2 < b) {
                best = Some((*p, d2));
            }
        }
        best
    }

    fn nearest_few_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> NearestFew {
        let mut few = NearestFew::new(radius * radius);
        for (i, p) in self.0.iter().enumerate() {
            if exclude.contains(&i) || !(p[0].is_finite() && p[1].is_finite()) {
                continue;
            }
            few.offer(*p, dist2(*p, q));
        }
        few
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_few_by_hand() {
        // Points on the x axis at 0.1, 0.2, ... 1.0 offered far ones first, from the origin.
        let pts: Vec<Point2> = (1..=10).rev().map(|i| [i as f64 * 0.1, 0.0]).collect();
        let g = EveryPoint(&pts);
        let few = g.nearest_few_within_excluding([0.0, 0.0], 0.1 * FEW as f64 + 0.05, 0..0);
        let xs: Vec<f64> = few.held().iter().map(|h| h.0[0]).collect();
        assert_eq!(xs.len(), FEW);
        for (k, x) in xs.iter().enumerate() {
            assert!((x - 0.1 * (k + 1) as f64).abs() < 1e-12, "{xs:?}");
        }
        // Full: every other point lies at least as far as the last held, 0.1 FEW.
        assert!((few.reach2() - (0.1 * FEW as f64).powi(2)).abs() < 1e-12);
        // Within a radius holding one fewer: every other point lies beyond the radius.
        let radius = 0.1 * (FEW as f64 - 0.5);
        let few = g.nearest_few_within_excluding([0.0, 0.0], radius, 0..0);
        assert_eq!(few.held().len(), FEW - 1);
        assert!((few.reach2() - radius * radius).abs() < 1e-15);
        assert_eq!(few.best().map(|b| b.0), Some([0.1, 0.0]));
        // Nothing within it.
        let none = g.nearest_few_within_excluding([5.0, 5.0], 0.5, 0..0);
        assert_eq!((none.best(), none.reach2()), (None, 0.25));
        // A tie: the one offered first comes first, and both are held.
        let tie = EveryPoint(&[[1.0, 0.0], [-1.0, 0.0]]).nearest_few_within_excluding(
            [0.0, 0.0],
            2.0,
            0..0,
        );
        assert_eq!(tie.held(), &[([1.0, 0.0], 1.0), ([-1.0, 0.0], 1.0)]);
        // NaN (no return) is never held.
        let mut few = NearestFew::new(1.0);
        few.offer([0.0; 2], f64::NAN);
        assert!(few.held().is_empty());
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
