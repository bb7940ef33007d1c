//! `low_reflectivity_dropout`: dark surfaces return nothing beyond a range.

use serde::{Deserialize, Serialize};

use super::check;
use crate::record::Material;
use crate::sim::beam_trace::{BeamTrace, Outcome};
use crate::sim::prediction::Prediction;

/// Dark surfaces out of reach.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LowReflectivityDropout {
    /// Longest range at which a dark surface still returns, metres.
    pub max_range_dark_m: f64,
}

impl Default for LowReflectivityDropout {
    fn default() -> Self {
        Self {
            max_range_dark_m: 4.0,
        }
    }
}

impl LowReflectivityDropout {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            self.max_range_dark_m > 0.0 && self.max_range_dark_m.is_finite(),
            "low_reflectivity_dropout",
            "max_range_dark_m must be > 0",
        )
    }

    /// No return from dark surfaces beyond the range.
    pub fn predict(&self, trace: &BeamTrace, p: &mut Prediction) {
        let dark = trace.last.is_some_and(|h| h.material == Material::Dark);
        if trace.outcome == Outcome::Diffuse && dark && trace.path > self.max_range_dark_m {
            p.p_return = 0.0;
        }
    }
}
