//! Zhu et al. 2024's thresholds, as the paper gives them.

use serde::{Deserialize, Serialize};

/// Parameters of the intensity + symmetry detector (Zhu et al. 2024, Sec. IV-V).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZhuParams {
    /// Intensity above which a beam is taken as a head-on mirror hit (8-bit scale; paper: 250).
    pub intensity_threshold: f32,
    /// Lower bound of the slope product `k_M k_c` of a symmetric pair (paper: -1.07, Eq. 6).
    pub k_min: f64,
    /// Upper bound of the slope product `k_M k_c` (paper: -0.93, Eq. 6).
    pub k_max: f64,
    /// Both points of a pair must lie farther than this from the mirror line, metres (paper: 0.08, Eq. 8).
    pub d_min: f64,
    /// Intersection points closer than this along the line belong to one cluster, metres (paper: 0.03).
    pub d_limit: f64,
    /// Not in the paper: intersection points also join a cluster when no farther
    /// apart than this many beam spacings (where the beams cross the line). The
    /// paper's d_limit assumes beams denser than 3 cm at the mirror; a 0.5-degree
    /// laser spaces them wider beyond 3.4 m head on, a 1-degree laser beyond 1.7 m.
    /// 1.5 joins neighbouring beams but not across a beam without a pair; 0 gives
    /// the paper's d_limit alone.
    pub d_limit_beams: f64,
    /// Not in the paper: the two points of a pair must be equally far from the
    /// line within this, metres (a reflection is exactly as far behind the mirror
    /// as its source is in front). Pairs of real objects that merely line up
    /// across the mirror line, such as desks placed symmetrically about the room
    /// rather than about the mirror, fail it. `inf` gives the paper's three conditions.
    pub max_distance_mismatch: f64,
    /// Same-line test for merging: largest offset difference, metres (paper: eps_length 0.15, Eq. 13-16).
    pub eps_length: f64,
    /// Same-line test for merging: largest angle difference, degrees (paper: eps_angle 2, Eq. 13-16).
    pub eps_angle_deg: f64,
    /// Not in the paper: merged mirrors are refitted from their segments'
    /// directions and offsets instead of by Eq. 17's least squares over the end
    /// points, which range noise tilts on short mirrors (1 cm over 20 cm: 3 deg,
    /// more than eps_angle, so the mirror splits). `false` gives the paper's fit.
    pub fit_segment_directions: bool,
}

impl Default for ZhuParams {
    fn default() -> Self {
        Self {
            intensity_threshold: 250.0,
            k_min: -1.07,
            k_max: -0.93,
            d_min: 0.08,
            d_limit: 0.03,
            d_limit_beams: 1.5,
            max_distance_mismatch: 0.1,
            eps_length: 0.15,
            eps_angle_deg: 2.0,
            fit_segment_directions: true,
        }
    }
}

impl ZhuParams {
    /// Checks every field; the message names the field and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        let bad = |what: &str| Err(format!("zhu.{what}"));
        if !(0.0..=255.0).contains(&self.intensity_threshold) {
            return bad("intensity_threshold must be in 0..255");
        }
        if !(self.k_min < -1.0 && self.k_max > -1.0 && self.k_min > -2.0 && self.k_max < -0.5) {
            return bad("k_min and k_max must bracket -1 (k_min in -2..-1, k_max in -1..-0.5)");
        }
        if !(self.d_min >= 0.0 && self.d_min < 5.0) {
            return bad("d_min must be in 0..5 m");
        }
        if !(self.d_limit > 0.0 && self.d_limit < 1.0) {
            return bad("d_limit must be in (0, 1) m");
        }
        if !(0.0..=10.0).contains(&self.d_limit_beams) {
            return bad("d_limit_beams must be in 0..10 beam spacings");
        }
        if self.max_distance_mismatch.is_nan() || self.max_distance_mismatch <= 0.0 {
            return bad("max_distance_mismatch must be > 0 m (inf to disable)");
        }
        if !(self.eps_length > 0.0 && self.eps_length < 5.0) {
            return bad("eps_length must be in (0, 5) m");
        }
        if !(self.eps_angle_deg > 0.0 && self.eps_angle_deg < 45.0) {
            return bad("eps_angle_deg must be in (0, 45) deg");
        }
        Ok(())
    }

    /// The pair test of Eq. 6 as bounds on the angle `eps` between the pair's
    /// direction and the mirror normal (radians, `(lo, hi)`).
    ///
    /// The paper writes lines as `y = k x + b` and asks
    /// `k_min < k_M k_c < k_max` for the pair's line (slope `k_M`) and the mirror
    /// line (`k_c`). Slopes are singular for vertical lines and their product
    /// depends on the lines' orientation, not only on the angle between them.
    /// We evaluate the paper's product in the frame where the mirror line lies at
    /// 45 degrees (`k_c = 1`): there a pair turned by `eps` from the normal has
    /// `k_M k_c = tan(135 deg + eps) = -tan(45 deg - eps)`, so the condition becomes
    /// `45 deg - atan(-k_min) < eps < 45 deg - atan(-k_max)`: about -1.94 to +2.08
    /// degrees for the paper's values. It is the paper's test exactly for a 45-degree
    /// mirror, the same for every orientation, and never divides by zero.
    pub fn pair_angle_bounds(&self) -> (f64, f64) {
        let q = std::f64::consts::FRAC_PI_4;
        (q - (-self.k_min).atan(), q - (-self.k_max).atan())
    }

    /// The tangents of [`Self::pair_angle_bounds`], as the pair test uses them.
    pub fn pair_tan_bounds(&self) -> (f64, f64) {
        let (lo, hi) = self.pair_angle_bounds();
        (lo.tan(), hi.tan())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_bounds_match_the_slope_product_at_45_degrees() {
        let p = ZhuParams::default();
        let (lo, hi) = p.pair_angle_bounds();
        assert!(
            (lo.to_degrees() + 1.936).abs() < 1e-3,
            "{}",
            lo.to_degrees()
        );
        assert!(
            (hi.to_degrees() - 2.077).abs() < 1e-3,
            "{}",
            hi.to_degrees()
        );
        // Directly with slopes: mirror line at 45 deg (k_c = 1), pair at 135 deg + eps.
        for eps in [lo, hi] {
            let k_m = (135f64.to_radians() + eps).tan();
            let product = k_m * 1.0;
            assert!(
                (product - p.k_min).abs() < 1e-9 || (product - p.k_max).abs() < 1e-9,
                "{product}"
            );
        }
    }

    #[test]
    fn validation_names_the_field() {
        let p = ZhuParams {
            k_min: -0.9,
            ..Default::default()
        };
        assert!(p.validate().unwrap_err().contains("k_min"));
        assert!(ZhuParams::default().validate().is_ok());
    }
}
