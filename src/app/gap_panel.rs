//! The "Model gap" panel: on a recording with a world, run the model-gap
//! workflow in the background (from the Simulate panel's model), show where
//! the gap lives, each named effect with its parameters and gaps, and
//! "Apply" the new model (the Simulate panel then replays the recording
//! through it, so the view shows the simulated scan and the disagreeing
//! beams with it). When the model turns or moves the laser (`mount_yaw`,
//! `mount_offset`), stamps its sweeps late (`latency`), offsets or scales
//! its ranges (`range_bias`, `range_scale`) or measures each beam at its own
//! moment (`motion_distortion`), "Detect with this calibration" gives the
//! detectors that calibration. The plots are in
//! the plots panel's "model gap" tab.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use crate::gap::{GapOptions, GapOutcome, detection_calibration, run_gap_until};
use crate::record::{LaserCalibration, Recording};
use crate::sim::SensorModel;

/// What the panel asks the viewer to do.
#[derive(Debug, Clone)]
pub enum GapAction {
    /// Make this model the current one (and replay through it).
    Apply(SensorModel),
    /// Detect with the laser calibrated so (the parameters' `[laser]`).
    Calibrate(LaserCalibration),
}

/// Panel state.
#[derive(Default)]
pub struct GapPanel {
    /// The last finished workflow.
    pub outcome: Option<Arc<GapOutcome>>,
    /// Why the last run failed, or what "Apply" did.
    pub message: Option<String>,
    job: Option<Job>,
}

/// A workflow in flight. Dropped (the panel cleared for another recording,
/// or a newer workflow started), it stops the workflow at its next candidate
/// fit rather than leave it running for nobody.
struct Job {
    /// Its result to come.
    result: Receiver<Result<GapOutcome, String>>,
    /// Its progress (f32 bits).
    progress: Arc<AtomicU32>,
    /// Set when nobody waits for it any more.
    stop: Arc<AtomicBool>,
}

impl Drop for Job {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

impl GapPanel {
    /// Whether a workflow is running.
    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// Forgets the last result (another recording was opened).
    pub fn clear(&mut self) {
        *self = GapPanel::default();
    }

    /// Starts the workflow over `recording` from `model`, in the background.
    pub fn start(
        &mut self,
        recording: Arc<Recording>,
        model: SensorModel,
        repaint: impl Fn() + Send + Sync + 'static,
    ) {
        let (tx, rx) = channel();
        let progress = Arc::new(AtomicU32::new(0));
        let stop = Arc::new(AtomicBool::new(false));
        let (p, stopped) = (progress.clone(), stop.clone());
        std::thread::spawn(move || {
            let step = |f: f32| {
                p.store(f.to_bits(), Ordering::Relaxed);
                repaint();
            };
            let keep_going = || !stopped.load(Ordering::Relaxed);
            let opts = GapOptions::default();
            let result = match &recording.world {
                None => Err(
                    "the recording carries no world: the workflow replays it through one".into(),
                ),
                Some(world) => run_gap_until(&recording, world, &model, &opts, &step, &keep_going)
                    .map_err(|e| e.to_string()),
            };
            // The receiver is gone only when the panel was cleared meanwhile.
            let _ = tx.send(result);
            repaint();
        });
        self.job = Some(Job {
            result: rx,
            progress,
            stop,
        });
        self.message = None;
    }

    fn poll(&mut self) {
        let Some(job) = &self.job else {
            return;
        };
        let done = match job.result.try_recv() {
            Ok(r) => r,
            Err(TryRecvError::Empty) => return,
            Err(TryRecvError::Disconnected) => Err("the workflow stopped".into()),
        };
        self.job = None;
        match done {
            Ok(o) => self.outcome = Some(Arc::new(o)),
            Err(e) => self.message = Some(e),
        }
    }

