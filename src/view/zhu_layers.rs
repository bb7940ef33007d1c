//! Zhu et al.'s per-frame steps, one layer each: the high-intensity beams,
//! the candidate mirror lines, the symmetric pairs, the reflection points
//! (in the mirror cluster or not) and the per-frame mirror segments.

use super::{Color, Layer, LayerKind, LayerSet, Shape};
use crate::geom::{Point2, Pose2};
use crate::pipeline::FrameData;

/// Half length of a drawn candidate line, metres.
const LINE_HALF_M: f64 = 1.5;

fn segments_layer(
    kind: LayerKind,
    segments: Vec<[[f64; 2]; 2]>,
    color: Color,
    width_px: f32,
) -> Layer {
    let colors = vec![color; segments.len()];
    Layer {
        kind,
        shapes: vec![Shape::Segments {
            segments,
            colors,
            width_px,
        }],
    }
}

fn points_layer(
    kind: LayerKind,
    positions: Vec<[f64; 2]>,
    colors: Vec<Color>,
    radius_px: f32,
) -> Layer {
    Layer {
        kind,
        shapes: vec![Shape::Points {
            positions,
            colors,
            radius_px,
        }],
    }
}

/// The layers of the Zhu steps that `layers` shows, for one frame.
pub fn build(data: &FrameData, layers: &LayerSet) -> Vec<Layer> {
    let place = data.laser_pose.unwrap_or(Pose2::IDENTITY);
    let at = |p: Point2| place.transform_point(p);
    let beam_point = |beam: usize| {
        data.beams
            .iter()
            .find(|b| b.index == beam)
            .map(|b| b.position)
    };
    let dets = &data.zhu;
    let mut out = Vec::new();
    if layers.shows(LayerKind::ZhuPairs) {
        let segments = dets
            .iter()
            .flat_map(|d| d.pairs.iter())
            .filter_map(|&(a, b)| Some([beam_point(a)?, beam_point(b)?]))
            .collect();
        out.push(segments_layer(
            LayerKind::ZhuPairs,
            segments,
            Color::ZHU_PAIR,
            1.0,
        ));
    }
    if layers.shows(LayerKind::ZhuLines) {
        let segments = dets
            .iter()
            .map(|d| {
                let s = d.line.along(d.detection.point);
                [
                    at(d.line.point_at(s - LINE_HALF_M)),
                    at(d.line.point_at(s + LINE_HALF_M)),
                ]
            })
            .collect();
        out.push(segments_layer(
            LayerKind::ZhuLines,
            segments,
            Color::ZHU_LINE,
            1.0,
        ));
    }
    if layers.shows(LayerKind::ZhuIntersections) {
        let (positions, colors) = dets
            .iter()
            .flat_map(|d| d.intersections.iter())
            .map(|(x, member)| {
                (
                    at(x.point),
                    if *member {
                        Color::ZHU_IN_CLUSTER
                    } else {
                        Color::ZHU_OUT_OF_CLUSTER
                    },
                )
            })
            .unzip();
        out.push(points_layer(
            LayerKind::ZhuIntersections,
            positions,
            colors,
            2.5,
        ));
    }
    if layers.shows(LayerKind::ZhuSegments) {
        // Dimmed where the sweep's edge may have cut the run: the fused tracker leaves those out.
        let (segments, colors) = dets
            .iter()
            .zip(&data.zhu_near_sweep_edge)
            .filter_map(|(d, &edge)| Some((d.segment?, edge)))
            .map(|([a, b], edge)| {
                let color = if edge {
                    Color::ZHU_SEGMENT_AT_EDGE
                } else {
                    Color::ZHU_SEGMENT
                };
                ([at(a), at(b)], color)
            })
            .unzip();
        out.push(Layer {
            kind: LayerKind::ZhuSegments,
            shapes: vec![Shape::Segments {
                segments,
                colors,
                width_px: 4.0,
            }],
        });
    }
    if layers.shows(LayerKind::ZhuBeams) {
        let positions: Vec<[f64; 2]> = dets.iter().map(|d| at(d.detection.point)).collect();
        let colors = vec![Color::ZHU_BEAM; positions.len()];
        out.push(points_layer(LayerKind::ZhuBeams, positions, colors, 5.0));
    }
    out
}
