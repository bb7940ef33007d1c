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
/// the origin, `t` along the tangent), `cov = t_mean s2 / S`: the usual
/// straight-line regression formulas written for the normal form (turning the
/// line by `d alpha` about its centre moves it by `-t d alpha` at `t`, so
/// `rho = rho_centre + t_mean alpha` to first order). `None` for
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
    let cov = t_mean * var_a;
    Some(LineFit {
        line,
        covariance: [[var_a, cov], [cov, var_r]],
    })
}

/// Fits a line to line *segments* whose directions are better known than their
/// offsets: Zhu et al.'s segments lie on candidate lines perpendicular to a
/// head-on beam (direction good to the 1.5-degree incidence window) but each is
/// shifted by that beam's range noise. Fitting their end points (Eq. 17 as
/// written) turns 1 cm of shift between two segments 20 cm apart into a
/// 3-degree tilt; this fit does not.
///
/// The direction is the length-weighted mean of the segments' directions
/// (axial data: doubled angles averaged as unit vectors), the offset the
/// length-weighted mean of the segments' midpoint offsets along that normal,
/// which is the least-squares offset of the segments' points given the
/// direction. Covariance from the weighted scatter of the per-segment angles
/// `a_i` and offsets `r_i` with `n` segments: `var(alpha) = sum w (a_i - a)^2 /
/// (W (n - 1))`, `var(rho) = sum w (r_i - r)^2 / (W (n - 1)) + t^2 var(alpha)`,
/// `cov = t var(alpha)` with `t` the weighted centre along the line (zero for
/// a single segment, as [`fit_line`] gives for two points). `None` when every
/// segment has zero length.
pub fn fit_segments(segments: &[[Point2; 2]], prefer: [f64; 2]) -> Option<LineFit> {
    let lengths: Vec<f64> = segments
        .iter()
        .map(|[a, b]| (b[0] - a[0]).hypot(b[1] - a[1]))
        .collect();
    let total: f64 = lengths.iter().sum();
    if total.is_nan() || total <= 1e-12 {
        return None;
    }
    let (mut c2, mut s2) = (0.0, 0.0);
    for ([a, b], w) in segments.iter().zip(&lengths) {
        let theta = (b[1] - a[1]).atan2(b[0] - a[0]);
        c2 += w * (2.0 * theta).cos();
        s2 += w * (2.0 * theta).sin();
    }
    let theta = 0.5 * s2.atan2(c2);
    let mut normal = [-theta.sin(), theta.cos()];
    if normal[0] * prefer[0] + normal[1] * prefer[1] < 0.0 {
        normal = [-normal[0], -normal[1]];
    }
    let mid = |[a, b]: &[Point2; 2]| [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
    let offset_of = |p: Point2| normal[0] * p[0] + normal[1] * p[1];
    let offset = segments
        .iter()
        .zip(&lengths)
        .map(|(s, w)| w * offset_of(mid(s)))
        .sum::<f64>()
        / total;
    let line = Line2 { normal, offset };
    let t_mean = segments
        .iter()
        .zip(&lengths)
        .map(|(s, w)| w * line.along(mid(s)))
        .sum::<f64>()
        / total;
    let n = segments
        .iter()
        .zip(&lengths)
        .filter(|(_, w)| **w > 0.0)
        .count();
    let (mut sa, mut sr) = (0.0, 0.0);
    for ([a, b], w) in segments.iter().zip(&lengths) {
        let d = [b[0] - a[0], b[1] - a[1]];
        // The segment's angle from the fitted direction, folded to +-90 degrees.
        let t = line.tangent();
        let mut da = (t[0] * d[1] - t[1] * d[0]).atan2(t[0] * d[0] + t[1] * d[1]);
        if da > std::f64::consts::FRAC_PI_2 {
            da -= std::f64::consts::PI;
        } else if da < -std::f64::consts::FRAC_PI_2 {
            da += std::f64::consts::PI;
        }
        sa += w * da * da;
        sr += w * (offset_of(mid(&[*a, *b])) - offset).powi(2);
    }
    let dof = if n > 1 { (n - 1) as f64 } else { f64::INFINITY };
    let var_a = sa / (total * dof);
    let var_r = sr / (total * dof) + t_mean * t_mean * var_a;
    let cov = t_mean * var_a;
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

    #[test]
    fn covariance_off_centre_by_hand() {
        // The same residuals at x = 1, 2, 3 on y = 0 (normal (0, 1), tangent
        // (-1, 0): t = -1, -2, -3, t_mean = -2). var_a = 3 e^2 as before;
        // var_r = 2 e^2 + 4 * 3 e^2 = 14 e^2; cov = t_mean var_a = -6 e^2 (a
        // line tilted up to the right, y = rho + d_alpha x, crosses x = 0 lower:
        // alpha and rho anticorrelate, as 40,000 noisy fits of these points did).
        let e = 0.01;
        let pts = [[1.0, e], [2.0, -2.0 * e], [3.0, e]];
        let f = fit_line(&pts, [0.0, 1.0]).unwrap();
        assert!((f.covariance[0][0] - 3.0 * e * e).abs() < 1e-9);
        assert!((f.covariance[1][1] - 14.0 * e * e).abs() < 1e-9);
        assert!((f.covariance[0][1] + 6.0 * e * e).abs() < 1e-9);
    }

    #[test]
    fn segments_shifted_apart_keep_their_direction() {
        // Two horizontal 10 cm segments 20 cm apart, one 2 cm higher: the end
        // point fit tilts (x at -0.2, -0.1, 0.1, 0.2 about 4, y at -/+0.01:
        // slope 0.006 / 0.1, atan(0.06) = 3.4 deg); the segment fit stays
        // horizontal at the mean offset y = 4.01.
        let segs = [[[3.8, 4.0], [3.9, 4.0]], [[4.1, 4.02], [4.2, 4.02]]];
        let ends: Vec<Point2> = segs.iter().flatten().copied().collect();
        let tilted = fit_line(&ends, [0.0, 1.0]).unwrap();
        let tilt = (tilted.alpha() - std::f64::consts::FRAC_PI_2)
            .abs()
            .to_degrees();
        assert!((tilt - 0.06f64.atan().to_degrees()).abs() < 0.05, "{tilt}");
        let f = fit_segments(&segs, [0.0, 1.0]).unwrap();
        assert!((f.alpha() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((f.rho() - 4.01).abs() < 1e-12);
        // Same angle: no angle variance; offsets 4.00 and 4.02 about 4.01 with
        // equal weights and n - 1 = 1: var(rho) = 0.01^2.
        assert!(f.covariance[0][0].abs() < 1e-18);
        assert!((f.covariance[1][1] - 1e-4).abs() < 1e-12);
    }

    #[test]
    fn segment_directions_are_length_weighted_and_axial() {
        // A 30 cm segment at +1 deg and a 10 cm one at -3 deg, the second drawn
        // backwards (direction 177 deg, the same line): mean (0.3 - 0.3) / 0.4 = 0 deg.
        let r = |deg: f64, len: f64, x: f64| -> [Point2; 2] {
            let (s, c) = deg.to_radians().sin_cos();
            [[x, 0.0], [x + len * c, len * s]]
        };
        let segs = [r(1.0, 0.3, 0.0), r(177.0, 0.1, 0.5)];
        let f = fit_segments(&segs, [0.0, 1.0]).unwrap();
        let tangent_deg = (-f.line.normal[0]).atan2(f.line.normal[1]).to_degrees();
        assert!(tangent_deg.abs() < 0.01, "{tangent_deg}");
        // var(alpha) = (0.3 * 1^2 + 0.1 * 3^2) deg^2 / (0.4 * 1) = 3 deg^2.
        let var_deg2 = f.covariance[0][0] * (180.0 / std::f64::consts::PI).powi(2);
        assert!((var_deg2 - 3.0).abs() < 0.01, "{var_deg2}");
        assert!(fit_segments(&[[[1.0, 1.0], [1.0, 1.0]]], [0.0, 1.0]).is_none());
    }
}
