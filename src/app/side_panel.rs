//! The side panel: recording facts, layers, legend, simulation, the hovered beam, warnings.

use std::sync::Arc;

use super::RecordingRun;
use super::map_view::{Hover, hover_text};
use super::simulate_panel::{SimulateAction, SimulatePanel};
use super::{frame_gaps, legend_panel, topic_picker};
use crate::geom::Point2;
use crate::io::TopicChoice;
use crate::pipeline::{Fate, MirrorRun, Pipeline, outcomes_at, run_story, zhu_story};
use crate::view::{LayerKind, LayerSet, legend_for};

/// Side panel (stateless: everything it changes lives in the viewer).
pub struct SidePanel;

/// What the side panel asks of the viewer.
#[derive(Default)]
pub struct SidePanelAction {
    /// The simulate section's request.
    pub simulate: Option<SimulateAction>,
    /// Read the file shown again with these topics (picked in the Recording section).
    pub topics: Option<TopicChoice>,
    /// Copy the `mirrorscope explain` command that prints this frame's story.
    pub copy_explain: bool,
    /// Show the history of this line of A's run, which stood last at these ends.
    pub history: Option<(usize, [Point2; 2])>,
}

impl SidePanel {
    /// Draws the panel; returns what it asks for. `run` is the last finished
    /// whole-recording run; `topics` what the file shown was read with (none
    /// for a recording not read from a file).
    #[allow(clippy::too_many_arguments)]
    pub fn ui(
        ui: &mut egui::Ui,
        pipeline: &Pipeline,
        run: Option<&RecordingRun>,
        frame: usize,
        layers: &mut LayerSet,
        hover: Option<&Hover>,
        simulate: &mut SimulatePanel,
        topics: Option<&TopicChoice>,
    ) -> SidePanelAction {
        let rec = pipeline.recording();
        let mut action = SidePanelAction::default();
        // The viewer puts the whole left panel in one scroll area.
        egui::CollapsingHeader::new("Recording")
            .default_open(true)
            .show(ui, |ui| {
                ui.label(&rec.source);
                ui.label(format!("{} frames, {:.1} s", rec.len(), rec.duration_s()));
                action.topics = topic_picker::ui(ui, rec, topics);
                ui.label(format!("laser mount {}", rec.laser_mount_text()))
                    .on_hover_text(
                        "base_link -> laser, as /tf_static (or a fixed /tf) gives it (through every frame between); \
                     a laser upside down sweeps clockwise, and its scans are read turned over",
                    );
                if !rec.laser_calibration.is_none() {
                    ui.colored_label(
                        ui.visuals().warn_fg_color,
                        format!(
                            "detected with the laser {} (Parameters, Laser)",
                            rec.laser_calibration.describe()
                        ),
                    );
                }
                if rec.laser_calibration.deskew && !rec.has_beam_times() {
                    ui.label("(no scan gives its beams' times: each sweep is placed by its stamp)");
                }
                if let Some(d) = pipeline.frame(frame) {
                    ui.label(format!(
                        "beams {} ({} returns)",
                        d.beam_count,
                        d.beams.len()
                    ));
                    match d.robot_pose {
                        Some(p) => ui.label(format!(
                            "pose x {:.3} m, y {:.3} m, yaw {:.1} deg",
                            p.x,
                            p.y,
                            p.yaw.to_degrees()
                        )),
                        None => ui.label("no pose: scan shown in the laser frame"),
                    };
                }
            });
        if let Some(d) = pipeline.frame(frame) {
            egui::CollapsingHeader::new("Zhu detection points")
                .default_open(false)
                .show(ui, |ui| {
                    let threshold = pipeline.params().zhu.intensity_threshold;
                    for line in zhu_story(&d, threshold, pipeline.has_intensities()) {
                        ui.label(line);
                    }
                });
            egui::CollapsingHeader::new("Yang & Wang gaps")
                .default_open(false)
                .show(ui, |ui| {
                    frame_gaps::ui(ui, &d, &pipeline.params().yang_wang);
                });
        }
        egui::CollapsingHeader::new("The run at this frame")
            .default_open(false)
            .show(ui, |ui| {
                action.history = run_at_frame(ui, pipeline, run, frame);
                action.copy_explain = ui
                    .button("Copy explain command for this frame")
                    .on_hover_text(
                        "The command line that prints this frame's story in a terminal \
                         (Zhu's points, Yang & Wang's gaps and jumps out, the run at the frame: \
                         `mirrorscope explain FILE --frame N --run`), for a bug report",
                    )
                    .clicked();
            });
        egui::CollapsingHeader::new("Layers")
            .default_open(true)
            .show(ui, |ui| {
                for kind in LayerKind::ALL {
                    let mut on = layers.shows(kind);
                    if ui
                        .checkbox(&mut on, kind.name())
                        .on_hover_text(kind.description())
                        .changed()
                    {
                        layers.set(kind, on);
                    }
                }
            });
        egui::CollapsingHeader::new("Legend")
            .default_open(true)
            .show(ui, |ui| {
                legend_panel::ui(ui, &legend_for(pipeline, layers, simulate.replay.is_some()));
            });
        egui::CollapsingHeader::new("Simulate")
            .default_open(true)
            .show(ui, |ui| {
                action.simulate = simulate.ui(ui, &Arc::clone(rec));
            });
        egui::CollapsingHeader::new("Beam under the mouse")
            .default_open(true)
            .show(ui, |ui| match hover {
                Some(h) => ui.label(hover_text(h)),
                None => ui.weak("hover a scan point"),
            });
        // A paged recording's scan that could not be read from the file (changed since?).
        let unread = rec.scans.as_ref().and_then(|s| s.last_problem());
        let count = rec.warnings.len() + usize::from(unread.is_some());
        if count > 0 {
            egui::CollapsingHeader::new(format!("Warnings ({count})")).show(ui, |ui| {
                for w in rec.warnings.iter().chain(&unread) {
                    ui.label(w);
                }
            });
        }
        action
    }
}

