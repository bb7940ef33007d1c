//! The 2-sigma uncertainty of a tracked mirror, for drawing.
//!
//! In (alpha, rho) the k-sigma region is the ellipse `x^T P^-1 x <= k^2`; for a
//! 2-D Gaussian it holds `1 - exp(-k^2 / 2)` of the mass (86.5% for k = 2). It
//! is drawn from the eigen-decomposition `P = V diag(l1, l2) V^T` as
//! `mean + k V diag(sqrt l1, sqrt l2) (cos t, sin t)`.
//!
//! In the map, a line perturbed by (d alpha, d rho) passes the point at
//! tangent position `s` of the mean line at a perpendicular offset
//! `d rho - s d alpha` (the normal turns by d alpha about the foot of the
//! perpendicular from the origin). Over the lines of the k-sigma ellipse the
//! largest offset at `s` is `k sqrt(v^T P v)` with `v = (-s, 1)`: the band
//! between `+-` that offset along the mirror's extent is the envelope of the
//! 2-sigma lines, the region drawn over the mirror (narrowest where the
//! (alpha, rho) correlation puts the line's pivot).

use nalgebra::{Matrix2, SymmetricEigen, Vector2};

use super::map_frame::MapLine;
use crate::geom::Point2;

/// `n` points of the `k`-sigma ellipse of `cov` about `mean`.
pub fn ellipse(mean: [f64; 2], cov: &Matrix2<f64>, k: f64, n: usize) -> Vec<[f64; 2]> {
    let eig = SymmetricEigen::new(*cov);
    let v = eig.eigenvectors;
    let l = eig.eigenvalues.map(|x| x.max(0.0).sqrt());
    (0..n)
        .map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            let u = v * Vector2::new(k * l[0] * t.cos(), k * l[1] * t.sin());
            [mean[0] + u[0], mean[1] + u[1]]
        })
        .collect()
}

/// Half-width of the `k`-sigma band of `line` at tangent position `s`.
pub fn band_half_width(line: &MapLine, s: f64, k: f64) -> f64 {
    let v = Vector2::new(-s, 1.0);
    k * (v.transpose() * line.covariance * v)[(0, 0)]
        .max(0.0)
        .sqrt()
}

/// The outline of the `k`-sigma band of `line` over `ends` (map frame), `n`
/// samples per side, as a closed loop.
pub fn band_outline(line: &MapLine, ends: [Point2; 2], k: f64, n: usize) -> Vec<Point2> {
    let l = line.line();
    let (a, b) = (l.along(ends[0]), l.along(ends[1]));
    let n = n.max(2);
    let at = |i: usize| a + (b - a) * i as f64 / (n - 1) as f64;
    let offset = |s: f64, d: f64| {
        let p = l.point_at(s);
        [p[0] + d * l.normal[0], p[1] + d * l.normal[1]]
    };
    let mut out: Vec<Point2> = (0..n)
        .map(|i| offset(at(i), band_half_width(line, at(i), k)))
        .collect();
    out.extend(
        (0..n)
            .rev()
            .map(|i| offset(at(i), -band_half_width(line, at(i), k))),
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
        let mut c = false;
        let n = poly.len();
        for i in 0..n {
            let (a, b) = (poly[i], poly[(i + n - 1) % n]);
            if (a[1] > p[1]) != (b[1] > p[1])
                && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]
            {
                c = !c;
            }
        }
        c
    }

    /// A correlated covariance: 2 deg and 5 cm, correlation -0.6.
    fn track() -> MapLine {
        let (sa, sr, r) = (2f64.to_radians(), 0.05, -0.6);
        MapLine {
            alpha: 0.4,
            rho: 3.0,
            covariance: Matrix2::new(sa * sa, r * sa * sr, r * sa * sr, sr * sr),
        }
    }

    fn samples(t: &MapLine, n: usize) -> Vec<[f64; 2]> {
        let chol = t.covariance.cholesky().unwrap().l();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        (0..n)
            .map(|_| {
                let z = Vector2::new(
                    StandardNormal.sample(&mut rng),
                    StandardNormal.sample(&mut rng),
                );
                let d = chol * z;
                [t.alpha + d[0], t.rho + d[1]]
            })
            .collect()
    }

    #[test]
    fn the_drawn_two_sigma_ellipse_holds_86_5_percent_of_sampled_lines() {
        let t = track();
        let poly = ellipse([t.alpha, t.rho], &t.covariance, 2.0, 256);
        let s = samples(&t, 20_000);
        let held = s.iter().filter(|p| inside(&poly, **p)).count() as f64 / s.len() as f64;
        // 1 - exp(-2) = 0.8647; 20,000 samples: standard error 0.0024.
        assert!((held - 0.8647).abs() < 0.01, "{held}");
        // The 1-sigma ellipse holds 1 - exp(-1/2) = 39.3%.
        let one = ellipse([t.alpha, t.rho], &t.covariance, 1.0, 256);
        let held1 = s.iter().filter(|p| inside(&one, **p)).count() as f64 / s.len() as f64;
        assert!((held1 - 0.3935).abs() < 0.015, "{held1}");
    }

    #[test]
    fn lines_inside_the_ellipse_stay_inside_the_band_over_the_mirror() {
        let t = track();
        let l = t.line();
        let ends = [l.point_at(-0.5), l.point_at(1.0)];
        let inv = t.covariance.try_inverse().unwrap();
        for p in samples(&t, 5_000) {
            let d = Vector2::new(p[0] - t.alpha, p[1] - t.rho);
            if (d.transpose() * inv * d)[(0, 0)] > 4.0 {
                continue;
            }
            // The sampled line's offset at s, to first order d rho - s d alpha, and exactly.
            for s in [-0.5, 0.0, 0.25, 1.0] {
                let q = l.point_at(s);
                let m = MapLine {
                    alpha: p[0],
                    rho: p[1],
                    covariance: t.covariance,
                };
                let w = band_half_width(&t, s, 2.0);
                // To first order (the EKF's linearisation) the band is the envelope...
                let linear = (p[1] - t.rho) - s * (p[0] - t.alpha);
                assert!(linear.abs() <= w + 1e-12, "s {s}: {linear} > {w}");
                // ... and exactly it holds up to the second-order term rho d alpha^2 / 2.
                let exact = -m.line().distance(q);
                let second = t.rho * (p[0] - t.alpha).powi(2) / 2.0 + 1e-9;
                assert!(exact.abs() <= w + second * 1.5, "s {s}: {exact} > {w}");
            }
        }
        // The outline: n points along each side.
        assert_eq!(band_outline(&t, ends, 2.0, 10).len(), 20);
    }
}
