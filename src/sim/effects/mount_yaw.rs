//! `mount_yaw`: the laser is turned relative to the mount in `/tf_static`.

use serde::{Deserialize, Serialize};

use super::check;

/// A mount turned by a fixed angle.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MountYaw {
    /// Extra yaw of the laser, degrees (counter-clockwise).
    pub yaw_deg: f64,
}

impl MountYaw {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        check(
            self.yaw_deg.is_finite() && self.yaw_deg.abs() <= 180.0,
            "mount_yaw",
            "yaw_deg must be in -180..180",
        )
    }

    /// The extra yaw in radians.
    pub fn yaw(&self) -> f64 {
        self.yaw_deg.to_radians()
    }
}