/// What the last whole-recording run did with the frame's observations.
/// The run's story at `frame`, with a button per line it names that shows
/// that line's history (and life); returns the line clicked and where it
/// stood last.
fn run_at_frame(
    ui: &mut egui::Ui,
    pipeline: &Pipeline,
    run: Option<&RecordingRun>,
    frame: usize,
) -> Option<(usize, [Point2; 2])> {
    let Some(r) = run else {
        ui.weak("the whole-recording run has not finished yet");
        return None;
    };
    ui.label(format!(
        "the {} run over the whole recording",
        r.run.detector.name()
    ));
    if &r.params != pipeline.params() {
        ui.colored_label(
            ui.visuals().warn_fg_color,
            "with the parameters before the last change (a newer run is on its way)",
        );
    }
    let k = r.params.map.min_observations;
    for line in run_story(&r.run, &r.report, k, frame) {
        ui.label(line);
    }
    let named = lines_named_at(&r.run, frame);
    let mut clicked = None;
    if !named.is_empty() {
        ui.horizontal_wrapped(|ui| {
            ui.label("history of:");
            for id in named {
                let Some(t) = r.tracks.find(id) else {
                    continue;
                };
                if ui
                    .button(format!("#{id}"))
                    .on_hover_text(format!(
                        "{}: its history and its life, frame by frame",
                        t.words
                    ))
                    .clicked()
                {
                    clicked = Some((id, [t.start, t.end]));
                }
            }
        });
    }
    clicked
}

/// The lines frame `frame`'s story names: those its observations updated,
/// started or lay behind, and those its beams voted on, in id order.
fn lines_named_at(run: &MirrorRun, frame: usize) -> Vec<usize> {
    let mut ids: Vec<usize> = outcomes_at(&run.outcomes, frame)
        .iter()
        .filter_map(|o| match o.fate {
            Fate::Joined(id) | Fate::Started(id) | Fate::SeenThrough(id) => Some(id),
            Fate::Waiting | Fate::NoPose => None,
        })
        .chain(run.surface_tallies_at(frame).iter().map(|t| t.track))
        .collect();
    ids.sort_unstable();
    ids.dedup();
    ids
}
