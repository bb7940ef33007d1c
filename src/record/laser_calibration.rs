//! What the laser's mount in `/tf_static` and its ranges get wrong, as
//! detection should undo it: the turn the model-gap workflow names
//! `mount_yaw`, the displacement it names `mount_offset`, the late stamp it
//! names `latency`, the range errors it names `range_bias` and `range_scale`, and
//! the sweep's own motion it names `motion_distortion` ([`super::deskewed_scan`]);
//! and the scale of a driver's intensities, which Zhu et al.'s threshold takes
//! on the 8-bit scale.
//!
//! What the recording holds stays what the file says
//! ([`super::Recording::laser_mount`], [`super::Recording::file_scan`]); the
//! calibration is applied where the laser's pose in the map and its scans are
//! asked for ([`super::Recording::laser_pose`], [`super::Recording::scan`]),
//! so the simulator and the model-gap workflow, which model these errors as
//! sensor effects of their own, still see the file's mount and ranges.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use crate::geom::Pose2;

use super::Scan;

/// The laser's calibration relative to its `/tf_static` mount and its
/// reported ranges; `Default` is none (mount and ranges are right).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaserCalibration {
    /// How far the laser is turned from its `/tf_static` mount, degrees
    /// (counter-clockwise, about the mount's origin): what `mirrorscope gap`
    /// reports as `mount_yaw`. Added to the mount's yaw.
    pub mount_yaw_deg: f64,
    /// How far the laser sits ahead of its `/tf_static` mount, metres (along
    /// the mount's x): `x_m` of what `mirrorscope gap` reports as `mount_offset`.
    pub mount_x_m: f64,
    /// How far the laser sits to the left of its mount, metres (along the
    /// mount's y): `y_m` of `mount_offset`.
    pub mount_y_m: f64,
    /// How long before its stamp the laser measured each sweep, seconds
    /// (a driver stamping on arrival): what `mirrorscope gap` reports as
    /// `latency`. The laser is placed by the pose at `stamp - latency_s`,
    /// interpolated in the pose stream.
    pub latency_s: f64,
    /// Metres the laser adds to every range after scaling it: a return
    /// reported at `r` lies at `(r - range_bias_m) / range_scale` (what
    /// `mirrorscope gap` reports as `range_bias`).
    pub range_bias_m: f64,
    /// Factor the laser puts on every true range (`range_scale` of
    /// `mirrorscope gap`; 1: none).
    pub range_scale: f64,
    /// Whether each beam is placed by the pose at its own moment,
    /// `stamp + i * time_increment`, instead of the scan's stamp: what
    /// `mirrorscope gap` reports as `motion_distortion` (a sweep that takes
    /// 0.1 s while the robot turns at 60 deg/s ends 6 deg off). Sweeps with
    /// no `time_increment` and frames without a pose are left as they are.
    pub deskew: bool,
    /// Factor put on every intensity, so that what the laser reports for a
    /// mirror met head on (its saturation) lands at the top of the 8-bit scale
    /// Zhu et al.'s threshold is on (250 of 255): 255 for a driver that
    /// reports 0-1, 255 / 65535 for 16-bit values (1: as reported).
    pub intensity_scale: f64,
}

impl Default for LaserCalibration {
    fn default() -> Self {
        Self {
            mount_yaw_deg: 0.0,
            mount_x_m: 0.0,
            mount_y_m: 0.0,
            latency_s: 0.0,
            range_bias_m: 0.0,
            range_scale: 1.0,
            deskew: false,
            intensity_scale: 1.0,
        }
    }
}

/// The largest turn [`LaserCalibration::validate`] accepts, degrees: a laser
/// turned further than this is mounted differently, not miscalibrated.
pub const MAX_MOUNT_YAW_DEG: f64 = 45.0;

/// The largest displacement from the mount accepted, metres, by the
/// calibration and by the simulator's `mount_offset` alike: a laser further
/// off is mounted elsewhere, not miscalibrated.
pub const MAX_MOUNT_OFFSET_M: f64 = 1.0;

/// The largest latency accepted, seconds, by the calibration and by the
/// simulator's `latency` alike (a laser a second late is a broken driver).
pub const MAX_LATENCY_S: f64 = 1.0;

