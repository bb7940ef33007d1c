//! Steps 3-5: name, add, repeat. Each round fits every catalog effect the
//! model lacks (and refits its range noise, a calibration) on the training
//! frames, scores each on the held-out frames, and adds the one that gains
//! most, if it is significant: a held-out gain of at least `min_z` standard
//! errors (paired per frame), at least `min_gain_per_beam` nats per beam, and
//! a lower BIC on the training frames. Rounds stop when nothing passes.

use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::curves::curves;
use super::fit::Fitter;
use super::replayed::{ReplayedFrame, replay_frames};
use super::report::{Calibration, CandidateScore, GapReport, Iteration, effect_params};
use super::score::{GAP_METRIC, excess_by_frame, frame_log_likelihood, mean_excess, predictions};
use super::slices::{describe, rank_slices};
use super::world_fit::world_fit;
use crate::record::{Recording, World};
use crate::sim::{Effect, SensorModel, Tracer};

/// The workflow's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GapOptions {
    /// Seed of the model's own draws (its expected surprise).
    pub seed: u64,
    /// At most this many effects are added.
    pub max_effects: usize,
    /// Frames are split in blocks of this many: even blocks fit, odd blocks are held out.
    pub block_frames: usize,
    /// A candidate's held-out gain must reach this many standard errors.
    pub min_z: f64,
    /// ... and this many nats per held-out beam.
    pub min_gain_per_beam: f64,
    /// Use at most this many frames, evenly spread (0: all).
    pub max_frames: usize,
}

impl Default for GapOptions {
    fn default() -> Self {
        GapOptions {
            seed: 1,
            max_effects: 4,
            block_frames: 10,
            min_z: 5.0,
            min_gain_per_beam: 0.002,
            max_frames: 0,
        }
    }
}

impl GapOptions {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), String> {
        if self.block_frames == 0 {
            return Err("block_frames must be at least 1".into());
        }
        if !(self.min_z.is_finite() && self.min_z >= 0.0) {
            return Err("min_z must be a number >= 0".into());
        }
        if !(self.min_gain_per_beam.is_finite() && self.min_gain_per_beam >= 0.0) {
            return Err("min_gain_per_beam must be a number >= 0".into());
        }
        Ok(())
    }
}

/// Why the workflow could not run.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum GapError {
    /// A setting out of range.
    #[error("gap options: {0}")]
    Options(String),
    /// The model given is not valid.
    #[error("sensor model: {0}")]
    Model(String),
    /// Too few frames with a pose to fit and hold out.
    #[error(
        "only {0} frames with a pose and a scan the world can be traced for (the workflow needs at least 4)"
    )]
    TooFewFrames(usize),
    /// Its caller stopped it (`keep_going` said no): a viewer that opened
    /// another recording meanwhile.
    #[error("the workflow was stopped before it finished")]
    Stopped,
}

/// The report and the final model.
#[derive(Debug, Clone)]
pub struct GapOutcome {
    /// The report.
    pub report: GapReport,
    /// The model with every effect found and calibration made.
    pub model: SensorModel,
    /// The gap on each held-out frame, under the starting and the final
    /// model, in frame order: where in the recording the model disagreed,
    /// and where it still does.
    pub per_frame: Vec<FrameGap>,
}

/// One held-out frame's gap: its beams' mean excess surprise
/// ([`crate::gap::GAP_METRIC`]), nats per beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameGap {
    /// The frame's index in the recording.
    pub frame: usize,
    /// Its beams under the starting model.
    pub before: f64,
    /// Its beams under the final model.
    pub after: f64,
    /// How many beams the means are over.
    pub beams: usize,
}

/// Each frame's mean of `excess` (per beam, by frame of `frames`), with the
/// frame's index and beam count.
fn frame_means(frames: &[ReplayedFrame], excess: &[Vec<f64>]) -> Vec<(usize, f64, usize)> {
    frames
        .iter()
        .zip(excess)
        .map(|(f, e)| {
            (
                f.index,
                e.iter().sum::<f64>() / e.len().max(1) as f64,
                e.len(),
            )
        })
        .collect()
}

/// The frame indices to use, split into training and held-out blocks.
fn split(rec: &Recording, opts: &GapOptions) -> (Vec<usize>, Vec<usize>) {
    let with_pose: Vec<usize> = (0..rec.len())
        .filter(|&i| rec.frames[i].pose.is_some())
        .collect();
    let step = if opts.max_frames > 0 {
        with_pose.len().div_ceil(opts.max_frames).max(1)
    } else {
        1
    };
    let used: Vec<usize> = with_pose.into_iter().step_by(step).collect();
    let (mut train, mut test) = (Vec::new(), Vec::new());
    for (k, i) in used.into_iter().enumerate() {
        if (k / opts.block_frames).is_multiple_of(2) {
            train.push(i);
        } else {
            test.push(i);
        }
    }
    (train, test)
}

