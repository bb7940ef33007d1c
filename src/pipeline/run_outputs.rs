//! What `run --out` adds to a recording: the corrected scans, the maps latched
//! at intervals and at the end, and the mirrors as they stood then. Pure data;
//! `io` encodes it.

use super::Params;
use super::grids::{IncrementalMaps, MapInputs, RecordingMaps};
use super::report::ReportMirror;
use crate::correct::cut_scan;
use crate::grid::{GridGeometry, OccupancyGrid};
use crate::record::{Recording, Scan};

/// The maps and surfaces as they stood at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// Stamp, nanoseconds (the frame's).
    pub stamp_ns: i64,
    /// Frames `0..frames` went into the maps.
    pub frames: usize,
    /// The raw map.
    pub before: OccupancyGrid,
    /// The corrected map.
    pub after: OccupancyGrid,
    /// The mirrors confirmed by then.
    pub mirrors: Vec<ReportMirror>,
    /// The windows confirmed by then.
    pub windows: Vec<ReportMirror>,
}

/// Everything `run --out` writes besides the input's own messages.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutputs {
    /// Per frame with a pose: its stamp and the scan cut at the mirrors
    /// confirmed by then (Zhu Sec. VI).
    pub corrected: Vec<(i64, Scan)>,
    /// Snapshots at intervals (the online map, Zhu Sec. VII, as it grew) and
    /// last the final maps (by `params.correction`, the fused ones where there
    /// is sonar).
    pub snapshots: Vec<Snapshot>,
}

/// The outputs of a run over `recording` whose report found `mirrors` and
/// `windows`, its final maps `maps`; snapshots every `interval_ns` of recording time.
pub fn run_outputs(
    recording: &Recording,
    geometry: GridGeometry,
    mirrors: &[ReportMirror],
    windows: &[ReportMirror],
    maps: &RecordingMaps,
    params: &Params,
    interval_ns: i64,
) -> RunOutputs {
    let confirmed_by = |list: &[ReportMirror], i: usize| -> Vec<ReportMirror> {
        list.iter()
            .filter(|m| m.confirmed_frame <= i)
            .cloned()
            .collect()
    };
    let mut corrected = Vec::with_capacity(recording.len());
    for (i, f) in recording.frames.iter().enumerate() {
        let Some(laser) = recording.laser_pose(i) else {
            continue;
        };
        let inv = laser.inverse();
        let local: Vec<_> = mirrors
            .iter()
            .filter(|m| m.confirmed_frame <= i)
            .map(|m| [inv.transform_point(m.start), inv.transform_point(m.end)])
            .collect();
        corrected.push((f.stamp_ns, cut_scan(&f.scan, &local).0));
    }
    let mut snapshots = Vec::new();
    // The maps as they grew are the online method's: what a robot running the
    // correction would have had at that time.
    let inputs = MapInputs {
        after: super::AfterMethod::Online,
        ..MapInputs::new(recording, mirrors, windows, params)
    };
    let mut growing = IncrementalMaps::new(geometry, &inputs);
    growing.sonar = None;
    let mut next = recording
        .frames
        .first()
        .map(|f| f.stamp_ns + interval_ns.max(1));
    for (i, f) in recording.frames.iter().enumerate() {
        if next.is_some_and(|t| f.stamp_ns >= t) && i + 1 < recording.len() {
            growing.advance_to(&inputs, i + 1);
            snapshots.push(Snapshot {
                stamp_ns: f.stamp_ns,
                frames: i + 1,
                before: growing.before.clone(),
                after: growing.after.clone(),
                mirrors: confirmed_by(mirrors, i),
                windows: confirmed_by(windows, i),
            });
            next = Some(f.stamp_ns + interval_ns.max(1));
        }
    }
    if let Some(last) = recording.frames.last() {
        snapshots.push(Snapshot {
            stamp_ns: last.stamp_ns,
            frames: recording.len(),
            before: maps
                .fused_before
                .clone()
                .unwrap_or_else(|| maps.before.clone()),
            after: maps
                .fused_after
                .clone()
                .unwrap_or_else(|| maps.after.clone()),
            mirrors: mirrors.to_vec(),
            windows: windows.to_vec(),
        });
    }
    RunOutputs {
        corrected,
        snapshots,
    }
}