/// Seconds as nanoseconds, rounded: one conversion for the simulator's
/// stamps and latency and the calibration's, so that a latency the
/// model-gap workflow fits places the laser where the simulator put it.
pub fn seconds_to_ns(s: f64) -> i64 {
    (s * 1e9).round() as i64
}

/// The largest range bias accepted, metres (a laser off by more is broken).
pub const MAX_RANGE_BIAS_M: f64 = 1.0;

/// The range factors accepted, by the calibration and by the simulator's
/// `range_scale` alike (so every scale the model-gap workflow fits can be
/// given to the detectors).
pub const RANGE_SCALES: std::ops::RangeInclusive<f64> = 0.5..=2.0;

/// The intensity factors accepted: from 16-bit values (255 / 65535 = 0.0039)
/// and beyond, to fractions of one (255) and beyond.
pub const INTENSITY_SCALES: std::ops::RangeInclusive<f64> = 1e-6..=1e6;

impl LaserCalibration {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.mount_yaw_deg.is_finite() && self.mount_yaw_deg.abs() <= MAX_MOUNT_YAW_DEG) {
            return Err(format!(
                "laser.mount_yaw_deg must be in -{MAX_MOUNT_YAW_DEG}..{MAX_MOUNT_YAW_DEG} (got {})",
                self.mount_yaw_deg
            ));
        }
        for (name, v) in [("mount_x_m", self.mount_x_m), ("mount_y_m", self.mount_y_m)] {
            if !(v.is_finite() && v.abs() <= MAX_MOUNT_OFFSET_M) {
                return Err(format!(
                    "laser.{name} must be in -{MAX_MOUNT_OFFSET_M}..{MAX_MOUNT_OFFSET_M} m (got {v})"
                ));
            }
        }
        if !(self.latency_s.is_finite() && self.latency_s.abs() <= MAX_LATENCY_S) {
            return Err(format!(
                "laser.latency_s must be in -{MAX_LATENCY_S}..{MAX_LATENCY_S} s (got {})",
                self.latency_s
            ));
        }
        if !(self.range_bias_m.is_finite() && self.range_bias_m.abs() <= MAX_RANGE_BIAS_M) {
            return Err(format!(
                "laser.range_bias_m must be in -{MAX_RANGE_BIAS_M}..{MAX_RANGE_BIAS_M} m (got {})",
                self.range_bias_m
            ));
        }
        if !RANGE_SCALES.contains(&self.range_scale) {
            return Err(format!(
                "laser.range_scale must be in {}..{} (got {})",
                RANGE_SCALES.start(),
                RANGE_SCALES.end(),
                self.range_scale
            ));
        }
        if !INTENSITY_SCALES.contains(&self.intensity_scale) {
            return Err(format!(
                "laser.intensity_scale must be in {:e}..{:e} (got {})",
                INTENSITY_SCALES.start(),
                INTENSITY_SCALES.end(),
                self.intensity_scale
            ));
        }
        Ok(())
    }

    /// Whether it changes nothing.
    pub fn is_none(&self) -> bool {
        !self.moves_mount()
            && self.latency_s == 0.0
            && !self.corrects_ranges()
            && !self.deskew
            && !self.scales_intensities()
    }

    /// Whether it moves or turns the laser on its mount.
    pub fn moves_mount(&self) -> bool {
        self.mount_yaw_deg != 0.0 || self.mount_x_m != 0.0 || self.mount_y_m != 0.0
    }

    /// How long before its stamp a sweep was measured, nanoseconds (rounded).
    pub fn latency_ns(&self) -> i64 {
        seconds_to_ns(self.latency_s)
    }

    /// Whether it changes the intensities.
    pub fn scales_intensities(&self) -> bool {
        self.intensity_scale != 1.0
    }

    /// Whether it changes the ranges.
    pub fn corrects_ranges(&self) -> bool {
        self.range_bias_m != 0.0 || self.range_scale != 1.0
    }

    /// `base_link` -> laser once `mount` (from `/tf_static`) is corrected:
    /// the laser moved by (`mount_x_m`, `mount_y_m`) in the mount's frame,
    /// then turned about its own origin (as the simulator's `mount_offset`
    /// and `mount_yaw` place it: [`crate::sim::SensorModel::laser_mount`]).
    pub fn corrected_mount(&self, mount: Pose2) -> Pose2 {
        if !self.moves_mount() {
            return mount;
        }
        mount.compose(&Pose2::new(
            self.mount_x_m,
            self.mount_y_m,
            self.mount_yaw_deg.to_radians(),
        ))
    }

    /// In words, for messages: "turned 2.0000 deg from its mount, reporting
    /// 1.0100 r + 0.0500 m for a true range r".
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if self.mount_yaw_deg != 0.0 {
            parts.push(format!(
                "turned {:.4} deg from its mount",
                self.mount_yaw_deg
            ));
        }
        if self.mount_x_m != 0.0 || self.mount_y_m != 0.0 {
            parts.push(format!(
                "sitting {:.4} m ahead of and {:.4} m left of its mount",
                self.mount_x_m, self.mount_y_m
            ));
        }
        if self.latency_s != 0.0 {
            parts.push(format!(
                "measuring each sweep {:.1} ms before its stamp",
                self.latency_s * 1e3
            ));
        }
        if self.corrects_ranges() {
            parts.push(format!(
                "reporting {:.4} r {} {:.4} m for a true range r",
                self.range_scale,
                if self.range_bias_m < 0.0 { "-" } else { "+" },
                self.range_bias_m.abs()
            ));
        }
        if self.deskew {
            parts.push(
                "sweeping while the robot moves (each beam placed by the pose at its own time)"
                    .into(),
            );
        }
        if self.scales_intensities() {
            parts.push(format!(
                "reporting intensities on a scale of 0 to {}",
                // Rounded for reading: 255 / 0.003891 is 65535.3.
                (super::INTENSITY_SCALE_MAX as f64 / self.intensity_scale * 10.0).round() / 10.0
            ));
        }
        if parts.is_empty() {
            "calibrated as it is".into()
        } else {
            parts.join(", ")
        }
    }

    /// The true range of a return reported at `r`.
    fn true_range(&self, r: f64) -> f64 {
        (r - self.range_bias_m) / self.range_scale
    }

    /// [`LaserCalibration::corrected_scan`] of `scan`, which is passed on
    /// as it is when the ranges need no correction.
    pub fn corrected<'a>(&self, scan: Cow<'a, Scan>) -> Cow<'a, Scan> {
        if self.corrects_ranges() || self.scales_intensities() {
            Cow::Owned(self.corrected_scan(&scan))
        } else {
            scan
        }
    }

    /// `scan` with its ranges corrected and its intensities scaled. Its
    /// limits are corrected alike, so a beam is a return exactly when it was
    /// one (the map is monotone); infinite and NaN ranges stay what they
    /// were. A near limit that would fall below zero is zero: a return that
    /// would then lie behind the laser is none.
    pub fn corrected_scan(&self, scan: &Scan) -> Scan {
        // One copy, corrected in place (a struct update from a clone would
        // copy the ranges and intensities twice, per frame).
        let mut out = scan.clone();
        if self.scales_intensities() {
            let k = self.intensity_scale;
            out.intensities
                .iter_mut()
                .for_each(|v| *v = (*v as f64 * k) as f32);
        }
        if self.corrects_ranges() {
            let fix = |r: f32| {
                if r.is_finite() {
                    self.true_range(r as f64) as f32
                } else {
                    r
                }
            };
            out.ranges.iter_mut().for_each(|r| *r = fix(*r));
            out.range_min = fix(scan.range_min).max(0.0);
            out.range_max = fix(scan.range_max);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_offset_moves_the_laser_in_its_mounts_frame_before_the_turn() {
        // By hand: the mount 0.2 m ahead of and 0.1 m left of base_link,
        // facing 90 deg (+y). 5 cm ahead of it in its own frame is +y in
        // base_link, 3 cm to its left is -x: the laser at (0.17, 0.15),
        // turned 30 deg about that point, so facing 120 deg.
        let mount = Pose2::new(0.2, 0.1, 90f64.to_radians());
        let c = LaserCalibration {
            mount_x_m: 0.05,
            mount_y_m: 0.03,
            mount_yaw_deg: 30.0,
            ..Default::default()
        };
        assert!(c.moves_mount() && !c.is_none());
        let m = c.corrected_mount(mount);
        assert!(
            (m.x - 0.17).abs() < 1e-12 && (m.y - 0.15).abs() < 1e-12,
            "{m:?}"
        );
        assert!((m.yaw - 120f64.to_radians()).abs() < 1e-12);
        // Beyond a metre, or not finite: refused, naming the field.
        for (x, y, field) in [
            (1.2, 0.0, "laser.mount_x_m"),
            (0.0, f64::NAN, "laser.mount_y_m"),
        ] {
            let bad = LaserCalibration {
                mount_x_m: x,
                mount_y_m: y,
                ..Default::default()
            };
            assert!(bad.validate().unwrap_err().starts_with(field));
        }
    }

    #[test]
    fn a_late_stamp_places_the_laser_by_the_pose_that_long_before() {
        use crate::record::{Frame, PoseTrack, Recording};
        // By hand: the robot drives +x at 1 m/s from the origin, turning at
        // 0.5 rad/s; the frame stamped at 1 s. Measured 0.1 s earlier, the
        // robot stood at x = 0.9, yaw 0.45; the laser 0.2 m ahead of it.
        let track = PoseTrack::new(
            (0..=4)
                .map(|k| {
                    (
                        k * 500_000_000,
                        Pose2::new(k as f64 * 0.5, 0.0, k as f64 * 0.25),
                    )
                })
                .collect(),
        );
        let rec = Recording {
            frames: vec![Frame {
                stamp_ns: 1_000_000_000,
                scan: Default::default(),
                pose: Some(Pose2::new(1.0, 0.0, 0.5)),
                sonar: Vec::new(),
            }],
            poses: track,
            laser_mount: Pose2::new(0.2, 0.0, 0.0),
            ..Default::default()
        };
        // On time: 0.2 m ahead of (1, 0) along yaw 0.5.
        let at = rec.laser_pose(0).unwrap();
        let (x, y) = (1.0 + 0.2 * 0.5f64.cos(), 0.2 * 0.5f64.sin());
        assert!((at.x - x).abs() < 1e-12 && (at.y - y).abs() < 1e-12);
        assert!((at.yaw - 0.5).abs() < 1e-12);
        let late = LaserCalibration {
            latency_s: 0.1,
            ..Default::default()
        };
        assert!(!late.is_none());
        assert_eq!(
            late.describe(),
            "measuring each sweep 100.0 ms before its stamp"
        );
        let rec = rec.calibrated(&late);
        let at = rec.laser_pose(0).unwrap();
        let (x, y) = (0.9 + 0.2 * 0.45f64.cos(), 0.2 * 0.45f64.sin());
        assert!((at.x - x).abs() < 1e-9 && (at.y - y).abs() < 1e-9, "{at:?}");
        assert!((at.yaw - 0.45).abs() < 1e-9);
        // Before the pose stream begins there is no pose to place it by.
        let early = LaserCalibration {
            latency_s: 1.5,
            ..Default::default()
        };
        assert!(early.validate().unwrap_err().starts_with("laser.latency_s"));
        let mut before = rec.into_owned();
        before.frames[0].stamp_ns = 50_000_000;
        assert_eq!(before.laser_pose(0), None);
    }

    #[test]
    fn a_turn_keeps_the_laser_where_it_is_and_adds_to_its_yaw() {
        // Worked by hand: a laser 0.2 m ahead of and 0.1 m left of base_link,
        // facing 90 deg; turned 30 deg it faces 120 deg from the same place.
        let mount = Pose2::new(0.2, 0.1, 90f64.to_radians());
        let c = LaserCalibration {
            mount_yaw_deg: 30.0,
            ..Default::default()
        };
        let m = c.corrected_mount(mount);
        assert!((m.x - 0.2).abs() < 1e-12 && (m.y - 0.1).abs() < 1e-12);
        assert!((m.yaw - 120f64.to_radians()).abs() < 1e-12);
        assert_eq!(LaserCalibration::default().corrected_mount(mount), mount);
    }

    #[test]
    fn corrected_ranges_by_hand_keep_which_beams_return() {
        // A laser that scales by 1.02 and adds 5 cm reports 2.0 m for
        // (2.0 - 0.05) / 1.02 = 1.911765 m.
        let c = LaserCalibration {
            range_bias_m: 0.05,
            range_scale: 1.02,
            ..Default::default()
        };
        let scan = Scan {
            angle_min: -0.1,
            angle_increment: 0.1,
            range_min: 0.1,
            range_max: 10.0,
            ranges: vec![2.0, 0.05, 10.5, f32::INFINITY, f32::NAN],
            intensities: vec![1.0, 2.0, 3.0, 4.0, 5.0],
            ..Default::default()
        };
        let fixed = c.corrected_scan(&scan);
        assert!(
            (fixed.ranges[0] - 1.911_765).abs() < 1e-6,
            "{:?}",
            fixed.ranges
        );
        assert!((fixed.range_min - 0.049_019_6).abs() < 1e-6);
        assert!((fixed.range_max - 9.754_902).abs() < 1e-5);
        assert!(fixed.ranges[3].is_infinite() && fixed.ranges[4].is_nan());
        assert_eq!(fixed.intensities, scan.intensities);
        assert_eq!(fixed.angle_min, scan.angle_min);
        for k in 0..scan.len() {
            assert_eq!(fixed.is_return(k), scan.is_return(k), "beam {k}");
        }
        // A bias past the near limit: the limit stops at zero.
        let far = LaserCalibration {
            range_bias_m: 0.2,
            ..Default::default()
        };
        assert_eq!(far.corrected_scan(&scan).range_min, 0.0);
        assert_eq!(
            LaserCalibration::default().corrected_scan(&scan).ranges[0],
            2.0
        );
    }

    #[test]
    fn a_recording_places_its_laser_by_the_calibration_and_keeps_the_files_mount() {
        use super::super::{Frame, Recording};
        let rec = Recording {
            frames: vec![Frame {
                stamp_ns: 0,
                scan: Scan {
                    range_max: 10.0,
                    ranges: vec![3.0],
                    ..Default::default()
                },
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
        let c = LaserCalibration {
            mount_yaw_deg: 90.0,
            range_bias_m: 0.5,
            ..Default::default()
        };
        let turned = rec.calibrated(&c);
        // By hand: the laser stays 0.5 m ahead of the robot, now facing +y.
        let p = turned.laser_pose(0).unwrap();
        assert!((p.x - 1.5).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12);
        assert!((p.yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(turned.laser_mount, rec.laser_mount);
        // The scan the pipeline reads is corrected; the file's is not.
        assert_eq!(turned.scan(0).ranges, [2.5]);
        assert_eq!(turned.file_scan(0).ranges, [3.0]);
        assert_eq!(rec.scan(0).ranges, [3.0]);
        // Calibrating again starts from the file's: nothing is applied twice.
        assert!(matches!(turned.calibrated(&c), Cow::Borrowed(_)));
        let back = turned.calibrated(&LaserCalibration::default());
        assert_eq!(back.laser_pose(0), rec.laser_pose(0));
        assert_eq!(back.scan(0).ranges, [3.0]);
    }

    #[test]
    fn a_deskewed_recording_sees_a_wall_from_where_the_laser_was_at_the_stamp() {
        use super::super::{Frame, PoseTrack, Recording};
        // Worked by hand: the robot turns in place at 1 rad/s, its laser
        // 0.5 m ahead of it, while a sweep of 11 beams 1 deg apart from 60
        // deg takes 5 ms a beam. Beam i is measured at yaw psi = 0.005 i
        // rad from (0.5 cos psi, 0.5 sin psi), so it reports the wall y = 2
        // at (2 - 0.5 sin psi) / sin(60 deg + i deg + psi). From the
        // laser at the stamp, (0.5, 0) facing +x, bearing k sees 2 / sin
        // of it.
        let deg = std::f64::consts::PI / 180.0;
        let bearing = |i: usize| (60.0 + i as f64) * deg;
        let psi = |i: usize| 0.005 * i as f64;
        let scan = Scan {
            angle_min: (60.0 * deg) as f32,
            angle_increment: deg as f32,
            time_increment: 0.005,
            range_max: 10.0,
            ranges: (0..11)
                .map(|i| ((2.0 - 0.5 * psi(i).sin()) / (bearing(i) + psi(i)).sin()) as f32)
                .collect(),
            ..Default::default()
        };
        let still = Pose2::new(0.0, 0.0, 0.0);
        let mut rec = Recording {
            frames: vec![Frame {
                stamp_ns: 0,
                scan: scan.clone(),
                pose: Some(still),
                sonar: Vec::new(),
            }],
            poses: PoseTrack::new(vec![(0, still), (100_000_000, Pose2::new(0.0, 0.0, 0.1))]),
            laser_mount: Pose2::new(0.5, 0.0, 0.0),
            ..Default::default()
        };
        assert_eq!(*rec.scan(0), scan, "not deskewed unless asked");
        rec.laser_calibration.deskew = true;
        let fixed = rec.scan(0);
        for k in 0..11 {
            let want = 2.0 / bearing(k).sin();
            assert!(
                (fixed.ranges[k] as f64 - want).abs() < 1e-5,
                "beam {k}: {} against {want}",
                fixed.ranges[k]
            );
        }
        // The laser is placed where it was at the stamp.
        assert_eq!(rec.laser_pose(0), Some(Pose2::new(0.5, 0.0, 0.0)));
        // A sweep with no time between its beams, or a frame with no pose,
        // is left as it is.
        rec.frames[0].scan.time_increment = 0.0;
        assert_eq!(rec.scan(0).ranges, scan.ranges);
        rec.frames[0].scan.time_increment = 0.005;
        rec.frames[0].pose = None;
        assert_eq!(*rec.scan(0), scan);
    }

    #[test]
    fn validate_refuses_what_no_calibration_means() {
        let yaw = |mount_yaw_deg| LaserCalibration {
            mount_yaw_deg,
            ..Default::default()
        };
        let bias = |range_bias_m| LaserCalibration {
            range_bias_m,
            ..Default::default()
        };
        let scale = |range_scale| LaserCalibration {
            range_scale,
            ..Default::default()
        };
        for (bad, field) in [
            (yaw(f64::NAN), "mount_yaw_deg"),
            (yaw(f64::INFINITY), "mount_yaw_deg"),
            (yaw(45.5), "mount_yaw_deg"),
            (yaw(-90.0), "mount_yaw_deg"),
            (bias(f64::NAN), "range_bias_m"),
            (bias(1.5), "range_bias_m"),
            (scale(0.0), "range_scale"),
            (scale(-1.0), "range_scale"),
            (scale(f64::NAN), "range_scale"),
            (scale(2.5), "range_scale"),
        ] {
            let e = bad.validate().unwrap_err();
            assert!(e.contains(&format!("laser.{field}")), "{e}");
        }
        for good in [yaw(0.0), yaw(-2.0), yaw(45.0), bias(-0.05), scale(0.98)] {
            assert!(good.validate().is_ok(), "{good:?}");
        }
        assert!(LaserCalibration::default().is_none());
        assert!(!scale(1.01).is_none() && !bias(0.01).is_none() && !yaw(1.0).is_none());
        let deskew = LaserCalibration {
            deskew: true,
            ..Default::default()
        };
        assert!(!deskew.is_none() && !deskew.corrects_ranges() && deskew.validate().is_ok());
    }

    #[test]
    fn scaled_intensities_by_hand_leave_the_ranges_alone() {
        // A driver reporting 0-1: a mirror met head on at 0.99 is 252.45 on
        // the 8-bit scale, over Zhu's 250; 0.5 is 127.5. NaN stays NaN.
        let c = LaserCalibration {
            intensity_scale: 255.0,
            ..Default::default()
        };
        assert!(!c.is_none() && !c.corrects_ranges());
        let scan = Scan {
            range_max: 10.0,
            ranges: vec![2.0, 3.0, f32::INFINITY],
            intensities: vec![0.99, 0.5, f32::NAN],
            ..Default::default()
        };
        let fixed = c.corrected_scan(&scan);
        assert!(
            (fixed.intensities[0] - 252.45).abs() < 1e-4,
            "{:?}",
            fixed.intensities
        );
        assert_eq!(fixed.intensities[1], 127.5);
        assert!(fixed.intensities[2].is_nan());
        assert_eq!(fixed.ranges[..2], scan.ranges[..2]);
        assert_eq!(fixed.range_max, 10.0);
        assert!(matches!(c.corrected(Cow::Borrowed(&scan)), Cow::Owned(_)));
        assert_eq!(c.describe(), "reporting intensities on a scale of 0 to 1");
        // No intensities, none made up.
        let bare = Scan {
            intensities: Vec::new(),
            ..scan.clone()
        };
        assert!(c.corrected_scan(&bare).intensities.is_empty());
        for bad in [0.0, -255.0, f64::NAN, f64::INFINITY, 1e7] {
            let c = LaserCalibration {
                intensity_scale: bad,
                ..Default::default()
            };
            assert!(
                c.validate().unwrap_err().contains("intensity_scale"),
                "{bad}"
            );
        }
        assert!(c.validate().is_ok());
    }
}
