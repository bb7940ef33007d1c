//! The "Simulate" panel: replay the open recording through a sensor model and
//! show simulated beside measured, or simulate a new run in the open world.
//! The work runs on a background thread; the panel only starts it and shows it.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use crate::io::{
    TopicChoice, assemble, read_model_file, read_trajectory_file, scene_trajectory,
    sim_run_to_store,
};
use crate::pipeline::Pipeline;
use crate::record::{Recording, Scan};
use crate::sim::{Agreement, SensorModel, SimulatedScan, agreement, replay, simulate_run};

/// A finished replay.
pub struct ReplayResult {
    /// One simulated sweep per frame (`None` where the frame has no pose).
    pub sims: Vec<Option<SimulatedScan>>,
    /// How the simulated scans agree with the measured ones.
    pub agreement: Agreement,
    /// Which model and seed made it.
    pub label: String,
}

impl ReplayResult {
    /// The simulated scan of frame `i`.
    pub fn scan(&self, i: usize) -> Option<&Scan> {
        self.sims.get(i)?.as_ref().map(|s| &s.scan)
    }
}

enum Job {
    Replay(Receiver<Result<ReplayResult, String>>),
    Simulate(Receiver<Result<Pipeline, String>>),
}

/// Runs `work` on a background thread; its result arrives on the receiver, then `repaint` is called.
fn spawn_job<T: Send + 'static>(
    work: impl FnOnce() -> Result<T, String> + Send + 'static,
    repaint: impl Fn() + Send + 'static,
) -> Receiver<Result<T, String>> {
    let (tx, rx) = channel();
    std::thread::spawn(move || {
        // The receiver is gone only when the panel dropped the job.
        let _ = tx.send(work());
        repaint();
    });
    rx
}

/// The job's result once it has one (a vanished thread is an error).
fn finished<T>(rx: &Receiver<Result<T, String>>) -> Option<Result<T, String>> {
    match rx.try_recv() {
        Ok(r) => Some(r),
        Err(TryRecvError::Empty) => None,
        Err(TryRecvError::Disconnected) => Some(Err("the simulation stopped".into())),
    }
}

/// What the panel asks the viewer to do.
pub enum SimulateAction {
    /// Show this newly simulated recording.
    Open(Pipeline),
}

/// Panel state.
#[derive(Default)]
pub struct SimulatePanel {
    /// Sensor model file; empty for the spec's default model.
    pub model_path: String,
    /// Trajectory file for a new run; empty for the scene's own.
    pub trajectory_path: String,
    /// Random seed.
    pub seed: u64,
    /// The replay shown, if any.
    pub replay: Option<Arc<ReplayResult>>,
    /// The last error or note.
    pub message: Option<String>,
    job: Option<Job>,
}

fn load_model(path: &str) -> Result<(SensorModel, String), String> {
    if path.trim().is_empty() {
        return Ok((SensorModel::default(), "default model".into()));
    }
    let p = Path::new(path.trim());
    read_model_file(p)
        .map(|m| (m, p.display().to_string()))
        .map_err(|e| e.to_string())
}

/// The recording's world and the chosen model (with its name), or why not.
fn world_and_model<'a>(
    recording: &'a Recording,
    model_path: &str,
) -> Result<(&'a crate::record::World, SensorModel, String), String> {
    let world = recording
        .world
        .as_ref()
        .ok_or("the recording carries no world")?;
    let (model, name) = load_model(model_path)?;
    Ok((world, model, name))
}

impl SimulatePanel {
    /// Whether work is running.
    pub fn is_busy(&self) -> bool {
        self.job.is_some()
    }

    /// Forgets the replay (another recording was opened).
    pub fn clear(&mut self) {
        self.replay = None;
        self.job = None;
        self.message = None;
    }

    /// Starts replaying `recording` through the chosen model.
    /// The model the panel's field names (the default model when empty).
    pub fn model(&self) -> Result<SensorModel, String> {
        load_model(&self.model_path).map(|(m, _)| m)
    }

    pub fn start_replay(&mut self, recording: Arc<Recording>, repaint: impl Fn() + Send + 'static) {
        let (model_path, seed) = (self.model_path.clone(), self.seed);
        let rx = spawn_job(
            move || {
                let (world, model, name) = world_and_model(&recording, &model_path)?;
                let sims = replay(&recording, world, &model, seed);
                let measured: Vec<_> = (0..recording.len())
                    .map(|i| recording.file_scan(i))
                    .collect();
                let pairs = sims
                    .iter()
                    .zip(&measured)
                    .filter_map(|(s, m)| s.as_ref().map(|s| (&s.scan, m.as_ref())));
                let agreement = agreement(pairs);
                Ok(ReplayResult {
                    sims,
                    agreement,
                    label: format!("{name}, seed {seed}"),
                })
            },
            repaint,
        );
        self.job = Some(Job::Replay(rx));
        self.message = None;
    }

