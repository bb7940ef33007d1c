//! `mount_offset`: the laser sits off the position its mount in `/tf_static`
//! gives (a catalog addition, which ../shared/spec/sensor-model.md leaves
//! open: a laser bolted a few centimetres from where the URDF puts it).

use serde::{Deserialize, Serialize};

use super::check;
use crate::record::MAX_MOUNT_OFFSET_M;

/// A laser displaced from its mount.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MountOffset {
    /// How far the laser sits ahead of its mount, metres (along the mount's x).
    pub x_m: f64,
    /// How far the laser sits to the left of its mount, metres (along the mount's y).
    pub y_m: f64,
}

impl MountOffset {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), String> {
        let within = |v: f64| v.is_finite() && v.abs() <= MAX_MOUNT_OFFSET_M;
        check(
            within(self.x_m) && within(self.y_m),
            "mount_offset",
            "x_m and y_m must be in -1..1 m",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_beyond_a_metre_or_not_finite_are_refused() {
        let at = |x_m, y_m| MountOffset { x_m, y_m }.validate();
        assert!(at(0.05, -1.0).is_ok());
        for (x, y) in [
            (1.01, 0.0),
            (0.0, -1.5),
            (f64::NAN, 0.0),
            (0.0, f64::INFINITY),
        ] {
            let e = at(x, y).unwrap_err();
            assert!(e.starts_with("mount_offset: "), "{e}");
        }
    }
}
