//! Serde mirrors of the ROS 2 message layouts (field order is the wire order).

use serde::{Deserialize, Serialize};
use serde_big_array::BigArray;

use crate::geom::Pose2;

/// `builtin_interfaces/msg/Time`
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds, 0..1e9.
    pub nanosec: u32,
}

impl Time {
    /// Nanoseconds since the epoch.
    pub fn to_ns(self) -> i64 {
        self.sec as i64 * 1_000_000_000 + self.nanosec as i64
    }

    /// From nanoseconds since the epoch (saturating outside the i32 second range).
    pub fn from_ns(ns: i64) -> Time {
        let sec = ns.div_euclid(1_000_000_000);
        let nanosec = ns.rem_euclid(1_000_000_000) as u32;
        Time {
            sec: sec.clamp(i32::MIN as i64, i32::MAX as i64) as i32,
            nanosec,
        }
    }
}

/// `std_msgs/msg/Header`
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Header {
    /// Stamp.
    pub stamp: Time,
    /// Frame id.
    pub frame_id: String,
}

/// `sensor_msgs/msg/LaserScan`
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LaserScanMsg {
    /// Header.
    pub header: Header,
    /// Start angle, rad.
    pub angle_min: f32,
    /// End angle, rad.
    pub angle_max: f32,
    /// Angular step, rad.
    pub angle_increment: f32,
    /// Time between beams, s.
    pub time_increment: f32,
    /// Time between scans, s.
    pub scan_time: f32,
    /// Minimum range, m.
    pub range_min: f32,
    /// Maximum range, m.
    pub range_max: f32,
    /// Ranges, m.
    pub ranges: Vec<f32>,
    /// Intensities (device units).
    pub intensities: Vec<f32>,
}

/// `geometry_msgs/msg/Vector3` (also `Point`)
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// x
    pub x: f64,
    /// y
    pub y: f64,
    /// z
    pub z: f64,
}

/// `geometry_msgs/msg/Quaternion`
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x
    pub x: f64,
    /// y
    pub y: f64,
    /// z
    pub z: f64,
    /// w
    pub w: f64,
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion::from_yaw(0.0)
    }
}

impl Quaternion {
    /// The rotation about z by `yaw` radians.
    pub fn from_yaw(yaw: f64) -> Quaternion {
        let (s, c) = (yaw * 0.5).sin_cos();
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }
    }

    /// Heading about z (the yaw of the ZYX Euler decomposition).
    pub fn yaw(&self) -> f64 {
        let siny_cosp = 2.0 * (self.w * self.z + self.x * self.y);
        let cosy_cosp = 1.0 - 2.0 * (self.y * self.y + self.z * self.z);
        siny_cosp.atan2(cosy_cosp)
    }
}

/// `geometry_msgs/msg/Pose`
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseMsg {
    /// Position.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

impl PoseMsg {
    /// The planar part.
    pub fn to_pose2(&self) -> Pose2 {
        Pose2::new(self.position.x, self.position.y, self.orientation.yaw())
    }

    /// A pose in the plane.
    pub fn from_pose2(p: Pose2) -> PoseMsg {
        PoseMsg {
            position: Vector3 {
                x: p.x,
                y: p.y,
                z: 0.0,
            },
            orientation: Quaternion::from_yaw(p.yaw),
        }
    }
}

/// `geometry_msgs/msg/PoseWithCovariance`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// Pose.
    pub pose: PoseMsg,
    /// Row-major 6x6 covariance.
    #[serde(with = "BigArray")]
    pub covariance: [f64; 36],
}

impl Default for PoseWithCovariance {
    fn default() -> Self {
        Self {
            pose: PoseMsg::default(),
            covariance: [0.0; 36],
        }
    }
}

/// `geometry_msgs/msg/Twist`
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity.
    pub linear: Vector3,
    /// Angular velocity.
    pub angular: Vector3,
}

/// `geometry_msgs/msg/TwistWithCovariance`
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// Twist.
    pub twist: Twist,
    /// Row-major 6x6 covariance.
    #[serde(with = "BigArray")]
    pub covariance: [f64; 36],
}

impl Default for TwistWithCovariance {
    fn default() -> Self {
        Self {
            twist: Twist::default(),
            covariance: [0.0; 36],
        }
    }
}

/// `nav_msgs/msg/Odometry`
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct OdometryMsg {
    /// Header (frame of the pose).
    pub header: Header,
    /// Frame of the twist.
    pub child_frame_id: String,
    /// Pose.
    pub pose: PoseWithCovariance,
    /// Twist.
    pub twist: TwistWithCovariance,
}

/// `geometry_msgs/msg/PoseWithCovarianceStamped`
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseWithCovarianceStampedMsg {
    /// Header.
    pub header: Header,
    /// Pose.
    pub pose: PoseWithCovariance,
}

/// `sensor_msgs/msg/Range` up to ROS 2 Iron (no `variance`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RangeMsg {
    /// Header.
    pub header: Header,
    /// 0 ultrasound, 1 infrared.
    pub radiation_type: u8,
    /// Cone opening, rad.
    pub field_of_view: f32,
    /// Minimum range, m.
    pub min_range: f32,
    /// Maximum range, m.
    pub max_range: f32,
    /// Range, m.
    pub range: f32,
}

