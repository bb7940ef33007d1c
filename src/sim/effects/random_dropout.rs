//! `random_dropout`: any beam is lost with a fixed probability.

use serde::{Deserialize, Serialize};

use super::check;
use crate::sim::prediction::Prediction;

/// Random losses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RandomDropout {
    /// Probability that a beam is lost.
    pub prob: f64,
}

impl Default for RandomDropout {
    fn default() -> Self {
        Self { prob: 0.01 }
    }
}

impl RandomDropout {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            (0.0..=1.0).contains(&self.prob),
            "random_dropout",
            "prob must be in 0..1",
        )
    }

    /// Lowers every return probability.
    pub fn predict(&self, p: &mut Prediction) {
        p.p_return *= 1.0 - self.prob;
    }
}
