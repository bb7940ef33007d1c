//! Total least squares fit of a line to points (Zhu et al. 2024, Eq. 17), in
//! the (alpha, rho) form `x cos(alpha) + y sin(alpha) = rho`, with the
//! covariance of (alpha, rho) from the scatter of the points about the line.

use crate::detect::Line2;
use crate::geom::Point2;

/// A fitted line and how well the points support it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    /// The line.
    pub line: Line2,
    /// Covariance of (alpha, rho): `[[var_a, cov], [cov, var_r]]`.
    pub covariance: [[f64; 2]; 2],
}

/// Fits the line minimising the squared perpendicular distances of `points`
/// (the smallest principal axis of their scatter is the normal). The normal is
/// oriented to `prefer` (positive dot product) so fits of the same mirror agree.
///
/// Covariance: with residual variance `s2` (n - 2 degrees of freedom), the
/// spread `S = sum (t_i - t_mean)^2` of the points along the line and `n` points,
/// `var(alpha) = s2 / S` and `var(rho) = s2 / n + t_mean^2 s2 / S` (rho measured at
/// the origin, `t` along the tangent), `cov = -t_mean s2 / S`: the usual
/// straight-line regression formulas written for the normal form. `None` for
/// fewer than two distinct points.
pub fn fit_line(points: &[Point2], prefer: [f64; 2]) -> Option<LineFit> {
    let n = points.len();
    if n < 2 {
        return None;
    }
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p[0], y + p[1]));
    let (mx, my) = (mx / n as f64, my / n as f64);
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for p in points {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        syy += dy * dy;
        sxy += dx * dy;
    }
    if sxx + syy <= 1e-18 {
        return None;
    }
    // Direction of largest spread; the normal is perpendicular to it.
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let mut normal = [-theta.sin(), theta.cos()];
    if normal[0] * prefer[0] + normal[1] * prefer[1] < 0.0 {
        normal = [-normal[0], -normal[1]];
    }
    let line = Line2 {
        normal,
        offset: normal[0] * mx + normal[1] * my,
    };
    let t_mean = line.along([mx, my]);
    let spread: f64 = points
        .iter()
        .map(|p| (line.along(*p) - t_mean).powi(2))
        .sum();
    let resid: f64 = points.iter().map(|p| line.distance(*p).powi(2)).sum();
    let s2 = if n > 2 { resid / (n - 2) as f64 } else { 0.0 };
    let var_a = if spread > 0.0 {
        s2 / spread
    } else {
        f64::INFINITY
    };
    let var_r = s2 / n as f64 + t_mean * t_mean * var_a;
    let cov = -t_mean * var_a;
    Some(LineFit {
        line,
        covariance: [[var_a, cov], [cov, var_r]],
    })
}

impl LineFit {
    /// `alpha` in `(-pi, pi]`: the direction of the normal.
    pub fn alpha(&self) -> f64 {
        self.line.normal[1].atan2(self.line.normal[0])
    }

    /// `rho`: the line's offset along its normal.
    pub fn rho(&self) -> f64 {
        self.line.offset
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_points_give_the_line_and_no_spread() {
        // The line y = 2 (alpha 90 deg, rho 2).
        let pts: Vec<Point2> = (0..5).map(|i| [i as f64, 2.0]).collect();
        let f = fit_line(&pts, [0.0, 1.0]).unwrap();
        assert!((f.alpha() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((f.rho() - 2.0).abs() < 1e-12);
        assert_eq!(f.covariance[0][0], 0.0);
        // Oriented the other way when asked.
        let g = fit_line(&pts, [0.0, -1.0]).unwrap();
        assert!((g.rho() + 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_vertical_line_has_no_slope_trouble() {
        let pts = [[3.0, -1.0], [3.0, 0.0], [3.0, 4.0]];
        let f = fit_line(&pts, [1.0, 0.0]).unwrap();
        assert!(f.alpha().abs() < 1e-12 && (f.rho() - 3.0).abs() < 1e-12);
    }

    #[test]
    fn covariance_by_hand() {
        // Points at t = -1, 0, 1 along y = 0, with residuals +e, -2e, +e (sum 0).
        let e = 0.01;
        let pts = [[-1.0, e], [0.0, -2.0 * e], [1.0, e]];
        let f = fit_line(&pts, [0.0, 1.0]).unwrap();
        // s2 = 6 e^2 / (3 - 2); S = 2; t_mean = 0: var_a = 3 e^2, var_r = 2 e^2, cov = 0.
        assert!((f.covariance[0][0] - 3.0 * e * e).abs() < 1e-9);
        assert!((f.covariance[1][1] - 2.0 * e * e).abs() < 1e-9);
        assert!(f.covariance[0][1].abs() < 1e-12);
    }
}
