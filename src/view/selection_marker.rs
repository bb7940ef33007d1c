//! The selected line, drawn over every layer: a wide pale halo along it and
//! at its ends, so that a line a few pixels long, or a point (a track seen
//! once head on), still stands out on a whole building's map. The layers draw
//! what the run found; this draws what the user picked, whichever layers
//! are on.

use super::{Color, Shape};

/// Width of the halo along the line, pixels.
const HALO_PX: f32 = 14.0;
/// Width of the line itself, pixels.
const LINE_PX: f32 = 3.0;
/// Radius of the halo round each end, pixels.
const END_HALO_PX: f32 = 10.0;
/// Radius of each end's dot, pixels.
const END_PX: f32 = 4.0;

/// The shapes that mark the line between `ends` (map frame) as selected,
/// bottom first.
pub fn selection_marker(ends: [[f64; 2]; 2]) -> Vec<Shape> {
    let halo = Color::SELECTED.with_alpha(90);
    vec![
        Shape::Segments {
            segments: vec![ends],
            colors: vec![halo],
            width_px: HALO_PX,
        },
        Shape::Points {
            positions: ends.to_vec(),
            colors: vec![halo; 2],
            radius_px: END_HALO_PX,
        },
        Shape::Segments {
            segments: vec![ends],
            colors: vec![Color::SELECTED],
            width_px: LINE_PX,
        },
        Shape::Points {
            positions: ends.to_vec(),
            colors: vec![Color::SELECTED; 2],
            radius_px: END_PX,
        },
    ]
}
