//! Building ROS 2 messages (and their channels) from mirrorscope's types.

use super::messages::*;
use super::schemas::{RosType, schema_text};
use crate::geom::Pose2;
use crate::record::{RawChannel, Scan};

/// A CDR channel of a known type on `topic`.
pub fn cdr_channel(ty: RosType, topic: &str) -> RawChannel {
    RawChannel {
        topic: topic.into(),
        schema_name: ty.schema_name().into(),
        schema_encoding: "ros2msg".into(),
        schema_data: schema_text(ty).as_bytes().to_vec(),
        message_encoding: "cdr".into(),
        metadata: Default::default(),
    }
}

/// The JSON world channel (`mirrorscope.World`).
pub fn world_channel(topic: &str) -> RawChannel {
    RawChannel {
        topic: topic.into(),
        schema_name: "mirrorscope.World".into(),
        schema_encoding: "jsonschema".into(),
        schema_data: br#"{"type":"object"}"#.to_vec(),
        message_encoding: "json".into(),
        metadata: Default::default(),
    }
}

fn header(stamp_ns: i64, frame_id: &str) -> Header {
    Header {
        stamp: Time::from_ns(stamp_ns),
        frame_id: frame_id.into(),
    }
}

/// A `LaserScan` of `scan` stamped `stamp_ns`.
pub fn laser_scan_msg(stamp_ns: i64, scan: &Scan) -> LaserScanMsg {
    let n = scan.len();
    LaserScanMsg {
        header: header(stamp_ns, &scan.frame_id),
        angle_min: scan.angle_min,
        angle_max: scan.angle_min + scan.angle_increment * n.saturating_sub(1) as f32,
        angle_increment: scan.angle_increment,
        time_increment: scan.time_increment,
        scan_time: scan.scan_time,
        range_min: scan.range_min,
        range_max: scan.range_max,
        ranges: scan.ranges.clone(),
        intensities: scan.intensities.clone(),
    }
}

/// An `Odometry` of `child` (usually `base_link`) in `frame`, with planar speed `v`
/// (m/s, forward) and turn rate `w` (rad/s).
pub fn odometry_msg(
    stamp_ns: i64,
    frame: &str,
    child: &str,
    pose: Pose2,
    v: f64,
    w: f64,
) -> OdometryMsg {
    let mut msg = OdometryMsg {
        header: header(stamp_ns, frame),
        child_frame_id: child.into(),
        ..Default::default()
    };
    msg.pose.pose = PoseMsg::from_pose2(pose);
    msg.twist.twist.linear.x = v;
    msg.twist.twist.angular.z = w;
    msg
}

/// A `TFMessage` of planar transforms `parent` -> child at height `z`.
pub fn tf_msg(stamp_ns: i64, parent: &str, children: &[(String, Pose2)], z: f64) -> TfMessageMsg {
    TfMessageMsg {
        transforms: children
            .iter()
            .map(|(child, p)| {
                let rotation = Quaternion::from_yaw(p.yaw);
                transform_msg(stamp_ns, parent, child, [p.x, p.y, z], rotation)
            })
            .collect(),
    }
}

/// `child`'s pose in `parent` at `stamp_ns`: at `xyz`, turned by `rotation`.
pub fn transform_msg(
    stamp_ns: i64,
    parent: &str,
    child: &str,
    xyz: [f64; 3],
    rotation: Quaternion,
) -> TransformStampedMsg {
    let [x, y, z] = xyz;
    TransformStampedMsg {
        header: header(stamp_ns, parent),
        child_frame_id: child.into(),
        transform: TransformMsg {
            translation: Vector3 { x, y, z },
            rotation,
        },
    }
}

/// An ultrasonic `Range` (no `variance`: the layout before ROS 2 Jazzy).
pub fn range_msg(stamp_ns: i64, frame: &str, fov: f32, min: f32, max: f32, range: f32) -> RangeMsg {
    RangeMsg {
        header: header(stamp_ns, frame),
        radiation_type: 0,
        field_of_view: fov,
        min_range: min,
        max_range: max,
        range,
    }
}
