//! Step 3a: the maximum-likelihood parameters of one catalog effect on the
//! training frames, under the model's scoring of each beam
//! ([`crate::sim::Prediction::log_likelihood`]). An effect that changes only
//! what a beam reports is shaped onto the model's predictions of the traced
//! beams (the tracing is shared by every trial); one that changes where the
//! beams go (mount yaw and offset, latency, per-beam time) is traced again for each trial.

use rayon::prelude::*;

use super::replayed::{ReplayedFrame, replay_frames};
use super::score::{frame_log_likelihood, predictions};
use super::search::{golden, grid_then_golden};
use crate::record::Recording;
use crate::sim::effects::*;
use crate::sim::{Effect, Prediction, SensorModel, Tracer};

/// The training frames under the current model, for fitting.
pub struct Fitter<'a> {
    /// The recording.
    pub recording: &'a Recording,
    /// The world.
    pub tracer: &'a Tracer,
    /// The current model.
    pub model: &'a SensorModel,
    /// Training frames traced under the current model.
    pub frames: &'a [ReplayedFrame],
    /// The current model's predictions of them.
    pub base: Vec<Vec<Prediction>>,
    /// Their log-likelihood under the current model (every gain is against it).
    base_ll: f64,
}

/// Geometry trials use every this many training frames on the grid (the
/// golden-section refinement uses all of them).
const GRID_FRAME_STRIDE: usize = 3;

impl<'a> Fitter<'a> {
    /// Prepares fitting on `frames` (traced under `model`).
    pub fn new(
        recording: &'a Recording,
        tracer: &'a Tracer,
        model: &'a SensorModel,
        frames: &'a [ReplayedFrame],
    ) -> Self {
        let base: Vec<Vec<Prediction>> = frames.par_iter().map(|f| predictions(model, f)).collect();
        let base_ll = frames
            .par_iter()
            .zip(&base)
            .map(|(f, p)| frame_log_likelihood(p, f))
            .sum();
        Fitter {
            recording,
            tracer,
            model,
            frames,
            base,
            base_ll,
        }
    }

    /// Log-likelihood of the training beams under the current model.
    pub fn base_log_likelihood(&self) -> f64 {
        self.base_ll
    }

    /// How much more likely the training beams are under `candidate` (traced
    /// again) than under the current model, nats per beam.
    pub fn retraced_gain_per_beam(&self, candidate: &SensorModel) -> f64 {
        let beams: usize = self.frames.iter().map(|f| f.measured.len()).sum();
        (self.retraced(candidate, 1) - self.base_log_likelihood()) / beams.max(1) as f64
    }

    /// Log-likelihood with `effect` appended to the model (it must not change
    /// geometry), on every `stride`-th training frame.
    fn appending_on(&self, effect: &Effect, stride: usize) -> f64 {
        self.frames
            .par_iter()
            .zip(&self.base)
            .step_by(stride.max(1))
            .map(|(f, base)| {
                let mut p = base.clone();
                effect.shape(&f.traces, &mut p);
                frame_log_likelihood(&p, f)
            })
            .sum()
    }

    /// Log-likelihood under `model`, traced again on every `stride`-th training frame.
    fn retraced(&self, model: &SensorModel, stride: usize) -> f64 {
        let indices: Vec<usize> = self
            .frames
            .iter()
            .step_by(stride.max(1))
            .map(|f| f.index)
            .collect();
        replay_frames(self.recording, self.tracer, model, &indices)
            .par_iter()
            .map(|f| frame_log_likelihood(&predictions(model, f), f))
            .sum()
    }

    /// [`Fitter::appending_on`] every training frame.
    fn appending(&self, effect: &Effect) -> f64 {
        self.appending_on(effect, 1)
    }

    /// Log-likelihood under `model` on the current tracing (no geometry
    /// change), on every `stride`-th training frame.
    fn rescored(&self, model: &SensorModel, stride: usize) -> f64 {
        self.frames
            .par_iter()
            .step_by(stride.max(1))
            .map(|f| frame_log_likelihood(&predictions(model, f), f))
            .sum()
    }

    /// The maximum of a one-parameter family `effect(x)` over `[lo, hi]`: the
    /// grid on every third training frame, then golden-section search on all
    /// of them around the grid's best.
    fn one_parameter(
        &self,
        effect: &dyn Fn(f64) -> Effect,
        lo: f64,
        hi: f64,
        steps: usize,
        tol: f64,
    ) -> f64 {
        let (x, _) = grid_then_golden(
            &mut |x| self.appending_on(&effect(x), GRID_FRAME_STRIDE),
            lo,
            hi,
            steps,
            (hi - lo) / steps as f64,
        );
        let h = (hi - lo) / steps as f64;
        grid_then_golden(
            &mut |x| self.appending(&effect(x)),
            (x - h).max(lo),
            (x + h).min(hi),
            4,
            tol,
        )
        .0
    }

