//! The mirror tracker's thresholds (Yang & Wang 2008, Sec. IV).

use serde::{Deserialize, Serialize};

use crate::validate::require;

/// Parameters of the EKF mirror tracker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackParams {
    /// Mahalanobis gate on the (alpha, rho) innovation: chi-square with 2 degrees of freedom (9.21 = 99%).
    pub gate_chi2: f64,
    /// Standard deviation of the laser's map position when the recording gives none, metres (Eq. 10-11).
    pub pose_sigma_xy_m: f64,
    /// Standard deviation of the laser's map heading when the recording gives none, degrees (Eq. 10-11).
    pub pose_sigma_theta_deg: f64,
    /// An observation joins a track only if its extent overlaps the track's or comes this close along the line, metres (two mirrors on one wall stay two).
    pub max_end_gap_m: f64,
    /// A track not yet confirmed is dropped after this many frames without an observation.
    pub max_unseen_frames: usize,
    /// Observations over which a track's mean normalised innovation is taken.
    pub nis_window: usize,
    /// A track whose mean normalised innovation squared exceeds this diverges and is dropped (a consistent track averages 2).
    pub max_mean_nis: f64,
    /// Zhu observations (intensity + symmetry) and head-on returns in the fused detector: angle uncertainty, degrees.
    pub intensity_sigma_alpha_deg: f64,
    /// Head-on returns with no segment (a pane, or a mirror met only head on) in the fused detector: offset uncertainty, metres (one range: the sensor model's range noise is 1 cm).
    pub intensity_sigma_rho_m: f64,
    /// Zhu segments in the fused detector: offset uncertainty, metres. Not in Zhu et al.: as Yang & Wang's sigma_rho weighs a gap (0.2 m), since a mirror's gaps observe it too and are as sure of its line as one head-on range (on corridor60 the offsets of 215 gaps scatter by 5.6 mm, of 23 segments by 9.2 mm); at 0.02 m a few segments pulled the line off and its ends out along grazing beams.
    pub segment_sigma_rho_m: f64,
    /// The fused detector's head-on observations whose run the sweep's edge or a wall in the surface's own plane cut: angle uncertainty, degrees (the middle beam may be off the normal by up to the near-normal window's half-width, 1.5-3 deg in the sensor model).
    pub cut_run_sigma_alpha_deg: f64,
    /// The fused detector's window seeds: head-on returns above this intensity (0-255) but below Zhu's threshold (glass returns about 240 at normal incidence).
    pub window_intensity_threshold: f32,
    /// A window needs see-through crossings on at least this many frames (glass is seen through wherever the laser meets it obliquely; a metal face or a wall end only now and then).
    pub min_window_frames: usize,
    /// Not in either paper: the fused detector grows two confirmed mirrors whose lines meet within this distance of their seen ends into their corner, where a sweep's beams bounce off both and their returns, restored through both lines, land on real surfaces, metres (0: never).
    pub corner_reach_m: f64,
}

impl Default for TrackParams {
    fn default() -> Self {
        Self {
            gate_chi2: 9.21,
            pose_sigma_xy_m: 0.02,
            pose_sigma_theta_deg: 0.5,
            max_end_gap_m: 0.3,
            max_unseen_frames: 30,
            nis_window: 10,
            max_mean_nis: 6.0,
            intensity_sigma_alpha_deg: 1.0,
            intensity_sigma_rho_m: 0.02,
            segment_sigma_rho_m: 0.2,
            cut_run_sigma_alpha_deg: 3.0,
            window_intensity_threshold: 200.0,
            min_window_frames: 20,
            corner_reach_m: 1.5,
        }
    }
}

impl TrackParams {
    /// Checks every field; the message names the field and its valid range.
    pub fn validate(&self) -> Result<(), String> {
        let check = |ok: bool, what: &str| require(ok, "track", what);
        check(
            self.gate_chi2 > 0.0 && self.gate_chi2 <= 1000.0,
            "gate_chi2 must be in (0, 1000]",
        )?;
        check(
            (0.0..=5.0).contains(&self.pose_sigma_xy_m),
            "pose_sigma_xy_m must be in 0..5 m",
        )?;
        check(
            (0.0..=90.0).contains(&self.pose_sigma_theta_deg),
            "pose_sigma_theta_deg must be in 0..90 deg",
        )?;
        check(
            (0.0..=10.0).contains(&self.max_end_gap_m),
            "max_end_gap_m must be in 0..10 m",
        )?;
        check(
            (1..=100_000).contains(&self.max_unseen_frames),
            "max_unseen_frames must be in 1..100000",
        )?;
        check(
            (1..=1000).contains(&self.nis_window),
            "nis_window must be in 1..1000",
        )?;
        check(
            self.max_mean_nis > 0.0 && self.max_mean_nis <= 1000.0,
            "max_mean_nis must be in (0, 1000]",
        )?;
        check(
            self.intensity_sigma_alpha_deg > 0.0 && self.intensity_sigma_alpha_deg <= 90.0,
            "intensity_sigma_alpha_deg must be in (0, 90] deg",
        )?;
        check(
            self.intensity_sigma_rho_m > 0.0 && self.intensity_sigma_rho_m <= 10.0,
            "intensity_sigma_rho_m must be in (0, 10] m",
        )?;
        check(
            self.segment_sigma_rho_m > 0.0 && self.segment_sigma_rho_m <= 10.0,
            "segment_sigma_rho_m must be in (0, 10] m",
        )?;
        check(
            self.cut_run_sigma_alpha_deg > 0.0 && self.cut_run_sigma_alpha_deg <= 45.0,
            "cut_run_sigma_alpha_deg must be in (0, 45] deg",
        )?;
        check(
            (0.0..=255.0).contains(&self.window_intensity_threshold),
            "window_intensity_threshold must be in 0..255",
        )?;
        check(
            (1..=100_000).contains(&self.min_window_frames),
            "min_window_frames must be in 1..100000",
        )?;
        check(
            (0.0..=10.0).contains(&self.corner_reach_m),
            "corner_reach_m must be in 0..10 m",
        )
    }
}
