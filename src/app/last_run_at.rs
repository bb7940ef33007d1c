//! What the parameter panel's last whole-recording run says of one frame,
//! for the main view and the map's clicks: the mirrors and windows known by
//! then, their bands, and the fused run's evidence at that frame (its
//! observations' fates, surface votes, corner passes, sonar verdicts, and
//! what it did after the last frame to the tracks seen by then).

use super::params_panel::ParamsPanel;
use crate::geom::Point2;
use crate::pipeline::{
    CornerBeams, EndOfRunEdit, ObservationOutcome, ReportMirror, SonarTally, SurfaceBeams,
    TrackState, corner_beams_at, outcomes_at, surface_beams_at, tracks_at,
};
use crate::record::Recording;
use crate::track::uncertainty::band_outline;
use crate::view::{LayerKind, LayerSet};

/// What the fused run says of one frame, for the layers that draw it
/// ([`crate::view::FrameExtras`] borrows each).
#[derive(Debug, Clone, Default)]
pub struct FrameEvidence {
    /// The frame's surface tallies, beam by beam (`surface_votes`).
    pub surface_beams: Vec<SurfaceBeams>,
    /// The frame's corner passes, bounce by bounce (`corner_bounces`).
    pub corner_beams: Vec<CornerBeams>,
    /// The frame's sonar verdicts (`sonar`).
    pub sonar_verdicts: Vec<SonarTally>,
    /// What the run did with the frame's observations, in order (`observations`).
    pub outcomes: Vec<ObservationOutcome>,
    /// What the run did after its last frame to the tracks seen by the frame (`end_of_run`).
    pub end_of_run: Vec<EndOfRunEdit>,
    /// The run's tracks as they stood at the end of the frame (`tracks`).
    pub tracks: Vec<TrackState>,
}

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

    /// The fused run's evidence at frame `frame` for the layers `layers`
    /// shows (nothing for the others): the beams and corner passes
    /// recomputed from `recording` (the one shown, calibrated by the panel's
    /// laser) while the last run ran over it as calibrated, and the sonar
    /// verdicts and observations' fates while it ran with the panel's
    /// parameters (both are paired with the frame's own by order).
    pub fn evidence_at(
        &self,
        recording: &Recording,
        frame: usize,
        layers: &LayerSet,
    ) -> FrameEvidence {
        let over = self
            .last_run
            .as_ref()
            .filter(|r| r.params.laser == recording.laser_calibration);
        let current = self.last_run.as_ref().filter(|r| r.params == self.params);
        FrameEvidence {
            surface_beams: over
                .filter(|_| layers.shows(LayerKind::SurfaceVotes))
                .map(|r| {
                    let sigma = r.params.yang_wang.likelihood_sigma_m;
                    surface_beams_at(&r.run, recording, frame, sigma)
                })
                .unwrap_or_default(),
            corner_beams: over
                .filter(|_| layers.shows(LayerKind::CornerBounces))
                .map(|r| corner_beams_at(&r.run, recording, frame, &r.params))
                .unwrap_or_default(),
            sonar_verdicts: current
                .filter(|_| layers.shows(LayerKind::Sonar))
                .map(|r| r.run.sonar_tallies_at(frame).to_vec())
                .unwrap_or_default(),
            outcomes: current
                .filter(|_| layers.shows(LayerKind::Observations))
                .map(|r| outcomes_at(&r.run.outcomes, frame).to_vec())
                .unwrap_or_default(),
            // As the mirror map shows the last run's mirrors, whatever its parameters.
            end_of_run: self
                .last_run
                .iter()
                .filter(|_| layers.shows(LayerKind::EndOfRun))
                .flat_map(|r| &r.run.end_of_run)
                .filter(|e| e.first_frame <= frame)
                .cloned()
                .collect(),
            tracks: self
                .last_run
                .iter()
                .filter(|_| layers.shows(LayerKind::Tracks))
                .flat_map(|r| tracks_at(&r.run, frame))
                .collect(),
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
