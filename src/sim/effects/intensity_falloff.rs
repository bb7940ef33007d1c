//! `intensity_falloff`: diffuse returns have
//! `I = i0 * reflectivity * cos(incidence) * exp(-beta_per_m * path)`, times the
//! attenuation of every bounce and pane, plus N(0, 2) noise, clipped to 0..255.

use serde::{Deserialize, Serialize};

use super::check;
use crate::sim::beam_trace::{BeamTrace, Outcome};
use crate::sim::prediction::{IntensityPrediction, Prediction};

/// Intensity noise standard deviation (the spec's N(0, 2)).
pub const INTENSITY_SIGMA: f64 = 2.0;

/// Intensity of diffuse returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntensityFalloff {
    /// Intensity of a perfect reflector head on at zero range.
    pub i0: f64,
    /// Extinction per metre of path.
    pub beta_per_m: f64,
}

impl Default for IntensityFalloff {
    fn default() -> Self {
        Self {
            i0: 230.0,
            beta_per_m: 0.08,
        }
    }
}

impl IntensityFalloff {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            self.i0 >= 0.0 && self.i0.is_finite(),
            "intensity_falloff",
            "i0 must be >= 0",
        )?;
        check(
            self.beta_per_m >= 0.0 && self.beta_per_m.is_finite(),
            "intensity_falloff",
            "beta_per_m must be >= 0",
        )
    }

    /// Sets the intensity of a diffuse return.
    pub fn predict(&self, trace: &BeamTrace, p: &mut Prediction) {
        if trace.outcome != Outcome::Diffuse {
            return;
        }
        let mean = self.i0
            * trace.reflectivity
            * trace.last_incidence().cos()
            * (-self.beta_per_m * trace.path).exp()
            * trace.attenuation;
        p.intensity = IntensityPrediction::Normal {
            mean,
            sigma: INTENSITY_SIGMA,
        };
    }
}
