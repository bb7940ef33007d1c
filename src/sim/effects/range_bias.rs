//! `range_bias`: every return is offset by a constant.

use serde::{Deserialize, Serialize};

use super::check;
use crate::sim::prediction::Prediction;

/// Constant range offset.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RangeBias {
    /// Offset added to every range, metres.
    pub bias_m: f64,
}

impl RangeBias {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            self.bias_m.is_finite() && self.bias_m.abs() < 10.0,
            "range_bias",
            "bias_m must be in -10..10",
        )
    }

    /// Shifts the expected range.
    pub fn predict(&self, p: &mut Prediction) {
        p.range += self.bias_m;
    }
}
