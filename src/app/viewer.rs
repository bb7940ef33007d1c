//! The whole viewer: top bar, side panel, timeline, map view.

use std::path::PathBuf;
use std::sync::Arc;

use super::bookmarks_panel::BookmarksPanel;
use super::compare_panel::{CompareAction, ComparePanel};
use super::gap_panel::{GapAction, GapPanel};
use super::keys_help::KeysHelp;
use super::loader::{LoadState, Loader};
use super::map_view::MapView;
use super::maps_panel::{MapShown, MapsPanel};
use super::panel_layout::{PanelKind::*, PanelLayout, PanelSizes};
use super::params_panel::ParamsPanel;
use super::plots_panel::PlotsPanel;
use super::recording_memory::RecordingMemories;
use super::side_panel::SidePanel;
use super::simulate_panel::{SimulateAction, SimulatePanel};
use super::timeline::Timeline;
use super::timeline_marks::MarksCache;
use super::top_bar::{TopBar, TopBarAction};
use crate::io::TopicChoice;
use crate::pipeline::Pipeline;
use crate::view::{FrameExtras, LayerSet};
use export::Explained;

mod compare_views;
mod dropped;
mod export;
mod gap_actions;
mod load_status;
mod memory;
mod opening;
mod plots_area;

/// The viewer's state; `ui` draws it and handles input.
pub struct Viewer {
    /// Loading status and, once loaded, the pipeline.
    pub state: LoadState,
    /// The load in flight.
    pub loader: Option<Loader>,
    /// The file shown (or being loaded).
    pub path: Option<PathBuf>,
    /// The topics `path` is read with.
    pub topics: TopicChoice,
    /// Timeline.
    pub timeline: Timeline,
    /// Map view.
    pub map: MapView,
    /// Visible layers.
    pub layers: LayerSet,
    /// Top bar (path field).
    pub top_bar: TopBar,
    /// The keyboard and mouse help window.
    pub keys_help: KeysHelp,
    /// The timeline's marks, made when the run or the bookmarks change.
    timeline_marks: MarksCache,
    /// The simulate section of the side panel.
    pub simulate: SimulatePanel,
    /// The parameter panel (right).
    pub params: ParamsPanel,
    /// The plots under the map.
    pub plots: PlotsPanel,
    /// Which occupancy map the view shows, and the maps grown so far.
    pub maps: MapsPanel,
    /// Bookmarks and "next change".
    pub bookmarks: BookmarksPanel,
    /// The right-hand view when before and after are side by side.
    pub map_right: MapView,
    /// The views shown at the last paint: (A | B, before | after side by side).
    views_shown: (bool, bool),
    /// A second parameter set (B) beside the first.
    pub compare: ComparePanel,
    /// Which panels are open, and their sizes.
    pub layout: PanelLayout,
    /// Keeps the panels at those sizes.
    panel_sizes: PanelSizes,
    /// The model-gap workflow.
    pub gap: GapPanel,
    /// Where "Export view as PNG" writes (and a non-default parameter file goes).
    pub export_dir: PathBuf,
    /// The last command "Copy snapshot command" made.
    pub last_snapshot_command: Option<String>,
    /// The last command a "Copy explain command" made (the side panel's for
    /// the frame, a mirror history's for its line).
    pub last_explain_command: Option<String>,
    /// The light theme (the map view keeps its dark canvas either way).
    pub light_theme: bool,
    /// What was kept of the recordings shown before (and, from the session,
    /// in earlier runs): given back when one opens again. The one shown
    /// keeps its own in the panels until another opens.
    pub recordings: RecordingMemories,
    /// The file whose frames the timeline steps through (`path` while it
    /// loads is the next one).
    shown_path: Option<PathBuf>,
    /// Frame times, seconds since the first frame (for playback).
    times: Vec<f64>,
    /// The recording shown when the load in flight began, given back if it fails.
    before_open: Option<load_status::BeforeOpen>,
    /// Why the last file could not be opened, shown above the recording that stayed.
    pub load_error: Option<String>,
    /// The context to wake when background work finishes (known after the first frame).
    repaint_ctx: Option<egui::Context>,
    /// The run the selection was last followed into ([`PlotsPanel::follow_run`]).
    followed_run: Option<Arc<super::RecordingRun>>,
}

