//! A line in normal form, `n . x = offset` with `n` a unit vector: no slope, so
//! vertical and horizontal mirrors are handled alike.

use crate::geom::Point2;

/// A line `n . x = offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line2 {
    /// Unit normal.
    pub normal: [f64; 2],
    /// Signed distance of the line from the origin along `normal`.
    pub offset: f64,
}

impl Line2 {
    /// The line through `p` with unit normal `normal`.
    pub fn through(p: Point2, normal: [f64; 2]) -> Line2 {
        Line2 {
            normal,
            offset: normal[0] * p[0] + normal[1] * p[1],
        }
    }

    /// The line through `a` and `b` (`None` when they coincide), its normal the
    /// direction `a -> b` turned a quarter counter-clockwise.
    pub fn through_points(a: Point2, b: Point2) -> Option<Line2> {
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        (len >= 1e-9).then(|| Line2::through(a, [-d[1] / len, d[0] / len]))
    }

    /// The same line with its normal pointing away from the origin (the laser,
    /// in the laser frame), so that the offset is not negative.
    pub fn facing_away_from_origin(self) -> Line2 {
        if self.offset < 0.0 {
            Line2 {
                normal: [-self.normal[0], -self.normal[1]],
                offset: -self.offset,
            }
        } else {
            self
        }
    }

    /// Unit tangent: the normal turned a quarter counter-clockwise.
    pub fn tangent(&self) -> [f64; 2] {
        [-self.normal[1], self.normal[0]]
    }

    /// Signed distance of `p` from the line (positive on the side the normal points to).
    pub fn distance(&self, p: Point2) -> f64 {
        self.normal[0] * p[0] + self.normal[1] * p[1] - self.offset
    }

    /// Position of `p`'s projection along the tangent.
    pub fn along(&self, p: Point2) -> f64 {
        let t = self.tangent();
        t[0] * p[0] + t[1] * p[1]
    }

    /// The point of the line at tangent position `s`.
    pub fn point_at(&self, s: f64) -> Point2 {
        let t = self.tangent();
        [
            self.normal[0] * self.offset + t[0] * s,
            self.normal[1] * self.offset + t[1] * s,
        ]
    }

    /// `p` reflected across the line (mirror symmetry).
    pub fn reflect(&self, p: Point2) -> Point2 {
        let d = self.distance(p);
        [
            p[0] - 2.0 * d * self.normal[0],
            p[1] - 2.0 * d * self.normal[1],
        ]
    }

    /// Where the segment from `a` to `b` crosses the line, as the fraction along it
    /// (`None` when both ends are on the same side or the segment lies along the line).
    pub fn crossing(&self, a: Point2, b: Point2) -> Option<f64> {
        let (da, db) = (self.distance(a), self.distance(b));
        if da == db || da.signum() == db.signum() {
            return None;
        }
        Some(da / (da - db))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_positions_reflections_by_hand() {
        // The vertical line x = 2.
        let l = Line2::through([2.0, 5.0], [1.0, 0.0]);
        assert_eq!(l.offset, 2.0);
        assert_eq!(l.distance([3.5, -1.0]), 1.5);
        assert_eq!(l.reflect([3.5, -1.0]), [0.5, -1.0]);
        assert_eq!(l.along([3.5, -1.0]), -1.0);
        assert_eq!(l.point_at(4.0), [2.0, 4.0]);
        assert_eq!(l.crossing([0.0, 0.0], [4.0, 2.0]), Some(0.5));
        assert_eq!(l.crossing([0.0, 0.0], [1.0, 2.0]), None);
        // Through (2, 1) then (2, -1): the direction (0, -1) turned counter-clockwise is (1, 0).
        let t = Line2::through_points([2.0, 1.0], [2.0, -1.0]).unwrap();
        assert_eq!((t.normal, t.offset), ([1.0, 0.0], 2.0));
        let back = Line2::through_points([2.0, -1.0], [2.0, 1.0]).unwrap();
        assert_eq!((back.normal, back.offset), ([-1.0, 0.0], -2.0));
        assert_eq!(back.facing_away_from_origin(), t);
        assert_eq!(Line2::through_points([1.0, 1.0], [1.0, 1.0]), None);
    }
}
