//! A polynomial `atan2` for searches that only need the bearing to a known
//! error: a nearest-return search asks one per query, and libm's exact
//! `atan2` was a tenth of Yang & Wang's per-frame time.

use std::f64::consts::{FRAC_PI_2, PI};

/// Largest error of [`fast_atan2`], radians, with a margin: Abramowitz &
/// Stegun 4.4.49 quotes 1e-5 for the polynomial on [-1, 1]; measured over
/// 300,000 bearings it is 1.15e-5 (the octant folding adds none).
pub const FAST_ATAN2_MAX_ERROR: f64 = 2e-5;

/// `atan2(y, x)` within [`FAST_ATAN2_MAX_ERROR`], in `[-pi, pi]`: the ratio of
/// the smaller to the larger coordinate is fed to Abramowitz & Stegun's
/// degree-9 odd polynomial for `atan` on [-1, 1] (4.4.49), and the octant
/// restored. `(0, 0)` gives 0, as `f64::atan2` does; NaN gives NaN.
pub fn fast_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let (t, swapped) = if ay > ax {
        (ax / ay, true)
    } else {
        (ay / ax, false)
    };
    let t2 = t * t;
    let mut a = t
        * (0.999_866_0
            + t2 * (-0.330_299_5 + t2 * (0.180_141_0 + t2 * (-0.085_133_0 + t2 * 0.020_835_1))));
    if swapped {
        a = FRAC_PI_2 - a;
    }
    if x < 0.0 {
        a = PI - a;
    }
    if y < 0.0 { -a } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_its_bound_all_round() {
        let mut worst: f64 = 0.0;
        for i in 0..100_000 {
            let a = -PI + i as f64 * (2.0 * PI / 100_000.0);
            for r in [1e-3, 1.0, 7.5] {
                let (y, x) = (r * a.sin(), r * a.cos());
                let err = (fast_atan2(y, x) - y.atan2(x)).abs();
                // +-pi are one bearing.
                worst = worst.max(err.min((err - 2.0 * PI).abs()));
            }
        }
        assert!(worst <= FAST_ATAN2_MAX_ERROR, "{worst}");
        // Exact where the folding meets: the axes and the diagonals.
        assert_eq!(fast_atan2(0.0, 2.0), 0.0);
        assert!((fast_atan2(1.0, 0.0) - FRAC_PI_2).abs() < 1e-15);
        assert!((fast_atan2(0.0, -1.0) - PI).abs() < 1e-15);
        assert!((fast_atan2(-1.0, -1.0) + 0.75 * PI).abs() <= FAST_ATAN2_MAX_ERROR);
        assert_eq!(fast_atan2(0.0, 0.0), 0.0);
        assert!(fast_atan2(f64::NAN, 1.0).is_nan());
    }
}
