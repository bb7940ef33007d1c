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
}

#[cfg(test)]
mod tests {
    use super::*;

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