impl Default for Viewer {
    fn default() -> Self {
        Self::new()
    }
}

impl Viewer {
    /// An empty viewer.
    pub fn new() -> Self {
        Self {
            state: LoadState::Empty,
            loader: None,
            path: None,
            topics: TopicChoice::default(),
            timeline: Timeline::default(),
            map: MapView::default(),
            layers: LayerSet::default(),
            top_bar: TopBar::default(),
            keys_help: KeysHelp::default(),
            timeline_marks: MarksCache::default(),
            simulate: SimulatePanel::default(),
            params: ParamsPanel::default(),
            plots: PlotsPanel::default(),
            maps: MapsPanel::default(),
            bookmarks: BookmarksPanel::default(),
            map_right: MapView::default(),
            views_shown: (false, false),
            compare: ComparePanel::default(),
            layout: PanelLayout::default(),
            panel_sizes: PanelSizes::default(),
            gap: GapPanel::default(),
            export_dir: PathBuf::from("."),
            last_snapshot_command: None,
            last_explain_command: None,
            light_theme: false,
            recordings: RecordingMemories::new(),
            shown_path: None,
            times: Vec::new(),
            before_open: None,
            load_error: None,
            repaint_ctx: None,
            followed_run: None,
        }
    }

    /// A viewer on `pipeline` (with its parameters) whose whole-recording run
    /// has already finished, computed here rather than in the background:
    /// what headless rendering shows.
    pub fn with_finished_run(pipeline: Arc<Pipeline>) -> Self {
        let params = pipeline.params().clone();
        let mut v = Self::new();
        v.params.params = params.clone();
        v.show(pipeline.clone());
        v.params.last_run = Some(super::RecordingRun::finished(pipeline.recording(), &params));
        v.give_map_field(&pipeline);
        v
    }

    /// A viewer showing an already loaded pipeline (tests, headless rendering).
    pub fn with_pipeline(pipeline: Arc<Pipeline>) -> Self {
        let mut v = Self::new();
        v.show(pipeline);
        v
    }

    /// Shows a recording other than the one shown: from its first frame (or
    /// the one it was left at, [`super::RecordingMemory::frame`]), with none
    /// of the last one's results (its runs, A's and B's, the mirror
    /// selected, the simulation and the model gap) until its own run
    /// finishes; the line picked in it when it was shown before is picked
    /// again.
    fn show(&mut self, pipeline: Arc<Pipeline>) {
        self.timeline = Timeline::default();
        self.shown_other();
        self.shown_path = self.path.clone();
        // At the frame it was left at, with the line picked then, if it was shown before.
        let (frame, selected) = self
            .remembered()
            .map_or((0, None), |m| (m.frame, m.selected));
        self.timeline.frame = frame;
        self.recall_selection(selected);
        self.params.last_run = None;
        self.compare.b.last_run = None;
        self.map.fit_requested = true;
        self.simulate.clear();
        self.gap.clear();
        self.replace(pipeline);
    }

    /// The pipeline with the panel's parameters (rebuilt when they differ).
    fn with_current_params(&self, pipeline: Arc<Pipeline>) -> Arc<Pipeline> {
        if pipeline.params() == &self.params.params {
            pipeline
        } else {
            let next =
                Pipeline::with_params(pipeline.recording().clone(), self.params.params.clone());
            // The map so far depends on few parameters (and on where the laser
            // stood): keep it while they hold, so the frame rerun at once is
            // checked as the coming run will check it.
            let (old, new) = (pipeline.params(), next.params());
            if old.yang_wang.same_map_as(&new.yang_wang) && old.laser == new.laser {
                next.set_map_field(pipeline.map_field());
            }
            Arc::new(next)
        }
    }

