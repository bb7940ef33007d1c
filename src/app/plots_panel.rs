//! The plots under the map: intensity by beam, detections and timing per
//! frame, the evaluation table, every line tracked, and the selected
//! mirror's history.

use super::beam_link::BeamLink;
use super::beam_over_frames::BeamOverFrames;
use super::params_panel::RecordingRun;
use super::tracks_table::{TracksTable, TracksTableAction};
use crate::geom::Point2;
use crate::pipeline::{
    MirrorRun, Pipeline, ReportMirror, RunMap, RunReport, SurfaceKind, segment_coverage,
    track_fate, track_mirror, zhu_mirror,
};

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
    /// Every line the run tracked and what became of it.
    Tracks,
    /// The selected mirror's history.
    Mirror,
    /// The model-gap workflow's plots.
    ModelGap,
    /// The pinned beam's range and intensity over the recording.
    PinnedBeam,
}

/// What the "intensity by beam" tab plots against the beam index (in the
/// session file: `intensity` or `range`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ByBeam {
    /// Each return's intensity, with Zhu et al.'s threshold.
    #[default]
    Intensity,
    /// Each return's range, with Yang & Wang's gaps.
    Range,
}

impl PlotTab {
    /// Every tab, in the order the panel shows them.
    pub const ALL: [PlotTab; 7] = [
        PlotTab::Intensity,
        PlotTab::PinnedBeam,
        PlotTab::PerFrame,
        PlotTab::Evaluation,
        PlotTab::Tracks,
        PlotTab::Mirror,
        PlotTab::ModelGap,
    ];

    /// What the tab says.
    pub fn label(self) -> &'static str {
        match self {
            PlotTab::Intensity => "intensity by beam",
            PlotTab::PerFrame => "per frame",
            PlotTab::Evaluation => "evaluation",
            PlotTab::Tracks => "all tracks",
            PlotTab::Mirror => "mirror history",
            PlotTab::ModelGap => "model gap",
            PlotTab::PinnedBeam => "pinned beam",
        }
    }

    /// Its name in the session file.
    pub fn name(self) -> &'static str {
        match self {
            PlotTab::Intensity => "intensity",
            PlotTab::PerFrame => "per_frame",
            PlotTab::Evaluation => "evaluation",
            PlotTab::Tracks => "tracks",
            PlotTab::Mirror => "mirror_history",
            PlotTab::ModelGap => "model_gap",
            PlotTab::PinnedBeam => "pinned_beam",
        }
    }
}

/// Panel state.
#[derive(Debug, Default)]
pub struct PlotsPanel {
    /// The tab shown.
    pub tab: PlotTab,
    /// The mirror (or window) clicked on the map, followed from run to run.
    pub selected: Option<SelectedMirror>,
    /// Whether `selected` is a line of B's run (clicked on B's view when
    /// comparing A with B), whose history is then B's; else A's.
    pub selected_in_b: bool,
    /// The table of every line tracked.
    pub tracks: TracksTable,
    /// Whether the per-frame, evaluation and all-tracks tabs tell B's run
    /// (when comparing), else A's.
    pub of_b: bool,
    /// The line the table last named, for the map to bring into view.
    reveal: Option<[Point2; 2]>,
    /// The beams the intensity plot and the map point at together (the
    /// one on the plot is none while another tab shows).
    pub beams: BeamLink,
    /// What the "intensity by beam" tab plots (range on a scan without
    /// intensities, whatever this says).
    pub by_beam: ByBeam,
    /// The pinned beam over the recording, read a paint at a time.
    pub over_frames: BeamOverFrames,
    /// The line whose `explain --track` command the history asked to copy
    /// since the viewer last took it, and whether it is B's run's.
    pub explain_asked: Option<(usize, bool)>,
}

/// The finished whole-recording runs the plots tell: A's (the parameter
/// panel's), and B's when comparing.
#[derive(Clone, Copy, Default)]
pub struct PlotRuns<'a> {
    /// A's last finished run.
    pub a: Option<&'a RecordingRun>,
    /// B's last finished run, when B is shown beside A.
    pub b: Option<&'a RecordingRun>,
    /// B's pipeline (its per-frame detections), when B is shown beside A.
    pub b_pipeline: Option<&'a Pipeline>,
}

/// A mirror clicked on the map: its id in the run it was last found in, and
/// where it lay then (map frame). A rerun with other parameters numbers its
/// tracks afresh (one tentative track more or fewer early on moves every
/// later id), so the history shown is of the mirror lying where the clicked
/// one lay, not of its old id.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelectedMirror {
    /// Its id in the run it was last found in.
    pub id: usize,
    /// Its end points then.
    pub ends: [Point2; 2],
}