/// Per-frame log-likelihoods of `frames` under `model`.
fn frame_lls(model: &SensorModel, frames: &[ReplayedFrame]) -> Vec<f64> {
    frames
        .par_iter()
        .map(|f| frame_log_likelihood(&predictions(model, f), f))
        .collect()
}

/// What the caller of a round of fits is told (the fraction done) and asks
/// (whether to go on).
#[derive(Clone, Copy)]
struct Caller<'a> {
    progress: &'a dyn Fn(f32),
    keep_going: &'a dyn Fn() -> bool,
}

/// How a fitted candidate model does against the current one.
struct Trial {
    name: String,
    effect: Effect,
    model: SensorModel,
    calibration: bool,
    score: CandidateScore,
}

/// The whole workflow on `rec` (measured, with poses) in `world`, starting
/// from `model`. `progress` gets the fraction of candidate fits done.
pub fn run_gap(
    rec: &Recording,
    world: &World,
    model: &SensorModel,
    opts: &GapOptions,
    progress: &dyn Fn(f32),
) -> Result<GapOutcome, GapError> {
    run_gap_until(rec, world, model, opts, progress, &|| true)
}

/// [`run_gap`], asking `keep_going` before each candidate fit (the bulk of
/// the work: a few hundred milliseconds each on the bundled recordings) and
/// each replay, and stopping with [`GapError::Stopped`] once it says no.
pub fn run_gap_until(
    rec: &Recording,
    world: &World,
    model: &SensorModel,
    opts: &GapOptions,
    progress: &dyn Fn(f32),
    keep_going: &dyn Fn() -> bool,
) -> Result<GapOutcome, GapError> {
    let go_on = || keep_going().then_some(()).ok_or(GapError::Stopped);
    opts.validate().map_err(GapError::Options)?;
    model.validate().map_err(GapError::Model)?;
    let started = Instant::now();
    let tracer = Tracer::new(world);
    let (train_idx, test_idx) = split(rec, opts);
    let mut model = model.clone();
    go_on()?;
    let mut train = replay_frames(rec, &tracer, &model, &train_idx);
    let mut test = replay_frames(rec, &tracer, &model, &test_idx);
    if train.len() < 2 || test.len() < 2 {
        return Err(GapError::TooFewFrames(train.len() + test.len()));
    }
    // The held-out frames' per-beam excess under the current model, kept from
    // round to round (the gap, where it lives, and what an effect removed).
    let mut test_excess = excess_by_frame(&model, &test, opts.seed);
    let gap_initial = mean_excess(&test_excess);
    let initial_by_frame = frame_means(&test, &test_excess);
    let test_preds: Vec<_> = test.iter().map(|f| predictions(&model, f)).collect();
    let where_initial: Vec<_> = rank_slices(&test, &test_preds, &test_excess)
        .into_iter()
        .take(12)
        .collect();
    let mut report = GapReport {
        verdict: String::new(),
        found: Vec::new(),
        iterations: Vec::new(),
        calibrated: Vec::new(),
        gap_metric: GAP_METRIC.into(),
        gap_initial,
        gap_final: gap_initial,
        where_initial,
        world_fit: Default::default(),
        last_candidates: Vec::new(),
        train_frames: train.len(),
        heldout_frames: test.len(),
        seconds: 0.0,
    };
    let rounds = opts.max_effects + 2;
    for round in 0..rounds {
        let gap_before = report.gap_final;
        go_on()?;
        let step = |f| progress((round as f32 + f) / rounds as f32);
        let caller = Caller {
            progress: &step,
            keep_going,
        };
        let trials = trials(rec, &tracer, &model, (&train, &test), opts, &caller);
        go_on()?;
        let Some(best) = trials.iter().find(|t| t.score.significant) else {
            report.last_candidates = trials.into_iter().map(|t| t.score).collect();
            break;
        };
        let best_name = best.name.clone();
        let new_model = best.model.clone();
        let geometry = traces_differently(&model, &new_model);
        let new_test = if geometry {
            replay_frames(rec, &tracer, &new_model, &test_idx)
        } else {
            test.clone()
        };
        let new_excess = excess_by_frame(&new_model, &new_test, opts.seed);
        let gap_after = mean_excess(&new_excess);
        if best.calibration {
            let before = model.get(&best_name).map(effect_params).unwrap_or_default();
            report.calibrated.push(Calibration {
                effect: best_name.clone(),
                params_before: before,
                params: effect_params(&best.effect),
                gap_before,
                gap_after,
            });
        } else {
            if report.found.len() >= opts.max_effects {
                break;
            }
            // Where the gap it removed was: the slices of (before - after).
            let removed: Vec<Vec<f64>> = test_excess
                .iter()
                .zip(&new_excess)
                .map(|(b, a)| b.iter().zip(a).map(|(x, y)| x - y).collect())
                .collect();
            let preds: Vec<_> = test.iter().map(|f| predictions(&model, f)).collect();
            let where_ = describe(&rank_slices(&test, &preds, &removed));
            // Effects already found that were fitted again beside it ([`polished`]).
            for (old, new) in model.effects.iter().filter_map(|old| {
                let new = new_model.get(old.name())?;
                (new != old && old.name() != best_name).then_some((old, new))
            }) {
                report.calibrated.push(Calibration {
                    effect: old.name().to_string(),
                    params_before: effect_params(old),
                    params: effect_params(new),
                    gap_before,
                    gap_after,
                });
            }
            report.found.push(best_name.clone());
            report.iterations.push(Iteration {
                effect: best_name,
                params: effect_params(&best.effect),
                where_,
                gap_before,
                gap_after,
                split: format!(
                    "held-out frames ({} of {}, blocks of {})",
                    test.len(),
                    test.len() + train.len(),
                    opts.block_frames
                ),
                candidates: trials.iter().map(|t| t.score.clone()).collect(),
                curves: curves(
                    &best.effect,
                    (&model, &test, &test_excess),
                    (&new_model, &new_test, &new_excess),
                ),
            });
        }
        report.gap_final = gap_after;
        model = new_model;
        if geometry {
            train = replay_frames(rec, &tracer, &model, &train_idx);
        }
        test = new_test;
        test_excess = new_excess;
    }
    report.world_fit = world_fit(&model, &test);
    report.verdict = if report.found.is_empty() {
        "no missing effect"
    } else {
        "effects found"
    }
    .into();
    report.seconds = started.elapsed().as_secs_f64();
    // The held-out frames are the same ones (replayed again under a new
    // geometry, in the same order) from the first round to the last.
    let mut per_frame: Vec<FrameGap> = initial_by_frame
        .iter()
        .zip(frame_means(&test, &test_excess))
        .map(|(&(frame, before, beams), (_, after, _))| FrameGap {
            frame,
            before,
            after,
            beams,
        })
        .collect();
    per_frame.sort_by_key(|g| g.frame);
    progress(1.0);
    Ok(GapOutcome {
        report,
        model,
        per_frame,
    })
}

