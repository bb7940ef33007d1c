//! Step 2: where the disagreement lives. Every beam carries what the tracer
//! knows of it (material, incidence, range, beam angle, turn rate, a depth
//! edge beside it, bounces); the beams are sliced by each feature and the
//! slices ranked by how much of the total excess surprise they hold.

use serde::Serialize;

use super::replayed::ReplayedFrame;
use crate::sim::{BeamTrace, Prediction};

/// A neighbour this much nearer or farther marks a depth edge (m).
const DEPTH_EDGE_M: f64 = 0.3;

/// One slice of the beams.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Slice {
    /// The feature sliced by (`material`, `incidence`, `range`, `beam_angle`,
    /// `turn_rate`, `depth_edge`, `bounces`).
    pub feature: String,
    /// The bucket, with its unit.
    pub bucket: String,
    /// Beams in it.
    pub beams: usize,
    /// Its part of the total (excess surprise, or of what an effect removed).
    pub share: f64,
    /// Its part of the beams.
    pub beam_share: f64,
    /// Mean per beam, nats.
    pub mean: f64,
    /// Fraction of its beams the laser returned.
    pub measured_return_rate: f64,
    /// Fraction the model expects to return.
    pub model_return_rate: f64,
    /// Mean measured minus predicted range where both return, metres.
    pub mean_range_residual_m: f64,
    /// Mean measured minus predicted intensity where both return (0-255).
    pub mean_intensity_residual: f64,
}

fn bucket(value: f64, edges: &[f64], unit: &str) -> String {
    for w in edges.windows(2) {
        if value < w[1] {
            return format!("{}-{} {unit}", w[0], w[1]);
        }
    }
    format!(">= {} {unit}", edges[edges.len() - 1])
}

fn material(t: &BeamTrace) -> String {
    match &t.last {
        Some(h) if t.returned() => format!("{:?}", h.material).to_lowercase(),
        _ => "no surface".into(),
    }
}

