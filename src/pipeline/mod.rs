//! The pipeline answers per-frame questions about a recording and caches the
//! answers, so the GUI and the headless renderer never compute anything
//! themselves. (Detection, tracking, correction and mapping join here as
//! stages when they exist.)

mod at_its_place;
mod corner_tally;
mod detector;
mod end_of_run;
mod evaluation;
mod frame_data;
mod frame_events;
mod frames_tally;
mod grids;
mod map_quality;
mod maps_report;
mod mirror_run;
mod observation_outcome;
mod observations;
mod params;
mod report;
mod run_diff;
mod run_outputs;
mod run_story;
#[cfg(test)]
pub(crate) mod story_scene;
mod surface_tally;
mod track_log;
mod track_report;
mod track_story;
mod yang_wang_story;
mod zhu_story;

pub use at_its_place::{AtItsPlace, at_its_place};
pub use corner_tally::{CornerBeams, CornerTally, corner_beams_at};
pub use end_of_run::{EndOfRunEdit, EndOfRunStep};
pub use evaluation::{
    Detected, Evaluation, TrueMirrorResult, WindowEvaluation, evaluate, evaluate_windows,
    segment_coverage,
};
pub use frame_data::{BeamPoint, FrameData};
pub use frame_events::{FrameEvent, FrameEventKind, frame_events, next_event, track_events};
pub use frames_tally::{FramesTally, JumpOutTally};
pub use grids::{
    AfterMethod, CorrectionParams, GridBounds, IncrementalMaps, MapInputs, RecordingMaps,
    map_after, map_before, mark_surfaces, recording_geometry, recording_maps,
};
pub use map_quality::{MapQuality, SURFACE_TOLERANCE_CELLS, WorldMasks};
pub use maps_report::{
    CellCounts, MAP_METHODS, MapsAgainstWorld, MapsReport, MethodQuality, is_configured_method,
    maps_report, maps_report_with,
};
pub use mirror_run::{
    MirrorRun, MirrorRunner, RunMap, SurfaceKind, run_mirrors, run_mirrors_until, surface_kind,
};
pub use observation_outcome::{Fate, ObservationOutcome, outcomes_at};
pub use observations::{frame_observations, head_on_observation, zhu_observation};
pub use params::{DetectorKind, MapParams, Params};
pub use report::{
    ReportMirror, ReportTopics, RunReport, Timing, TrackEvidence, run_report, track_mirror,
    zhu_mirror,
};
pub use run_diff::{LinesDiff, ParamChange, RunDiff, diff_runs, params_diff};
pub use run_outputs::{FrameScans, RunOutput, RunOutputs, Snapshot, own_scans, run_outputs};
pub use run_story::{run_story, track_fate};
pub use surface_tally::{SonarTally, SurfaceBeams, SurfaceTally, surface_beams_at};
pub use track_log::{TrackState, tracks_at};
pub use track_report::{
    EndOfRunRecord, StateRecord, TrackFate, TrackLife, TracksReport, tracks_report,
};
pub use track_story::{LifeKind, LifeLine, UNSEEN_TOLD_FRAMES, track_story};
pub use yang_wang_story::{fate_words, jump_out_at, opened_a_gap, yang_wang_story};
pub use zhu_story::{detection_story, zhu_story};

use std::collections::HashMap;
use std::sync::{Arc, Mutex};

use crate::detect::yang_wang::MapField;
use crate::geom::Point2;
use crate::record::Recording;

/// How many frames' results are kept.
const CACHE_FRAMES: usize = 64;

/// Per-frame results over one recording.
pub struct Pipeline {
    recording: Arc<Recording>,
    /// Robot position per frame (`None` without a pose), for trajectories.
    positions: Vec<Option<Point2>>,
    /// Whether any scan carries intensities (asked on every paint by the legend).
    has_intensities: bool,
    params: Params,
    /// The map built so far of a whole-recording run with these parameters.
    map_field: Mutex<Option<Arc<MapField>>>,
    cache: Mutex<HashMap<usize, Arc<FrameData>>>,
}

impl Pipeline {
    /// A pipeline over `recording` with the papers' parameters.
    pub fn new(recording: Arc<Recording>) -> Self {
        Self::with_params(recording, Params::default())
    }

    /// A pipeline over `recording` with `params`; the recording's laser
    /// calibrated by `params.laser` ([`Recording::calibrated`]: a copy only
    /// when that changes it).
    pub fn with_params(recording: Arc<Recording>, params: Params) -> Self {
        let recording = recording.calibrated_arc(&params.laser);
        let positions = recording
            .frames
            .iter()
            .map(|f| f.pose.map(|p| [p.x, p.y]))
            .collect();
        let has_intensities = recording.has_intensities();
        Self {
            recording,
            positions,
            has_intensities,
            params,
            map_field: Mutex::new(None),
            cache: Mutex::new(HashMap::new()),
        }
    }

    /// Gives Yang & Wang's per-frame likelihood the map built so far, from a
    /// whole-recording run ([`MirrorRun::map_field`]) with these parameters:
    /// from then on each frame's gaps are checked against the map before it,
    /// as the run checked them. Frames computed before are recomputed.
    pub fn set_map_field(&self, field: Option<Arc<MapField>>) {
        // The cache first, as `frame` takes them: no frame computed with the
        // old field lands in the cache after it is cleared.
        let mut cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        let mut mine = self.map_field.lock().unwrap_or_else(|e| e.into_inner());
        let same = match (&*mine, &field) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        if !same {
            *mine = field;
            cache.clear();
        }
    }

    /// The map built so far the frames are checked against, if one was given.
    pub fn map_field(&self) -> Option<Arc<MapField>> {
        self.map_field
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone()
    }

    /// Whether any scan of the recording carries intensities.
    pub fn has_intensities(&self) -> bool {
        self.has_intensities
    }

    /// The parameters the pipeline runs with.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The recording, its laser calibrated by the parameters.
    pub fn recording(&self) -> &Arc<Recording> {
        &self.recording
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.recording.len()
    }

    /// Whether there are no frames.
    pub fn is_empty(&self) -> bool {
        self.recording.is_empty()
    }

    /// The results for frame `i` (computed once, then cached).
    pub fn frame(&self, i: usize) -> Option<Arc<FrameData>> {
        if i >= self.recording.len() {
            return None;
        }
        // A poisoned lock only means another thread panicked mid-insert; the map is still valid.
        let mut cache = self.cache.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(hit) = cache.get(&i) {
            return Some(hit.clone());
        }
        let field = self.map_field();
        let data = Arc::new(FrameData::compute(
            &self.recording,
            i,
            &self.params,
            field.as_deref(),
        ));
        if cache.len() >= CACHE_FRAMES {
            cache.clear();
        }
        cache.insert(i, data.clone());
        Some(data)
    }

    /// The robot's position at frame `i`, when the frame has a pose.
    pub fn robot_position(&self, i: usize) -> Option<Point2> {
        self.positions.get(i).copied().flatten()
    }

    /// Robot positions of frames `0..=i` that have a pose, in order.
    pub fn trajectory_until(&self, i: usize) -> impl Iterator<Item = Point2> + '_ {
        let end = i.saturating_add(1).min(self.positions.len());
        self.positions[..end].iter().flatten().copied()
    }
}
