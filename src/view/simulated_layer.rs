//! The simulated scan of the current frame, drawn over the measured one.

use super::{Color, Layer, LayerKind, Shape};
use crate::geom::Pose2;
use crate::record::Scan;

/// Screen radius of a simulated point (smaller than a measured one, so both show).
const POINT_RADIUS_PX: f32 = 1.3;

/// The returns of `scan` placed from the laser pose `laser` (map frame).
pub fn build(scan: &Scan, laser: Pose2) -> Layer {
    let positions = returns_from(scan, laser);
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

/// Where the returns of `scan` lie seen from the laser at `laser` (map frame).
pub fn returns_from(scan: &Scan, laser: Pose2) -> Vec<[f32; 2]> {
    (0..scan.len())
        .filter_map(|i| scan.point(i))
        .map(|p| {
            let m = laser.transform_point(p);
            [m[0] as f32, m[1] as f32]
        })
        .collect()
}
