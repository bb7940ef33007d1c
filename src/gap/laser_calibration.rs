//! What a found sensor model tells detection: a laser turned from its mount
//! (`mount_yaw`) is a calibration the detectors can undo
//! ([`crate::record::LaserCalibration`], `[laser]` of the parameters). The
//! other catalog effects are the sensor's noise and losses, which detection
//! already tolerates.

use crate::record::LaserCalibration;
use crate::sim::{Effect, SensorModel};

/// The laser calibration `model` implies, when it has a `mount_yaw` that a
/// calibration can hold (`None`: no turn, or one beyond
/// [`crate::record::MAX_MOUNT_YAW_DEG`], which is a different mount).
pub fn detection_calibration(model: &SensorModel) -> Option<LaserCalibration> {
    let yaw_deg = model.effects.iter().find_map(|e| match e {
        Effect::MountYaw(m) => Some(m.yaw_deg),
        _ => None,
    })?;
    let c = LaserCalibration {
        mount_yaw_deg: yaw_deg,
    };
    (!c.is_none() && c.validate().is_ok()).then_some(c)
}

/// The lines of a parameter file that give detection `c`, to paste under
/// `--params` (a `[laser]` section).
pub fn params_lines(c: &LaserCalibration) -> String {
    format!("[laser]\nmount_yaw_deg = {:?}\n", c.mount_yaw_deg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::Params;
    use crate::sim::effects::MountYaw;

    fn with_yaw(yaw_deg: f64) -> SensorModel {
        let mut m = SensorModel::default();
        m.effects.push(Effect::MountYaw(MountYaw { yaw_deg }));
        m
    }

    #[test]
    fn a_turned_mount_becomes_the_parameters_laser_section() {
        assert_eq!(detection_calibration(&SensorModel::default()), None);
        assert_eq!(detection_calibration(&with_yaw(0.0)), None);
        assert_eq!(detection_calibration(&with_yaw(120.0)), None);
        let c = detection_calibration(&with_yaw(-2.25)).unwrap();
        assert_eq!(c.mount_yaw_deg, -2.25);
        // The printed lines are a parameter file that gives the same turn.
        let p = Params::from_toml_str(&params_lines(&c)).unwrap();
        assert_eq!(p.laser, c);
        // A whole number of degrees is still written as a float TOML reads back.
        let two = detection_calibration(&with_yaw(2.0)).unwrap();
        assert_eq!(params_lines(&two), "[laser]\nmount_yaw_deg = 2.0\n");
        assert_eq!(
            Params::from_toml_str(&params_lines(&two)).unwrap().laser,
            two
        );
    }
}
