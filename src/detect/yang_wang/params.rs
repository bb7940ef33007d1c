//! Yang & Wang 2008's thresholds, as the paper gives them.

use serde::{Deserialize, Serialize};

/// Parameters of the gap + symmetry detector (Yang & Wang 2008, Sec. III).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct YangWangParams {
    /// A range jump larger than this between neighbouring beams opens or closes a gap, metres (paper: d = 1.5, Eq. 3-5).
    pub gap_jump_m: f64,
    /// Restored points must be this likely under the likelihood field of the real scan (paper: l = 0.5).
    pub min_likelihood: f64,
    /// Spread of the likelihood field: a restored point this far from the nearest real point has likelihood exp(-1/2), metres.
    pub likelihood_sigma_m: f64,
    /// Gaps narrower than this many beams are not considered (a gap needs restored points to verify).
    pub min_gap_beams: usize,
}

impl Default for YangWangParams {
    fn default() -> Self {
        Self {
            gap_jump_m: 1.5,
            min_likelihood: 0.5,
            likelihood_sigma_m: 0.1,
            min_gap_beams: 3,
        }
    }
}

impl YangWangParams {
    /// Checks every field; the message names the field and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        let check = |ok: bool, what: &str| {
            if ok {
                Ok(())
            } else {
                Err(format!("yang_wang.{what}"))
            }
        };
        check(
            self.gap_jump_m > 0.0 && self.gap_jump_m < 20.0,
            "gap_jump_m must be in (0, 20) m",
        )?;
        check(
            (0.0..=1.0).contains(&self.min_likelihood),
            "min_likelihood must be in 0..1",
        )?;
        check(
            self.likelihood_sigma_m > 0.0 && self.likelihood_sigma_m < 5.0,
            "likelihood_sigma_m must be in (0, 5) m",
        )?;
        check(
            (1..=10_000).contains(&self.min_gap_beams),
            "min_gap_beams must be in 1..10000",
        )
    }
}
