//! The plots panel at the bottom, and the beam it points at marked on the
//! map views (A's, the side-by-side one, and B's when comparing).

use std::sync::Arc;

use super::Viewer;
use super::export::Explained;
use crate::app::panel_layout::PanelKind::Plots;
use crate::app::plots_panel::PlotRuns;
use crate::pipeline::Pipeline;

impl Viewer {
    /// The plots panel (collapsible), over A's run and B's when comparing;
    /// a frame clicked on a plot becomes the current frame.
    pub(super) fn plots_area(&mut self, ui: &mut egui::Ui, pipeline: &Arc<Pipeline>) {
        let frame = self.timeline.frame;
        let run = self.params.last_run.clone();
        let b_run = self.compare.b.last_run.clone();
        let b_pipeline = self
            .compare
            .enabled
            .then(|| self.compare.pipeline(pipeline.recording()));
        let mut open = self.layout.plots;
        let shown = egui::Panel::bottom(self.panel_sizes.id("plots_panel"))
            .resizable(true)
            .default_size(self.layout.plots_height)
            .show_collapsible(ui, &mut open, |ui| {
                let gap = self.gap.outcome.clone();
                let runs = PlotRuns {
                    a: run.as_deref(),
                    b: b_run.as_deref().filter(|_| b_pipeline.is_some()),
                    b_pipeline: b_pipeline.as_deref(),
                };
                // A scan point under the pointer on A's view, on B's when
                // comparing, or on the "after" view beside "before".
                let b_hover = self
                    .compare
                    .view
                    .hover
                    .as_ref()
                    .filter(|_| b_pipeline.is_some());
                let right_hover = self
                    .map_right
                    .hover
                    .as_ref()
                    .filter(|_| self.maps.side_by_side && b_pipeline.is_none());
                let hover = self.map.hover.as_ref().or(b_hover).or(right_hover);
                self.plots.beams.on_map = hover.map(|h| h.index);
                self.plots.ui(ui, pipeline, frame, runs, gap.as_deref())
            });
        // A collapsed panel points at no beam; the pinned one stays marked.
        self.map.linked_beam = match shown {
            Some(_) => self.plots.beams.marked(),
            None => self.plots.beams.pinned,
        };
        self.map_right.linked_beam = self.map.linked_beam;
        if let Some(f) = shown.as_ref().and_then(|r| r.inner) {
            self.timeline.frame = f.min(pipeline.len().saturating_sub(1));
        }
        if let Some((id, in_b)) = self.plots.explain_asked.take() {
            self.copy_explain_command(ui.ctx(), Explained::Track { id, in_b });
        }
        if let Some(ends) = self.plots.take_reveal() {
            self.map.reveal_requested = Some(ends);
        }
        self.layout.plots = open;
        if let Some(r) = shown {
            let h = &mut self.layout.plots_height;
            self.panel_sizes
                .measured(Plots, h, r.response.rect.height());
        }
    }
}