    fn with(&self, effect: Effect) -> SensorModel {
        let mut m = self.model.clone();
        m.effects.push(effect);
        m
    }

    /// The maximum-likelihood parameters of `candidate` (a catalog effect not
    /// in the model) on the training frames.
    pub fn fit(&self, candidate: &Effect) -> Effect {
        match candidate {
            Effect::GrazingDropout(_) => {
                // The onset on a grid with widths, then each refined in turn.
                let ll_on = |onset: f64, full: f64, stride: usize| {
                    self.appending_on(
                        &Effect::GrazingDropout(GrazingDropout {
                            onset_deg: onset,
                            full_deg: full.clamp(onset + 0.1, 90.0),
                        }),
                        stride,
                    )
                };
                let ll = |onset: f64, full: f64| ll_on(onset, full, 1);
                let mut best = (60.0, 80.0, f64::NEG_INFINITY);
                for onset in (4..=17).map(|k| k as f64 * 5.0) {
                    for width in [2.0, 5.0, 10.0, 20.0, 35.0] {
                        let full = (onset + width).min(90.0);
                        let v = ll_on(onset, full, GRID_FRAME_STRIDE);
                        if v > best.2 {
                            best = (onset, full, v);
                        }
                    }
                }
                let (mut onset, mut full) = (best.0, best.1);
                for _ in 0..2 {
                    onset = grid_then_golden(
                        &mut |o| ll(o, full),
                        (onset - 5.0).max(0.0),
                        (full - 0.2).min(onset + 5.0),
                        4,
                        0.05,
                    )
                    .0;
                    full = grid_then_golden(
                        &mut |x| ll(onset, x),
                        onset + 0.1,
                        (full + 5.0).min(90.0),
                        4,
                        0.05,
                    )
                    .0;
                }
                Effect::GrazingDropout(GrazingDropout {
                    onset_deg: onset,
                    full_deg: full.clamp(onset + 0.1, 90.0),
                })
            }
            Effect::RangeBias(_) => {
                let e = |b: f64| Effect::RangeBias(RangeBias { bias_m: b });
                e(self.one_parameter(&e, -0.3, 0.3, 60, 1e-5))
            }
            Effect::RangeScale(_) => {
                let e = |s: f64| Effect::RangeScale(RangeScale { scale: s });
                e(self.one_parameter(&e, 0.9, 1.1, 80, 1e-6))
            }
            Effect::RandomDropout(_) => {
                let e = |p: f64| Effect::RandomDropout(RandomDropout { prob: p });
                e(self.one_parameter(&e, 0.0, 0.5, 50, 1e-5))
            }
            Effect::LowReflectivityDropout(_) => {
                let e = |r: f64| {
                    Effect::LowReflectivityDropout(LowReflectivityDropout {
                        max_range_dark_m: r,
                    })
                };
                e(self.one_parameter(&e, 0.2, 15.0, 74, 1e-3))
            }
            Effect::MixedPixels(_) => {
                let ll = |jump: f64, prob: f64| {
                    self.appending(&Effect::MixedPixels(MixedPixels { jump_m: jump, prob }))
                };
                let ll_grid = |jump: f64, prob: f64| {
                    self.appending_on(
                        &Effect::MixedPixels(MixedPixels { jump_m: jump, prob }),
                        GRID_FRAME_STRIDE,
                    )
                };
                let mut best = (0.3, 0.5, f64::NEG_INFINITY);
                for jump in [0.1, 0.2, 0.3, 0.5, 0.8, 1.2] {
                    let (p, v) = grid_then_golden(&mut |p| ll_grid(jump, p), 0.0, 1.0, 10, 1e-2);
                    if v > best.2 {
                        best = (jump, p, v);
                    }
                }
                let (jump, prob) = (best.0, best.1);
                let (jump, _) = grid_then_golden(
                    &mut |j| ll(j, prob),
                    (jump * 0.5).max(0.02),
                    jump * 1.6,
                    6,
                    1e-3,
                );
                let (prob, _) = grid_then_golden(&mut |p| ll(jump, p), 0.0, 1.0, 10, 1e-4);
                Effect::MixedPixels(MixedPixels { jump_m: jump, prob })
            }
            Effect::MountYaw(_) => {
                let model_at = |y: f64| self.with(Effect::MountYaw(MountYaw { yaw_deg: y }));
                // A 0.25 deg grid over +-5 deg on a third of the frames, then all of them.
                let mut coarse = |y: f64| self.retraced(&model_at(y), GRID_FRAME_STRIDE);
                let (y, _) = grid_then_golden(&mut coarse, -5.0, 5.0, 40, 0.25);
                let mut fine = |x: f64| self.retraced(&model_at(x), 1);
                let (y, _) = grid_then_golden(&mut fine, y - 0.25, y + 0.25, 4, 0.005);
                Effect::MountYaw(MountYaw { yaw_deg: y })
            }
            Effect::MountOffset(_) => {
                let model_at =
                    |x: f64, y: f64| self.with(Effect::MountOffset(MountOffset { x_m: x, y_m: y }));
                // A beam along the mount's x sees only x, one along its y only
                // y: each on a 3 cm grid over +-30 cm with the other held,
                // twice round (the first x is found with y still 0), on a
                // ninth of the frames (the grid only finds the basin), then
                // each refined.
                let (mut x, mut y) = (0.0, 0.0);
                let coarse = |x: f64, y: f64| self.retraced(&model_at(x, y), 3 * GRID_FRAME_STRIDE);
                for _ in 0..2 {
                    x = grid_then_golden(&mut |v| coarse(v, y), -0.3, 0.3, 20, 0.03).0;
                    y = grid_then_golden(&mut |v| coarse(x, v), -0.3, 0.3, 20, 0.03).0;
                }
                // Golden section on a third of the frames, then a last pass on
                // all of them within 2 mm (diagonal beams couple x and y).
                let on = |x: f64, y: f64, stride: usize| self.retraced(&model_at(x, y), stride);
                let pass = |(x, y): (f64, f64), stride: usize, half: f64, tol: f64| {
                    let x = golden(&mut |v| on(v, y, stride), x - half, x + half, tol).0;
                    let y = golden(&mut |v| on(x, v, stride), y - half, y + half, tol).0;
                    (x, y)
                };
                let (x, y) = pass(
                    pass((x, y), GRID_FRAME_STRIDE, 0.03, 1e-3),
                    1,
                    0.002,
                    2.5e-4,
                );
                Effect::MountOffset(MountOffset { x_m: x, y_m: y })
            }
            Effect::Latency(_) => {
                let model_at = |t: f64| self.with(Effect::Latency(Latency { latency_s: t }));
                // A 5 ms grid over +-0.15 s on a ninth of the frames (it only
                // finds the basin), then golden section on all of them.
                let mut coarse = |t: f64| self.retraced(&model_at(t), 3 * GRID_FRAME_STRIDE);
                let (t, _) = grid_then_golden(&mut coarse, -0.15, 0.15, 60, 0.005);
                let mut fine = |t: f64| self.retraced(&model_at(t), 1);
                let (t, _) = golden(&mut fine, t - 0.005, t + 0.005, 2e-4);
                Effect::Latency(Latency { latency_s: t })
            }
            Effect::MotionDistortion(_) => Effect::MotionDistortion(MotionDistortion::default()),
            // Effects of the default model are calibrated, not fitted as missing.
            other => other.clone(),
        }
    }

