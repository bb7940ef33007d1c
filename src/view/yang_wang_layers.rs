//! Yang & Wang's per-frame steps, one layer each: the gaps (the line through
//! their edge points, green when verified as a mirror, red when rejected) and
//! the restored points (crosses in the paper's Fig. 5; dots here, same colours).

use super::{Color, Layer, LayerKind, LayerSet, Shape};
use crate::geom::{Point2, Pose2};
use crate::pipeline::FrameData;

fn verdict_color(is_mirror: bool) -> Color {
    if is_mirror {
        Color::YW_VERIFIED
    } else {
        Color::YW_REJECTED
    }
}

/// The layers of the Yang & Wang steps that `layers` shows, for one frame.
pub fn build(data: &FrameData, layers: &LayerSet) -> Vec<Layer> {
    let place = data.laser_pose.unwrap_or(Pose2::IDENTITY);
    let at = |p: Point2| place.transform_point(p);
    let mut out = Vec::new();
    if layers.shows(LayerKind::YwGaps) {
        let segments = data
            .yang_wang
            .iter()
            .map(|c| [at(c.gap.p_i), at(c.gap.p_j)])
            .collect();
        let colors = data
            .yang_wang
            .iter()
            .map(|c| verdict_color(c.is_mirror))
            .collect();
        out.push(Layer {
            kind: LayerKind::YwGaps,
            shapes: vec![Shape::Segments {
                segments,
                colors,
                width_px: 2.5,
            }],
        });
    }
    if layers.shows(LayerKind::YwRestored) {
        let (positions, colors) = data
            .yang_wang
            .iter()
            .flat_map(|c| c.restored.iter().map(move |(_, p)| (*p, c.is_mirror)))
            .map(|(p, ok)| (at(p), verdict_color(ok)))
            .unzip();
        out.push(Layer {
            kind: LayerKind::YwRestored,
            shapes: vec![Shape::Points {
                positions,
                colors,
                radius_px: 2.0,
            }],
        });
    }
    out
}
