//! Compare two parameter sets on one recording: B has its own parameters,
//! its own whole-recording run and its own view beside A's (one time cursor,
//! one camera); the panel lists the parameters that differ and the confirmed
//! mirrors and windows only one of the two reports.

use std::sync::{Arc, Weak};

use super::map_view::{MapView, format_length};
use super::maps_panel::MapsPanel;
use super::params_panel::ParamsPanel;
use crate::pipeline::{Pipeline, ReportMirror, RunDiff, diff_runs, params_diff};
use crate::record::Recording;

/// The comparison's state.
#[derive(Default)]
pub struct ComparePanel {
    /// Whether B is shown beside A.
    pub enabled: bool,
    /// Whether the parameter panel edits B (else A).
    pub editing_b: bool,
    /// B's parameters and its whole-recording run.
    pub b: ParamsPanel,
    /// B's view (its camera follows A's).
    pub view: MapView,
    /// B's maps, grown from B's run.
    pub maps: MapsPanel,
    /// Where A's title was last drawn above A's view (with both views: what an export of A | B shows).
    pub title_rect: Option<egui::Rect>,
    /// B's pipeline: the recording with B's parameters, and the recording it
    /// was built on (B's own is a copy when B calibrates the laser
    /// differently; held, so that its address is never another's).
    pipeline: Option<(Arc<Pipeline>, Arc<Recording>)>,
    /// The differences of the last pair of finished runs (A's, B's). The
    /// runs are known by weak references, not by address: no later run can
    /// be given the address of one still referred to.
    diff: Option<(RunPair, RunDiff)>,
    /// The recording B's last run was started on (weakly held, likewise).
    ran_on: Option<Weak<Recording>>,
}

/// A's run and B's, weakly held.
type RunPair = (Weak<super::RecordingRun>, Weak<super::RecordingRun>);

/// Whether `weak` refers to what `arc` holds.
fn refers_to<T>(weak: &Weak<T>, arc: &Arc<T>) -> bool {
    std::ptr::eq(weak.as_ptr(), Arc::as_ptr(arc))
}

/// What the panel asks the viewer to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CompareAction {
    /// Go to this frame (a listed mirror's first sighting).
    Jump(usize),
    /// B's parameters changed, or the comparison was switched on: rerun B.
    RerunB,
}

impl ComparePanel {
    /// B's pipeline over `recording`, rebuilt when the recording or B's
    /// parameters changed (the per-frame layers of B's view come from it).
    pub fn pipeline(&mut self, recording: &Arc<Recording>) -> Arc<Pipeline> {
        let p = match &self.pipeline {
            Some((p, on)) if Arc::ptr_eq(on, recording) && p.params() == &self.b.params => {
                p.clone()
            }
            _ => {
                let p = Arc::new(Pipeline::with_params(
                    recording.clone(),
                    self.b.params.clone(),
                ));
                self.pipeline = Some((p.clone(), recording.clone()));
                p
            }
        };
        // B's frames are checked against B's run's map so far, once it has finished.
        if let Some(run) = &self.b.last_run
            && run.params == *p.params()
        {
            p.set_map_field(run.run.map_field.clone());
        }
        p
    }

    /// Starts B's whole-recording run over `recording` (superseding an older one).
    pub fn rerun(&mut self, recording: Arc<Recording>, repaint: impl Fn() + Send + 'static) {
        self.diff = None;
        self.ran_on = Some(Arc::downgrade(&recording));
        self.b.start_run(recording, repaint);
    }

    /// Switches the comparison on with B = `params`, its run over `recording`
    /// computed here and now (headless rendering: `mirrorscope snapshot --params-b`).
    pub fn show_finished(&mut self, recording: &Arc<Recording>, params: crate::pipeline::Params) {
        self.enabled = true;
        self.diff = None;
        self.ran_on = Some(Arc::downgrade(recording));
        self.b.last_run = Some(super::RecordingRun::finished(recording, &params));
        self.b.params = params;
    }

    /// Whether B's last run was over another recording than `recording` (or none).
    pub fn needs_run(&self, recording: &Arc<Recording>) -> bool {
        !self
            .ran_on
            .as_ref()
            .is_some_and(|on| refers_to(on, recording))
    }

