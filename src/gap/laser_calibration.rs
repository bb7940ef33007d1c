//! What a found sensor model tells detection: a laser turned from its mount
//! (`mount_yaw`) or sitting off it (`mount_offset`), sweeps stamped late
//! (`latency`), ranges offset or scaled (`range_bias`, `range_scale`) and
//! beams measured over the sweep's time (`motion_distortion`) are what the
//! detectors can undo ([`LaserCalibration`], `[laser]` of the parameters).
//! The other catalog effects are the sensor's noise and losses, which
//! detection already tolerates.

use crate::record::LaserCalibration;
use crate::sim::{Effect, SensorModel};

/// The laser calibration `model` implies (`None`: it has no such effect, or
/// one a calibration cannot hold, like a turn beyond
/// [`crate::record::MAX_MOUNT_YAW_DEG`], which is a different mount). The
/// model applies its effects in order, so its range effects compose in
/// order: a bias then a scale reports `s (r + b)`, a scale then a bias
/// `s r + b`; the calibration holds the sum as `range_scale r + range_bias_m`.
pub fn detection_calibration(model: &SensorModel) -> Option<LaserCalibration> {
    let mut c = LaserCalibration::default();
    for e in &model.effects {
        match e {
            Effect::MountYaw(m) => c.mount_yaw_deg = m.yaw_deg,
            Effect::MountOffset(m) => (c.mount_x_m, c.mount_y_m) = (m.x_m, m.y_m),
            Effect::Latency(l) => c.latency_s = l.latency_s,
            Effect::RangeBias(b) => c.range_bias_m += b.bias_m,
            Effect::RangeScale(s) => {
                c.range_scale *= s.scale;
                c.range_bias_m *= s.scale;
            }
            Effect::MotionDistortion(_) => c.deskew = true,
            _ => {}
        }
    }
    (!c.is_none() && c.validate().is_ok()).then_some(c)
}

