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

impl SonarReading {
    /// Whether the range is a measurement: within the reading's own min and max.
    pub fn is_valid(&self) -> bool {
        self.range >= self.min_range && self.range < self.max_range
    }

    /// Whether the sonar heard no echo within its max range: a range of
    /// `+inf` or at or beyond `max_range` (REP 117 and the drivers that
    /// report their max instead). A NaN says nothing, so is neither.
    pub fn heard_nothing(&self) -> bool {
        self.range >= self.max_range
    }
}

/// A sonar's pose on the robot (`base_link` -> `sonar_<k>`).
#[derive(Debug, Clone, PartialEq)]
pub struct SonarMount {
    /// The sonar's frame id.
    pub frame_id: String,
    /// Its pose in `base_link`.
    pub pose: Pose2,
}
