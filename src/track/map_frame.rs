//! Yang & Wang 2008, Sec. IV (Eq. 10-11): a line observed from the laser at
//! pose (x, y, theta) seen in the map frame, with the observation's and the
//! pose's uncertainty carried through the Jacobians.
//!
//! The laser-frame line `n_l . p_l = rho_l` with `p_m = R p_l + t` becomes
//! `n_m . p_m = rho_l + n_m . t`, `n_m = R n_l`:
//!
//! ```text
//! alpha_m = alpha_l + theta
//! rho_m   = rho_l + x cos(alpha_m) + y sin(alpha_m)
//! ```
//!
//! `J_z = d(alpha_m, rho_m)/d(alpha_l, rho_l) = [[1, 0], [u, 1]]` and
//! `J_x = d(alpha_m, rho_m)/d(x, y, theta) = [[0, 0, 1], [cos, sin, u]]` with
//! `u = -x sin(alpha_m) + y cos(alpha_m)`; the map-frame covariance is
//! `J_z R J_z^T + J_x Sigma_pose J_x^T`.

use nalgebra::{Matrix2, Matrix2x3, Matrix3};

use crate::detect::LineObservation;
use crate::geom::{Point2, Pose2, normalize_angle};

/// A line in the map frame with its (alpha, rho) covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapLine {
    /// Normal direction, radians.
    pub alpha: f64,
    /// Offset along the normal, metres (may be negative in the map frame).
    pub rho: f64,
    /// Covariance of (alpha, rho).
    pub covariance: Matrix2<f64>,
}

impl MapLine {
    /// The same line written the other way round, `(alpha + pi, -rho)`.
    pub fn flipped(&self) -> MapLine {
        let j = Matrix2::new(1.0, 0.0, 0.0, -1.0);
        MapLine {
            alpha: normalize_angle(self.alpha + std::f64::consts::PI),
            rho: -self.rho,
            covariance: j * self.covariance * j.transpose(),
        }
    }
}

impl MapLine {
    /// The same line with its offset measured from `o` (map frame) instead
    /// of the map's origin: `rho' = rho - o . n(alpha)`, the covariance carried
    /// through `J = [[1, 0], [-u, 1]]`, `u = -o_x sin(alpha) + o_y cos(alpha)`
    /// (the derivative of `o . n` by alpha). `about([-o])` undoes it.
    ///
    /// Why: lines through one point `p` (a mirror seen at different angles)
    /// lie on the curve `rho = p . n(alpha)` in (alpha, rho), which bends by
    /// `|p| dalpha^2 / 2`. Fused as if it were straight, as the EKF does, two
    /// observations 3 deg apart land `|p| / 730` off the point: 1.4 cm for a
    /// mirror 10 m from the map's origin, 14 cm at 100 m. About a point on the
    /// mirror the bend is gone.
    pub fn about(&self, o: Point2) -> MapLine {
        let (s, c) = self.alpha.sin_cos();
        let u = -o[0] * s + o[1] * c;
        let j = Matrix2::new(1.0, 0.0, -u, 1.0);
        MapLine {
            alpha: self.alpha,
            rho: self.rho - (o[0] * c + o[1] * s),
            covariance: j * self.covariance * j.transpose(),
        }
    }
}

/// Eq. 10-11: `obs` seen from `laser` with pose covariance `pose_cov` (x, y, theta).
pub fn to_map(obs: &LineObservation, laser: &Pose2, pose_cov: &Matrix3<f64>) -> MapLine {
    let alpha = normalize_angle(obs.alpha + laser.yaw);
    let (s, c) = alpha.sin_cos();
    let rho = obs.rho + laser.x * c + laser.y * s;
    let u = -laser.x * s + laser.y * c;
    let jz = Matrix2::new(1.0, 0.0, u, 1.0);
    let jx = Matrix2x3::new(0.0, 0.0, 1.0, c, s, u);
    let r = Matrix2::new(
        obs.covariance[0][0],
        obs.covariance[0][1],
        obs.covariance[1][0],
        obs.covariance[1][1],
    );
    MapLine {
        alpha,
        rho,
        covariance: jz * r * jz.transpose() + jx * pose_cov * jx.transpose(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::{Evidence, Line2};

    fn obs(alpha: f64, rho: f64, cov: [[f64; 2]; 2]) -> LineObservation {
        let line = Line2 {
            normal: [alpha.cos(), alpha.sin()],
            offset: rho,
        };
        LineObservation::new(&line, [[0.0; 2]; 2], cov, Evidence::Gap)
    }

    #[test]
    fn a_line_ahead_of_a_turned_laser_by_hand() {
        // The laser at (1, 2) facing +y (theta 90 deg) sees a wall 3 m ahead: in the
        // map that is y = 5, alpha 90 deg, rho 5.
        let laser = Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2);
        let o = obs(0.0, 3.0, [[0.01, 0.0], [0.0, 0.04]]);
        let m = to_map(&o, &laser, &Matrix3::zeros());
        assert!((m.alpha - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((m.rho - 5.0).abs() < 1e-12);
        // u = -x sin + y cos = -1: var_rho = u^2 var_a + var_r = 0.01 + 0.04, cov = u var_a.
        assert!((m.covariance[(0, 0)] - 0.01).abs() < 1e-12);
        assert!((m.covariance[(0, 1)] + 0.01).abs() < 1e-12);
        assert!((m.covariance[(1, 1)] - 0.05).abs() < 1e-12);
        // Pose uncertainty: heading adds to var_alpha; x, y along the normal add to var_rho.
        let pose = Matrix3::from_diagonal(&nalgebra::Vector3::new(0.09, 0.16, 0.0004));
        let p = to_map(&obs(0.0, 3.0, [[0.0; 2]; 2]), &laser, &pose);
        assert!((p.covariance[(0, 0)] - 0.0004).abs() < 1e-12);
        // var_rho = cos^2 0.09 + sin^2 0.16 + u^2 0.0004 = 0.16 + 0.0004.
        assert!((p.covariance[(1, 1)] - 0.1604).abs() < 1e-12);
    }

    #[test]
    fn a_line_about_another_point_by_hand() {
        // y = 5 (alpha 90 deg, rho 5) about o = (2, 3): 2 m from o.
        let m = MapLine {
            alpha: std::f64::consts::FRAC_PI_2,
            rho: 5.0,
            covariance: Matrix2::new(0.01, 0.0, 0.0, 0.04),
        };
        let a = m.about([2.0, 3.0]);
        assert!((a.rho - 2.0).abs() < 1e-12);
        // u = -2 sin 90 + 3 cos 90 = -2: var_rho' = var_rho + u^2 var_alpha, cov = -u var_alpha.
        assert!((a.covariance[(1, 1)] - (0.04 + 4.0 * 0.01)).abs() < 1e-12);
        assert!((a.covariance[(0, 1)] - 0.02).abs() < 1e-12);
        let back = a.about([-2.0, -3.0]);
        assert!((back.rho - 5.0).abs() < 1e-12);
        assert!((back.covariance - m.covariance).abs().max() < 1e-12);
    }

    #[test]
    fn flipping_keeps_the_line_and_negates_the_correlation() {
        let m = MapLine {
            alpha: 0.3,
            rho: 2.0,
            covariance: Matrix2::new(0.01, 0.002, 0.002, 0.04),
        };
        let f = m.flipped();
        assert!((f.alpha - (0.3 - std::f64::consts::PI)).abs() < 1e-12);
        assert_eq!(f.rho, -2.0);
        assert_eq!(f.covariance[(0, 1)], -0.002);
        assert_eq!(f.covariance[(1, 1)], 0.04);
    }
}