/// The lines of a parameter file that give detection `c`, to paste under
/// `--params` (a `[laser]` section; fields at their default left out).
pub fn params_lines(c: &LaserCalibration) -> String {
    let none = LaserCalibration::default();
    let mut s = String::from("[laser]\n");
    // `{:?}` writes whole numbers as floats (2.0), which TOML reads back as such.
    if c.mount_yaw_deg != none.mount_yaw_deg {
        s += &format!("mount_yaw_deg = {:?}\n", c.mount_yaw_deg);
    }
    if c.mount_x_m != none.mount_x_m {
        s += &format!("mount_x_m = {:?}\n", c.mount_x_m);
    }
    if c.mount_y_m != none.mount_y_m {
        s += &format!("mount_y_m = {:?}\n", c.mount_y_m);
    }
    if c.latency_s != none.latency_s {
        s += &format!("latency_s = {:?}\n", c.latency_s);
    }
    if c.range_bias_m != none.range_bias_m {
        s += &format!("range_bias_m = {:?}\n", c.range_bias_m);
    }
    if c.range_scale != none.range_scale {
        s += &format!("range_scale = {:?}\n", c.range_scale);
    }
    if c.deskew != none.deskew {
        s += &format!("deskew = {}\n", c.deskew);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::Params;
    use crate::sim::effects::{MountOffset, MountYaw, RangeBias, RangeScale};

    fn with(effects: &[Effect]) -> SensorModel {
        let mut m = SensorModel::default();
        m.effects.extend(effects.iter().cloned());
        m
    }

    fn yaw(yaw_deg: f64) -> Effect {
        Effect::MountYaw(MountYaw { yaw_deg })
    }

    fn bias(bias_m: f64) -> Effect {
        Effect::RangeBias(RangeBias { bias_m })
    }

    fn scale(scale: f64) -> Effect {
        Effect::RangeScale(RangeScale { scale })
    }

    #[test]
    fn a_turned_mount_becomes_the_parameters_laser_section() {
        assert_eq!(detection_calibration(&SensorModel::default()), None);
        assert_eq!(detection_calibration(&with(&[yaw(0.0)])), None);
        assert_eq!(detection_calibration(&with(&[yaw(120.0)])), None);
        let c = detection_calibration(&with(&[yaw(-2.25)])).unwrap();
        assert_eq!(c.mount_yaw_deg, -2.25);
        assert!(!c.corrects_ranges());
        // The printed lines are a parameter file that gives the same turn.
        let p = Params::from_toml_str(&params_lines(&c)).unwrap();
        assert_eq!(p.laser, c);
        // A whole number of degrees is still written as a float TOML reads back.
        let two = detection_calibration(&with(&[yaw(2.0)])).unwrap();
        assert_eq!(params_lines(&two), "[laser]\nmount_yaw_deg = 2.0\n");
        assert_eq!(
            Params::from_toml_str(&params_lines(&two)).unwrap().laser,
            two
        );
        assert_eq!(two.describe(), "turned 2.0000 deg from its mount");
    }

    #[test]
    fn a_laser_off_its_mount_becomes_the_laser_section_with_its_turn() {
        let offset = |x_m, y_m| Effect::MountOffset(MountOffset { x_m, y_m });
        assert_eq!(detection_calibration(&with(&[offset(0.0, 0.0)])), None);
        assert_eq!(detection_calibration(&with(&[offset(1.5, 0.0)])), None);
        let c = detection_calibration(&with(&[offset(0.08, -0.05), yaw(1.0)])).unwrap();
        assert_eq!(
            (c.mount_x_m, c.mount_y_m, c.mount_yaw_deg),
            (0.08, -0.05, 1.0)
        );
        assert_eq!(
            params_lines(&c),
            "[laser]\nmount_yaw_deg = 1.0\nmount_x_m = 0.08\nmount_y_m = -0.05\n"
        );
        assert_eq!(Params::from_toml_str(&params_lines(&c)).unwrap().laser, c);
        assert_eq!(
            c.describe(),
            "turned 1.0000 deg from its mount, sitting 0.0800 m ahead of and -0.0500 m left of its mount"
        );
    }

    #[test]
    fn a_late_stamp_becomes_the_laser_sections_latency() {
        use crate::sim::effects::Latency;
        let late = |latency_s| Effect::Latency(Latency { latency_s });
        assert_eq!(detection_calibration(&with(&[late(0.0)])), None);
        assert_eq!(detection_calibration(&with(&[late(3.0)])), None);
        let c = detection_calibration(&with(&[late(0.035)])).unwrap();
        assert_eq!(c.latency_s, 0.035);
        assert_eq!(params_lines(&c), "[laser]\nlatency_s = 0.035\n");
        assert_eq!(Params::from_toml_str(&params_lines(&c)).unwrap().laser, c);
    }

    #[test]
    fn range_effects_compose_in_the_models_order() {
        // By hand: a bias of 5 cm then a scale of 1.02 reports
        // 1.02 (r + 0.05) = 1.02 r + 0.051; the other order 1.02 r + 0.05.
        let bias_first = detection_calibration(&with(&[bias(0.05), scale(1.02)])).unwrap();
        assert!((bias_first.range_scale - 1.02).abs() < 1e-12);
        assert!((bias_first.range_bias_m - 0.051).abs() < 1e-12);
        let scale_first = detection_calibration(&with(&[scale(1.02), bias(0.05)])).unwrap();
        assert!((scale_first.range_bias_m - 0.05).abs() < 1e-12);
        // Corrected, a reported 2.0 m is the true range either way.
        let true_range = |c: &LaserCalibration| (2.0 - c.range_bias_m) / c.range_scale;
        assert!((true_range(&bias_first) - (2.0 / 1.02 - 0.05)).abs() < 1e-12);
        assert!((true_range(&scale_first) - (1.95 / 1.02)).abs() < 1e-12);
        let p = Params::from_toml_str(&params_lines(&bias_first)).unwrap();
        assert_eq!(p.laser, bias_first);
        assert_eq!(
            scale_first.describe(),
            "reporting 1.0200 r + 0.0500 m for a true range r"
        );
        // A bias no calibration holds gives none.
        assert_eq!(detection_calibration(&with(&[bias(5.0)])), None);
    }

    #[test]
    fn beams_measured_over_the_sweep_ask_for_deskewing() {
        let distorted = Effect::MotionDistortion(Default::default());
        let c = detection_calibration(&with(std::slice::from_ref(&distorted))).unwrap();
        assert!(c.deskew && c.mount_yaw_deg == 0.0 && !c.corrects_ranges());
        assert_eq!(params_lines(&c), "[laser]\ndeskew = true\n");
        assert_eq!(Params::from_toml_str(&params_lines(&c)).unwrap().laser, c);
        assert_eq!(
            c.describe(),
            "sweeping while the robot moves (each beam placed by the pose at its own time)"
        );
        // With a turn as well, both are given.
        let both = detection_calibration(&with(&[yaw(1.5), distorted])).unwrap();
        assert!(both.deskew && both.mount_yaw_deg == 1.5);
        assert_eq!(
            Params::from_toml_str(&params_lines(&both)).unwrap().laser,
            both
        );
    }
}
