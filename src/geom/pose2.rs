//! A rigid transform in the plane.

use serde::{Deserialize, Serialize};

use super::angle::{normalize_angle, shortest_arc};

/// A point in the plane, metres.
pub type Point2 = [f64; 2];

/// A planar pose: position in metres, heading `yaw` in radians (counter-clockwise from +x).
///
/// As a transform it maps points of its own frame into the parent frame:
/// `p_parent = R(yaw) * p_child + (x, y)`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose2 {
    /// x in metres.
    pub x: f64,
    /// y in metres.
    pub y: f64,
    /// Heading in radians, in `(-pi, pi]`.
    pub yaw: f64,
}

impl Pose2 {
    /// The identity transform.
    pub const IDENTITY: Pose2 = Pose2 {
        x: 0.0,
        y: 0.0,
        yaw: 0.0,
    };

    /// A pose from position and heading (the heading is normalised).
    pub fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self {
            x,
            y,
            yaw: normalize_angle(yaw),
        }
    }

    /// Maps a point of this pose's frame into the parent frame.
    pub fn transform_point(&self, p: Point2) -> Point2 {
        let (s, c) = self.yaw.sin_cos();
        [c * p[0] - s * p[1] + self.x, s * p[0] + c * p[1] + self.y]
    }

    /// The inverse pose: maps parent-frame points into this pose's frame.
    pub fn inverse(&self) -> Pose2 {
        let (s, c) = self.yaw.sin_cos();
        Pose2::new(
            -(c * self.x + s * self.y),
            s * self.x - c * self.y,
            -self.yaw,
        )
    }

    /// `self * other`: first `other`, then `self` (e.g. `robot_in_map * laser_in_robot`).
    pub fn compose(&self, other: &Pose2) -> Pose2 {
        let [x, y] = self.transform_point([other.x, other.y]);
        Pose2::new(x, y, self.yaw + other.yaw)
    }

    /// Linear interpolation in x, y and along the shortest arc in yaw; `t` in `[0, 1]`.
    pub fn interpolate(&self, other: &Pose2, t: f64) -> Pose2 {
        Pose2::new(
            self.x + (other.x - self.x) * t,
            self.y + (other.y - self.y) * t,
            self.yaw + shortest_arc(self.yaw, other.yaw) * t,
        )
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.yaw.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_inverse_undoes_the_pose() {
        let p = Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2);
        // (1, 2) facing +y: the map point (1, 5) is 3 m ahead.
        let q = p.inverse().transform_point([1.0, 5.0]);
        assert!((q[0] - 3.0).abs() < 1e-12 && q[1].abs() < 1e-12);
        let i = p.compose(&p.inverse());
        assert!(i.x.abs() < 1e-12 && i.y.abs() < 1e-12 && i.yaw.abs() < 1e-12);
    }
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn transform_rotates_then_translates() {
        let p = Pose2::new(1.0, 2.0, FRAC_PI_2);
        let q = p.transform_point([1.0, 0.0]);
        assert!((q[0] - 1.0).abs() < 1e-12 && (q[1] - 3.0).abs() < 1e-12);
    }

    #[test]
    fn compose_matches_two_transforms() {
        let a = Pose2::new(1.0, 0.0, FRAC_PI_2);
        let b = Pose2::new(0.5, 0.0, 0.0);
        let ab = a.compose(&b);
        // b's origin, seen from a, lies 0.5 m along a's heading (+y).
        assert!((ab.x - 1.0).abs() < 1e-12 && (ab.y - 0.5).abs() < 1e-12);
        assert!((ab.yaw - FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn interpolation_takes_the_short_way_round() {
        let a = Pose2::new(0.0, 0.0, 170f64.to_radians());
        let b = Pose2::new(2.0, 4.0, (-170f64).to_radians());
        let m = a.interpolate(&b, 0.5);
        assert!((m.x - 1.0).abs() < 1e-12 && (m.y - 2.0).abs() < 1e-12);
        assert!((m.yaw.abs() - std::f64::consts::PI).abs() < 1e-9);
    }
}
