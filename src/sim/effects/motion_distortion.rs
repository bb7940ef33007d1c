//! `motion_distortion`: beam i is measured at `stamp + i * time_increment`,
//! from the pose at that moment, not the scan's stamp.

use serde::{Deserialize, Serialize};

/// Each beam from the pose at its own time (no parameters).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionDistortion {}

impl MotionDistortion {
    /// Nothing to check.
    pub fn validate(&self) -> Result<(), String> {
        Ok(())
    }
}
