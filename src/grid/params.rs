//! How scans become occupancy: the inverse sensor model's log-odds, the
//! clamps, the cell size, what a beam without a return says.

use serde::{Deserialize, Serialize};

use crate::record::Scan;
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
    /// Lower clamp of a cell's log-odds (-4: p = 0.018), so a cell can still
    /// turn occupied; below Yang & Wang's kappa_l = 0.05 (-2.94), which the
    /// fusion needs the laser map to reach.
    pub min_log_odds: f32,
    /// Upper clamp of a cell's log-odds (4: p = 0.982), so a cell can still
    /// turn free; above kappa_s = 0.95 (2.94), which the sonar map must reach.
    pub max_log_odds: f32,
    /// A cell at or above this probability is occupied (map_server's occupied_thresh).
    pub occupied_probability: f64,
    /// A cell at or below this probability is free (map_server's free_thresh).
    pub free_probability: f64,
    /// A beam without a return clears this far along it, metres (0: it says nothing).
    pub no_return_free_m: f64,
    /// Log-odds added to a cell on a sonar echo's arc.
    pub sonar_hit_log_odds: f32,
    /// Log-odds added to a cell inside a sonar cone before its echo (weaker
    /// than the laser's: the cone is wide and the sound may slip past an edge).
    pub sonar_miss_log_odds: f32,
    /// Thickness of a sonar echo's arc, metres.
    pub sonar_arc_m: f64,
    /// Room around the poses and hits, metres.
    pub margin_m: f64,
    /// Largest grid accepted, cells (a corrupt pose far away must not allocate gigabytes).
    pub max_cells: usize,
    /// Returns farther than this are mapped as no return, metres, as ranges
    /// above the sensor's `range_max` are: a sensor that reports `range_max`
    /// = inf, and one corrupt range (1e30 m) would otherwise span the grid
    /// past `max_cells`. The default is beyond any 2D laser's reach.
    pub max_range_m: f64,
}

impl Default for GridParams {
    fn default() -> Self {
        Self {
            resolution_m: 0.05,
            hit_log_odds: 0.85,
            miss_log_odds: -0.4,
            min_log_odds: -4.0,
            max_log_odds: 4.0,
            occupied_probability: 0.65,
            free_probability: 0.196,
            no_return_free_m: 0.0,
            sonar_hit_log_odds: 0.85,
            sonar_miss_log_odds: -0.2,
            sonar_arc_m: 0.1,
            margin_m: 1.0,
            max_cells: 1 << 26,
            max_range_m: 100.0,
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
            self.max_range_m >= 1.0 && self.max_range_m <= 10_000.0,
            "max_range_m must be in 1..10000 m",
        )?;
        check(
            self.sonar_hit_log_odds > 0.0
                && self.sonar_hit_log_odds < 20.0
                && self.sonar_miss_log_odds < 0.0
                && self.sonar_miss_log_odds > -20.0,
            "sonar_hit_log_odds must be in (0, 20) and sonar_miss_log_odds in (-20, 0)",
        )?;
        check(
            self.sonar_arc_m > 0.0 && self.sonar_arc_m <= 2.0,
            "sonar_arc_m must be in (0, 2] m",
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

impl GridParams {
    /// `scan` as the grid reads it: its returns beyond [`GridParams::max_range_m`]
    /// taken as no return (borrowed when none can be).
    pub fn within_reach<'a>(&self, scan: &'a Scan) -> std::borrow::Cow<'a, Scan> {
        let reach = self.max_range_m as f32;
        if scan.range_max <= reach || scan.range_max.is_nan() {
            return std::borrow::Cow::Borrowed(scan);
        }
        let mut capped = scan.clone();
        capped.range_max = reach;
        std::borrow::Cow::Owned(capped)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scan_is_read_within_the_maps_reach_by_hand() {
        let scan = |range_max: f32| Scan {
            range_min: 0.1,
            range_max,
            ranges: vec![2.0, 150.0, 1e30, f32::INFINITY],
            ..Default::default()
        };
        let params = GridParams::default();
        // A sensor's own limit under the reach: the scan itself, borrowed.
        let own = scan(30.0);
        assert!(matches!(
            params.within_reach(&own),
            std::borrow::Cow::Borrowed(_)
        ));
        // range_max = inf: everything past 100 m is no return, the rest kept.
        let wide = scan(f32::INFINITY);
        let read = params.within_reach(&wide);
        let returns: Vec<bool> = (0..4).map(|k| read.is_return(k)).collect();
        assert_eq!(returns, [true, false, false, false]);
        assert_eq!(read.ranges, wide.ranges);
        // A reach of 200 m keeps the 150 m return.
        let far = GridParams {
            max_range_m: 200.0,
            ..GridParams::default()
        };
        assert!(far.within_reach(&wide).is_return(1));
        // Out of its range, the reach is refused by name.
        let bad = GridParams {
            max_range_m: 0.5,
            ..GridParams::default()
        };
        assert!(bad.validate().unwrap_err().contains("max_range_m"));
    }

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
