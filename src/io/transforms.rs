//! A recording's transforms: `/tf_static` and a `/tf` channel read into a
//! [`TfBuffer`], and the robot's poses composed from it when no pose topic
//! gives them (a robot whose localization publishes `map` -> `odom` and whose
//! drive publishes `odom` -> `base_footprint`, as ROS 2's navigation stack
//! and SLAM nodes do, writes its poses nowhere else).

use super::assemble::{ProblemLog, ros_type};
use super::mounts::BODY_FRAME;
use super::ros::{RosType, TfBuffer, TfMessageMsg, decode_cdr, frame_name, planar};
use crate::record::{PoseTrack, RawStore};

/// The topic ROS gives moving transforms.
pub const TF_TOPIC: &str = "/tf";

/// The topic ROS gives static transforms.
pub const TF_STATIC_TOPIC: &str = "/tf_static";

/// Frames a robot's pose is commonly of, after [`BODY_FRAME`] (REP 105).
const OTHER_BODY_FRAMES: [&str; 1] = ["base_footprint"];

/// `/tf_static` and, when given, the moving transforms of channel `moving`
/// (`/tf`, or another `tf2_msgs/msg/TFMessage` topic). A message that does
/// not decode is logged in `problems` and skipped; a transform that is
/// refused is dropped from its message, the others kept.
pub fn read_transforms(
    raw: &RawStore,
    moving: Option<usize>,
    problems: &mut ProblemLog,
) -> TfBuffer {
    let mut buffer = TfBuffer::default();
    let is_tf = |c: usize| ros_type(&raw.channels[c]) == Some(RosType::TfMessage);
    let statics = raw.channel_by_topic(TF_STATIC_TOPIC).filter(|&c| is_tf(c));
    for (channel, is_static) in [(statics, true), (moving.filter(|&c| is_tf(c)), false)] {
        let Some(c) = channel else { continue };
        let topic = raw.channels[c].topic.clone();
        for m in raw.messages_of(c) {
            let tf: TfMessageMsg = match decode_cdr(&m.data) {
                Ok(tf) => tf,
                Err(e) => {
                    problems.push(&topic, m.log_time, &e.to_string());
                    continue;
                }
            };
            for t in &tf.transforms {
                let inserted = if is_static {
                    buffer.statics.insert(t)
                } else {
                    buffer.insert_moving(t)
                };
                if let Err(why) = inserted {
                    // The message's other transforms stand.
                    problems.repaired(
                        &topic,
                        m.log_time,
                        &format!("{why}: that transform dropped"),
                    );
                }
            }
        }
    }
    buffer.settle();
    buffer
}

/// The `/tf` channel, when the recording has one with messages.
pub fn tf_channel(raw: &RawStore) -> Option<usize> {
    raw.channel_by_topic(TF_TOPIC)
        .filter(|&c| ros_type(&raw.channels[c]) == Some(RosType::TfMessage) && raw.count_of(c) > 0)
}

/// The robot's poses from the transforms: [`BODY_FRAME`] (or
/// `base_footprint`, or else the frame moved last above the scans' frame
/// `laser_frame`) in the root of its frames, with that root and frame;
/// `None` when nothing above any of them moves.
pub fn tf_poses(buffer: &TfBuffer, laser_frame: &str) -> Option<(PoseTrack, String, String)> {
    let lowest_moving = buffer
        .moving_above(laser_frame)
        .first()
        .map(|(_, child)| child.clone());
    let candidates = [BODY_FRAME]
        .into_iter()
        .chain(OTHER_BODY_FRAMES)
        .map(str::to_string)
        .chain(lowest_moving);
    candidates
        .filter(|body| buffer.contains(body))
        .find_map(|body| {
            let (root, poses) = buffer.track(&body)?;
            let samples = poses
                .iter()
                .map(|(t, pose)| (*t, planar(pose).pose))
                .filter(|(_, p)| p.is_finite())
                .collect();
            Some((PoseTrack::new(samples), root, frame_name(&body).to_string()))
        })
}
