//! Ultrasonic readings (`sensor_msgs/msg/Range`) and their mounts.

use crate::geom::Pose2;

/// One sonar reading.
#[derive(Debug, Clone, PartialEq)]
pub struct SonarReading {
    /// Topic it came from, e.g. `/sonar/3`.
    pub topic: String,
    /// `header.frame_id`, e.g. `sonar_3`.
    pub frame_id: String,
    /// `header.stamp`, nanoseconds.
    pub stamp_ns: i64,
    /// Cone opening angle, radians.
    pub field_of_view: f32,
    /// Shortest valid range, metres.
    pub min_range: f32,
    /// Longest valid range, metres.
    pub max_range: f32,
    /// Measured range, metres.
    pub range: f32,
}

/// A sonar's pose on the robot (`base_link` -> `sonar_<k>`).
#[derive(Debug, Clone, PartialEq)]
pub struct SonarMount {
    /// The sonar's frame id.
    pub frame_id: String,
    /// Its pose in `base_link`.
    pub pose: Pose2,
}
