//! Yang & Wang 2008, Sec. III-C (Eq. 9): registering the restored points
//! against the real scan gives the mirror line's uncertainty. The unknowns are
//! the line's own parameters: a phantom `q` restores to
//! `p(alpha, rho) = q - 2 (n . q - rho) n` with `n = (cos alpha, sin alpha)`, so
//! ICP here moves the mirror, not the scan. Gauss-Newton on the point-to-point
//! residuals `e = p - m` (m the nearest real return) gives the normal matrix
//! `H = sum J^T J`; the registration's covariance is `s^2 H^-1` with the residual
//! variance `s^2 = sum |e|^2 / (2N - 2)`.

use super::GapField;
use crate::detect::Line2;
use crate::geom::Point2;

/// The outcome of registering a gap's phantoms by moving the mirror line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineRegistration {
    /// The registered line.
    pub line: Line2,
    /// Covariance of (alpha, rho) from the registration (Eq. 9).
    pub covariance: [[f64; 2]; 2],
    /// Phantoms that found a real return within reach at the end.
    pub matched: usize,
    /// Root mean square residual at the end, metres.
    pub rms_m: f64,
}

/// `d p / d alpha` and `d p / d rho` for the phantom `q` restored across the
/// line with normal `n = (cos alpha, sin alpha)` and offset `rho`
/// (`dn = d n / d alpha = (-sin alpha, cos alpha)`).
fn jacobian(n: Point2, rho: f64, q: Point2) -> [[f64; 2]; 2] {
    let dn = [-n[1], n[0]];
    let nq = n[0] * q[0] + n[1] * q[1];
    let dnq = dn[0] * q[0] + dn[1] * q[1];
    // Columns: d/d alpha, d/d rho; rows: x, y.
    let da = [
        -2.0 * (dnq * n[0] + (nq - rho) * dn[0]),
        -2.0 * (dnq * n[1] + (nq - rho) * dn[1]),
    ];
    let dr = [2.0 * n[0], 2.0 * n[1]];
    [[da[0], dr[0]], [da[1], dr[1]]]
}

fn inverse(m: [[f64; 2]; 2]) -> Option<[[f64; 2]; 2]> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if !det.is_finite() || det.abs() < 1e-18 {
        return None;
    }
    Some([
        [m[1][1] / det, -m[0][1] / det],
        [-m[1][0] / det, m[0][0] / det],
    ])
}