    /// How B's finished run differs from A's (`a`), when both have finished
    /// with the parameters now set.
    pub fn diff(&mut self, a: Option<&Arc<super::RecordingRun>>) -> Option<&RunDiff> {
        self.b.poll();
        let (a, b) = (a?, self.b.last_run.as_ref()?);
        let same = |(ka, kb): &RunPair| refers_to(ka, a) && refers_to(kb, b);
        if self.diff.as_ref().is_none_or(|(k, _)| !same(k)) {
            let key = (Arc::downgrade(a), Arc::downgrade(b));
            self.diff = Some((key, diff_runs(&a.report, &b.report)));
        }
        self.diff.as_ref().map(|(_, d)| d)
    }

    /// The panel: switch, which set the sliders edit, B = A, the parameters
    /// that differ and the mirrors only one run has (click one to go to the
    /// frame that first saw it).
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        a: &crate::pipeline::Params,
        a_run: Option<&Arc<super::RecordingRun>>,
        a_running: bool,
    ) -> Option<CompareAction> {
        let mut action = None;
        if ui
            .checkbox(&mut self.enabled, "compare with B")
            .on_hover_text("Run a second parameter set (B) on this recording and show it beside A")
            .changed()
            && self.enabled
        {
            action = Some(CompareAction::RerunB);
        }
        if !self.enabled {
            return action;
        }
        ui.horizontal(|ui| {
            ui.label("sliders edit");
            ui.radio_value(&mut self.editing_b, false, "A")
                .on_hover_text("The parameter panel edits A (the left view)");
            ui.radio_value(&mut self.editing_b, true, "B")
                .on_hover_text("The parameter panel edits B (the right view)");
        });
        if ui
            .button("B = A")
            .on_hover_text("Copy A's parameters into B (B's Undo takes it back)")
            .clicked()
            && self.b.set(a.clone(), ui.input(|i| i.time))
        {
            action = Some(CompareAction::RerunB);
        }
        let changes = params_diff(a, &self.b.params);
        if changes.is_empty() {
            ui.label("A and B have the same parameters");
        } else {
            ui.label(format!("{} parameters differ (A -> B):", changes.len()));
            for c in changes.iter().take(12) {
                ui.label(format!("  {}: {} -> {}", c.name, c.a, c.b));
            }
            if changes.len() > 12 {
                ui.label(format!("  ... and {} more", changes.len() - 12));
            }
        }
        let b_running = self.b.is_running();
        if a_running || b_running {
            ui.label(match (a_running, b_running) {
                (true, true) => "running A and B ...",
                (true, false) => "running A ...",
                _ => "running B ...",
            });
            return action;
        }
        let Some(diff) = self.diff(a_run).cloned() else {
            return action;
        };
        if diff.is_empty() {
            ui.label(format!(
                "same mirrors and windows ({} mirrors, {} windows)",
                diff.mirrors.both.len(),
                diff.windows.both.len()
            ));
        }
        let mut list = |ui: &mut egui::Ui, title: &str, lines: &[ReportMirror]| {
            if lines.is_empty() {
                return;
            }
            ui.label(format!("{title} ({})", lines.len()));
            for m in lines {
                let len = (m.end[0] - m.start[0]).hypot(m.end[1] - m.start[1]);
                // Centimetre rounding, and no "-0.00".
                let cm = |v: f64| (v * 100.0).round() / 100.0 + 0.0;
                let text = format!(
                    "  #{} {} at ({:.2}, {:.2}) m, frame {}",
                    m.id,
                    format_length(len),
                    cm((m.start[0] + m.end[0]) / 2.0),
                    cm((m.start[1] + m.end[1]) / 2.0),
                    m.first_frame
                );
                if ui
                    .link(text)
                    .on_hover_text("Go to the frame that first saw it")
                    .clicked()
                {
                    action = Some(CompareAction::Jump(m.first_frame));
                }
            }
        };
        list(ui, "mirrors only in A", &diff.mirrors.only_a);
        list(ui, "mirrors only in B", &diff.mirrors.only_b);
        list(ui, "windows only in A", &diff.windows.only_a);
        list(ui, "windows only in B", &diff.windows.only_b);
        if !diff.is_empty() {
            ui.label(format!(
                "in both: {} mirrors, {} windows",
                diff.mirrors.both.len(),
                diff.windows.both.len()
            ));
        }
        action
    }
}
