//! Trajectory files and a unicycle that follows their waypoints.

use serde::{Deserialize, Serialize};

use crate::geom::{Pose2, normalize_angle};

/// Which laser the run carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LaserPreset {
    /// 10 Hz, 720 beams over 360 degrees, range 12 m.
    #[default]
    Default,
    /// 37.5 Hz, 361 beams over 180 degrees, range 20 m (SICK LMS-like).
    Sick,
}

/// A trajectory file (TOML).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trajectory {
    /// Points to drive through, metres, map frame; the robot starts at the first.
    pub waypoints: Vec<[f64; 2]>,
    /// Forward speed, m/s.
    #[serde(default = "default_speed")]
    pub speed: f64,
    /// Largest turn rate, degrees per second.
    #[serde(default = "default_turn_rate")]
    pub max_turn_rate_deg: f64,
    /// How many times the waypoints are driven (the last leads back to the first between laps).
    #[serde(default = "default_laps")]
    pub laps: u32,
    /// Heading at the start, degrees (default: towards the second waypoint).
    #[serde(default)]
    pub start_yaw_deg: Option<f64>,
    /// The laser.
    #[serde(default)]
    pub laser: LaserPreset,
}

fn default_speed() -> f64 {
    0.5
}
fn default_turn_rate() -> f64 {
    60.0
}
fn default_laps() -> u32 {
    1
}

/// Integration step of the unicycle, seconds.
pub const STEP_S: f64 = 0.01;
/// A waypoint counts as reached within this distance, metres.
const REACHED_M: f64 = 0.05;
/// Turn-rate gain on the heading error, 1/s.
const HEADING_GAIN: f64 = 3.0;
/// The run stops after this long whatever happens, seconds.
const MAX_DURATION_S: f64 = 3600.0;

/// A sample of the driven path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionSample {
    /// Time since the start, seconds.
    pub t: f64,
    /// Pose.
    pub pose: Pose2,
    /// Forward speed, m/s.
    pub v: f64,
    /// Turn rate, rad/s.
    pub w: f64,
}

impl Trajectory {
    /// Parses and validates a trajectory file's text.
    pub fn from_toml_str(text: &str) -> Result<Trajectory, String> {
        let t: Trajectory = toml::from_str(text).map_err(|e| e.to_string())?;
        t.validate()?;
        Ok(t)
    }

    /// Checks the fields.
    pub fn validate(&self) -> Result<(), String> {
        if self.waypoints.len() < 2 {
            return Err("need at least two waypoints".into());
        }
        if let Some(i) = self
            .waypoints
            .iter()
            .position(|p| !(p[0].is_finite() && p[1].is_finite()))
        {
            return Err(format!("waypoint {i} is not finite"));
        }
        if !(self.speed > 0.0 && self.speed <= 5.0) {
            return Err(format!("speed {} m/s outside (0, 5]", self.speed));
        }
        if !(self.max_turn_rate_deg > 0.0 && self.max_turn_rate_deg <= 720.0) {
            return Err(format!(
                "max_turn_rate_deg {} outside (0, 720]",
                self.max_turn_rate_deg
            ));
        }
        if self.laps == 0 || self.laps > 100 {
            return Err(format!("laps {} outside 1..100", self.laps));
        }
        Ok(())
    }

    /// Drives the unicycle through the waypoints: it turns towards the next one at
    /// most at `max_turn_rate_deg`, slows down while facing away, and stops at the
    /// last waypoint of the last lap. Samples every `STEP_S`.
    pub fn drive(&self) -> Vec<MotionSample> {
        let w_max = self.max_turn_rate_deg.to_radians();
        // A closed loop (last = first) goes on from the second waypoint; an open
        // one drives back to the first between laps.
        let closed = self.waypoints.first() == self.waypoints.last();
        let mut targets: Vec<[f64; 2]> = Vec::new();
        for lap in 0..self.laps {
            let from = if lap == 0 || closed { 1 } else { 0 };
            targets.extend(&self.waypoints[from..]);
        }
        let start = self.waypoints[0];
        let first = self.waypoints[1];
        let yaw0 = self
            .start_yaw_deg
            .map(f64::to_radians)
            .unwrap_or_else(|| (first[1] - start[1]).atan2(first[0] - start[0]));
        let mut pose = Pose2::new(start[0], start[1], yaw0);
        let mut samples = vec![MotionSample {
            t: 0.0,
            pose,
            v: 0.0,
            w: 0.0,
        }];
        let mut t = 0.0;
        for target in targets {
            while t < MAX_DURATION_S {
                let (dx, dy) = (target[0] - pose.x, target[1] - pose.y);
                let dist = dx.hypot(dy);
                if dist < REACHED_M {
                    break;
                }
                let err = normalize_angle(dy.atan2(dx) - pose.yaw);
                let w = (HEADING_GAIN * err).clamp(-w_max, w_max);
                // Full speed when facing the target, none when facing away; never overshoot.
                let v = (self.speed * err.cos().max(0.0)).min(dist / STEP_S);
                let yaw_mid = pose.yaw + 0.5 * w * STEP_S;
                pose = Pose2::new(
                    pose.x + v * STEP_S * yaw_mid.cos(),
                    pose.y + v * STEP_S * yaw_mid.sin(),
                    pose.yaw + w * STEP_S,
                );
                t += STEP_S;
                samples.push(MotionSample { t, pose, v, w });
            }
        }
        samples
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_run_takes_distance_over_speed() {
        let t = Trajectory::from_toml_str("waypoints = [[0.0, 0.0], [5.0, 0.0]]\nspeed = 0.5\n")
            .unwrap();
        let path = t.drive();
        let last = path.last().unwrap();
        assert!((last.pose.x - 5.0).abs() < REACHED_M && last.pose.y.abs() < 1e-9);
        // 5 m at 0.5 m/s: 10 s (the last 5 cm are not driven).
        assert!((last.t - 9.9).abs() < 0.02, "{}", last.t);
    }

    #[test]
    fn turns_respect_the_turn_rate_and_laps_repeat() {
        let t = Trajectory::from_toml_str(
            "waypoints = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]\nspeed = 1.0\nmax_turn_rate_deg = 45.0\nlaps = 2\n",
        )
        .unwrap();
        let path = t.drive();
        let w_max = 45f64.to_radians();
        assert!(path.iter().all(|s| s.w.abs() <= w_max + 1e-12));
        // Two laps of the square (back to the start between them), ending at the last corner.
        let last = path.last().unwrap().pose;
        assert!(
            (last.x - 0.0).abs() < 0.1 && (last.y - 4.0).abs() < 0.1,
            "{last:?}"
        );
        let near_start = path
            .iter()
            .filter(|s| s.pose.x.hypot(s.pose.y) < 0.06)
            .count();
        assert!(near_start >= 2, "passes the start again between laps");
    }

    #[test]
    fn bad_files_say_what_is_wrong() {
        assert!(
            Trajectory::from_toml_str("waypoints = [[0.0, 0.0]]")
                .unwrap_err()
                .contains("two waypoints")
        );
        assert!(
            Trajectory::from_toml_str("waypoints = [[0.0, 0.0], [1.0, 0.0]]\nspeed = -1.0")
                .unwrap_err()
                .contains("speed")
        );
        assert!(
            Trajectory::from_toml_str("waypoints = [[0.0, 0.0], [1.0, 0.0]]\nsped = 1.0")
                .unwrap_err()
                .contains("sped")
        );
    }
}
