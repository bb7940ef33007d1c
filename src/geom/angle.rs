//! Angle helpers.

use std::f64::consts::{PI, TAU};

/// Wraps an angle in radians into `(-pi, pi]`.
pub fn normalize_angle(a: f64) -> f64 {
    let mut r = a.rem_euclid(TAU);
    if r > PI {
        r -= TAU;
    }
    r
}

/// The signed difference `to - from` along the shorter way round, in `(-pi, pi]`.
pub fn shortest_arc(from: f64, to: f64) -> f64 {
    normalize_angle(to - from)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_into_half_open_interval() {
        assert!((normalize_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(-PI) - PI).abs() < 1e-12);
        assert!((normalize_angle(0.5) - 0.5).abs() < 1e-12);
        assert!((normalize_angle(-0.5 - TAU) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn shortest_arc_crosses_pi() {
        // From 170 deg to -170 deg is +20 deg, not -340 deg.
        let d = shortest_arc(170f64.to_radians(), (-170f64).to_radians());
        assert!((d - 20f64.to_radians()).abs() < 1e-12);
    }
}
