//! The distance from a point to a segment.

use super::Point2;

/// The distance from `p` to the segment `a`-`b` (to `a` when the segment is
/// a point), metres.
pub fn segment_distance(a: Point2, b: Point2, p: Point2) -> f64 {
    let e = [b[0] - a[0], b[1] - a[1]];
    let len2 = e[0] * e[0] + e[1] * e[1];
    let u = if len2 > 0.0 {
        (((p[0] - a[0]) * e[0] + (p[1] - a[1]) * e[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - u * e[0]).hypot(p[1] - a[1] - u * e[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn beside_past_either_end_and_onto_a_point() {
        let (a, b) = ([0.0, 0.0], [2.0, 0.0]);
        assert_eq!(segment_distance(a, b, [1.0, 0.5]), 0.5);
        assert_eq!(segment_distance(a, b, [1.0, 0.0]), 0.0);
        assert!((segment_distance(a, b, [3.0, 1.0]) - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(segment_distance(a, b, [-3.0, 4.0]), 5.0);
        assert_eq!(segment_distance(a, a, [3.0, 4.0]), 5.0);
    }
}
