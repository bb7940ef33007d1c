//! The beams of the current frame where measurement and model disagree
//! (after a replay through the model), coloured by kind: measured returns the
//! model does not expect at its own range, returns the model expects and the
//! laser did not give, ranges more than 3 sigma off.

use super::{Color, Layer, LayerKind, Shape};
use crate::gap::{Disagreement, disagreement};
use crate::geom::Pose2;
use crate::record::Scan;
use crate::sim::{Measurement, Prediction};

/// Screen radius of a highlighted beam end.
const POINT_RADIUS_PX: f32 = 3.0;

/// The colour of a kind (shared with the legend).
pub fn color(kind: Disagreement) -> Color {
    match kind {
        Disagreement::OnlyMeasured => Color::GAP_ONLY_MEASURED,
        Disagreement::OnlyModel => Color::GAP_ONLY_MODEL,
        Disagreement::RangeOff => Color::GAP_RANGE_OFF,
    }
}

/// The disagreeing beams of `scan` (measured) under `predictions` (the
/// model's, beam by beam), placed from the laser pose `laser`: a measured
/// return at its point, a missing one where the model puts it.
pub fn build(scan: &Scan, predictions: &[Prediction], laser: Pose2) -> Layer {
    let limits = [scan.range_min as f64, scan.range_max as f64];
    let mut positions = Vec::new();
    let mut colors = Vec::new();
    for (i, p) in predictions.iter().enumerate().take(scan.len()) {
        let measured = Measurement {
            range: scan.is_return(i).then(|| scan.ranges[i] as f64),
            intensity: 0.0,
        };
        let Some(kind) = disagreement(&measured, p, limits) else {
            continue;
        };
        let range = measured.range.unwrap_or(p.range);
        let a = scan.beam_angle(i);
        let m = laser.transform_point([range * a.cos(), range * a.sin()]);
        positions.push(m);
        colors.push(color(kind));
    }
    Layer {
        kind: LayerKind::ModelGap,
        shapes: vec![Shape::Points {
            positions,
            colors,
            radius_px: POINT_RADIUS_PX,
        }],
    }
}