/// Registers `phantoms` (the gap's returns with their beams, laser frame)
/// across `start` against `real` (the scan's returns without the gap's),
/// matching within `max_distance`, for at most `iterations` Gauss-Newton
/// steps. `None` when fewer than three phantoms match or the normal matrix is
/// singular (all matches on one point, say).
pub fn register_line(
    phantoms: &[(usize, Point2)],
    start: &Line2,
    real: &GapField,
    max_distance: f64,
    iterations: usize,
) -> Option<LineRegistration> {
    let mut alpha = start.normal[1].atan2(start.normal[0]);
    let mut rho = start.offset;
    let mut last: Option<([[f64; 2]; 2], usize, f64)> = None;
    for _ in 0..iterations.max(1) {
        let line = Line2 {
            normal: [alpha.cos(), alpha.sin()],
            offset: rho,
        };
        let (mut h, mut g, mut sum_e2, mut n) = ([[0.0; 2]; 2], [0.0; 2], 0.0, 0usize);
        for &(beam, q) in phantoms {
            let p = line.reflect(q);
            let Some((m, d2)) = real.nearest(beam, p, max_distance) else {
                continue;
            };
            let e = [p[0] - m[0], p[1] - m[1]];
            let j = jacobian(line.normal, rho, q);
            for a in 0..2 {
                for b in 0..2 {
                    h[a][b] += j[0][a] * j[0][b] + j[1][a] * j[1][b];
                }
                g[a] += j[0][a] * e[0] + j[1][a] * e[1];
            }
            sum_e2 += d2;
            n += 1;
        }
        if n < 3 {
            return None;
        }
        let h_inv = inverse(h)?;
        last = Some((h_inv, n, sum_e2));
        let step = [
            -(h_inv[0][0] * g[0] + h_inv[0][1] * g[1]),
            -(h_inv[1][0] * g[0] + h_inv[1][1] * g[1]),
        ];
        alpha += step[0];
        rho += step[1];
        if step[0].abs() < 1e-6 && step[1].abs() < 1e-6 {
            break;
        }
    }
    let (h_inv, n, sum_e2) = last?;
    let s2 = sum_e2 / (2 * n - 2) as f64;
    let line = Line2 {
        normal: [alpha.cos(), alpha.sin()],
        offset: rho,
    };
    Some(LineRegistration {
        line,
        covariance: [
            [s2 * h_inv[0][0], s2 * h_inv[0][1]],
            [s2 * h_inv[1][0], s2 * h_inv[1][1]],
        ],
        matched: n,
        rms_m: (sum_e2 / n as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::EveryPoint;

    /// Points numbered as beams 0, 1, ...
    fn beams(points: &[Point2]) -> Vec<(usize, Point2)> {
        points.iter().copied().enumerate().collect()
    }

    /// A real wall x = 1 (y from -1 to 1, every 1 cm) seen in a mirror x = 2:
    /// its phantoms lie on x = 3.
    fn wall_and_phantoms() -> (Vec<Point2>, Vec<Point2>) {
        let wall: Vec<Point2> = (-100..=100).map(|i| [1.0, i as f64 * 0.01]).collect();
        let phantoms: Vec<Point2> = (-50..=50).map(|i| [3.0, i as f64 * 0.02]).collect();
        (wall, phantoms)
    }

    #[test]
    fn a_misplaced_mirror_line_is_moved_onto_the_true_one() {
        let (wall, phantoms) = wall_and_phantoms();
        let grid = EveryPoint(&wall);
        // Start 0.1 m too near: restored points land at x = 0.8, 0.2 m off the wall.
        let start = Line2::through([1.9, 0.0], [1.0, 0.0]);
        let r = register_line(
            &beams(&phantoms),
            &start,
            &GapField::plain(&grid, 0..0),
            0.5,
            10,
        )
        .unwrap();
        assert!((r.line.offset - 2.0).abs() < 1e-6, "{:?}", r.line);
        assert!(r.line.normal[1].abs() < 1e-6);
        assert_eq!(r.matched, phantoms.len());
        // Exact data: the residuals vanish, and so does the covariance.
        assert!(r.rms_m < 1e-6 && r.covariance[1][1] < 1e-12);
    }

    #[test]
    fn the_covariance_is_the_residual_variance_over_the_normal_matrix_by_hand() {
        // Two phantoms at (3, +-1) and one at (3, 0), the real points 0.01 m in
        // front of and behind where they restore to across x = 2, so that the
        // mirror cannot move to explain them: e = (+0.01, 0), (-0.01, 0) at y = +-1 and
        // (0, 0) in the middle... the normal matrix at alpha = 0, rho = 2:
        // J = [[-2 (y n + 0), 2], ...] -> for q = (3, y): d p / d alpha = -2 (y, 1) and
        // d p / d rho = (2, 0).
        let phantoms = [[3.0, -1.0], [3.0, 0.0], [3.0, 1.0]];
        let real = [[1.01, -1.0], [1.0, 0.0], [0.99, 1.0]];
        let grid = EveryPoint(&real);
        let start = Line2::through([2.0, 0.0], [1.0, 0.0]);
        let r = register_line(
            &beams(&phantoms),
            &start,
            &GapField::plain(&grid, 0..0),
            0.5,
            1,
        )
        .unwrap();
        // H = sum J^T J: H_aa = sum 4 (y^2 + 1) = 4 (2 + 3) = 20, H_ar = sum -4 y = 0,
        // H_rr = 3 * 4 = 12. e: (-0.01, 0), (0, 0), (0.01, 0): s^2 = 2e-4 / 4 = 5e-5.
        let s2 = 2.0e-4 / 4.0;
        assert!(
            (r.covariance[0][0] - s2 / 20.0).abs() < 1e-12,
            "{:?}",
            r.covariance
        );
        assert!((r.covariance[1][1] - s2 / 12.0).abs() < 1e-12);
        assert!(r.covariance[0][1].abs() < 1e-12);
        // One step: the residuals tilt the mirror, not shift it. g_a = sum J_a . e
        // = -2 (-1 * -0.01 + 1 * 0.01) = -0.04 (the x parts: -2 y e_x): alpha moves by 0.04/20.
        let alpha = r.line.normal[1].atan2(r.line.normal[0]);
        assert!((alpha - 0.002).abs() < 1e-9, "{alpha}");
        assert!((r.line.offset - 2.0).abs() < 1e-9);
    }

    #[test]
    fn too_few_matches_give_no_registration() {
        let grid = EveryPoint(&[[1.0, 0.0]]);
        let start = Line2::through([2.0, 0.0], [1.0, 0.0]);
        let field = GapField::plain(&grid, 0..0);
        assert!(register_line(&beams(&[[3.0, 0.0], [9.0, 9.0]]), &start, &field, 0.5, 5).is_none());
    }
}
