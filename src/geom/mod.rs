//! Planar geometry shared by every stage: poses, angles, points.
//!
//! Kept tiny and dependency-light on purpose: the later stages (detectors,
//! trackers) build their own math on nalgebra where the literature does.

mod angle;
mod closest_two;
mod fast_atan2;
mod nearest;
mod pose2;
mod segment_distance;

pub use angle::{normalize_angle, shortest_arc};
pub use closest_two::{ClosestTwo, Looking};
pub use fast_atan2::{FAST_ATAN2_MAX_ERROR, fast_atan2};
pub use nearest::{EveryPoint, NearestPoint, Survey, Window, dist2, distance};
pub use pose2::{Point2, Pose2};
pub use segment_distance::segment_distance;
