//! `glass_transmission`: outside the near-normal window glass lets the beam through.

use serde::{Deserialize, Serialize};

use super::check;

/// Transparent panes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GlassTransmission {
    /// Intensity factor per pane crossed, 0..1.
    pub attenuation: f64,
}

impl Default for GlassTransmission {
    fn default() -> Self {
        Self { attenuation: 0.85 }
    }
}

impl GlassTransmission {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            (0.0..=1.0).contains(&self.attenuation),
            "glass_transmission",
            "attenuation must be in 0..1",
        )
    }
}