impl PlotsPanel {
    /// Selects mirror `id`, lying at `ends`, and shows its history.
    pub fn select(&mut self, id: usize, ends: [Point2; 2]) {
        self.mark(id, ends);
        self.tab = PlotTab::Mirror;
    }

    /// Selects B's mirror `id`, lying at `ends` (clicked on B's view), and
    /// shows its history in B's run.
    pub fn select_in_b(&mut self, id: usize, ends: [Point2; 2]) {
        self.select(id, ends);
        self.selected_in_b = true;
    }

    /// Marks line `id` of A's run, lying at `ends`, as the selected one (the
    /// map draws it; its history is one tab away), leaving the tab shown.
    pub fn mark(&mut self, id: usize, ends: [Point2; 2]) {
        self.selected = Some(SelectedMirror { id, ends });
        self.selected_in_b = false;
    }

    /// A new `run` numbers its lines afresh (one tentative track more or
    /// fewer early on moves every later id): the selection takes the id, and
    /// the ends where it stood last, of the line of `run` lying where it lay,
    /// so that the map's mark names this run's line. The line with the very
    /// same ends (what a change that moved nothing gives), else the reported
    /// mirror or window covering most of it, else any line that does. Where
    /// none lies there now the selection is left as it is (its history tab
    /// says no mirror of this run lies there).
    pub fn follow_run(&mut self, run: &RecordingRun) {
        let Some(sel) = self.selected else {
            return;
        };
        let lines = &run.tracks.tracks;
        let covering = |reported_only: bool| {
            lines
                .iter()
                .filter(|t| !reported_only || t.fate.is_reported())
                .filter_map(|t| {
                    let c = segment_coverage(sel.ends, [t.start, t.end]).filter(|c| *c > 0.0)?;
                    Some((c, t))
                })
                .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.id.cmp(&a.1.id)))
                .map(|(_, t)| t)
        };
        let found = lines
            .iter()
            .find(|t| [t.start, t.end] == sel.ends)
            .or_else(|| covering(true))
            .or_else(|| covering(false));
        if let Some(t) = found {
            self.selected = Some(SelectedMirror {
                id: t.id,
                ends: [t.start, t.end],
            });
        }
    }

    /// The segment the tracks table asked to see since the last call, once.
    pub fn take_reveal(&mut self) -> Option<[Point2; 2]> {
        self.reveal.take()
    }

    /// The selected mirror in `report`: the one with its id where it lay,
    /// else the one that covers most of where it lay (on its line, see
    /// [`segment_coverage`]), which it then is. `None` when no mirror or
    /// window of the run lies there.
    pub fn selected_in<'r>(
        &mut self,
        report: &'r RunReport,
    ) -> Option<(&'r ReportMirror, SurfaceKind)> {
        let sel = self.selected?;
        if let Some(found) = report.find(sel.id)
            && [found.0.start, found.0.end] == sel.ends
        {
            return Some(found);
        }
        let covers = |m: &ReportMirror| segment_coverage(sel.ends, [m.start, m.end]);
        let (m, kind) = report
            .mirrors
            .iter()
            .map(|m| (m, SurfaceKind::Mirror))
            .chain(report.windows.iter().map(|m| (m, SurfaceKind::Window)))
            .filter_map(|(m, kind)| Some((covers(m)?, m, kind)))
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, m, kind)| (m, kind))?;
        self.selected = Some(SelectedMirror {
            id: m.id,
            ends: [m.start, m.end],
        });
        Some((m, kind))
    }

    /// The selected line of `run` when its report does not list it (never
    /// confirmed, dropped, merged, or judged neither mirror nor window) and
    /// it lies where the one clicked did (a line the `tracks` layer drew),
    /// as the report would list it, confirmed at `k` observations: an EKF
    /// track, or a mirror of Zhu's map (one folded into another has no life
    /// of its own left).
    pub fn selected_unreported(
        &self,
        run: &MirrorRun,
        report: &RunReport,
        k: usize,
    ) -> Option<ReportMirror> {
        let sel = self.selected?;
        if report.find(sel.id).is_some() {
            return None;
        }
        let (ends, line) = match &run.map {
            RunMap::Tracks(map) => map.find(sel.id).map(|t| (t.ends, track_mirror(t, k)))?,
            RunMap::Zhu(map) => map
                .mirrors
                .iter()
                .find(|m| m.id == sel.id)
                .map(|m| (m.ends, zhu_mirror(m, k)))?,
        };
        // Where it lay exactly (a track seen once head on may be a point,
        // which covers nothing), else on most of it.
        if ends != sel.ends {
            segment_coverage(sel.ends, ends).filter(|c| *c > 0.0)?;
        }
        Some(line)
    }

    /// The history of `mirror` (judged `judged`) from run `r` with `frame`
    /// marked; its life's "Copy explain command" is kept for the viewer.
    fn history(
        &mut self,
        ui: &mut egui::Ui,
        mirror: &ReportMirror,
        judged: SurfaceKind,
        r: &RecordingRun,
        frame: usize,
    ) -> Option<usize> {
        let mut explain = false;
        let went = super::mirror_history::ui(
            ui,
            mirror,
            judged,
            &r.run,
            &r.report,
            &r.params,
            frame,
            &mut explain,
        );
        if explain {
            self.explain_asked = Some((mirror.id, self.selected_in_b));
        }
        went
    }

    /// The run a tab tells: comparing, A's or B's as the user picks (each
    /// run numbers its own lines, so a line picked there is of that run);
    /// else A's. With whether it is B's (B's run may not have finished).
    fn run_told<'r>(
        &mut self,
        ui: &mut egui::Ui,
        runs: PlotRuns<'r>,
    ) -> (Option<&'r RecordingRun>, bool) {
        if runs.b_pipeline.is_none() {
            return (runs.a, false);
        }
        ui.horizontal(|ui| {
            ui.label("run told:");
            ui.radio_value(&mut self.of_b, false, "A's run");
            ui.radio_value(&mut self.of_b, true, "B's run");
        });
        if self.of_b {
            (runs.b, true)
        } else {
            (runs.a, false)
        }
    }

    /// Draws the tabs and the chosen plot for `frame`; returns the frame to
    /// go to, if one was asked for (the tracks table's buttons, a click on a
    /// plot over frames).
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        pipeline: &Pipeline,
        frame: usize,
        runs: PlotRuns<'_>,
        gap: Option<&crate::gap::GapOutcome>,
    ) -> Option<usize> {
        let run = runs.a;
        // A panel is as tall as what it holds: a tab with one line to show
        // (a scan without intensities) would shrink it, and the session would
        // keep the sliver. Fill it instead.
        ui.set_min_height(ui.available_height());
        ui.horizontal(|ui| {
            for tab in PlotTab::ALL {
                ui.selectable_value(&mut self.tab, tab, tab.label());
            }
        });
        if self.tab != PlotTab::Intensity {
            self.beams.on_plot = None;
        }
        match self.tab {
            PlotTab::Intensity => {
                // B's frame under B's threshold (and B's laser calibration).
                let pipeline = match (self.run_told(ui, runs).1, runs.b_pipeline) {
                    (true, Some(b)) => b,
                    _ => pipeline,
                };
                match pipeline.frame(frame) {
                    Some(data) => {
                        let intensities = data.beams.iter().any(|b| b.intensity.is_some());
                        // Decided before the radios: a click shows at the next paint.
                        let show_intensity = intensities && self.by_beam == ByBeam::Intensity;
                        let choice = &mut self.by_beam;
                        let lead = |ui: &mut egui::Ui| {
                            ui.add_enabled_ui(intensities, |ui| {
                                ui.radio_value(choice, ByBeam::Intensity, "intensity")
                                    .on_disabled_hover_text("this scan carries no intensities");
                            });
                            ui.radio_value(choice, ByBeam::Range, "range");
                        };
                        if show_intensity {
                            let threshold = pipeline.params().zhu.intensity_threshold;
                            super::intensity_plot::ui(ui, &data, threshold, lead, &mut self.beams)
                        } else {
                            let why = if intensities {
                                ""
                            } else {
                                "no intensities on this scan: range by beam. "
                            };
                            let params = &pipeline.params().yang_wang;
                            super::range_plot::ui(ui, &data, params, why, lead, &mut self.beams)
                        }
                    }
                    None => {
                        ui.label("no frame");
                        self.beams.on_plot = None;
                    }
                }
            }
            // Both runs' curves together when comparing: where they part is
            // what the comparison is for.
            PlotTab::PerFrame => match (runs.a, runs.b.filter(|_| runs.b_pipeline.is_some())) {
                (Some(a), Some(b)) => {
                    let both = [("A: ", &a.run), ("B: ", &b.run)];
                    return super::per_frame_plot::ui(ui, &both, frame);
                }
                (Some(a), None) => {
                    if runs.b_pipeline.is_some() {
                        ui.label("B's run has not finished yet: A's alone");
                    }
                    return super::per_frame_plot::ui(ui, &[("", &a.run)], frame);
                }
                (None, _) => {
                    ui.label("the whole-recording run has not finished yet");
                }
            },
            PlotTab::Evaluation => match self.run_told(ui, runs).0 {
                Some(r) => super::evaluation_table::ui(ui, &r.report),
                None => {
                    ui.label("the whole-recording run has not finished yet");
                }
            },
            PlotTab::Tracks => {
                let (told, in_b) = self.run_told(ui, runs);
                match told {
                    Some(r) => {
                        let zhu_map = matches!(r.run.map, RunMap::Zhu(_));
                        match self.tracks.ui(ui, &r.tracks, frame, zhu_map) {
                            Some(TracksTableAction::GoTo { frame, id, ends }) => {
                                self.mark(id, ends);
                                self.selected_in_b = in_b;
                                self.reveal = Some(ends);
                                return Some(frame);
                            }
                            Some(TracksTableAction::History { id, ends }) => {
                                self.select(id, ends);
                                self.selected_in_b = in_b;
                                self.reveal = Some(ends);
                            }
                            None => {}
                        }
                    }
                    None => {
                        ui.label("the whole-recording run has not finished yet");
                    }
                }
            }
            PlotTab::PinnedBeam => {
                // B's beam when B's run is told: B's laser calibration may not be A's.
                let pipeline = match (self.run_told(ui, runs).1, runs.b_pipeline) {
                    (true, Some(b)) => b,
                    _ => pipeline,
                };
                let threshold = pipeline.params().zhu.intensity_threshold;
                let (recording, pinned) = (pipeline.recording(), self.beams.pinned);
                return self.over_frames.ui(ui, recording, pinned, frame, threshold);
            }
            PlotTab::ModelGap => match gap {
                Some(out) => return model_gap_plots(ui, out, pipeline.len()),
                None => {
                    ui.label("run the model-gap workflow (left panel) to see its plots");
                }
            },
            PlotTab::Mirror => {
                // B's line is told from B's run (A's may have nothing there).
                let run = if self.selected_in_b {
                    if let Some(b) = runs.b {
                        ui.label(format!("B's run ({}):", b.params.detector.name()));
                    }
                    runs.b
                } else {
                    run
                };
                let unreported = run.and_then(|r| {
                    let k = r.params.map.min_observations;
                    Some((r, k, self.selected_unreported(&r.run, &r.report, k)?))
                });
                if let Some((r, k, m)) = unreported {
                    ui.label(format!(
                        "not reported: {}",
                        track_fate(&r.run, &r.report, k, m.id)
                    ));
                    return self.history(ui, &m, SurfaceKind::Unknown, r, frame);
                }
                let found = run.and_then(|r| Some((r, self.selected_in(&r.report)?)));
                match found {
                    Some((r, (m, judged))) => {
                        return self.history(ui, m, judged, r, frame);
                    }
                    None if self.selected.is_some() && run.is_some() => {
                        ui.label(
                            "no mirror of this run lies where the one clicked did: \
                             click a confirmed mirror on the map to see its history",
                        );
                    }
                    None => {
                        ui.label("click a confirmed mirror on the map to see its history");
                    }
                }
            }
        }
        None
    }
}

