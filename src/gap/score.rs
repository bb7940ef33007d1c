//! Scoring measured beams under a model, and the gap metric.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::replayed::ReplayedFrame;
use crate::sim::{Prediction, SensorModel};

/// What the gap number means (written into every report).
pub const GAP_METRIC: &str = "excess surprise in nats per beam: over the beams of the held-out \
frames, the mean negative log-likelihood of the measured beam under the model (return or not, \
and its range) minus the mean the model expects of beams it simulates itself; 0 when the \
measurement looks like the model's own simulation, and the more the model is surprised by the \
measurement, the larger";

/// Draws per beam for the model's expected surprise.
const DRAWS: usize = 4;

/// The model's predictions for every beam of `frame`.
pub fn predictions(model: &SensorModel, frame: &ReplayedFrame) -> Vec<Prediction> {
    model.predict_scan(&frame.traces)
}

/// Log-likelihood of each measured beam of `frame` under `predictions`.
pub fn beam_log_likelihoods(predictions: &[Prediction], frame: &ReplayedFrame) -> Vec<f64> {
    predictions
        .iter()
        .zip(&frame.measured)
        .map(|(p, m)| p.log_likelihood(m, frame.limits))
        .collect()
}

/// Sum of the log-likelihoods of the measured beams of `frame`.
pub fn frame_log_likelihood(predictions: &[Prediction], frame: &ReplayedFrame) -> f64 {
    predictions
        .iter()
        .zip(&frame.measured)
        .map(|(p, m)| p.log_likelihood(m, frame.limits))
        .sum()
}

/// The negative log-likelihood the model expects of each beam of `frame`:
/// the mean over [`DRAWS`] beams it draws itself (a fixed stream per frame,
/// so reruns give the same number).
pub fn expected_surprise(predictions: &[Prediction], frame: &ReplayedFrame, seed: u64) -> Vec<f64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (frame.index as u64).wrapping_mul(0x9E37_79B9));
    predictions
        .iter()
        .map(|p| {
            (0..DRAWS)
                .map(|_| -p.log_likelihood(&p.sample(&mut rng, frame.limits), frame.limits))
                .sum::<f64>()
                / DRAWS as f64
        })
        .collect()
}

/// Per-beam excess surprise of `frame` under `model`: measured minus expected.
pub fn excess_surprise(model: &SensorModel, frame: &ReplayedFrame, seed: u64) -> Vec<f64> {
    let p = predictions(model, frame);
    let expected = expected_surprise(&p, frame, seed);
    beam_log_likelihoods(&p, frame)
        .into_iter()
        .zip(expected)
        .map(|(ll, e)| -ll - e)
        .collect()
}

/// [`excess_surprise`] of every beam of every frame of `frames` (in parallel).
pub fn excess_by_frame(model: &SensorModel, frames: &[ReplayedFrame], seed: u64) -> Vec<Vec<f64>> {
    use rayon::prelude::*;
    frames
        .par_iter()
        .map(|f| excess_surprise(model, f, seed))
        .collect()
}

/// The mean over all beams of per-beam excess surprise ([`GAP_METRIC`]).
pub fn mean_excess(excess: &[Vec<f64>]) -> f64 {
    let n: usize = excess.iter().map(Vec::len).sum();
    excess.iter().map(|e| e.iter().sum::<f64>()).sum::<f64>() / n.max(1) as f64
}

/// The gap metric ([`GAP_METRIC`]) of `model` on `frames`.
pub fn gap(model: &SensorModel, frames: &[ReplayedFrame], seed: u64) -> f64 {
    mean_excess(&excess_by_frame(model, frames, seed))
}