    /// The model with its `range_noise` refitted (the calibration the
    /// workflow weighs against naming a missing effect), or `None` when the
    /// model has no range noise.
    pub fn calibrate_range_noise(&self) -> Option<SensorModel> {
        let at = self
            .model
            .effects
            .iter()
            .position(|e| matches!(e, Effect::RangeNoise(_)))?;
        let model_with = |sigma0: f64, sigma1: f64| {
            let mut m = self.model.clone();
            m.effects[at] = Effect::RangeNoise(RangeNoise {
                sigma0_m: sigma0,
                sigma1,
            });
            m
        };
        let mut best = (0.01, 0.0, f64::NEG_INFINITY);
        for sigma1 in [0.0, 0.0025, 0.005, 0.01, 0.02] {
            let (s0, v) = grid_then_golden(
                &mut |s| self.rescored(&model_with(s, sigma1), GRID_FRAME_STRIDE),
                0.001,
                0.1,
                20,
                1e-3,
            );
            if v > best.2 {
                best = (s0, sigma1, v);
            }
        }
        let sigma1 = best.1;
        let (s0, _) = grid_then_golden(
            &mut |s| self.rescored(&model_with(s, sigma1), 1),
            (best.0 - 0.005).max(0.0005),
            best.0 + 0.005,
            4,
            1e-5,
        );
        Some(model_with(s0, sigma1))
    }
}
