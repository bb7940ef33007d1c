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
    /// 5.5 Hz, 360 beams over 360 degrees (1 degree apart), range 0.15-12 m
    /// (RPLIDAR A1-like: the coarse lasers of small robots).
    Rplidar,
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
pub const MAX_DURATION_S: f64 = 3600.0;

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
        // The robot stays where it starts while every target counts as reached there.
        let first = self.waypoints[0];
        if self
            .waypoints
            .iter()
            .all(|p| (p[0] - first[0]).hypot(p[1] - first[1]) < REACHED_M)
        {
            return Err(format!(
                "the waypoints lie within {} cm of the first: the robot would not move",
                REACHED_M * 100.0
            ));
        }
        let length = self.path_length();
        // Driving takes at least this long (turns only slow it down): refused
        // rather than simulated for an hour and silently cut.
        if length / self.speed > MAX_DURATION_S {
            return Err(format!(
                "the path is {length:.0} m long: at {} m/s it takes at least {:.0} s, more than \
                 the {MAX_DURATION_S:.0} s a simulation may last (raise speed, or fewer laps)",
                self.speed,
                length / self.speed
            ));
        }
        Ok(())
    }

    /// The waypoints in the order [`Trajectory::drive`] drives to them, every lap's.
    fn targets(&self) -> Vec<[f64; 2]> {
        // A closed loop (last = first) goes on from the second waypoint; an open
        // one drives back to the first between laps.
        let closed = self.waypoints.first() == self.waypoints.last();
        let mut targets: Vec<[f64; 2]> = Vec::new();
        for lap in 0..self.laps {
            let from = if lap == 0 || closed { 1 } else { 0 };
            targets.extend(&self.waypoints[from..]);
        }
        targets
    }

    /// The length of the polyline from the first waypoint through every
    /// target, metres: the shortest path the robot can drive.
    pub fn path_length(&self) -> f64 {
        let Some(&start) = self.waypoints.first() else {
            return 0.0;
        };
        self.targets()
            .iter()
            .scan(start, |at, &p| {
                let d = (p[0] - at[0]).hypot(p[1] - at[1]);
                *at = p;
                Some(d)
            })
            .sum()
    }

    /// Whether `motion` (what [`Trajectory::drive`] gave) stopped at
    /// [`MAX_DURATION_S`] short of the last waypoint.
    pub fn cut_short(&self, motion: &[MotionSample]) -> bool {
        match (motion.last(), self.waypoints.last()) {
            (Some(s), Some(goal)) => {
                s.t >= MAX_DURATION_S && (s.pose.x - goal[0]).hypot(s.pose.y - goal[1]) >= REACHED_M
            }
            _ => false,
        }
    }

    /// Drives the unicycle through the waypoints: it turns towards the next one at
    /// most at `max_turn_rate_deg`, slows down while facing away, and stops at the
    /// last waypoint of the last lap, or after [`MAX_DURATION_S`] (a path that
    /// [`Trajectory::validate`] let through can still take longer, by its turns).
    /// Samples every `STEP_S`.
    pub fn drive(&self) -> Vec<MotionSample> {
        let w_max = self.max_turn_rate_deg.to_radians();
        let targets = self.targets();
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

    fn lab_loop(extra: &str) -> Result<Trajectory, String> {
        Trajectory::from_toml_str(&format!(
            "waypoints = [[1.0, 1.0], [8.0, 1.0], [8.0, 6.0], [5.5, 6.0], [5.5, 3.8], [1.0, 3.8], \
             [1.0, 1.0]]\n{extra}"
        ))
    }

    #[test]
    fn the_path_length_follows_every_lap() {
        // 7 + 5 + 2.5 + 2.2 + 4.5 + 2.8 m round the closed loop.
        let one = lab_loop("speed = 0.5\n").unwrap();
        assert!(
            (one.path_length() - 24.0).abs() < 1e-9,
            "{}",
            one.path_length()
        );
        let three = lab_loop("speed = 0.5\nlaps = 3\n").unwrap();
        assert!((three.path_length() - 72.0).abs() < 1e-9);
        // An open path drives back to its first waypoint between laps: 3 + 3 + 3 m.
        let open =
            Trajectory::from_toml_str("waypoints = [[0.0, 0.0], [3.0, 0.0]]\nlaps = 2\n").unwrap();
        assert!((open.path_length() - 9.0).abs() < 1e-9);
    }

    #[test]
    fn a_path_that_cannot_end_within_the_hour_is_refused() {
        // 24 m at 6 mm/s: at least 4,000 s.
        let e = lab_loop("speed = 0.006\n").unwrap_err();
        assert!(
            e.starts_with("the path is 24 m long: at 0.006 m/s it takes at least 4000 s"),
            "{e}"
        );
        // At 7 mm/s it takes 3,429 s and is driven to its end.
        let t = lab_loop("speed = 0.007\n").unwrap();
        let last = t.drive().last().copied().unwrap();
        assert!((last.pose.x - 1.0).abs() < REACHED_M && (last.pose.y - 1.0).abs() < REACHED_M);
        assert!(last.t < MAX_DURATION_S);
        assert!(!t.cut_short(&t.drive()));
        // 796 m back and forth at 0.23 m/s: 3,461 s of driving, but each of the
        // 199 half turns takes 6 s at 30 deg/s: cut at the hour.
        let t = Trajectory::from_toml_str(
            "waypoints = [[1.0, 1.0], [5.0, 1.0]]\nspeed = 0.23\nlaps = 100\nmax_turn_rate_deg = 30.0\n",
        )
        .unwrap();
        let path = t.drive();
        assert!(t.cut_short(&path));
        assert!((path.last().unwrap().t - MAX_DURATION_S).abs() < 0.02);
    }

    #[test]
    fn waypoints_that_go_nowhere_are_refused() {
        let e = Trajectory::from_toml_str("waypoints = [[1.0, 1.0], [1.01, 1.0], [1.0, 1.02]]\n")
            .unwrap_err();
        assert_eq!(
            e,
            "the waypoints lie within 5 cm of the first: the robot would not move"
        );
    }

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
