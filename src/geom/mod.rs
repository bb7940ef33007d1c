//! Planar geometry shared by every stage: poses, angles, points.
//!
//! Kept tiny and dependency-light on purpose: the later stages (detectors,
//! trackers) build their own math on nalgebra where the literature does.

mod angle;
mod nearest;
mod pose2;

pub use angle::{normalize_angle, shortest_arc};
pub use nearest::{EveryPoint, NearestPoint};
pub use pose2::{Point2, Pose2};
