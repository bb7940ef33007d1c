//! One-dimensional maximisation for the parameter fits: a grid over the
//! whole range (the likelihood of a parameter such as a mount yaw has many
//! local maxima far from the truth), then golden-section search in the best
//! grid cell.

/// Maximises `f` over `[lo, hi]`: `steps` grid cells, then golden-section
/// search to `tol` in the cells beside the best grid point. Returns the
/// argument and the value.
pub fn grid_then_golden(
    f: &mut dyn FnMut(f64) -> f64,
    lo: f64,
    hi: f64,
    steps: usize,
    tol: f64,
) -> (f64, f64) {
    let steps = steps.max(1);
    let h = (hi - lo) / steps as f64;
    let (mut best_x, mut best_f) = (lo, f64::NEG_INFINITY);
    for k in 0..=steps {
        let x = lo + h * k as f64;
        let v = f(x);
        if v > best_f {
            (best_x, best_f) = (x, v);
        }
    }
    let (a, b) = ((best_x - h).max(lo), (best_x + h).min(hi));
    let (x, v) = golden(f, a, b, tol);
    if v > best_f { (x, v) } else { (best_x, best_f) }
}

/// Golden-section search for a maximum of `f` on `[a, b]`, to width `tol`.
pub fn golden(f: &mut dyn FnMut(f64) -> f64, mut a: f64, mut b: f64, tol: f64) -> (f64, f64) {
    let r = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while (b - a).abs() > tol {
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - r * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + r * (b - a);
            fd = f(d);
        }
    }
    if fc >= fd { (c, fc) } else { (d, fd) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_global_maximum_among_local_ones() {
        // Local maxima every 1.0 (cos), the global one at x = 2.3 (the envelope).
        let mut f = |x: f64| (std::f64::consts::TAU * (x - 2.3)).cos() - 0.1 * (x - 2.3).powi(2);
        let (x, v) = grid_then_golden(&mut f, -5.0, 5.0, 40, 1e-6);
        assert!((x - 2.3).abs() < 1e-5, "{x}");
        assert!((v - 1.0).abs() < 1e-9);
        // A maximum at the edge of the range.
        let mut g = |x: f64| -x;
        let (x, _) = grid_then_golden(&mut g, 0.0, 1.0, 10, 1e-6);
        assert!(x.abs() < 1e-5, "{x}");
    }
}
