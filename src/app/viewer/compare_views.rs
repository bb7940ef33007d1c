//! A's view and B's side by side when comparing, and the line picked on
//! either kept through the runs that replace the one it was picked in.

use std::sync::Arc;

use super::Viewer;
use crate::pipeline::Pipeline;
use crate::view::FrameExtras;

impl Viewer {
    /// A run that has just finished numbers its lines afresh: the selection
    /// (and the map's mark) takes the id of its line lying where it lay, in
    /// B's run when it is B's line. B's line is dropped when B is no longer
    /// shown.
    pub(super) fn follow_selection(&mut self) {
        if self.plots.selected_in_b && !self.compare.enabled {
            self.plots.selected = None;
            self.plots.selected_in_b = false;
        }
        let run = if self.plots.selected_in_b {
            self.compare.b.last_run.clone()
        } else {
            self.params.last_run.clone()
        };
        let Some(run) = run else {
            self.followed_run = None;
            return;
        };
        if self
            .followed_run
            .as_ref()
            .is_some_and(|f| Arc::ptr_eq(f, &run))
        {
            return;
        }
        self.plots.follow_run(&run);
        self.followed_run = Some(run);
    }

    /// A's view (the panel's parameters) and B's (the comparison's) side by
    /// side, one time cursor and one camera: `a_extras` are A's.
    pub(super) fn compare_views(
        &mut self,
        ui: &mut egui::Ui,
        p: &Arc<Pipeline>,
        a_extras: FrameExtras<'_>,
    ) {
        let frame = self.timeline.frame;
        let rec = p.recording().clone();
        let b_pipeline = self.compare.pipeline(&rec);
        let b_run = self.compare.b.last_run.clone();
        let b_params = self.compare.b.params.clone();
        self.compare.maps.shown = self.maps.shown;
        self.compare.maps.source = self.maps.source;
        // B's map from B's recording: calibrated by B's laser, which may not be A's.
        let b_rec = b_pipeline.recording().clone();
        let b_image =
            self.compare
                .maps
                .image(&b_rec, b_run.as_ref(), &b_params, frame, self.maps.shown);
        let b = &self.compare.b;
        let (mirrors, bands, windows) = (
            b.mirrors_known_by(frame),
            b.bands_known_by(frame),
            b.windows_known_by(frame),
        );
        let b_evidence = b.evidence_at(&b_rec, frame, &self.layers);
        let b_extras = FrameExtras {
            surface_beams: &b_evidence.surface_beams,
            corner_beams: &b_evidence.corner_beams,
            sonar_verdicts: &b_evidence.sonar_verdicts,
            outcomes: &b_evidence.outcomes,
            end_of_run: &b_evidence.end_of_run,
            tracks: &b_evidence.tracks,
            mirrors: &mirrors,
            bands: &bands,
            windows: &windows,
            occupancy: b_image.as_ref(),
            correction: b_params.correction.mode,
            cut_at_windows: b_params.correction.cut_at_windows,
            ..a_extras
        };
        let running = |on: bool| if on { " (running ...)" } else { "" };
        let a_title = format!(
            "A: {}{}",
            self.params.params.detector.name(),
            running(self.params.is_running())
        );
        let b_title = format!(
            "B: {}{}",
            b_params.detector.name(),
            running(self.compare.b.is_running())
        );
        // One camera: B starts each frame where A is; whichever moves it, the other follows.
        self.compare.view.camera = self.map.camera;
        self.compare.view.marked = self.map.marked;
        // The beam the plots point at, marked on both: the same beam of the same sweep.
        self.compare.view.linked_beam = self.map.linked_beam;
        let in_b = self.plots.selected_in_b;
        self.compare.view.mark_label_prefix = if in_b { "" } else { "A " };
        ui.columns(2, |cols| {
            self.compare.title_rect = Some(cols[0].label(a_title).rect);
            self.map.ui(&mut cols[0], p, frame, &self.layers, a_extras);
            self.compare.view.camera = self.map.camera;
            self.compare.view.fit_requested = false;
            cols[1].label(b_title);
            self.compare
                .view
                .ui(&mut cols[1], &b_pipeline, frame, &self.layers, b_extras);
            self.map.camera = self.compare.view.camera;
        });
        // B's lines are clickable on B's view as A's are on A's: their
        // history is then told from B's run.
        let b = &self.compare.b;
        let mut clickable = b.known_surfaces(frame);
        clickable.extend(b_evidence.tracks.iter().map(|t| (t.track, t.ends)));
        match self.compare.view.clicked_mirror(&clickable) {
            Some((id, ends)) => self.plots.select_in_b(id, ends),
            None if self.compare.view.clicked_at.is_some() => self.plots.selected = None,
            None => {}
        }
    }
}
