//! The world's segments, coloured by material.

use super::{Layer, LayerKind, Shape, material_color};
use crate::record::World;

/// Screen width of world segments.
const WIDTH_PX: f32 = 2.0;

/// One segments shape for the whole world.
pub fn build(world: &World) -> Layer {
    let segments = world.segments.iter().map(|s| [s.from, s.to]).collect();
    let colors = world
        .segments
        .iter()
        .map(|s| material_color(s.material))
        .collect();
    Layer {
        kind: LayerKind::World,
        shapes: vec![Shape::Segments {
            segments,
            colors,
            width_px: WIDTH_PX,
        }],
    }
}