/// The feature buckets of beam `k` of `frame`.
fn features(frame: &ReplayedFrame, k: usize) -> [(&'static str, String); 7] {
    let t = &frame.traces[k];
    let edge = [k.checked_sub(1), Some(k + 1)]
        .into_iter()
        .flatten()
        .filter_map(|j| frame.traces.get(j))
        .any(|o| o.returned() != t.returned() || (o.path - t.path).abs() > DEPTH_EDGE_M);
    let range = if t.returned() {
        bucket(t.path, &[0.0, 1.0, 2.0, 4.0, 8.0], "m")
    } else {
        "no surface".into()
    };
    let beam_deg = frame.beam_angles[k].to_degrees();
    [
        ("material", material(t)),
        (
            "incidence",
            if t.returned() {
                bucket(
                    t.last_incidence().to_degrees(),
                    &[0.0, 15.0, 30.0, 45.0, 60.0, 75.0],
                    "deg",
                )
            } else {
                "no surface".into()
            },
        ),
        ("range", range),
        (
            "beam_angle",
            bucket(
                beam_deg,
                &[-180.0, -135.0, -90.0, -45.0, 0.0, 45.0, 90.0, 135.0],
                "deg",
            ),
        ),
        (
            "turn_rate",
            bucket(
                frame.turn_rate.abs().to_degrees(),
                &[0.0, 5.0, 15.0, 30.0],
                "deg/s",
            ),
        ),
        (
            "depth_edge",
            if edge { "beside one" } else { "not beside one" }.into(),
        ),
        (
            "bounces",
            match t.bounces {
                0 => "0".into(),
                1 => "1".into(),
                _ => "2 or more".into(),
            },
        ),
    ]
}

/// The intensity a prediction expects on average.
fn expected_intensity(p: &Prediction) -> f64 {
    match p.intensity {
        crate::sim::IntensityPrediction::Normal { mean, .. } => mean.clamp(0.0, 255.0),
        crate::sim::IntensityPrediction::Uniform { lo, hi } => 0.5 * (lo + hi),
    }
}

#[derive(Default)]
struct Tally {
    beams: usize,
    sum: f64,
    measured_returns: usize,
    model_returns: f64,
    residual_sum: f64,
    residual_n: usize,
    intensity_sum: f64,
}

/// The slices of `frames` ranked by their share of the total of `value`
/// (one number per beam, e.g. the excess surprise), largest first;
/// `predictions` are the model's for the same beams.
pub fn rank_slices(
    frames: &[ReplayedFrame],
    predictions: &[Vec<Prediction>],
    value: &[Vec<f64>],
) -> Vec<Slice> {
    let mut tallies: std::collections::BTreeMap<(&'static str, String), Tally> = Default::default();
    let mut total = 0.0;
    let mut beams = 0usize;
    for ((f, preds), vals) in frames.iter().zip(predictions).zip(value) {
        for k in 0..f.traces.len().min(vals.len()).min(preds.len()) {
            let v = vals[k];
            total += v;
            beams += 1;
            for key in features(f, k) {
                let t = tallies.entry(key).or_default();
                t.beams += 1;
                t.sum += v;
                t.model_returns += preds[k].p_return;
                if let Some(r) = f.measured[k].range {
                    t.measured_returns += 1;
                    if f.traces[k].returned() {
                        t.residual_sum += r - preds[k].range;
                        t.residual_n += 1;
                        t.intensity_sum += f.measured[k].intensity - expected_intensity(&preds[k]);
                    }
                }
            }
        }
    }
    let mut slices: Vec<Slice> = tallies
        .into_iter()
        .map(|((feature, bucket), t)| Slice {
            feature: feature.into(),
            bucket,
            beams: t.beams,
            share: if total.abs() > 0.0 {
                t.sum / total
            } else {
                0.0
            },
            beam_share: t.beams as f64 / beams.max(1) as f64,
            mean: t.sum / t.beams.max(1) as f64,
            measured_return_rate: t.measured_returns as f64 / t.beams.max(1) as f64,
            model_return_rate: t.model_returns / t.beams.max(1) as f64,
            mean_range_residual_m: t.residual_sum / t.residual_n.max(1) as f64,
            mean_intensity_residual: t.intensity_sum / t.residual_n.max(1) as f64,
        })
        .collect();
    slices.sort_by(|a, b| b.share.total_cmp(&a.share));
    slices
}

/// A sentence naming where `slices`' total is concentrated: the slices whose
/// share of it most exceeds their share of the beams, one per feature, two
/// features.
pub fn describe(slices: &[Slice]) -> String {
    let mut by_excess: Vec<&Slice> = slices.iter().collect();
    by_excess.sort_by(|a, b| (b.share - b.beam_share).total_cmp(&(a.share - a.beam_share)));
    let mut parts: Vec<String> = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    for s in by_excess {
        if seen.contains(&s.feature.as_str()) || s.share <= 0.0 {
            continue;
        }
        seen.push(&s.feature);
        parts.push(format!(
            "{} {} ({:.0}% of it in {:.0}% of the beams; returned {:.0}% vs model {:.0}%, range residual {:+.3} m)",
            s.feature.replace('_', " "),
            s.bucket,
            100.0 * s.share,
            100.0 * s.beam_share,
            100.0 * s.measured_return_rate,
            100.0 * s.model_return_rate,
            s.mean_range_residual_m
        ));
        if parts.len() == 2 {
            break;
        }
    }
    if parts.is_empty() {
        "nowhere in particular".into()
    } else {
        parts.join("; ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slice(feature: &str, bucket: &str, share: f64, beam_share: f64) -> Slice {
        Slice {
            feature: feature.into(),
            bucket: bucket.into(),
            beams: 100,
            share,
            beam_share,
            mean: 0.0,
            measured_return_rate: 0.5,
            model_return_rate: 1.0,
            mean_range_residual_m: 0.0,
            mean_intensity_residual: 0.0,
        }
    }

    #[test]
    fn the_description_names_where_the_gap_is_concentrated() {
        // "not beside a depth edge" holds most of the gap but also most of the
        // beams; incidence 75-90 deg holds 60% of it in 10% of the beams.
        let slices = [
            slice("depth_edge", "not beside one", 0.9, 0.92),
            slice("incidence", "75-90 deg", 0.6, 0.1),
            slice("incidence", "60-75 deg", 0.3, 0.1),
            slice("material", "wall", 0.8, 0.5),
        ];
        let d = describe(&slices);
        assert!(
            d.starts_with("incidence 75-90 deg (60% of it in 10% of the beams"),
            "{d}"
        );
        assert!(d.contains("; material wall (80% of it in 50%"), "{d}");
        assert!(!d.contains("depth edge"), "{d}");
        assert_eq!(describe(&[]), "nowhere in particular");
    }
}
