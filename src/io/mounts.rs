//! The laser's and the sonars' mounts on the robot, from `/tf_static`, as
//! tf2 would place them: composed along the frames' tree from the frame the
//! poses are of (`base_link`, or the odometry's own `child_frame_id`), then
//! laid on the plane ([`crate::io::ros::planar`]).

use nalgebra::Isometry3;

use super::assemble::{ProblemLog, ros_type};
use super::ros::{RosType, TfMessageMsg, TfTree, decode_cdr, frame_name, planar};
use crate::geom::Pose2;
use crate::record::{RawStore, SonarMount};

/// The frame the spec puts the robot's pose on.
pub const BODY_FRAME: &str = "base_link";

/// A tilt from level beyond this is worth a warning, degrees: at 2 deg a
/// beam 10 m out is 35 cm above or below the laser's height.
const TILT_WARNING_DEG: f64 = 2.0;

/// Where the sensors are on the robot.
#[derive(Debug, Clone, Default)]
pub struct Mounts {
    /// The laser's mount in the robot's frame (identity when `/tf_static`
    /// does not give it).
    pub laser: Pose2,
    /// Whether the laser is mounted upside down.
    pub laser_upside_down: bool,
    /// Each `sonar*` frame's mount, in the order `/tf_static` first names them.
    pub sonars: Vec<SonarMount>,
    /// What the file's transforms left unsure, for the recording's warnings.
    pub warnings: Vec<String>,
}

/// The mounts of the laser (whose scans are in `laser_frame`, `laser` when
/// they name none) and the sonars, relative to `body` (the poses' own frame
/// when the pose topic names one) or else [`BODY_FRAME`], or else the root
/// of the sensor's tree (with a warning). A message that does not decode is
/// logged in `problems` and skipped, a transform tf2 would refuse dropped.
pub fn decode_mounts(
    raw: &RawStore,
    name: &str,
    laser_frame: &str,
    body: Option<&str>,
    problems: &mut ProblemLog,
) -> Mounts {
    let laser_frame = match frame_name(laser_frame) {
        "" => "laser",
        f => f,
    };
    let mut tree = TfTree::default();
    let mut sonar_frames: Vec<String> = Vec::new();
    let channel = raw
        .channel_by_topic("/tf_static")
        .filter(|&c| ros_type(&raw.channels[c]) == Some(RosType::TfMessage));
    for m in channel.into_iter().flat_map(|c| raw.messages_of(c)) {
        let tf: TfMessageMsg = match decode_cdr(&m.data) {
            Ok(tf) => tf,
            Err(e) => {
                problems.push("/tf_static", m.log_time, &e.to_string());
                continue;
            }
        };
        for t in &tf.transforms {
            if let Err(why) = tree.insert(t) {
                // The message's other transforms stand.
                let what = format!("{why}: that transform dropped");
                problems.repaired("/tf_static", m.log_time, &what);
                continue;
            }
            let child = frame_name(&t.child_frame_id);
            if child.starts_with("sonar") && !sonar_frames.iter().any(|f| f == child) {
                sonar_frames.push(child.to_string());
            }
        }
    }
    let bodies: Vec<&str> = body
        .map(frame_name)
        .filter(|b| !b.is_empty())
        .into_iter()
        .chain([BODY_FRAME])
        .collect();
    let mut mounts = Mounts::default();
    let place = |sensor: &str, warnings: &mut Vec<String>| -> Option<Isometry3<f64>> {
        if !tree.contains(sensor) {
            return None;
        }
        if let Some(m) = bodies.iter().find_map(|b| tree.between(b, sensor)) {
            return Some(m);
        }
        match tree.in_root(sensor) {
            Some((root, m)) => {
                warnings.push(format!(
                    "{name}: /tf_static does not connect `{sensor}` to `{}`: mounted relative to `{root}`, the root of its frames",
                    bodies[0]
                ));
                Some(m)
            }
            None => {
                warnings.push(format!(
                    "{name}: /tf_static loops above `{sensor}`: its mount is taken as none"
                ));
                None
            }
        }
    };
    let mut warnings = Vec::new();
    match place(laser_frame, &mut warnings) {
        Some(m) => {
            let m = planar(&m);
            if m.tilt_deg > TILT_WARNING_DEG {
                warnings.push(format!(
                    "{name}: /tf_static tilts the laser ({laser_frame}) {:.1} deg from level: its beams are taken as level",
                    m.tilt_deg
                ));
            }
            mounts.laser = m.pose;
            mounts.laser_upside_down = m.upside_down;
        }
        None if channel.is_some() && !tree.contains(laser_frame) => {
            warnings.push(format!(
                "{name}: /tf_static has no transform to the scans' frame `{laser_frame}`: the laser is taken to sit at the robot's origin, facing ahead"
            ));
        }
        None => {}
    }
    for frame in sonar_frames {
        if let Some(m) = place(&frame, &mut warnings) {
            mounts.sonars.push(SonarMount {
                frame_id: frame,
                pose: planar(&m).pose,
            });
        }
    }
    mounts.warnings = warnings;
    mounts
}
