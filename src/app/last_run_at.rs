//! What the parameter panel's last whole-recording run says of one frame,
//! for the main view and the map's clicks: the mirrors and windows known by
//! then, their bands, and the fused run's evidence at that frame (its
//! observations' fates, surface votes, corner passes, sonar verdicts).

use super::params_panel::ParamsPanel;
use crate::geom::Point2;
use crate::pipeline::ReportMirror;
use crate::record::Recording;
use crate::track::uncertainty::band_outline;

impl ParamsPanel {
    /// The confirmed mirrors (or windows, with `windows`) of the last run
    /// already seen by `frame`.
    fn known(&self, frame: usize, windows: bool) -> impl Iterator<Item = &ReportMirror> {
        self.last_run
            .iter()
            .flat_map(move |r| {
                if windows {
                    &r.report.windows
                } else {
                    &r.report.mirrors
                }
            })
            .filter(move |m| m.first_frame <= frame)
    }

    /// Confirmed mirrors of the last run already seen by `frame` (map frame).
    pub fn mirrors_known_by(&self, frame: usize) -> Vec<[Point2; 2]> {
        self.known(frame, false).map(|m| [m.start, m.end]).collect()
    }

    /// [`ParamsPanel::mirrors_known_by`] with the mirrors' ids.
    pub fn known_mirrors(&self, frame: usize) -> Vec<(usize, [Point2; 2])> {
        self.known(frame, false)
            .map(|m| (m.id, [m.start, m.end]))
            .collect()
    }

    /// [`ParamsPanel::known_mirrors`] and the windows known by `frame`, with
    /// their ids: what a click on the map may pick, to show its history.
    pub fn known_surfaces(&self, frame: usize) -> Vec<(usize, [Point2; 2])> {
        self.known(frame, false)
            .chain(self.known(frame, true))
            .map(|m| (m.id, [m.start, m.end]))
            .collect()
    }

    /// What frame `frame`'s beams said of each tracked line in the last run,
    /// beam by beam (the fused detector's surface votes), from `recording`
    /// (the one shown, calibrated by the panel's laser). Nothing while the
    /// run is one with another laser calibration (a newer run is coming).
    pub fn surface_beams_at(
        &self,
        recording: &Recording,
        frame: usize,
    ) -> Vec<crate::pipeline::SurfaceBeams> {
        match &self.last_run {
            Some(r) if r.params.laser == recording.laser_calibration => {
                crate::pipeline::surface_beams_at(
                    &r.run,
                    recording,
                    frame,
                    r.params.yang_wang.likelihood_sigma_m,
                )
            }
            _ => Vec::new(),
        }
    }

    /// What frame `frame`'s corner passes found in the last run, bounce by
    /// bounce, from `recording` (as [`ParamsPanel::surface_beams_at`]).
    pub fn corner_beams_at(
        &self,
        recording: &Recording,
        frame: usize,
    ) -> Vec<crate::pipeline::CornerBeams> {
        match &self.last_run {
            Some(r) if r.params.laser == recording.laser_calibration => {
                crate::pipeline::corner_beams_at(&r.run, recording, frame, &r.params)
            }
            _ => Vec::new(),
        }
    }

    /// The last run's sonar verdicts of frame `frame` (empty until a run with
    /// the panel's parameters has finished: readings are matched by order).
    pub fn sonar_verdicts_at(&self, frame: usize) -> Vec<crate::pipeline::SonarTally> {
        match &self.last_run {
            Some(r) if r.params == self.params => r.run.sonar_tallies_at(frame).to_vec(),
            _ => Vec::new(),
        }
    }

    /// What the last run did with frame `frame`'s observations, in order:
    /// empty until a run with the panel's parameters has finished (the
    /// frame's observations are made with those).
    pub fn outcomes_at(&self, frame: usize) -> Vec<crate::pipeline::ObservationOutcome> {
        match &self.last_run {
            Some(r) if r.params == self.params => {
                crate::pipeline::outcomes_at(&r.run.outcomes, frame).to_vec()
            }
            _ => Vec::new(),
        }
    }

    /// Confirmed windows of the last run already seen by `frame` (map frame).
    pub fn windows_known_by(&self, frame: usize) -> Vec<[Point2; 2]> {
        self.known(frame, true).map(|m| [m.start, m.end]).collect()
    }

    /// The 2-sigma bands of [`ParamsPanel::mirrors_known_by`], in the same order.
    pub fn bands_known_by(&self, frame: usize) -> Vec<Vec<Point2>> {
        self.known(frame, false)
            .map(|m| band_outline(&m.line(), [m.start, m.end], 2.0, 16))
            .collect()
    }
}
