//! The plots under the map: intensity by beam, detections and timing per
//! frame, the evaluation table, and the selected mirror's history.

use super::params_panel::RecordingRun;
use crate::pipeline::Pipeline;

/// Which plot is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlotTab {
    /// Intensity by beam index on the current frame.
    #[default]
    Intensity,
    /// Detections and timing per frame.
    PerFrame,
    /// The evaluation against the truth.
    Evaluation,
    /// The selected mirror's history.
    Mirror,
    /// The model-gap workflow's plots.
    ModelGap,
}

/// Panel state.
#[derive(Debug, Default)]
pub struct PlotsPanel {
    /// The tab shown.
    pub tab: PlotTab,
    /// The mirror clicked on the map (its id in the last run's report).
    pub selected_mirror: Option<usize>,
}

impl PlotsPanel {
    /// Selects mirror `id` and shows its history.
    pub fn select(&mut self, id: usize) {
        self.selected_mirror = Some(id);
        self.tab = PlotTab::Mirror;
    }

    /// Draws the tabs and the chosen plot for `frame`.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        pipeline: &Pipeline,
        frame: usize,
        run: Option<&RecordingRun>,
        gap: Option<&crate::gap::GapOutcome>,
    ) {
        // A panel is as tall as what it holds: a tab with one line to show
        // (a scan without intensities) would shrink it, and the session would
        // keep the sliver. Fill it instead.
        ui.set_min_height(ui.available_height());
        ui.horizontal(|ui| {
            for (tab, name) in [
                (PlotTab::Intensity, "intensity by beam"),
                (PlotTab::PerFrame, "per frame"),
                (PlotTab::Evaluation, "evaluation"),
                (PlotTab::Mirror, "mirror history"),
                (PlotTab::ModelGap, "model gap"),
            ] {
                ui.selectable_value(&mut self.tab, tab, name);
            }
        });
        match self.tab {
            PlotTab::Intensity => match pipeline.frame(frame) {
                Some(data) => {
                    super::intensity_plot::ui(ui, &data, pipeline.params().zhu.intensity_threshold)
                }
                None => {
                    ui.label("no frame");
                }
            },
            PlotTab::PerFrame => match run {
                Some(r) => super::per_frame_plot::ui(ui, &r.run, frame),
                None => {
                    ui.label("the whole-recording run has not finished yet");
                }
            },
            PlotTab::Evaluation => match run {
                Some(r) => super::evaluation_table::ui(ui, &r.report),
                None => {
                    ui.label("the whole-recording run has not finished yet");
                }
            },
            PlotTab::ModelGap => match gap {
                Some(out) => model_gap_plots(ui, out),
                None => {
                    ui.label("run the model-gap workflow (left panel) to see its plots");
                }
            },
            PlotTab::Mirror => {
                let found = run.and_then(|r| {
                    let id = self.selected_mirror?;
                    let (m, judged) = r.report.find(id)?;
                    Some((r, m, judged))
                });
                match found {
                    Some((r, m, judged)) => super::mirror_history::ui(ui, m, judged, &r.run),
                    None => {
                        ui.label("click a confirmed mirror on the map to see its history");
                    }
                }
            }
        }
    }
}

/// The gap per iteration and each named effect's curves, side by side.
fn model_gap_plots(ui: &mut egui::Ui, out: &crate::gap::GapOutcome) {
    let curves: Vec<(String, &crate::gap::Curve)> = out
        .report
        .iterations
        .iter()
        .flat_map(|it| it.curves.iter().map(move |c| (it.effect.clone(), c)))
        .collect();
    ui.columns(1 + curves.len(), |cols| {
        super::gap_plots::gap_per_iteration_plot(&mut cols[0], "gap_per_iteration", &out.report);
        for (k, (effect, c)) in curves.iter().enumerate() {
            cols[k + 1].label(effect.as_str());
            super::gap_plots::curve_plot(&mut cols[k + 1], &format!("gap_curve_{k}"), c);
        }
    });
}
