//! The parameter panel: a slider for every threshold, each rerunning the
//! current frame at once (the pipeline recomputes it) and the whole recording
//! in the background; a newer change cancels an older run.

mod background_run;

use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc::Receiver;

pub use background_run::RecordingRun;

use super::file_picker::FilePicker;
use super::param_history::ParamHistory;
use crate::pipeline::{DetectorKind, Params};

/// Panel state.
pub struct ParamsPanel {
    /// The parameters being edited.
    pub params: Params,
    /// The last finished whole-recording run.
    pub last_run: Option<Arc<RecordingRun>>,
    /// The parameter file field (save / load).
    pub file_text: String,
    /// What the last save or load did (or why it failed).
    pub file_status: Option<String>,
    generation: Arc<AtomicU64>,
    progress: Arc<AtomicUsize>,
    pending: Option<(u64, usize, Receiver<RecordingRun>)>,
    /// "..."'s chooser of parameter files.
    pub picker: FilePicker,
    /// The panel's edits, to undo and redo.
    pub history: ParamHistory,
}

impl Default for ParamsPanel {
    fn default() -> Self {
        Self {
            params: Params::default(),
            last_run: None,
            file_text: "params.toml".into(),
            file_status: None,
            generation: Arc::new(AtomicU64::new(0)),
            progress: Arc::new(AtomicUsize::new(0)),
            pending: None,
            picker: FilePicker::new("parameters", &["toml"]),
            history: ParamHistory::default(),
        }
    }
}

fn detector_tip(d: DetectorKind) -> &'static str {
    match d {
        DetectorKind::Zhu => "Zhu et al. 2024: intensity peaks + symmetric pairs, Sec. V map",
        DetectorKind::YangWang => "Yang & Wang 2008: range gaps + restored points, EKF tracks",
        DetectorKind::Fused => "Both in one EKF map; windows told apart from mirrors",
    }
}

/// A labelled slider with the paper's default in its tooltip; true when moved.
fn slider<T: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    value: &mut T,
    range: std::ops::RangeInclusive<T>,
    label: &str,
    tip: &str,
) -> bool {
    // The range is what dragging covers, not what is valid (`validate()` says
    // that): a loaded value outside it stays as it is until the user moves
    // the slider (egui's default clamps it, silently changing a loaded file's
    // parameter and rerunning).
    ui.add(
        egui::Slider::new(value, range)
            .text(label)
            .clamping(egui::SliderClamping::Edits),
    )
    .on_hover_text(tip)
    .changed()
}

impl ParamsPanel {
    /// Saves the parameters to `path` (the `--params` file of `mirrorscope
    /// run`), atomically; the status line says where, or why not.
    pub fn save(&mut self, path: &std::path::Path) {
        self.file_status = Some(match crate::io::write_params_file(&self.params, path) {
            Ok(()) => format!("saved {}", path.display()),
            Err(e) => e.to_string(),
        });
    }

    /// Sets the parameters to `params` from outside the panel (a file
    /// dropped, the model gap's calibration, "B = A"), kept in the history
    /// as an edit made at `now` (seconds), so that Undo takes it back; true
    /// when they changed.
    pub fn set(&mut self, params: Params, now: f64) -> bool {
        if params == self.params {
            return false;
        }
        let before = std::mem::replace(&mut self.params, params);
        self.history.record(&before, &self.params, now);
        true
    }

    /// Loads the parameters from `path`; true when they changed. A bad file
    /// leaves them as they were and says why.
    pub fn load(&mut self, path: &std::path::Path) -> bool {
        match crate::io::read_params_file(path) {
            Ok(p) => {
                let changed = p != self.params;
                self.params = p;
                self.file_status = Some(format!("loaded {}", path.display()));
                changed
            }
            Err(e) => {
                self.file_status = Some(e.to_string());
                false
            }
        }
    }

