//! The scan as the file holds it, where the file's mount and the scan's stamp
//! put it: drawn under the scan layer while a `[laser]` calibration changes
//! the scan (a turned mount, corrected ranges, deskewed beams), so the
//! correction itself shows.

use super::{Color, Layer, LayerKind, Shape};
use crate::geom::Pose2;
use crate::record::Scan;

/// Screen radius of a recorded point (smaller than the calibrated scan's, so both show).
const POINT_RADIUS_PX: f32 = 1.3;

/// The returns of `scan`, the file's, placed from `laser`, the laser pose the
/// file's mount gives (map frame).
pub fn build(scan: &Scan, laser: Pose2) -> Layer {
    let positions = super::scan_layer::returns_from(scan, laser);
    let colors = vec![Color::SCAN_RECORDED; positions.len()];
    Layer {
        kind: LayerKind::RecordedScan,
        shapes: vec![Shape::Points {
            positions,
            colors,
            radius_px: POINT_RADIUS_PX,
        }],
    }
}
