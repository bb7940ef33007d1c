//! `range_noise`: Gaussian range noise, sigma = sigma0_m + sigma1 * range.

use serde::{Deserialize, Serialize};

use super::check;
use crate::sim::prediction::Prediction;

/// Gaussian range noise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RangeNoise {
    /// Constant part of sigma, metres.
    pub sigma0_m: f64,
    /// Part of sigma proportional to the range (metres per metre).
    pub sigma1: f64,
}

impl Default for RangeNoise {
    fn default() -> Self {
        Self {
            sigma0_m: 0.01,
            sigma1: 0.0,
        }
    }
}

impl RangeNoise {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            self.sigma0_m >= 0.0 && self.sigma0_m.is_finite(),
            "range_noise",
            "sigma0_m must be >= 0",
        )?;
        check(
            self.sigma1 >= 0.0 && self.sigma1.is_finite(),
            "range_noise",
            "sigma1 must be >= 0",
        )
    }

    /// Sets the range spread.
    pub fn predict(&self, p: &mut Prediction) {
        p.range_sigma = self.sigma0_m + self.sigma1 * p.range;
    }
}
