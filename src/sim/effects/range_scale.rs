//! `range_scale`: every return is scaled.

use serde::{Deserialize, Serialize};

use super::check;
use crate::sim::prediction::Prediction;

/// Proportional range error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RangeScale {
    /// Factor on every range.
    pub scale: f64,
}

impl Default for RangeScale {
    fn default() -> Self {
        Self { scale: 1.0 }
    }
}

impl RangeScale {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            crate::record::RANGE_SCALES.contains(&self.scale),
            "range_scale",
            "scale must be in 0.5..2",
        )
    }

    /// Scales the expected range.
    pub fn predict(&self, p: &mut Prediction) {
        p.range *= self.scale;
    }
}
