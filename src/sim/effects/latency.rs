//! `latency`: the sweep was measured `latency_s` before its stamp (a driver
//! that stamps a scan on arrival, not when it was taken). A catalog
//! addition the spec names as one to add: everything the laser saw is
//! placed by the pose at the wrong moment, so the error grows with the
//! robot's speed and turn rate.

use serde::{Deserialize, Serialize};

use super::check;
use crate::record::{MAX_LATENCY_S, seconds_to_ns};

/// A scan stamped late.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Latency {
    /// How long before its stamp the sweep was measured, seconds (negative:
    /// stamped early).
    pub latency_s: f64,
}

impl Latency {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            self.latency_s.is_finite() && self.latency_s.abs() <= MAX_LATENCY_S,
            "latency",
            "latency_s must be in -1..1 s",
        )
    }

    /// The latency in nanoseconds, rounded.
    pub fn latency_ns(&self) -> i64 {
        seconds_to_ns(self.latency_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_latency_beyond_a_second_or_not_finite_is_refused() {
        let of = |latency_s| Latency { latency_s };
        assert!(of(-0.04).validate().is_ok());
        assert_eq!(of(0.0345).latency_ns(), 34_500_000);
        for bad in [1.5, -2.0, f64::NAN] {
            assert!(of(bad).validate().unwrap_err().starts_with("latency: "));
        }
    }
}
