//! The laser's and the sonars' mounts on the robot, from `/tf_static` (and
//! the fixed transforms of `/tf`), as tf2 would place them: composed along
//! the frames' tree from the frame the poses are of (`base_link`, or the
//! pose source's own frame), then laid on the plane ([`crate::io::ros::planar`]).

use nalgebra::Isometry3;

use super::ros::{TfBuffer, frame_name, planar};
use crate::geom::Pose2;
use crate::record::SonarMount;

/// The frame the spec puts the robot's pose on.
pub const BODY_FRAME: &str = "base_link";

/// A tilt from level beyond this is worth a warning, degrees: at 2 deg a
/// beam 10 m out is 35 cm above or below the laser's height.
const TILT_WARNING_DEG: f64 = 2.0;

/// Where the sensors are on the robot.
#[derive(Debug, Clone, Default)]
pub struct Mounts {
    /// The laser's mount in the robot's frame (identity when the transforms
    /// do not give it).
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
/// when the pose source names one) or else [`BODY_FRAME`], or else the root
/// of the sensor's tree (with a warning). `buffer` holds `/tf_static` and
/// the moving transforms read (`sources` names them for the warnings): one
/// on `/tf` that never moves is a mount (ROS 1's `static_transform_publisher`
/// published them so); a sensor mounted only through transforms that move
/// is placed as they stand at `first_stamp` (the first scan's), or where
/// they are first given when that is later, with a warning.
pub fn decode_mounts(
    buffer: &TfBuffer,
    sources: &str,
    name: &str,
    laser_frame: &str,
    body: Option<&str>,
    first_stamp: Option<i64>,
) -> Mounts {
    let laser_frame = match frame_name(laser_frame) {
        "" => "laser",
        f => f,
    };
    let mut tree = buffer.statics.clone();
    for (parent, child, pose) in buffer.fixed_moving() {
        if tree.parent_of(&child).is_none() {
            tree.insert_pose(parent, child, pose);
        }
    }
    let sonar_frames: Vec<String> = tree
        .children()
        .filter(|c| c.starts_with("sonar"))
        .map(str::to_string)
        .collect();
    let bodies: Vec<&str> = body
        .map(frame_name)
        .filter(|b| !b.is_empty())
        .into_iter()
        .chain([BODY_FRAME])
        .collect();
    let mut mounts = Mounts::default();
    let place = |sensor: &str, warnings: &mut Vec<String>| -> Option<Isometry3<f64>> {
        if !buffer.contains(sensor) {
            return None;
        }
        if let Some(m) = bodies.iter().find_map(|b| tree.between(b, sensor)) {
            return Some(m);
        }
        // At the first scan, else where the moving transforms first give it
        // (a joint's states often begin a little after the first sweep).
        let at = |t: i64| {
            bodies
                .iter()
                .find_map(|b| Some((*b, buffer.between_at(b, sensor, t).ok()?)))
        };
        let first_given = || {
            let (_, from, to) = buffer.moving_span(sensor)?;
            (from <= to).then_some(from)
        };
        let looked_up = match first_stamp.and_then(at) {
            Some((b, m)) => Some((b, m, true)),
            None => first_given().and_then(at).map(|(b, m)| (b, m, false)),
        };
        if let Some((b, m, at_first_scan)) = looked_up {
            let moving: Vec<String> = buffer
                .moving_above(sensor)
                .into_iter()
                .filter(|edge| !buffer.moving_above(b).contains(edge))
                .map(|(parent, child)| format!("`{parent}` -> `{child}`"))
                .collect();
            let when = if at_first_scan {
                "at the first scan"
            } else {
                "where they first give it (after the first scan)"
            };
            warnings.push(format!(
                "{name}: `{sensor}` is mounted on `{b}` through transforms that move on {sources} ({}): its mount {when} is used throughout",
                moving.join(", ")
            ));
            return Some(m);
        }
        if !tree.contains(sensor) {
            warnings.push(format!(
                "{name}: {sources} places `{sensor}` only through transforms that move, and not on `{}` at the first scan: its mount is taken as none",
                bodies[0]
            ));
            return None;
        }
        match tree.in_root(sensor) {
            Some((root, m)) => {
                warnings.push(format!(
                    "{name}: {sources} does not connect `{sensor}` to `{}`: mounted relative to `{root}`, the root of its frames",
                    bodies[0]
                ));
                Some(m)
            }
            None => {
                warnings.push(format!(
                    "{name}: {sources} loops above `{sensor}`: its mount is taken as none"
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
                    "{name}: {sources} tilts the laser ({laser_frame}) {:.1} deg from level: its beams are taken as level",
                    m.tilt_deg
                ));
            }
            mounts.laser = m.pose;
            mounts.laser_upside_down = m.upside_down;
        }
        None if !sources.is_empty() && !buffer.contains(laser_frame) => {
            warnings.push(format!(
                "{name}: {sources} has no transform to the scans' frame `{laser_frame}`: the laser is taken to sit at the robot's origin, facing ahead"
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
