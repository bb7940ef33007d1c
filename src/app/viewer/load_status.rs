//! What the window shows of a load: its progress, and what a failed load
//! leaves. A file that cannot be opened leaves the recording shown before
//! it: a mistyped path or a file that is not a recording costs the user
//! nothing but a message above the view (the path field keeps what they
//! typed, to correct it).

use std::path::PathBuf;
use std::sync::Arc;

use super::super::loader::LoadState;
use super::super::recording_memory::RecordingMemory;
use super::Viewer;
use crate::pipeline::Pipeline;

/// The whole recording shown when a load began, given back if the load fails.
pub(super) struct BeforeOpen {
    /// The recording, with the parameters it was shown with.
    pipeline: Arc<Pipeline>,
    /// Its file (none for a simulated run).
    path: Option<PathBuf>,
    /// Its frame, bookmarks and calibrations as the panels held them: kept
    /// here, not only under its path, since a simulated run has none.
    memory: RecordingMemory,
    /// Whether the view still holds it: nothing else was shown since (the
    /// beginning of another file shown while it loads drops its runs and
    /// its frame).
    untouched: bool,
}

impl Viewer {
    /// Before a load begins: keeps the recording shown, if it is whole. While
    /// another load is in flight what shows is at most that file's
    /// beginning, so the last whole one stays kept.
    pub(super) fn keep_before_open(&mut self) {
        self.load_error = None;
        if self.loader.is_some() {
            return;
        }
        self.before_open = self.pipeline().cloned().map(|pipeline| BeforeOpen {
            pipeline,
            path: self.path.clone(),
            memory: self.shown_memory(),
            untouched: true,
        });
    }

    /// Something else is shown: the kept recording no longer is.
    pub(super) fn shown_other(&mut self) {
        if let Some(b) = &mut self.before_open {
            b.untouched = false;
        }
    }

    /// A load failed with `error`: back to the recording shown before it, with
    /// what was kept of it (frame, bookmarks, calibrations) and the error
    /// above it; with none, the error fills the window.
    pub(super) fn fail_load(&mut self, error: String) {
        let Some(before) = self.before_open.take() else {
            self.state = LoadState::Failed(error);
            return;
        };
        self.path = before.path;
        self.recall(&before.memory);
        if before.untouched {
            // Frame, camera and runs are as they were.
            self.state = LoadState::Loaded(before.pipeline);
        } else {
            self.show(before.pipeline);
            self.timeline.frame = before.memory.frame;
            self.recall_selection(before.memory.selected);
        }
        self.load_error = Some(error);
    }

    /// The failed load's message above the view, with a button to dismiss it.
    pub(super) fn load_error_ui(&mut self, ui: &mut egui::Ui) {
        let Some(error) = &self.load_error else {
            return;
        };
        let mut dismiss = false;
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(ui.visuals().error_fg_color, "Could not open the recording:");
            ui.label(error);
            let shown = self.path.as_ref().map_or_else(
                || "the simulated run".to_string(),
                |p| p.display().to_string(),
            );
            ui.label(format!("(still showing {shown})"));
            dismiss = ui.button("Dismiss").clicked();
        });
        if dismiss {
            self.load_error = None;
        }
    }

    /// The centre while no recording shows: the load's progress, why it
    /// failed, or how to open one.
    pub(super) fn no_recording_ui(&self, ui: &mut egui::Ui) {
        ui.vertical_centered(|ui| {
            ui.add_space(ui.available_height() / 3.0);
            match &self.state {
                LoadState::Loading => {
                    let progress = self.loader.as_ref().map_or(0.0, |l| l.progress());
                    let path = self.path.as_ref().map(|p| p.display().to_string());
                    ui.label(format!("Loading {}", path.unwrap_or_default()));
                    ui.add(
                        egui::ProgressBar::new(progress)
                            .show_percentage()
                            .desired_width(400.0),
                    );
                }
                LoadState::Failed(e) => {
                    ui.colored_label(ui.visuals().error_fg_color, "Could not open the recording");
                    ui.label(e);
                    ui.label("Open another file above, or drop one on the window.");
                }
                LoadState::Empty | LoadState::Loaded(_) => {
                    ui.label("Open a recording (MCAP or CARMEN .log/.log.gz) above, or drop one on the window.");
                }
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::{TopicChoice, read_recording};

    fn pipeline(file: &str) -> Arc<Pipeline> {
        let rec = read_recording(file.as_ref(), &TopicChoice::default(), &|_| {}).unwrap();
        Arc::new(Pipeline::new(Arc::new(rec)))
    }

    /// A file whose beginning showed before it failed: the one before comes
    /// back at the frame it was left at, with its bookmarks.
    #[test]
    fn a_load_that_fails_after_its_beginning_showed_gives_the_last_whole_one_back() {
        let ctx = egui::Context::default();
        let mut v = Viewer::new();
        let x = "recordings/lab.mcap";
        v.path = Some(x.into());
        v.show(pipeline(x));
        let lab = v.pipeline().unwrap().recording().clone();
        v.timeline.frame = 12;
        v.bookmarks.mark(5, "phantom");
        v.open("/nowhere/a.mcap".into(), &ctx);
        // What the loader does when the beginning arrives.
        v.show(pipeline("recordings/zhu_corridor.mcap"));
        assert_eq!(v.timeline.frame, 0);
        v.loader = None;
        v.fail_load("/nowhere/a.mcap: broken".into());

        let shown = v.pipeline().expect("a recording shown");
        assert!(Arc::ptr_eq(shown.recording(), &lab), "not the lab shown");
        assert_eq!(v.path, Some(PathBuf::from(x)));
        assert_eq!(v.timeline.frame, 12);
        let marks: Vec<_> = v.bookmarks.marks.iter().map(|m| m.frame).collect();
        assert_eq!(marks, [5]);
        assert_eq!(v.load_error.as_deref(), Some("/nowhere/a.mcap: broken"));
    }

    #[test]
    fn a_load_that_fails_with_nothing_shown_before_fills_the_window() {
        let ctx = egui::Context::default();
        let mut v = Viewer::new();
        v.open("/nowhere/a.mcap".into(), &ctx);
        v.loader = None;
        v.fail_load("/nowhere/a.mcap: missing".into());
        assert!(matches!(&v.state, LoadState::Failed(e) if e == "/nowhere/a.mcap: missing"));
        assert!(v.load_error.is_none());
    }
}