/// The gap per iteration and each named effect's curves, side by side.
/// The workflow's plots of `out` on a recording of `len` frames; returns the
/// frame clicked on the gap per frame.
fn model_gap_plots(ui: &mut egui::Ui, out: &crate::gap::GapOutcome, len: usize) -> Option<usize> {
    let curves: Vec<(String, &crate::gap::Curve)> = out
        .report
        .iterations
        .iter()
        .flat_map(|it| it.curves.iter().map(move |c| (it.effect.clone(), c)))
        .collect();
    ui.columns(2 + curves.len(), |cols| {
        super::gap_plots::gap_per_iteration_plot(&mut cols[0], "gap_per_iteration", &out.report);
        let per_frame =
            super::gap_plots::gap_per_frame_plot(&mut cols[1], "gap_per_frame", &out.per_frame);
        for (k, (effect, c)) in curves.iter().enumerate() {
            cols[k + 2].label(effect.as_str());
            super::gap_plots::curve_plot(&mut cols[k + 2], &format!("gap_curve_{k}"), c);
        }
        super::frame_click::clicked_frame(&per_frame, "gap per held-out frame", len)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;
    use crate::pipeline::story_scene::{mirror_room, without_mirror};
    use crate::pipeline::{DetectorKind, Params, run_mirrors, run_report};

    #[test]
    fn a_tentative_zhu_mirror_clicked_has_its_history_a_reported_one_the_reports() {
        let zhu = Params {
            detector: DetectorKind::Zhu,
            ..Params::default()
        };
        // Seen on the first frame only: mirror #0, one segment, unreported.
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 3]);
        without_mirror(&mut rec, 1..);
        let run = run_mirrors(&rec, &zhu);
        let report = run_report("room", &rec, &run, &zhu);
        let RunMap::Zhu(map) = &run.map else {
            panic!("Zhu's map")
        };
        let ends = map.mirrors[0].ends;
        let mut panel = PlotsPanel::default();
        panel.select(0, ends);
        let m = panel
            .selected_unreported(&run, &report, 3)
            .expect("its life");
        assert_eq!((m.id, m.observations, m.first_frame), (0, 1, 0));
        // Two metres off, it is not the one clicked.
        panel.select(0, ends.map(|p| [p[0], p[1] + 2.0]));
        assert_eq!(panel.selected_unreported(&run, &report, 3), None);
        // Seen on four frames it is reported: the report's history, not this.
        let rec = mirror_room(&[Some(Pose2::IDENTITY); 4]);
        let run = run_mirrors(&rec, &zhu);
        let report = run_report("room", &rec, &run, &zhu);
        panel.select(0, [report.mirrors[0].start, report.mirrors[0].end]);
        assert_eq!(panel.selected_unreported(&run, &report, 3), None);
        assert!(panel.selected_in(&report).is_some());
    }

    #[test]
    fn a_selection_takes_the_id_of_the_new_runs_line_lying_where_it_lay() {
        use crate::pipeline::TrackFate;
        let zhu = Params {
            detector: DetectorKind::Zhu,
            ..Params::default()
        };
        // The room's mirror on x = 2 (|y| <= 0.5), reported as #0.
        let rec = mirror_room(&[Some(Pose2::IDENTITY); 4]);
        let first = RecordingRun::finished(&rec, &zhu);
        let mirror = first.tracks.tracks[0].clone();
        assert!(mirror.fate.is_reported() && (mirror.start[0] - 2.0).abs() < 0.02);
        let ends = [mirror.start, mirror.end];
        let mut panel = PlotsPanel::default();
        panel.select(mirror.id, ends);
        // A rerun whose lines are renumbered: #0 is now a line 2 m away, the
        // mirror #5 at the very same ends.
        let rerun = |lines: Vec<(usize, TrackFate, [Point2; 2])>| {
            let mut run = RecordingRun::finished(&rec, &zhu);
            let r = std::sync::Arc::get_mut(&mut run).expect("fresh");
            r.tracks.tracks = lines
                .into_iter()
                .map(|(id, fate, [start, end])| crate::pipeline::TrackLife {
                    id,
                    fate,
                    start,
                    end,
                    ..mirror.clone()
                })
                .collect();
            run
        };
        let away = ends.map(|p| [p[0] + 2.0, p[1]]);
        let dropped = TrackFate::DroppedUnconfirmed { frame: 1 };
        panel.follow_run(&rerun(vec![
            (0, dropped, away),
            (5, TrackFate::Mirror, ends),
        ]));
        assert_eq!(panel.selected, Some(SelectedMirror { id: 5, ends }));
        // Not the same ends: the reported line covering it (9: 0.9 of it)
        // before a dropped one covering it whole (1: 10 cm longer).
        let (a, b) = (ends[0], ends[1]);
        let shorter = [[a[0] + 0.1 * (b[0] - a[0]), a[1] + 0.1 * (b[1] - a[1])], b];
        let longer = [[a[0] - 0.1 * (b[0] - a[0]), a[1] - 0.1 * (b[1] - a[1])], b];
        panel.follow_run(&rerun(vec![
            (1, dropped, longer),
            (9, TrackFate::Mirror, shorter),
        ]));
        assert_eq!(
            panel.selected,
            Some(SelectedMirror {
                id: 9,
                ends: shorter
            })
        );
        // Only unreported lines there: the one covering most of it.
        panel.follow_run(&rerun(vec![(3, dropped, away), (4, dropped, ends)]));
        assert_eq!(panel.selected, Some(SelectedMirror { id: 4, ends }));
        // None there: the selection stays.
        panel.follow_run(&rerun(vec![(0, TrackFate::Mirror, away)]));
        assert_eq!(panel.selected, Some(SelectedMirror { id: 4, ends }));
    }
}
