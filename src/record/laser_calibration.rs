//! What the laser's mount in `/tf_static` gets wrong, as detection should
//! undo it: the turn the model-gap workflow names `mount_yaw`.
//!
//! The mount a recording carries stays what the file says
//! ([`super::Recording::laser_mount`]); the calibration is applied where the
//! laser's pose in the map is asked for ([`super::Recording::laser_pose`]),
//! so the simulator and the model-gap workflow, which model the turn as a
//! sensor effect of their own, still see the file's mount.

use serde::{Deserialize, Serialize};

use crate::geom::Pose2;

/// The laser's calibration relative to its `/tf_static` mount; `Default` is
/// none (the mount is right).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaserCalibration {
    /// How far the laser is turned from its `/tf_static` mount, degrees
    /// (counter-clockwise, about the mount's origin): what `mirrorscope gap`
    /// reports as `mount_yaw`. Added to the mount's yaw.
    pub mount_yaw_deg: f64,
}

/// The largest turn [`LaserCalibration::validate`] accepts, degrees: a laser
/// turned further than this is mounted differently, not miscalibrated.
pub const MAX_MOUNT_YAW_DEG: f64 = 45.0;

impl LaserCalibration {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.mount_yaw_deg.is_finite() && self.mount_yaw_deg.abs() <= MAX_MOUNT_YAW_DEG) {
            return Err(format!(
                "laser.mount_yaw_deg must be in -{MAX_MOUNT_YAW_DEG}..{MAX_MOUNT_YAW_DEG} (got {})",
                self.mount_yaw_deg
            ));
        }
        Ok(())
    }

    /// Whether it changes nothing.
    pub fn is_none(&self) -> bool {
        self.mount_yaw_deg == 0.0
    }

    /// `base_link` -> laser once `mount` (from `/tf_static`) is corrected:
    /// the laser turned about its own origin, so its position stays.
    pub fn corrected_mount(&self, mount: Pose2) -> Pose2 {
        if self.is_none() {
            return mount;
        }
        mount.compose(&Pose2::new(0.0, 0.0, self.mount_yaw_deg.to_radians()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_turn_keeps_the_laser_where_it_is_and_adds_to_its_yaw() {
        // Worked by hand: a laser 0.2 m ahead of and 0.1 m left of base_link,
        // facing 90 deg; turned 30 deg it faces 120 deg from the same place.
        let mount = Pose2::new(0.2, 0.1, 90f64.to_radians());
        let c = LaserCalibration {
            mount_yaw_deg: 30.0,
        };
        let m = c.corrected_mount(mount);
        assert!((m.x - 0.2).abs() < 1e-12 && (m.y - 0.1).abs() < 1e-12);
        assert!((m.yaw - 120f64.to_radians()).abs() < 1e-12);
        assert_eq!(LaserCalibration::default().corrected_mount(mount), mount);
    }

    #[test]
    fn a_recording_places_its_laser_by_the_calibration_and_keeps_the_files_mount() {
        use super::super::{Frame, Recording};
        use std::borrow::Cow;
        let rec = Recording {
            frames: vec![Frame {
                stamp_ns: 0,
                scan: Default::default(),
                pose: Some(Pose2::new(1.0, 2.0, 0.0)),
                sonar: Vec::new(),
            }],
            laser_mount: Pose2::new(0.5, 0.0, 0.0),
            ..Default::default()
        };
        assert!(matches!(
            rec.calibrated(&LaserCalibration::default()),
            Cow::Borrowed(_)
        ));
        let turned = rec.calibrated(&LaserCalibration {
            mount_yaw_deg: 90.0,
        });
        // By hand: the laser stays 0.5 m ahead of the robot, now facing +y.
        let p = turned.laser_pose(0).unwrap();
        assert!((p.x - 1.5).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12);
        assert!((p.yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(turned.laser_mount, rec.laser_mount);
        // Calibrating again starts from the file's mount: the turn is not added twice.
        let again = turned.calibrated(&LaserCalibration {
            mount_yaw_deg: 90.0,
        });
        assert!(matches!(again, Cow::Borrowed(_)));
        let back = turned.calibrated(&LaserCalibration::default());
        assert_eq!(back.laser_pose(0), rec.laser_pose(0));
    }

    #[test]
    fn validate_refuses_what_no_calibration_means() {
        for bad in [f64::NAN, f64::INFINITY, 45.5, -90.0] {
            let e = LaserCalibration { mount_yaw_deg: bad }
                .validate()
                .unwrap_err();
            assert!(e.contains("laser.mount_yaw_deg"), "{e}");
        }
        for good in [0.0, -2.0, 45.0] {
            assert!(
                LaserCalibration {
                    mount_yaw_deg: good
                }
                .validate()
                .is_ok()
            );
        }
    }
}
