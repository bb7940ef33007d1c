//! The robot at the current frame: a triangle pointing along its heading, and
//! the laser's position.

use super::{Color, Layer, LayerKind, Shape};
use crate::pipeline::FrameData;

/// Robot triangle length, metres.
const LENGTH_M: f64 = 0.5;
/// Robot triangle width, metres.
const WIDTH_M: f64 = 0.35;

/// The robot, or nothing when the frame has no pose (the scan is then in the laser frame).
pub fn build(data: &FrameData) -> Option<Layer> {
    let pose = data.robot_pose?;
    let corners = [
        [LENGTH_M * 0.6, 0.0],
        [-LENGTH_M * 0.4, WIDTH_M / 2.0],
        [-LENGTH_M * 0.4, -WIDTH_M / 2.0],
    ]
    .map(|c| pose.transform_point(c));
    let mut shapes = vec![Shape::Polygon {
        points: corners.to_vec(),
        fill: Color::ROBOT,
        stroke: Color::ROBOT_OUTLINE,
        stroke_px: 1.0,
    }];
    if let Some(l) = data.laser_pose {
        shapes.push(Shape::Points {
            positions: vec![[l.x, l.y]],
            colors: vec![Color::ROBOT_OUTLINE],
            radius_px: 3.0,
        });
    }
    Some(Layer {
        kind: LayerKind::Robot,
        shapes,
    })
}
