//! The simulated scan of the current frame, drawn over the measured one.

use super::{Color, Layer, LayerKind, Shape};
use crate::geom::Pose2;
use crate::record::Scan;

/// Screen radius of a simulated point (smaller than a measured one, so both show).
const POINT_RADIUS_PX: f32 = 1.3;

/// The returns of `scan` placed from the laser pose `laser` (map frame).
pub fn build(scan: &Scan, laser: Pose2) -> Layer {
    let positions = super::scan_layer::returns_from(scan, laser);
    let colors = vec![Color::SIMULATED; positions.len()];
    Layer {
        kind: LayerKind::Simulated,
        shapes: vec![Shape::Points {
            positions,
            colors,
            radius_px: POINT_RADIUS_PX,
        }],
    }
}
