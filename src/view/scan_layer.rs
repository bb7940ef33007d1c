//! The current scan's returns, coloured by intensity (a fixed colour without intensities).

use super::{Color, Layer, LayerKind, Shape, intensity_color};
use crate::pipeline::FrameData;

/// Screen radius of a scan point.
pub const POINT_RADIUS_PX: f32 = 2.0;

/// One points shape for the frame's returns.
pub fn build(data: &FrameData) -> Layer {
    let positions = data
        .beams
        .iter()
        .map(|b| [b.position[0] as f32, b.position[1] as f32])
        .collect();
    let colors = data
        .beams
        .iter()
        .map(|b| b.intensity.map_or(Color::SCAN_PLAIN, intensity_color))
        .collect();
    Layer {
        kind: LayerKind::Scan,
        shapes: vec![Shape::Points {
            positions,
            colors,
            radius_px: POINT_RADIUS_PX,
        }],
    }
}
