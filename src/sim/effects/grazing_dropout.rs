//! `grazing_dropout`: returns from diffuse surfaces are lost more and more often
//! as incidence grows past an onset angle (linearly, all lost at `full_deg`).

use serde::{Deserialize, Serialize};

use super::check;
use crate::record::Material;
use crate::sim::beam_trace::{BeamTrace, Outcome};
use crate::sim::prediction::Prediction;

/// Loss of grazing returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GrazingDropout {
    /// Incidence where losses start, degrees.
    pub onset_deg: f64,
    /// Incidence where every return is lost, degrees.
    pub full_deg: f64,
}

impl Default for GrazingDropout {
    fn default() -> Self {
        Self {
            onset_deg: 60.0,
            full_deg: 80.0,
        }
    }
}

impl GrazingDropout {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            (0.0..=90.0).contains(&self.onset_deg)
                && self.onset_deg < self.full_deg
                && self.full_deg <= 90.0,
            "grazing_dropout",
            "need 0 <= onset_deg < full_deg <= 90",
        )
    }

    /// Probability that a diffuse return at `incidence` (rad) is lost.
    pub fn loss(&self, incidence: f64) -> f64 {
        ((incidence.to_degrees() - self.onset_deg) / (self.full_deg - self.onset_deg))
            .clamp(0.0, 1.0)
    }

    /// Lowers the return probability of grazing diffuse returns.
    pub fn predict(&self, trace: &BeamTrace, p: &mut Prediction) {
        let diffuse = trace.last.is_some_and(|h| {
            matches!(
                h.material,
                Material::Wall | Material::Dark | Material::Metal
            )
        });
        if trace.outcome == Outcome::Diffuse && diffuse {
            p.p_return *= 1.0 - self.loss(trace.last_incidence());
        }
    }
}