    /// Starts a new run through the recording's world.
    pub fn start_simulation(
        &mut self,
        recording: Arc<Recording>,
        repaint: impl Fn() + Send + 'static,
    ) {
        let (model_path, trajectory_path, seed) = (
            self.model_path.clone(),
            self.trajectory_path.clone(),
            self.seed,
        );
        let rx = spawn_job(
            move || {
                let (world, model, _) = world_and_model(&recording, &model_path)?;
                let tpath = if trajectory_path.trim().is_empty() {
                    scene_trajectory(&world.name).ok_or_else(|| {
                        format!(
                            "no bundled trajectory for the scene {:?}: name a trajectory file",
                            world.name
                        )
                    })?
                } else {
                    PathBuf::from(trajectory_path.trim())
                };
                let trajectory = read_trajectory_file(&tpath).map_err(|e| e.to_string())?;
                let run = simulate_run(world, &model, &trajectory, seed);
                let name = format!("simulated {} (seed {seed})", world.name);
                let rec = assemble(
                    sim_run_to_store(&run),
                    Path::new(&name),
                    &TopicChoice::default(),
                    run.cut_warning().into_iter().collect(),
                )
                .map_err(|e| e.to_string())?;
                Ok(Pipeline::new(Arc::new(rec)))
            },
            repaint,
        );
        self.job = Some(Job::Simulate(rx));
        self.message = None;
    }

    fn poll(&mut self) -> Option<SimulateAction> {
        let outcome = match self.job.as_ref()? {
            Job::Replay(rx) => finished(rx)?.map(|r| {
                self.replay = Some(Arc::new(r));
                None
            }),
            Job::Simulate(rx) => finished(rx)?.map(|p| Some(SimulateAction::Open(p))),
        };
        self.job = None;
        outcome.unwrap_or_else(|e| {
            self.message = Some(e);
            None
        })
    }

    /// Draws the panel for `recording`; returns what the viewer should do.
    pub fn ui(&mut self, ui: &mut egui::Ui, recording: &Arc<Recording>) -> Option<SimulateAction> {
        let action = self.poll();
        let has_world = recording.world.is_some();
        ui.horizontal(|ui| {
            ui.label("model");
            ui.add(
                egui::TextEdit::singleline(&mut self.model_path)
                    .hint_text("default model")
                    .desired_width(150.0),
            )
            .on_hover_text("A sensor model file (TOML); empty for the default model of the spec");
        });
        ui.horizontal(|ui| {
            ui.label("seed");
            ui.add(egui::DragValue::new(&mut self.seed))
                .on_hover_text("The same seed gives the same simulation");
        });
        let ctx = ui.ctx().clone();
        let busy = self.is_busy();
        let replay = ui
            .add_enabled(has_world && !busy, egui::Button::new("Replay through the model"))
            .on_hover_text("Simulate every frame at its pose, beam geometry and stamp, and draw the simulated scan over the measured one")
            .on_disabled_hover_text("Needs a recording with a world (simulated or surveyed)");
        if replay.clicked() {
            let c = ctx.clone();
            self.start_replay(recording.clone(), move || c.request_repaint());
        }
        ui.horizontal(|ui| {
            ui.label("trajectory");
            ui.add(
                egui::TextEdit::singleline(&mut self.trajectory_path)
                    .hint_text("the scene's own")
                    .desired_width(130.0),
            )
            .on_hover_text(
                "A trajectory file (TOML); empty for assets/trajectories/<world name>.toml",
            );
        });
        let simulate = ui
            .add_enabled(has_world && !busy, egui::Button::new("Simulate a new run"))
            .on_hover_text(
                "Drive the trajectory through this world with the model and open the result",
            )
            .on_disabled_hover_text("Needs a recording with a world");
        if simulate.clicked() {
            self.start_simulation(recording.clone(), move || ctx.request_repaint());
        }
        if busy {
            ui.horizontal(|ui| {
                ui.spinner();
                ui.label("simulating…");
            });
        }
        if let Some(r) = &self.replay {
            let a = &r.agreement;
            ui.label(format!("replay: {}", r.label));
            if a.both_return == 0 {
                ui.label("no beam returned on both sides");
            } else {
                ui.label(format!(
                    "median |range difference| {:.4} m",
                    a.median_abs_range_m
                ));
                ui.label(format!(
                    "{:.1}% of both-return beams within 5 cm",
                    100.0 * a.within_5cm
                ));
            }
            ui.label(format!(
                "{:.2}% of beams return on one side only",
                100.0 * a.mismatch_rate()
            ));
            if let Some(w) = a.warning("the world", "the recording") {
                ui.colored_label(ui.visuals().warn_fg_color, w);
            }
        }
        if let Some(m) = &self.message {
            let text = super::file_error::file_error_text(m);
            ui.label(text.color(ui.visuals().error_fg_color));
        }
        action
    }
}