    /// The panel; `model` is where the workflow starts (the Simulate panel's).
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        recording: &Arc<Recording>,
        model: Result<SensorModel, String>,
    ) -> Option<GapAction> {
        self.poll();
        if recording.world.is_none() {
            ui.label("needs a recording with a world (the workflow replays it through the world)");
            return None;
        }
        let mut action = None;
        if let Some(Job { progress, .. }) = &self.job {
            let f = f32::from_bits(progress.load(Ordering::Relaxed));
            ui.add(egui::ProgressBar::new(f).text(format!("fitting the catalog: {:.0}%", 100.0 * f)));
        } else if ui
            .button("Run workflow")
            .on_hover_text(
                "Replay the recording through the world with the Simulate panel's model, fit every catalog effect it lacks on half the frames, and name the ones that explain the other half",
            )
            .clicked()
        {
            match model {
                Ok(m) => {
                    let ctx = ui.ctx().clone();
                    self.start(recording.clone(), m, move || ctx.request_repaint());
                }
                Err(e) => self.message = Some(e),
            }
        }
        if let Some(m) = &self.message {
            ui.label(super::file_error::file_error_text(m));
        }
        let Some(out) = self.outcome.clone() else {
            return action;
        };
        let r = &out.report;
        ui.label(format!(
            "{}: gap {:.4} -> {:.4} nats/beam",
            r.verdict, r.gap_initial, r.gap_final
        ))
        .on_hover_text(r.gap_metric.as_str());
        let fit = &r.world_fit;
        ui.label(format!(
            "beams the model still disagrees with: {:.1}%",
            100.0 * fit.disagreeing_share
        ))
        .on_hover_text(format!(
            "of {} held-out beams: {} returns it does not expect, {} missing returns, {} ranges off",
            fit.beams, fit.only_measured, fit.only_model, fit.range_off
        ));
        if let Some(w) = fit.warning("the recording's world", &recording.file_name()) {
            ui.colored_label(ui.visuals().warn_fg_color, w);
        }
        for (k, it) in r.iterations.iter().enumerate() {
            ui.label(format!(
                "{}. {} {}: {:.4} -> {:.4}",
                k + 1,
                it.effect,
                it.params,
                it.gap_before,
                it.gap_after
            ))
            .on_hover_text(format!("where: {}", it.where_));
        }
        for c in &r.calibrated {
            ui.label(format!("calibrated {}: {}", c.effect, c.params));
        }
        ui.label("where the gap was (share of it, of the beams):");
        for s in r.where_initial.iter().take(5) {
            ui.label(format!(
                "  {} {}: {:.0}%, {:.0}%",
                s.feature.replace('_', " "),
                s.bucket,
                100.0 * s.share,
                100.0 * s.beam_share
            ));
        }
        if (!r.found.is_empty() || !r.calibrated.is_empty())
            && ui
                .button("Apply")
                .on_hover_text(
                    "Make the model with these effects the current one, and replay through it",
                )
                .clicked()
        {
            action = Some(GapAction::Apply(out.model.clone()));
        }
        if let Some(c) = detection_calibration(&out.model)
            && ui
                .button("Detect with this calibration")
                .on_hover_text(format!(
                    "The laser is {}: set the parameters' Laser section so, and rerun the detectors",
                    c.describe()
                ))
                .clicked()
        {
            action = Some(GapAction::Calibrate(c));
        }
        action
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Clearing the panel (another recording opened) or starting anew tells
    /// the workflow in flight to stop: nobody waits for its result.
    #[test]
    fn a_job_nobody_waits_for_stops_its_workflow() {
        let job = |stop: &Arc<AtomicBool>| Job {
            result: channel().1,
            progress: Arc::new(AtomicU32::new(0)),
            stop: stop.clone(),
        };
        let stop = Arc::new(AtomicBool::new(false));
        let mut panel = GapPanel {
            job: Some(job(&stop)),
            ..GapPanel::default()
        };
        assert!(panel.is_running() && !stop.load(Ordering::Relaxed));
        panel.clear();
        assert!(!panel.is_running() && stop.load(Ordering::Relaxed));
        // A newer job replacing an older one stops the older.
        let (older, newer) = (
            Arc::new(AtomicBool::new(false)),
            Arc::new(AtomicBool::new(false)),
        );
        panel.job = Some(job(&older));
        panel.job = Some(job(&newer));
        assert!(older.load(Ordering::Relaxed) && !newer.load(Ordering::Relaxed));
    }
}
