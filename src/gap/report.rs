//! The `gap` report of ../shared/spec/cli.md, with what led to each verdict.

use serde::Serialize;

use super::slices::Slice;

/// How a candidate did in one iteration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CandidateScore {
    /// Catalog name (`range_noise` for the calibration).
    pub effect: String,
    /// Fitted parameters.
    pub params: serde_json::Value,
    /// Held-out log-likelihood gained, nats per held-out beam.
    pub heldout_gain_per_beam: f64,
    /// That gain in standard errors of its per-frame mean (paired over held-out frames).
    pub z: f64,
    /// Fall in the Bayesian information criterion on the training frames
    /// (2 x log-likelihood gained - parameters x ln beams; positive favours the effect).
    pub bic_gain: f64,
    /// Whether it passed every test (z, gain per beam, BIC).
    pub significant: bool,
}

/// One curve of a plot: a quantity against an effect's feature, before and
/// after the effect was added (and as measured, where that means something).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curve {
    /// What is plotted, e.g. "return rate against incidence".
    pub title: String,
    /// Horizontal axis, with unit.
    pub x_label: String,
    /// Vertical axis, with unit.
    pub y_label: String,
    /// Bin centres.
    pub x: Vec<f64>,
    /// The measured values (empty when the quantity is the model's alone).
    pub measured: Vec<f64>,
    /// The model before.
    pub before: Vec<f64>,
    /// The model after.
    pub after: Vec<f64>,
}

/// One named effect.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Iteration {
    /// Catalog name.
    pub effect: String,
    /// Fitted parameters.
    pub params: serde_json::Value,
    /// Where the gap it removed was (the slices that held most of it).
    #[serde(rename = "where")]
    pub where_: String,
    /// Gap on held-out frames before adding it.
    pub gap_before: f64,
    /// ... and after.
    pub gap_after: f64,
    /// Which frames the gaps are measured on.
    pub split: String,
    /// Every candidate of this iteration, best first.
    pub candidates: Vec<CandidateScore>,
    /// The plots of this effect's feature.
    pub curves: Vec<Curve>,
}

/// A refit of an effect already in the model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Calibration {
    /// Catalog name.
    pub effect: String,
    /// The parameters before.
    pub params_before: serde_json::Value,
    /// The parameters after.
    pub params: serde_json::Value,
    /// Gap on held-out frames before.
    pub gap_before: f64,
    /// ... and after.
    pub gap_after: f64,
}

/// The report (`G.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GapReport {
    /// `effects found` or `no missing effect`.
    pub verdict: String,
    /// Catalog names in the order they were added.
    pub found: Vec<String>,
    /// One per named effect.
    pub iterations: Vec<Iteration>,
    /// Refits of effects already in the model.
    pub calibrated: Vec<Calibration>,
    /// What the gap numbers mean.
    pub gap_metric: String,
    /// Gap of the model given, on held-out frames.
    pub gap_initial: f64,
    /// Gap of the final model, on held-out frames.
    pub gap_final: f64,
    /// Where the initial gap lived: slices ranked by their share of it.
    pub where_initial: Vec<Slice>,
    /// How many held-out beams the final model still disagrees with: whether the world fits at all.
    pub world_fit: super::world_fit::WorldFit,
    /// The candidates of the last round, when none was significant.
    pub last_candidates: Vec<CandidateScore>,
    /// Frames fitted on and held out.
    pub train_frames: usize,
    /// Frames held out.
    pub heldout_frames: usize,
    /// Wall time of the workflow, seconds.
    pub seconds: f64,
}

/// An effect's parameters without its name, as the report lists them.
pub fn effect_params(effect: &crate::sim::Effect) -> serde_json::Value {
    let mut v = serde_json::to_value(effect).unwrap_or(serde_json::Value::Null);
    if let Some(map) = v.as_object_mut() {
        map.remove("name");
    }
    v
}
