//! The current scan's returns, coloured by intensity (a fixed colour without intensities).

use super::{Color, Layer, LayerKind, Shape, intensity_color};
use crate::geom::Pose2;
use crate::pipeline::FrameData;
use crate::record::Scan;

/// Screen radius of a scan point.
pub const POINT_RADIUS_PX: f32 = 2.0;

/// One points shape for the frame's returns.
pub fn build(data: &FrameData) -> Layer {
    let positions = data.beams.iter().map(|b| b.position).collect();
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

/// Where the returns of `scan` lie seen from the laser at `laser` (map frame).
pub fn returns_from(scan: &Scan, laser: Pose2) -> Vec<[f64; 2]> {
    (0..scan.len())
        .filter_map(|i| scan.point(i))
        .map(|p| laser.transform_point(p))
        .collect()
}
