//! The robot's path so far.

use super::{Color, Layer, LayerKind, Shape};
use crate::geom::Point2;

/// A polyline through the robot positions.
pub fn build(points: impl Iterator<Item = Point2>) -> Layer {
    Layer {
        kind: LayerKind::Trajectory,
        shapes: vec![Shape::Polyline {
            points: points.collect(),
            color: Color::TRAJECTORY,
            width_px: 1.5,
        }],
    }
}