    fn file_ui(&mut self, ui: &mut egui::Ui) -> bool {
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.file_text)
                    .desired_width(120.0)
                    .hint_text("params.toml"),
            )
            .on_hover_text("The parameter file (TOML): what `mirrorscope run --params` reads");
            if ui.button("Save params").clicked() {
                let path = std::path::PathBuf::from(self.file_text.trim());
                self.save(&path);
            }
            if ui.button("Load params").clicked() {
                let path = std::path::PathBuf::from(self.file_text.trim());
                changed = self.load(&path);
            }
            if ui.button("...").on_hover_text("Choose the file").clicked()
                && let Some(p) = self.picker.start(Path::new(self.file_text.trim()))
            {
                self.file_text = p.display().to_string();
            }
        });
        if let Some(p) = self.picker.show(ui.ctx()) {
            self.file_text = p.display().to_string();
        }
        if let Some(s) = &self.file_status {
            ui.label(super::file_error::file_error_text(s));
        }
        changed
    }

    /// Scan correction and the maps: the "after" method, cut or reflect,
    /// whether the corrected scan stops at windows, Yang & Wang's kappas, the grid's cell size and inverse sensor model.
    fn correction_ui(&mut self, ui: &mut egui::Ui) -> bool {
        use crate::correct::CorrectionMode;
        use crate::pipeline::AfterMethod;
        let mut changed = false;
        ui.label("Correction and maps");
        let c = &mut self.params.correction;
        ui.horizontal(|ui| {
            ui.label("corrected map");
            changed |= ui
                .radio_value(&mut c.after, AfterMethod::Offline, "offline")
                .on_hover_text("Yang & Wang Sec. V-A: every frame corrected by every confirmed mirror")
                .changed();
            changed |= ui
                .radio_value(&mut c.after, AfterMethod::Online, "online")
                .on_hover_text("Zhu et al. Sec. VII: as each mirror is confirmed, what was seen through it is forgotten")
                .changed();
        });
        ui.horizontal(|ui| {
            ui.label("beams through a mirror");
            changed |= ui
                .radio_value(&mut c.mode, CorrectionMode::Cut, "cut")
                .on_hover_text("Zhu et al. Sec. VI: cut at the mirror")
                .changed();
            changed |= ui
                .radio_value(&mut c.mode, CorrectionMode::Reflect, "reflect")
                .on_hover_text("Yang & Wang Sec. V-B: the phantom reflected back onto the real surface (offline only)")
                .changed();
        });
        changed |= ui
            .checkbox(&mut c.cut_at_windows, "corrected scan stops at windows")
            .on_hover_text(
                "The corrected scan (scan_corrected layer, run --out's /scan_corrected) ends each beam \
                 through a confirmed window at the pane, as the corrected map holds it: for a localizer \
                 matching scans against that map. Off (default, as in both papers): the room seen \
                 through the glass stays. The maps are not cut.",
            )
            .changed();
        changed |= slider(
            ui,
            &mut c.kappa_l,
            0.005..=0.45,
            "kappa_l",
            "Fusion (Eq. 1): a potential obstacle where the laser map's probability is below this. Paper: 0.05.",
        );
        changed |= slider(
            ui,
            &mut c.kappa_s,
            0.55..=0.995,
            "kappa_s",
            "Fusion (Eq. 1): ... and the sonar map's above this. Paper: 0.95.",
        );
        let g = &mut self.params.grid;
        changed |= slider(
            ui,
            &mut g.resolution_m,
            0.02..=0.5,
            "cell (m)",
            "Occupancy grid cell side. Default 0.05 m.",
        );
        changed |= slider(
            ui,
            &mut g.hit_log_odds,
            0.05..=3.0,
            "hit log-odds",
            "Added to the cell a beam ends in. Default 0.85 (p = 0.7).",
        );
        changed |= slider(
            ui,
            &mut g.miss_log_odds,
            -3.0..=-0.05,
            "miss log-odds",
            "Added to each cell a beam passes. Default -0.4 (p = 0.4).",
        );
        changed |= slider(
            ui,
            &mut g.no_return_free_m,
            0.0..=20.0,
            "no-return clears (m)",
            "How far a beam that returned nothing clears (0: it says nothing). Default 0.",
        );
        changed |= slider(
            ui,
            &mut g.max_range_m,
            1.0..=200.0,
            "map reach (m)",
            "Returns farther than this are mapped as no return (a corrupt range must not span the map). Default 100.",
        );
        changed
    }

    /// Draws the sliders; returns true when a parameter changed (the viewer
    /// then rebuilds the pipeline and starts a run).
    pub fn ui(&mut self, ui: &mut egui::Ui) -> bool {
        self.poll();
        let before = self.params.clone();
        let mut changed = false;
        ui.horizontal(|ui| {
            ui.label("detector");
            for d in DetectorKind::ALL {
                changed |= ui
                    .radio_value(&mut self.params.detector, d, d.name())
                    .on_hover_text(detector_tip(d))
                    .changed();
            }
        });
        let z = &mut self.params.zhu;
        ui.label("Zhu et al. 2024");
        changed |= slider(
            ui,
            &mut z.intensity_threshold,
            0.0..=255.0,
            "intensity threshold",
            "Beams above this intensity (0-255) count as head-on mirror hits. Paper: 250.",
        );
        changed |= slider(
            ui,
            &mut z.k_min,
            -1.5..=-1.0,
            "k_min",
            "Lower bound of the slope product of a symmetric pair (Eq. 6). Paper: -1.07.",
        );
        changed |= slider(
            ui,
            &mut z.k_max,
            -1.0..=-0.6,
            "k_max",
            "Upper bound of the slope product of a symmetric pair (Eq. 6). Paper: -0.93.",
        );
        changed |= slider(
            ui,
            &mut z.d_min,
            0.0..=0.5,
            "d_min (m)",
            "Both points of a pair farther than this from the mirror line (Eq. 8). Paper: 0.08 m.",
        );
        changed |= slider(
            ui,
            &mut z.d_limit,
            0.005..=0.2,
            "d_limit (m)",
            "Reflection points closer than this along the line form one cluster. Paper: 0.03 m.",
        );
        changed |= slider(
            ui,
            &mut z.d_limit_beams,
            0.0..=5.0,
            "d_limit (beam spacings)",
            "Not in the paper: reflection points this many beam spacings apart (where the beams cross the line) also join, for lasers whose beams lie farther apart than d_limit at the mirror. 0: d_limit alone. Default 1.5.",
        );
        changed |= slider(
            ui,
            &mut z.max_distance_mismatch,
            0.01..=2.0,
            "distance mismatch (m)",
            "Not in the paper: a pair's two points equally far from the line within this. Default 0.1 m.",
        );
        changed |= slider(
            ui,
            &mut z.eps_length,
            0.01..=0.5,
            "eps_length (m)",
            "Same line when the new segment is this close to a map mirror (Eq. 13-16). Paper: 0.15 m.",
        );
        changed |= slider(
            ui,
            &mut z.eps_angle_deg,
            0.1..=10.0,
            "eps_angle (deg)",
            "Same line when the directions differ by less (Eq. 13-16). Paper: 2 deg.",
        );
        changed |= ui
            .checkbox(&mut z.fit_segment_directions, "merge by segment directions")
            .on_hover_text(
                "Not in the paper: refit merged mirrors from their segments' directions \
                 (off: Eq. 17's least squares over the end points, which range noise tilts).",
            )
            .changed();
        let y = &mut self.params.yang_wang;
        ui.label("Yang & Wang 2008");
        changed |= slider(
            ui,
            &mut y.gap_jump_m,
            0.2..=5.0,
            "gap jump d (m)",
            "A range jump larger than this opens or closes a gap (Eq. 3-5). Paper: 1.5 m.",
        );
        changed |= slider(
            ui,
            &mut y.min_likelihood,
            0.0..=1.0,
            "likelihood l",
            "Restored points at least this likely make the gap a mirror. Paper: 0.5.",
        );
        changed |= slider(
            ui,
            &mut y.likelihood_sigma_m,
            0.01..=1.0,
            "field sigma (m)",
            "Spread of the likelihood field of the real scan. Default 0.1 m.",
        );
        changed |= slider(
            ui,
            &mut y.min_gap_beams,
            1..=50,
            "min gap beams",
            "Narrower gaps are not considered. Default 3.",
        );
        changed |= slider(
            ui,
            &mut y.sigma_alpha_deg,
            0.1..=20.0,
            "sigma_alpha (deg)",
            "Angle uncertainty of a gap line besides its registration (Sec. III-C). Paper: 3 deg.",
        );
        changed |= slider(
            ui,
            &mut y.sigma_rho_m,
            0.01..=1.0,
            "sigma_rho (m)",
            "Offset uncertainty of a gap line besides its registration (Sec. III-C). Paper: 0.2 m.",
        );
        changed |= slider(
            ui,
            &mut y.edge_collinearity_m,
            0.005..=1.0,
            "edge collinearity (m)",
            "Not in the paper: the returns past each edge must lie this close to the edge line. Default 0.05 m.",
        );
        changed |= slider(
            ui,
            &mut y.edge_sigma_m,
            0.0..=0.1,
            "edge sigma (m)",
            "Not in the paper: noise of each gap edge point; narrow gaps give uncertain lines. 0 = paper. Default 0.02 m.",
        );
        changed |= slider(
            ui,
            &mut y.icp_max_distance_m,
            0.02..=2.0,
            "ICP match distance (m)",
            "Restored points match real returns within this in the registration (Eq. 9). Default 0.3 m.",
        );
        changed |= slider(
            ui,
            &mut y.icp_iterations,
            1..=30,
            "ICP iterations",
            "Gauss-Newton steps of the registration. Default 10.",
        );
        changed |= ui
            .checkbox(&mut y.map_likelihood, "check against the map so far")
            .on_hover_text(
                "Sec. III-B: restored points may also land on what earlier sweeps saw \
                 (the whole-recording run's map; the frame view uses it once that run has finished). Default on.",
            )
            .changed();
        changed |= slider(
            ui,
            &mut y.map_cell_m,
            0.01..=0.5,
            "map cell (m)",
            "Cell size of the map built so far. Default 0.05 m.",
        );
        changed |= slider(
            ui,
            &mut y.map_min_frames,
            1..=100,
            "map min sweeps",
            "Not in the paper: a cell joins the map so far once this many sweeps returned from it. Default 10.",
        );
        let t = &mut self.params.track;
        ui.label("EKF tracker");
        changed |= slider(
            ui,
            &mut t.gate_chi2,
            0.5..=50.0,
            "gate chi2",
            "Mahalanobis gate of data association, chi-square 2 dof (Sec. IV). Default 9.21 (99%).",
        );
        changed |= slider(
            ui,
            &mut t.max_end_gap_m,
            0.0..=2.0,
            "max end gap (m)",
            "An observation joins a track only if its extent overlaps or comes this close. Default 0.3 m.",
        );
        changed |= slider(
            ui,
            &mut t.max_unseen_frames,
            1..=500,
            "max unseen frames",
            "Unconfirmed tracks are dropped after this many frames without an observation. Default 30.",
        );
        changed |= slider(
            ui,
            &mut t.max_mean_nis,
            0.5..=50.0,
            "max mean NIS",
            "Tracks whose mean normalised innovation exceeds this diverge and are dropped (Fig. 7). Default 6.",
        );
        changed |= slider(
            ui,
            &mut t.nis_window,
            1..=100,
            "NIS window",
            "Updates over which the mean normalised innovation is taken. Default 10.",
        );
        changed |= slider(
            ui,
            &mut t.pose_sigma_xy_m,
            0.0..=0.5,
            "pose sigma xy (m)",
            "Laser position uncertainty carried into the map frame (Eq. 10-11). Default 0.02 m.",
        );
        changed |= slider(
            ui,
            &mut t.pose_sigma_theta_deg,
            0.0..=10.0,
            "pose sigma theta (deg)",
            "Laser heading uncertainty carried into the map frame (Eq. 10-11). Default 0.5 deg.",
        );
        ui.label("Fused detector");
        changed |= slider(
            ui,
            &mut t.intensity_sigma_alpha_deg,
            0.05..=10.0,
            "intensity sigma_alpha (deg)",
            "Angle uncertainty of a Zhu segment or a head-on return as an EKF observation. Default 1 deg.",
        );
        changed |= slider(
            ui,
            &mut t.intensity_sigma_rho_m,
            0.001..=0.5,
            "head-on sigma_rho (m)",
            "Offset uncertainty of a head-on return with no segment (a pane, or a mirror met only head on) as an EKF observation. Default 0.02 m.",
        );
        changed |= slider(
            ui,
            &mut t.segment_sigma_rho_m,
            0.001..=1.0,
            "segment sigma_rho (m)",
            "Offset uncertainty of a Zhu segment as an EKF observation: as a gap's (Yang & Wang's sigma_rho), since the mirror's gaps see its line as surely. Default 0.2 m.",
        );
        changed |= slider(
            ui,
            &mut t.cut_run_sigma_alpha_deg,
            0.05..=45.0,
            "cut run sigma_alpha (deg)",
            "Angle uncertainty of a head-on run the sweep's edge or a wall in the surface's plane cut: its middle beam is not the normal. Default 3 deg.",
        );
        changed |= slider(
            ui,
            &mut t.window_intensity_threshold,
            0.0..=255.0,
            "window threshold",
            "Head-on returns above this (below Zhu's threshold) seed window tracks. Default 200.",
        );
        changed |= slider(
            ui,
            &mut t.min_window_frames,
            1..=200,
            "min window frames",
            "Frames of see-through crossings before a track is judged a window. Default 20.",
        );
        changed |= slider(
            ui,
            &mut t.corner_reach_m,
            0.0..=5.0,
            "corner reach (m)",
            "Not in either paper: two confirmed mirrors whose lines meet within this of their ends grow into the corner where beams bounce off both and, restored through both lines, land on real surfaces. 0 never. Default 1.5 m.",
        );
        ui.label("Laser");
        changed |= slider(
            ui,
            &mut self.params.laser.mount_yaw_deg,
            -10.0..=10.0,
            "mount yaw (deg)",
            "How far the laser is turned from its /tf_static mount, counter-clockwise: what the model-gap workflow reports as mount_yaw. Default 0 (the mount is right).",
        );
        changed |= slider(
            ui,
            &mut self.params.laser.mount_x_m,
            -0.3..=0.3,
            "mount x (m)",
            "How far the laser sits ahead of its /tf_static mount, along the mount's x: x_m of what the model-gap workflow reports as mount_offset. Default 0.",
        );
        changed |= slider(
            ui,
            &mut self.params.laser.mount_y_m,
            -0.3..=0.3,
            "mount y (m)",
            "How far the laser sits to the left of its /tf_static mount, along the mount's y: y_m of mount_offset. Default 0.",
        );
        changed |= slider(
            ui,
            &mut self.params.laser.latency_s,
            -0.2..=0.2,
            "latency (s)",
            "How long before its stamp the laser measured each sweep (a driver stamping on arrival): the laser is placed by the pose that long before. What the model-gap workflow reports as latency. Default 0.",
        );
        changed |= slider(
            ui,
            &mut self.params.laser.range_bias_m,
            -0.2..=0.2,
            "range bias (m)",
            "What the laser adds to every range (after its scale): what the model-gap workflow reports as range_bias. Default 0.",
        );
        changed |= slider(
            ui,
            &mut self.params.laser.range_scale,
            0.95..=1.05,
            "range scale",
            "The factor the laser puts on every range: what the model-gap workflow reports as range_scale. Default 1.",
        );
        // Factors from 16-bit values (0.0039) to fractions of one (255): a
        // logarithmic slider covers both.
        changed |= ui
            .add(
                egui::Slider::new(&mut self.params.laser.intensity_scale, 0.001..=1000.0)
                    .logarithmic(true)
                    .text("intensity scale")
                    .clamping(egui::SliderClamping::Edits),
            )
            .on_hover_text(
                "Factor put on every intensity so that the laser's saturation (a mirror met \
                 head on) lands at the top of the 0-255 scale Zhu's threshold is on: 255 for \
                 a driver reporting 0-1, 0.0039 for 16-bit values. Default 1.",
            )
            .changed();
        changed |= ui
            .checkbox(
                &mut self.params.laser.deskew,
                "deskew: each beam at its own time",
            )
            .on_hover_text(
                "Place each beam by the pose at its own moment (stamp + i * time_increment) \
                 instead of the scan's stamp: what the model-gap workflow reports as \
                 motion_distortion. Off by default; sweeps without a time_increment are unchanged.",
            )
            .changed();
        // A calibration is the sensor's, not the recording's: kept with the
        // other parameters across recordings and sessions, so it must not go unseen.
        if !self.params.laser.is_none() {
            ui.colored_label(
                ui.visuals().warn_fg_color,
                format!("the laser is taken as {}", self.params.laser.describe()),
            );
        }
        ui.label("Mirror map");
        changed |= slider(
            ui,
            &mut self.params.map.min_observations,
            1..=20,
            "min observations",
            "Merged segments before a mirror is confirmed and reported. Default 3.",
        );
        changed |= self.correction_ui(ui);
        changed |= self.file_ui(ui);
        changed |= super::changed_params::ui(ui, &mut self.params);
        if self.history.ui(ui, &mut self.params) {
            changed = true;
        } else if changed {
            let now = ui.input(|i| i.time);
            self.history.record(&before, &self.params, now);
        }
        if let Some((_, total, _)) = &self.pending {
            let done = self.progress.load(Ordering::Relaxed) as f32 / (*total).max(1) as f32;
            ui.add(egui::ProgressBar::new(done).text("rerunning the recording"));
        }
        if let Some(r) = &self.last_run {
            ui.label(format!(
                "{}: {} mirror(s), {} window(s) confirmed over {} frames",
                r.report.detector,
                r.report.mirrors.len(),
                r.report.windows.len(),
                r.report.frames
            ));
            if let Some(e) = &r.report.evaluation {
                for t in &e.true_mirrors {
                    ui.label(format!(
                        "true mirror: length accuracy {:.1}%",
                        100.0 * t.length_accuracy
                    ));
                }
                ui.label(format!(
                    "false mirrors {}, glass as mirror {}",
                    e.false_mirrors, e.glass_as_mirror
                ));
            }
        }
        changed
    }
}