/// `sensor_msgs/msg/Range` from ROS 2 Jazzy on (with `variance`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RangeWithVarianceMsg {
    /// Header.
    pub header: Header,
    /// 0 ultrasound, 1 infrared.
    pub radiation_type: u8,
    /// Cone opening, rad.
    pub field_of_view: f32,
    /// Minimum range, m.
    pub min_range: f32,
    /// Maximum range, m.
    pub max_range: f32,
    /// Range, m.
    pub range: f32,
    /// Range variance, m^2.
    pub variance: f32,
}

/// `geometry_msgs/msg/Transform`
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TransformMsg {
    /// Translation.
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}

/// `geometry_msgs/msg/TransformStamped`
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TransformStampedMsg {
    /// Header (the parent frame).
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// Child in parent.
    pub transform: TransformMsg,
}

/// `tf2_msgs/msg/TFMessage`
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TfMessageMsg {
    /// Transforms.
    pub transforms: Vec<TransformStampedMsg>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::ros::{decode_cdr, encode_cdr};

    #[test]
    fn time_round_trips_negative_and_positive() {
        for ns in [0i64, 1, 1_500_000_000, -1, -1_500_000_001] {
            assert_eq!(Time::from_ns(ns).to_ns(), ns);
        }
    }

    #[test]
    fn yaw_from_quaternion() {
        for yaw in [-3.0, -1.0, 0.0, 0.5, 3.1] {
            assert!((Quaternion::from_yaw(yaw).yaw() - yaw).abs() < 1e-12);
        }
    }

    /// Worked out by hand from the XCDR1 rules: header, then i32 sec, u32 nanosec,
    /// string (u32 length incl. NUL), padding to 4, u8, padding to 4, four f32.
    #[test]
    fn range_layout_by_hand() {
        let msg = RangeMsg {
            header: Header {
                stamp: Time { sec: 1, nanosec: 2 },
                frame_id: "s".into(),
            },
            radiation_type: 0,
            field_of_view: 0.5,
            min_range: 0.25,
            max_range: 5.0,
            range: 2.0,
        };
        let bytes = encode_cdr(&msg).unwrap();
        let mut expected = vec![0u8, 1, 0, 0];
        expected.extend(1i32.to_le_bytes());
        expected.extend(2u32.to_le_bytes());
        expected.extend(2u32.to_le_bytes());
        expected.extend(b"s\0");
        expected.push(0); // radiation_type right after the string (no alignment for u8)
        expected.push(0); // pad to 4
        for v in [0.5f32, 0.25, 5.0, 2.0] {
            expected.extend(v.to_le_bytes());
        }
        assert_eq!(bytes, expected);
        assert_eq!(decode_cdr::<RangeMsg>(&bytes).unwrap(), msg);
    }

    #[test]
    fn big_endian_laserscan_decodes_like_little_endian() {
        let msg = LaserScanMsg {
            header: Header {
                stamp: Time { sec: 3, nanosec: 4 },
                frame_id: "laser".into(),
            },
            angle_min: -1.5,
            angle_increment: 0.25,
            ranges: vec![1.0, 2.5, f32::INFINITY],
            intensities: vec![10.0, 250.0, 0.0],
            ..Default::default()
        };
        let body = cdr_encoding::to_vec::<_, byteorder::BigEndian>(&msg).unwrap();
        let mut be = vec![0u8, 0, 0, 0];
        be.extend(body);
        assert_eq!(decode_cdr::<LaserScanMsg>(&be).unwrap(), msg);
        assert_eq!(
            decode_cdr::<LaserScanMsg>(&encode_cdr(&msg).unwrap()).unwrap(),
            msg
        );
        // An unknown representation (e.g. PL_CDR) is refused, not misread.
        be[1] = 2;
        assert!(decode_cdr::<LaserScanMsg>(&be).is_err());
    }

    #[test]
    fn big_endian_decodes() {
        let mut be = vec![0u8, 0, 0, 0];
        be.extend(7i32.to_be_bytes());
        be.extend(9u32.to_be_bytes());
        be.extend(1u32.to_be_bytes());
        be.push(0);
        let h: Header = decode_cdr(&be).unwrap();
        assert_eq!(h.stamp, Time { sec: 7, nanosec: 9 });
        assert_eq!(h.frame_id, "");
    }
}

/// `nav_msgs/msg/MapMetaData`
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MapMetaDataMsg {
    /// When the map was loaded.
    pub map_load_time: Time,
    /// Cell side, m.
    pub resolution: f32,
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Pose of cell (0, 0)'s corner in the map frame.
    pub origin: PoseMsg,
}

/// `nav_msgs/msg/OccupancyGrid`
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct OccupancyGridMsg {
    /// Header (frame `map`).
    pub header: Header,
    /// Geometry.
    pub info: MapMetaDataMsg,
    /// Row-major from (0, 0), rows along y: -1 unknown, else occupancy in percent.
    pub data: Vec<i8>,
}
