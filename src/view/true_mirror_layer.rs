//! The true mirror segments: a wide translucent band under each mirror of the
//! world, the answer a detector should find.

use super::{Color, Layer, LayerKind, Shape};
use crate::record::{Material, World};

/// Width of the band on screen.
const WIDTH_PX: f32 = 8.0;

/// One band per mirror segment.
pub fn build(world: &World) -> Layer {
    let segments: Vec<[[f64; 2]; 2]> = world
        .segments
        .iter()
        .filter(|s| s.material == Material::Mirror)
        .map(|s| [s.from, s.to])
        .collect();
    let colors = vec![Color::TRUE_MIRROR; segments.len()];
    Layer {
        kind: LayerKind::TrueMirrors,
        shapes: vec![Shape::Segments {
            segments,
            colors,
            width_px: WIDTH_PX,
        }],
    }
}
