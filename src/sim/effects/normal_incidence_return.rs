//! `normal_incidence_return`: near-normal incidence returns the surface itself
//! (a mirror saturates, a pane returns a bright but unsaturated echo).

use serde::{Deserialize, Serialize};

use super::check;
use crate::sim::beam_trace::{BeamTrace, Outcome};
use crate::sim::prediction::{IntensityPrediction, Prediction};

/// Lowest saturated mirror intensity (the spec's ">= 251").
pub const MIRROR_INTENSITY: (f64, f64) = (251.0, 255.0);
/// Intensity range of a pane met head on.
pub const GLASS_INTENSITY: (f64, f64) = (200.0, 240.0);

/// Near-normal returns of mirrors and glass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NormalIncidenceReturn {
    /// Incidence below this on a mirror returns its own range, saturated (degrees).
    pub mirror_window_deg: f64,
    /// Incidence below this on glass returns its own range, intensity 200-240 (degrees).
    pub glass_window_deg: f64,
}

impl Default for NormalIncidenceReturn {
    fn default() -> Self {
        Self {
            mirror_window_deg: 1.5,
            glass_window_deg: 3.0,
        }
    }
}

impl NormalIncidenceReturn {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        let ok = |w: f64| (0.0..90.0).contains(&w);
        check(
            ok(self.mirror_window_deg),
            "normal_incidence_return",
            "mirror_window_deg must be in 0..90",
        )?;
        check(
            ok(self.glass_window_deg),
            "normal_incidence_return",
            "glass_window_deg must be in 0..90",
        )
    }

    /// The intensity of a surface returned at normal incidence.
    pub fn predict(&self, trace: &BeamTrace, p: &mut Prediction) {
        let (lo, hi) = match trace.outcome {
            Outcome::MirrorNormal => MIRROR_INTENSITY,
            Outcome::GlassNormal => GLASS_INTENSITY,
            _ => return,
        };
        p.intensity = IntensityPrediction::Uniform { lo, hi };
    }
}
