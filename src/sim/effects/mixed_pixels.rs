//! `mixed_pixels`: at a depth discontinuity the beam on the far side reports a
//! range between foreground and background.

use serde::{Deserialize, Serialize};

use super::check;
use crate::sim::beam_trace::BeamTrace;
use crate::sim::prediction::{MixedRange, Prediction};

/// Mixed returns at depth edges.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MixedPixels {
    /// Range difference to a neighbouring beam that makes a depth edge, metres.
    pub jump_m: f64,
    /// Probability that the far-side beam reports a mixed range.
    pub prob: f64,
}

impl Default for MixedPixels {
    fn default() -> Self {
        Self {
            jump_m: 0.3,
            prob: 0.5,
        }
    }
}

impl MixedPixels {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            self.jump_m > 0.0 && self.jump_m.is_finite(),
            "mixed_pixels",
            "jump_m must be > 0",
        )?;
        check(
            (0.0..=1.0).contains(&self.prob),
            "mixed_pixels",
            "prob must be in 0..1",
        )
    }

    /// Marks far-side beams at depth edges (neighbours within the same sweep).
    pub fn predict_scan(&self, traces: &[BeamTrace], predictions: &mut [Prediction]) {
        let n = traces.len();
        for i in 0..n {
            if !traces[i].returned() {
                continue;
            }
            let far = traces[i].path;
            let near = [i.checked_sub(1), (i + 1 < n).then_some(i + 1)]
                .into_iter()
                .flatten()
                .filter(|&j| traces[j].returned() && far - traces[j].path > self.jump_m)
                .map(|j| traces[j].path)
                .fold(f64::INFINITY, f64::min);
            if near.is_finite() {
                predictions[i].mixed = Some(MixedRange {
                    prob: self.prob,
                    near,
                    far,
                });
            }
        }
    }
}
