//! Running Zhu et al.'s detector and mirror map over a whole recording.

use std::time::Instant;

use super::params::Params;
use crate::detect::zhu::{ZhuDetection, detect};
use crate::record::Recording;
use crate::track::{MergeOutcome, ZhuMirrorMap};

/// What the run found.
#[derive(Debug, Clone, Default)]
pub struct ZhuRun {
    /// The mirror map at the end.
    pub map: ZhuMirrorMap,
    /// Per frame: the detections (laser frame) and what the map did with each segment.
    pub frames: Vec<Vec<(ZhuDetection, Option<MergeOutcome>)>>,
    /// Per frame: detection time, microseconds.
    pub detect_us: Vec<f64>,
    /// Per frame: detection plus map update, microseconds.
    pub frame_us: Vec<f64>,
}

/// Detects in every frame and feeds the segments of frames with a pose to the map.
pub fn run_zhu(recording: &Recording, params: &Params) -> ZhuRun {
    run_zhu_until(recording, params, &|_| true).unwrap_or_default()
}

/// [`run_zhu`] that asks `keep_going(frame)` before each frame and gives up
/// (`None`) when it says no: a newer parameter change supersedes this run.
pub fn run_zhu_until(
    recording: &Recording,
    params: &Params,
    keep_going: &dyn Fn(usize) -> bool,
) -> Option<ZhuRun> {
    let mut run = ZhuRun::default();
    for (i, f) in recording.frames.iter().enumerate() {
        if !keep_going(i) {
            return None;
        }
        let start = Instant::now();
        let detections = detect(&f.scan, &params.zhu);
        let detected = start.elapsed();
        let laser = recording.laser_pose(i);
        let outcomes = detections
            .into_iter()
            .map(|d| {
                let outcome = laser
                    .and_then(|l| d.segment_in_map(&l))
                    .map(|seg| run.map.add(seg, i, &params.zhu));
                (d, outcome)
            })
            .collect();
        run.frames.push(outcomes);
        run.detect_us.push(detected.as_secs_f64() * 1e6);
        run.frame_us.push(start.elapsed().as_secs_f64() * 1e6);
    }
    Some(run)
}