/// Whether two models trace beams differently (the laser's place on its
/// mount, the sweep's time, per-beam time).
fn traces_differently(a: &SensorModel, b: &SensorModel) -> bool {
    a.mount_yaw() != b.mount_yaw()
        || a.mount_offset() != b.mount_offset()
        || a.latency_ns() != b.latency_ns()
        || a.motion_distortion() != b.motion_distortion()
}

/// `candidate`, the model with `added` (a geometry effect) fitted, with each
/// geometry effect of `present` (already in the model) refitted given
/// `added`, then `added` refitted given them. The effects that place the
/// beams are not independent: a laser stamped late looks, while the robot
/// drives straight, like one mounted behind where it is, so an offset found
/// first has taken in the part of the latency the straight runs show, and
/// the latency fitted beside it alone gains only through the turns.
fn polished(
    rec: &Recording,
    tracer: &Tracer,
    train: &[ReplayedFrame],
    mut candidate: SensorModel,
    mut added: Effect,
    present: &[&'static str],
) -> (Effect, SensorModel) {
    let indices: Vec<usize> = train.iter().map(|f| f.index).collect();
    for name in present.iter().copied().chain([added.name()]) {
        let Some(effect) = candidate.get(name).cloned() else {
            continue;
        };
        let mut without = candidate.clone();
        without.effects.retain(|e| e.name() != name);
        let frames = replay_frames(rec, tracer, &without, &indices);
        let refit = Fitter::new(rec, tracer, &without, &frames).fit(&effect);
        if refit.name() == added.name() {
            added = refit.clone();
        }
        without.effects.push(refit);
        candidate = without;
    }
    (added, candidate)
}

/// Every candidate fitted and scored against `model`, best held-out gain first:
/// each catalog effect it lacks, and as calibrations its range noise and each
/// catalog effect it has, refitted.
fn trials(
    rec: &Recording,
    tracer: &Tracer,
    model: &SensorModel,
    (train, test): (&[ReplayedFrame], &[ReplayedFrame]),
    opts: &GapOptions,
    caller: &Caller,
) -> Vec<Trial> {
    let Caller {
        progress,
        keep_going,
    } = *caller;
    let fitter = Fitter::new(rec, tracer, model, train);
    let base_train = fitter.base_log_likelihood();
    let base_test = frame_lls(model, test);
    let train_beams: usize = train.iter().map(|f| f.measured.len()).sum();
    let test_beams: usize = test.iter().map(|f| f.measured.len()).sum();
    let missing: Vec<Effect> = Effect::candidates()
        .into_iter()
        .filter(|c| !model.has(c.name()))
        .collect();
    let total = missing.len() + 1;
    let catalog: Vec<&'static str> = Effect::candidates().iter().map(|c| c.name()).collect();
    // The catalog effects already in the model that place the beams.
    let geometry_present: Vec<&'static str> = model
        .effects
        .iter()
        .filter(|e| catalog.contains(&e.name()) && e.changes_geometry())
        .map(|e| e.name())
        .collect();
    let mut out = Vec::new();
    let mut score =
        |name: &str, effect: Effect, candidate: SensorModel, calibration: bool, params: usize| {
            let geometry = traces_differently(model, &candidate);
            let retrace = |idx: &[ReplayedFrame]| {
                let indices: Vec<usize> = idx.iter().map(|f| f.index).collect();
                replay_frames(rec, tracer, &candidate, &indices)
            };
            let (train_c, test_c) = if geometry {
                (
                    frame_lls(&candidate, &retrace(train)),
                    frame_lls(&candidate, &retrace(test)),
                )
            } else {
                (frame_lls(&candidate, train), frame_lls(&candidate, test))
            };
            // Frames dropped by a retrace (none in practice) are left out of the pairing.
            let gains: Vec<f64> = if test_c.len() == base_test.len() {
                test_c.iter().zip(&base_test).map(|(a, b)| a - b).collect()
            } else {
                Vec::new()
            };
            let n = gains.len().max(1) as f64;
            let mean = gains.iter().sum::<f64>() / n;
            let var = gains.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
            let se = (var / n).sqrt().max(1e-12);
            let z = mean / se;
            let gain_per_beam = gains.iter().sum::<f64>() / test_beams.max(1) as f64;
            let bic_gain = 2.0 * (train_c.iter().sum::<f64>() - base_train)
                - params as f64 * (train_beams.max(1) as f64).ln();
            let significant =
                z >= opts.min_z && gain_per_beam >= opts.min_gain_per_beam && bic_gain > 0.0;
            out.push(Trial {
                name: name.to_string(),
                effect: effect.clone(),
                model: candidate.clone(),
                calibration,
                score: CandidateScore {
                    effect: name.to_string(),
                    params: effect_params(&effect),
                    heldout_gain_per_beam: gain_per_beam,
                    z,
                    bic_gain,
                    significant,
                },
            });
        };
    for (k, c) in missing.iter().enumerate() {
        // Stopped: what was tried so far (the caller stops too).
        if !keep_going() {
            return out;
        }
        progress(k as f32 / total as f32);
        let fitted = fitter.fit(c);
        let mut candidate = model.clone();
        candidate.effects.push(fitted.clone());
        // A geometry effect that gains (a latency after a mount offset was
        // found) is fitted again with the geometry effects already found.
        let (fitted, candidate) = if c.changes_geometry()
            && !geometry_present.is_empty()
            && fitter.retraced_gain_per_beam(&candidate) >= opts.min_gain_per_beam
        {
            polished(rec, tracer, train, candidate, fitted, &geometry_present)
        } else {
            (fitted, candidate)
        };
        let params = effect_params(&fitted).as_object().map_or(0, |m| m.len());
        score(c.name(), fitted, candidate, false, params);
    }
    progress((total - 1) as f32 / total as f32);
    if let Some(calibrated) = fitter.calibrate_range_noise()
        && let Some(e) = calibrated.get("range_noise").cloned()
    {
        score("range_noise", e, calibrated, true, 2);
    }
    // Catalog effects already in the model are refitted too: a calibration.
    for present in model.effects.iter().filter(|e| catalog.contains(&e.name())) {
        let mut without = model.clone();
        without.effects.retain(|e| e.name() != present.name());
        let frames = if traces_differently(model, &without) {
            let indices: Vec<usize> = train.iter().map(|f| f.index).collect();
            replay_frames(rec, tracer, &without, &indices)
        } else {
            train.to_vec()
        };
        let refit = Fitter::new(rec, tracer, &without, &frames).fit(present);
        let params = effect_params(&refit).as_object().map_or(0, |m| m.len());
        let mut candidate = without;
        candidate.effects.push(refit.clone());
        score(present.name(), refit, candidate, true, params);
    }
    out.sort_by(|a, b| {
        b.score
            .heldout_gain_per_beam
            .total_cmp(&a.score.heldout_gain_per_beam)
    });
    out
}