    /// Hands the finished run's map so far to `pipeline` when the run had its parameters.
    fn give_map_field(&self, pipeline: &Pipeline) {
        if let Some(run) = &self.params.last_run
            && run.params == *pipeline.params()
        {
            pipeline.set_map_field(run.run.map_field.clone());
        }
    }

    /// The loaded pipeline, if any.
    pub fn pipeline(&self) -> Option<&Arc<Pipeline>> {
        match &self.state {
            LoadState::Loaded(p) => Some(p),
            _ => None,
        }
    }

    /// Shows `pipeline` (with the current parameters), keeping frame and camera,
    /// and reruns the whole recording in the background.
    fn replace(&mut self, pipeline: Arc<Pipeline>) {
        let pipeline = self.with_current_params(pipeline);
        let rec = pipeline.recording().clone();
        self.times = (0..rec.len()).map(|i| rec.seconds_since_start(i)).collect();
        self.timeline.frame = self.timeline.frame.min(rec.len().saturating_sub(1));
        self.state = LoadState::Loaded(pipeline);
        if let Some(ctx) = &self.repaint_ctx {
            let ctx = ctx.clone();
            self.params
                .start_run(rec.clone(), move || ctx.request_repaint());
            if self.compare.enabled && self.compare.needs_run(&rec) {
                self.rerun_b();
            }
        }
    }

    /// Reruns B (the comparison's parameter set) over the recording shown.
    fn rerun_b(&mut self) {
        if let (Some(p), Some(ctx)) = (self.pipeline().cloned(), self.repaint_ctx.clone()) {
            self.compare
                .rerun(p.recording().clone(), move || ctx.request_repaint());
        }
    }

    /// The main view of frame `timeline.frame` (and, side by side, its right
    /// twin), with the extras the whole-recording run and the maps give: what
    /// the window shows in its centre, and what `mirrorscope snapshot` renders.
    pub fn main_view(&mut self, ui: &mut egui::Ui, p: &Arc<Pipeline>) {
        let p = p.clone();
        let frame = self.timeline.frame;
        let replay = self.simulate.replay.clone();
        let mirrors = self.params.mirrors_known_by(frame);
        let bands = self.params.bands_known_by(frame);
        let windows = self.params.windows_known_by(frame);
        let evidence = self.params.evidence_at(p.recording(), frame, &self.layers);
        let run = self.params.last_run.clone();
        let rec = p.recording().clone();
        let params = self.params.params.clone();
        let (side_by_side, shown) = (self.maps.side_by_side, self.maps.shown);
        let mut image_of =
            |shown: MapShown| self.maps.image(&rec, run.as_ref(), &params, frame, shown);
        let comparing = self.compare.enabled;
        let (left, right) = if side_by_side && !comparing {
            (image_of(MapShown::Before), image_of(MapShown::After))
        } else {
            (image_of(shown), None)
        };
        let extras = FrameExtras {
            simulated: replay.as_ref().and_then(|r| r.scan(frame)),
            predictions: replay
                .as_ref()
                .and_then(|r| r.sims.get(frame)?.as_ref())
                .map(|s| &s.predictions[..]),
            mirrors: &mirrors,
            bands: &bands,
            windows: &windows,
            occupancy: left.as_ref(),
            correction: params.correction.mode,
            cut_at_windows: params.correction.cut_at_windows,
            surface_beams: &evidence.surface_beams,
            corner_beams: &evidence.corner_beams,
            sonar_verdicts: &evidence.sonar_verdicts,
            outcomes: &evidence.outcomes,
            end_of_run: &evidence.end_of_run,
            tracks: &evidence.tracks,
        };
        // The selected line is drawn over A's views and over B's, named by
        // the run it is of where the other is shown (each run numbers its own
        // lines): to show what the other has there.
        let marked = self.plots.selected.map(|s| (s.id, s.ends));
        self.map.marked = marked;
        self.map_right.marked = marked;
        let in_b = self.plots.selected_in_b;
        self.map.mark_label_prefix = if in_b { "B " } else { "" };
        self.map_right.mark_label_prefix = self.map.mark_label_prefix;
        // One view or two: the view's width halves or doubles, and the
        // width of the map it showed stays in view.
        let views = (comparing, self.maps.side_by_side && !comparing);
        if views != self.views_shown {
            self.map.keep_width = true;
            self.views_shown = views;
        }
        if comparing {
            self.compare_views(ui, &p, extras);
        } else if self.maps.side_by_side {
            // One camera: whichever view moved it last, the other follows.
            let before = self.map.camera;
            ui.columns(2, |cols| {
                self.map.ui(&mut cols[0], &p, frame, &self.layers, extras);
                if self.map.camera != before {
                    self.map_right.camera = self.map.camera;
                }
                let moved = self.map_right.camera;
                self.map_right.fit_requested = false;
                let right_extras = FrameExtras {
                    occupancy: right.as_ref(),
                    ..extras
                };
                self.map_right
                    .ui(&mut cols[1], &p, frame, &self.layers, right_extras);
                if self.map_right.camera != moved {
                    self.map.camera = self.map_right.camera;
                }
            });
        } else {
            self.map.ui(ui, &p, frame, &self.layers, extras);
            self.map_right.camera = self.map.camera;
        }
        // The tracks as they stood are clickable while their layer shows them.
        let mut clickable = self.params.known_surfaces(frame);
        clickable.extend(evidence.tracks.iter().map(|t| (t.track, t.ends)));
        match self.map.clicked_mirror(&clickable) {
            Some((id, ends)) => self.plots.select(id, ends),
            // A click on nothing drops the selection (and its mark).
            None if self.map.clicked_at.is_some() => self.plots.selected = None,
            None => {}
        }
    }

