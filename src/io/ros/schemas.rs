//! The message types mirrorscope understands, with their `ros2msg` schema texts.

/// A ROS 2 message type mirrorscope decodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RosType {
    /// `sensor_msgs/msg/LaserScan`
    LaserScan,
    /// `nav_msgs/msg/Odometry`
    Odometry,
    /// `geometry_msgs/msg/PoseWithCovarianceStamped`
    PoseWithCovarianceStamped,
    /// `sensor_msgs/msg/Range` (Humble and older: no `variance`)
    Range,
    /// `tf2_msgs/msg/TFMessage`
    TfMessage,
    /// `nav_msgs/msg/OccupancyGrid` (written, not read)
    OccupancyGrid,
}

impl RosType {
    /// The type for a schema name, accepting both `pkg/msg/Name` and `pkg/Name`.
    pub fn from_schema_name(name: &str) -> Option<RosType> {
        let normalized = name.replacen("/msg/", "/", 1);
        Some(match normalized.as_str() {
            "sensor_msgs/LaserScan" => RosType::LaserScan,
            "nav_msgs/Odometry" => RosType::Odometry,
            "geometry_msgs/PoseWithCovarianceStamped" => RosType::PoseWithCovarianceStamped,
            "sensor_msgs/Range" => RosType::Range,
            "tf2_msgs/TFMessage" => RosType::TfMessage,
            "nav_msgs/OccupancyGrid" => RosType::OccupancyGrid,
            _ => return None,
        })
    }

    /// The schema name written to files.
    pub fn schema_name(self) -> &'static str {
        match self {
            RosType::LaserScan => "sensor_msgs/msg/LaserScan",
            RosType::Odometry => "nav_msgs/msg/Odometry",
            RosType::PoseWithCovarianceStamped => "geometry_msgs/msg/PoseWithCovarianceStamped",
            RosType::Range => "sensor_msgs/msg/Range",
            RosType::TfMessage => "tf2_msgs/msg/TFMessage",
            RosType::OccupancyGrid => "nav_msgs/msg/OccupancyGrid",
        }
    }
}

/// The `ros2msg` schema text written for a type (main definition, then each
/// dependency after a line of 80 `=` and `MSG: pkg/Name`).
pub fn schema_text(ty: RosType) -> &'static str {
    match ty {
        RosType::LaserScan => include_str!("schemas/LaserScan.msg"),
        RosType::Odometry => include_str!("schemas/Odometry.msg"),
        RosType::PoseWithCovarianceStamped => include_str!("schemas/PoseWithCovarianceStamped.msg"),
        RosType::Range => include_str!("schemas/Range.msg"),
        RosType::TfMessage => include_str!("schemas/TFMessage.msg"),
        RosType::OccupancyGrid => include_str!("schemas/OccupancyGrid.msg"),
    }
}

/// Whether a `sensor_msgs/msg/Range` schema has the Jazzy `variance` field.
pub fn range_has_variance(schema_text: &[u8]) -> bool {
    String::from_utf8_lossy(schema_text)
        .split("====")
        .next()
        .unwrap_or("")
        .lines()
        .any(|l| {
            let mut words = l.split_whitespace();
            words.next() == Some("float32") && words.next() == Some("variance")
        })
}
