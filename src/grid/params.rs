//! How scans become occupancy: the inverse sensor model's log-odds, the
//! clamps, the cell size, what a beam without a return says.

use serde::{Deserialize, Serialize};

use crate::validate::require;

/// Occupancy grid parameters (log-odds as in Thrun et al., Probabilistic
/// Robotics, Sec. 9.2; thresholds as ROS map_server reads them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GridParams {
    /// Cell side, metres.
    pub resolution_m: f64,
    /// Log-odds added to the cell a beam ends in (0.85: p = 0.7 per hit).
    pub hit_log_odds: f32,
    /// Log-odds added to every cell a beam passes before its end (-0.4: p = 0.4 per pass).
    pub miss_log_odds: f32,
    /// Lower clamp of a cell's log-odds (-2: p = 0.12), so a cell can still turn occupied.
    pub min_log_odds: f32,
    /// Upper clamp of a cell's log-odds (3.5: p = 0.97), so a cell can still turn free.
    pub max_log_odds: f32,
    /// A cell at or above this probability is occupied (map_server's occupied_thresh).
    pub occupied_probability: f64,
    /// A cell at or below this probability is free (map_server's free_thresh).
    pub free_probability: f64,
    /// A beam without a return clears this far along it, metres (0: it says nothing).
    pub no_return_free_m: f64,
    /// Room around the poses and hits, metres.
    pub margin_m: f64,
    /// Largest grid accepted, cells (a corrupt pose far away must not allocate gigabytes).
    pub max_cells: usize,
}

impl Default for GridParams {
    fn default() -> Self {
        Self {
            resolution_m: 0.05,
            hit_log_odds: 0.85,
            miss_log_odds: -0.4,
            min_log_odds: -2.0,
            max_log_odds: 3.5,
            occupied_probability: 0.65,
            free_probability: 0.196,
            no_return_free_m: 0.0,
            margin_m: 1.0,
            max_cells: 1 << 26,
        }
    }
}

impl GridParams {
    /// Checks every field; the message names the field and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        let check = |ok: bool, what: &str| require(ok, "grid", what);
        check(
            self.resolution_m > 0.005 && self.resolution_m <= 5.0,
            "resolution_m must be in (0.005, 5] m",
        )?;
        check(
            self.hit_log_odds > 0.0 && self.hit_log_odds < 20.0,
            "hit_log_odds must be in (0, 20)",
        )?;
        check(
            self.miss_log_odds < 0.0 && self.miss_log_odds > -20.0,
            "miss_log_odds must be in (-20, 0)",
        )?;
        check(
            self.min_log_odds < 0.0
                && self.max_log_odds > 0.0
                && self.max_log_odds < 50.0
                && self.min_log_odds > -50.0,
            "min_log_odds must be in (-50, 0) and max_log_odds in (0, 50)",
        )?;
        check(
            self.free_probability > 0.0
                && self.free_probability < 0.5
                && self.occupied_probability > 0.5
                && self.occupied_probability < 1.0,
            "free_probability must be in (0, 0.5) and occupied_probability in (0.5, 1)",
        )?;
        check(
            self.no_return_free_m >= 0.0 && self.no_return_free_m <= 100.0,
            "no_return_free_m must be in 0..100 m",
        )?;
        check(
            self.margin_m >= 0.0 && self.margin_m <= 100.0,
            "margin_m must be in 0..100 m",
        )?;
        check(
            self.max_cells >= 1 && self.max_cells <= 1 << 30,
            "max_cells must be in 1..2^30",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_pass_and_bad_values_are_named() {
        assert_eq!(GridParams::default().validate(), Ok(()));
        let bad = GridParams {
            resolution_m: 0.0,
            ..GridParams::default()
        };
        assert!(bad.validate().unwrap_err().contains("resolution_m"));
        let bad = GridParams {
            miss_log_odds: 0.3,
            ..GridParams::default()
        };
        assert!(bad.validate().unwrap_err().contains("miss_log_odds"));
        let bad = GridParams {
            occupied_probability: f64::NAN,
            ..GridParams::default()
        };
        assert!(bad.validate().unwrap_err().contains("occupied_probability"));
    }
}