    /// Draws the viewer into `ui` and handles its input.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.panel_sizes.begin(ctx.content_rect().size());
        if self.repaint_ctx.is_none() {
            self.repaint_ctx = Some(ctx.clone());
            // A pipeline shown before the first frame (tests, headless) gets its run now.
            if let Some(p) = self.pipeline().cloned() {
                self.replace(p);
            }
        }
        self.poll_loader();
        let theme = if self.light_theme {
            egui::Theme::Light
        } else {
            egui::Theme::Dark
        };
        if ctx.theme() != theme {
            ctx.set_theme(theme);
        }
        self.take_dropped(&ctx);

        let loaded = self.pipeline().cloned();
        let mut side_action = super::side_panel::SidePanelAction::default();
        let mut gap_action = None;
        egui::Panel::top("top_bar").show(ui, |ui| {
            match self.top_bar.ui(
                ui,
                &mut self.light_theme,
                &mut self.map.follow,
                &mut self.layout,
            ) {
                Some(TopBarAction::Open(p)) => self.open(p, &ctx),
                Some(TopBarAction::Fit) => self.map.fit_requested = true,
                Some(TopBarAction::ResetLayout) => self.panel_sizes.reset(),
                Some(TopBarAction::ToggleKeysHelp) => self.keys_help.open ^= true,
                Some(TopBarAction::ExportPng) => self.top_bar.status = Some(self.export_png()),
                Some(TopBarAction::CopySnapshotCommand) => {
                    self.top_bar.status = Some(match self.snapshot_command() {
                        Ok(cmd) => {
                            ui.ctx().copy_text(cmd.clone());
                            self.last_snapshot_command = Some(cmd);
                            "snapshot command copied".into()
                        }
                        Err(e) => e,
                    })
                }
                None => {}
            }
        });
        // Before the panels: F1 and Esc are the window's before any other's.
        self.keys_help.show(&ctx, self.top_bar.help_button);
        if let Some(pipeline) = &loaded {
            let len = pipeline.len();
            // A frame set from outside (or kept from a longer recording) stays in range.
            self.timeline.frame = self.timeline.frame.min(len.saturating_sub(1));
            self.timeline.handle_keys(&ctx, len);
            // F switches "follow robot" (not while typing in a field; a
            // slider or button that has the focus takes no letters).
            if !ctx.text_edit_focused()
                && ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::F))
            {
                self.map.follow = !self.map.follow;
            }
            let now = ctx.input(|i| i.time);
            if let Some(wait) = self.timeline.advance(now, &self.times) {
                ctx.request_repaint_after(std::time::Duration::from_secs_f64(wait));
            }
            let time_s = self.times.get(self.timeline.frame).copied().unwrap_or(0.0);
            let still_loading = self.loader.as_ref().map(|l| l.progress());
            egui::Panel::bottom("timeline").show(ui, |ui| {
                ui.add_space(4.0);
                if let Some(progress) = still_loading {
                    ui.add(egui::ProgressBar::new(progress).text(format!(
                        "loading the rest of the file: {:.0}%",
                        progress * 100.0
                    )));
                }
                let run = self.params.last_run.as_ref();
                let marks = self.timeline_marks.get(run, &self.bookmarks.marks);
                self.timeline.ui(ui, len, time_s, marks);
                ui.add_space(4.0);
            });
            let editing_b = self.compare.enabled && self.compare.editing_b;
            // The count of the set the sliders edit.
            let edited = if editing_b {
                self.compare.pipeline(pipeline.recording())
            } else {
                pipeline.clone()
            };
            // A scan without intensities gives Zhu's detector nothing to threshold: said so.
            let threshold_line = match edited.frame(self.timeline.frame) {
                Some(d) if !d.beams.is_empty() && d.beams.iter().all(|b| b.intensity.is_none()) => {
                    "this frame's scan carries no intensities: Zhu's threshold finds nothing"
                        .to_string()
                }
                d => {
                    let above = d.map_or(0, |d| {
                        d.zhu
                            .iter()
                            .map(|z| z.detection.run_len(d.beam_count))
                            .sum::<usize>()
                    });
                    format!("beams above the threshold on this frame: {above}")
                }
            };
            let mut params_changed = false;
            let mut b_changed = false;
            // Both runs are collected whichever set the sliders show.
            self.params.poll();
            self.compare.b.poll();
            self.follow_selection();
            self.give_map_field(pipeline);
            let mut open = self.layout.params;
            let shown = egui::Panel::right(self.panel_sizes.id("params_panel"))
                .resizable(true)
                .default_size(self.layout.params_width)
                .show_collapsible(ui, &mut open, |ui| {
                    egui::ScrollArea::vertical()
                        .auto_shrink(false)
                        .show(ui, |ui| {
                            ui.heading(match (self.compare.enabled, editing_b) {
                                (_, true) => "Parameters (B)",
                                (true, false) => "Parameters (A)",
                                _ => "Parameters",
                            });
                            ui.label(threshold_line);
                            if editing_b {
                                b_changed = self.compare.b.ui(ui);
                            } else {
                                params_changed = self.params.ui(ui);
                            }
                        });
                });
            self.layout.params = open;
            if let Some(r) = shown {
                let w = &mut self.layout.params_width;
                self.panel_sizes
                    .measured(Params, w, r.response.rect.width());
            }
            if params_changed && self.params.params.validate().is_ok() {
                self.replace(pipeline.clone());
            }
            if b_changed && self.compare.b.params.validate().is_ok() {
                self.rerun_b();
            }
            self.plots_area(ui, pipeline);
            let mut open = self.layout.side;
            let shown = egui::Panel::left(self.panel_sizes.id("side_panel"))
                .resizable(true)
                .default_size(self.layout.side_width)
                .show_collapsible(ui, &mut open, |ui| {
                    // One scroll area for every section, so none is ever out of reach.
                    egui::ScrollArea::vertical()
                        .auto_shrink(false)
                        .show(ui, |ui| {
                            let has_sonar = !pipeline.recording().sonar_mounts.is_empty();
                            let comparing = self.compare.enabled;
                            egui::CollapsingHeader::new("Maps")
                                .default_open(true)
                                .show(ui, |ui| self.maps.ui(ui, has_sonar, comparing));
                            let events = self.params.last_run.clone();
                            let events = events.as_ref().map_or(&[][..], |r| &r.events[..]);
                            let frame = self.timeline.frame;
                            let jump = egui::CollapsingHeader::new("Bookmarks")
                                .default_open(true)
                                .show(ui, |ui| self.bookmarks.ui(ui, frame, events))
                                .body_returned
                                .flatten();
                            let a_running = self.params.is_running();
                            let a_run = self.params.last_run.clone();
                            let compared = egui::CollapsingHeader::new("Compare")
                                .default_open(false)
                                .show(ui, |ui| {
                                    self.compare.ui(
                                        ui,
                                        &self.params.params,
                                        a_run.as_ref(),
                                        a_running,
                                    )
                                })
                                .body_returned
                                .flatten();
                            let jump = match compared {
                                Some(CompareAction::Jump(f)) => Some(f),
                                Some(CompareAction::RerunB) => {
                                    self.rerun_b();
                                    jump
                                }
                                None => jump,
                            };
                            if let Some(f) = jump {
                                self.timeline.frame = f.min(pipeline.len().saturating_sub(1));
                                self.timeline.playing = false;
                            }
                            // Above the scrolling sections, as Maps, Bookmarks and Compare are.
                            let model = self.simulate.model();
                            gap_action = egui::CollapsingHeader::new("Model-gap workflow")
                                .default_open(false)
                                .show(ui, |ui| self.gap.ui(ui, pipeline.recording(), model))
                                .body_returned
                                .flatten();
                            // Topics to pick only for the file shown (not a simulated run).
                            let from_file =
                                self.shown_path.is_some() && self.shown_path == self.path;
                            side_action = SidePanel::ui(
                                ui,
                                pipeline,
                                self.params.last_run.as_deref(),
                                self.timeline.frame,
                                &mut self.layers,
                                self.map.hover.as_ref(),
                                &mut self.simulate,
                                from_file.then_some(&self.topics),
                            );
                        });
                });
            self.layout.side = open;
            if let Some(r) = shown {
                let w = &mut self.layout.side_width;
                self.panel_sizes.measured(Side, w, r.response.rect.width());
            }
        }
        match gap_action {
            Some(GapAction::Apply(model)) => self.apply_model(model),
            Some(GapAction::Calibrate(c)) => self.calibrate_laser(c, ctx.input(|i| i.time)),
            None => {}
        }
        if let Some((id, ends)) = side_action.history {
            // A's line, as the tracks table's `history #N` shows it.
            self.plots.select(id, ends);
            self.plots.selected_in_b = false;
            self.map.reveal_requested = Some(ends);
            self.layout.plots = true;
        }
        if side_action.copy_explain {
            self.copy_explain_command(ui.ctx(), Explained::Frame(self.timeline.frame));
        }
        if let (Some(topics), Some(path)) = (side_action.topics, self.path.clone()) {
            self.open_with(path, topics, &ctx);
        }
        if let Some(SimulateAction::Open(p)) = side_action.simulate {
            let name = p.recording().source.clone();
            self.loader = None;
            self.before_open = None;
            // Another recording: the shown one's frame, bookmarks and
            // calibrations are kept for when it opens again, and the new run
            // starts with none of them.
            self.recordings = self.recording_memories();
            self.path = None;
            self.recall_recording();
            self.top_bar.path_text = name;
            self.show(Arc::new(p));
        }
        egui::CentralPanel::default().show(ui, |ui| match &self.state {
            LoadState::Loaded(p) => {
                let p = p.clone();
                self.load_error_ui(ui);
                self.main_view(ui, &p);
            }
            _ => self.no_recording_ui(ui),
        });
    }
}
