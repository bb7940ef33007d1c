//! What `run --out` adds to a recording: the corrected scans, the maps latched
//! at intervals and at the end, and the mirrors as they stood then, made one
//! at a time as the writer asks (an hour of recording is never held twice).
//! Pure data; `io` encodes it.

use std::borrow::Cow;

use super::Params;
use super::grids::{IncrementalMaps, MapInputs, RecordingMaps};
use super::report::ReportMirror;
use crate::correct::{MirrorCrossings, cut_at_windows, cut_scan_crossed};
use crate::grid::OccupancyGrid;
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

/// One thing `run --out` writes besides the input's own messages.
#[derive(Debug, Clone, PartialEq)]
pub enum RunOutput {
    /// A frame with a pose: its stamp and the scan cut at the mirrors
    /// confirmed by then (Zhu Sec. VI), and at the windows confirmed by then
    /// when `correction.cut_at_windows` asks.
    Corrected(i64, Scan),
    /// The maps at an interval (the online map, Zhu Sec. VII, as it grew), and
    /// last the final maps (by `params.correction`, the fused ones where there
    /// is sonar).
    Snapshot(Box<Snapshot>),
}

/// Everything `run --out` adds, made as it is asked for, in stamp order: each
/// frame's corrected scan, after it the snapshot when one is due, and last
/// the final maps. Nothing is kept from one item to the next but the growing
/// maps, so a writer that writes each item as it comes holds one at a time.
pub struct RunOutputs<'a> {
    recording: &'a Recording,
    scans: FrameScans<'a>,
    mirrors: &'a [ReportMirror],
    windows: &'a [ReportMirror],
    maps: &'a RecordingMaps,
    inputs: MapInputs<'a>,
    growing: IncrementalMaps,
    interval_ns: i64,
    cut_at_windows: bool,
    next_snapshot: Option<i64>,
    /// The next frame to yield.
    frame: usize,
    /// A snapshot due after the corrected scan just yielded.
    due: Option<Snapshot>,
    finished: bool,
}

/// Each frame's scan in frame order, `(frame, scan)`: the recording's own, or
/// read from its file as they are needed.
pub type FrameScans<'a> = Box<dyn Iterator<Item = (usize, Cow<'a, Scan>)> + 'a>;

/// The scans `recording` holds, as [`FrameScans`].
pub fn own_scans(recording: &Recording) -> FrameScans<'_> {
    Box::new((0..recording.len()).map(|i| (i, recording.scan(i))))
}

/// The outputs of a run over `recording` whose report found `mirrors` and
/// `windows`, its final maps `maps` (whose grid the growing maps take);
/// snapshots every `interval_ns` of recording time. `scans` are the frames' scans in order ([`own_scans`]
/// unless the recording does not hold them); outputs end where they end.
pub fn run_outputs<'a>(
    recording: &'a Recording,
    scans: FrameScans<'a>,
    mirrors: &'a [ReportMirror],
    windows: &'a [ReportMirror],
    maps: &'a RecordingMaps,
    params: &'a Params,
    interval_ns: i64,
) -> RunOutputs<'a> {
    // The maps as they grew are the online method's: what a robot running the
    // correction would have had at that time.
    let inputs = MapInputs {
        after: super::AfterMethod::Online,
        ..MapInputs::new(recording, mirrors, windows, params)
    };
    let mut growing = IncrementalMaps::new(maps.before.geometry, &inputs);
    growing.sonar = None;
    let interval_ns = interval_ns.max(1);
    RunOutputs {
        recording,
        scans,
        mirrors,
        windows,
        maps,
        inputs,
        growing,
        interval_ns,
        cut_at_windows: params.correction.cut_at_windows,
        next_snapshot: recording
            .frames
            .first()
            .map(|f| f.stamp_ns.saturating_add(interval_ns)),
        frame: 0,
        due: None,
        finished: false,
    }
}

fn confirmed_by(list: &[ReportMirror], i: usize) -> Vec<ReportMirror> {
    list.iter()
        .filter(|m| m.confirmed_frame <= i)
        .cloned()
        .collect()
}

impl RunOutputs<'_> {
    /// Frame `i`'s `scan` cut at the mirrors confirmed by then (and at the
    /// windows, when asked), if it has a pose.
    fn corrected(&self, i: usize, scan: &Scan) -> Option<RunOutput> {
        let laser = self.recording.laser_pose(i)?;
        let f = &self.recording.frames[i];
        let inv = laser.inverse();
        let local = |list: &[ReportMirror]| -> Vec<_> {
            list.iter()
                .filter(|m| m.confirmed_frame <= i)
                .map(|m| [inv.transform_point(m.start), inv.transform_point(m.end)])
                .collect()
        };
        let mirrors = local(self.mirrors);
        // The mirrors' crossings of the scan as recorded, for both cuts.
        let crossed = MirrorCrossings::new(scan, &mirrors);
        let scan = if self.cut_at_windows {
            Cow::Owned(cut_at_windows(scan, &local(self.windows), &crossed).0)
        } else {
            Cow::Borrowed(scan)
        };
        Some(RunOutput::Corrected(
            f.stamp_ns,
            cut_scan_crossed(&scan, &mirrors, &crossed).0,
        ))
    }

    /// Frame `i` (with its `scan`) into the growing maps, and the snapshot due
    /// there, if its interval has passed (never at the last frame, which the
    /// final maps stand for).
    fn snapshot_due(&mut self, i: usize, scan: &Scan) -> Option<Snapshot> {
        let rec = self.recording;
        // Frame by frame, so that no scan is needed after its own turn.
        self.growing.advance_with(&self.inputs, &[(i, scan)]);
        let f = &rec.frames[i];
        if !(self.next_snapshot.is_some_and(|t| f.stamp_ns >= t) && i + 1 < rec.len()) {
            return None;
        }
        self.next_snapshot = Some(f.stamp_ns.saturating_add(self.interval_ns));
        Some(Snapshot {
            stamp_ns: f.stamp_ns,
            frames: i + 1,
            before: self.growing.before.clone(),
            after: self.growing.after.clone(),
            mirrors: confirmed_by(self.mirrors, i),
            windows: confirmed_by(self.windows, i),
        })
    }

    /// The final maps, stamped with the last frame.
    fn last_snapshot(&self) -> Option<Snapshot> {
        let last = self.recording.frames.last()?;
        let maps = self.maps;
        Some(Snapshot {
            stamp_ns: last.stamp_ns,
            frames: self.recording.len(),
            before: maps
                .fused_before
                .clone()
                .unwrap_or_else(|| maps.before.clone()),
            after: maps
                .fused_after
                .clone()
                .unwrap_or_else(|| maps.after.clone()),
            mirrors: self.mirrors.to_vec(),
            windows: self.windows.to_vec(),
        })
    }
}

impl Iterator for RunOutputs<'_> {
    type Item = RunOutput;

    fn next(&mut self) -> Option<RunOutput> {
        if let Some(s) = self.due.take() {
            return Some(RunOutput::Snapshot(Box::new(s)));
        }
        while self.frame < self.recording.len() {
            let Some((i, scan)) = self.scans.next() else {
                // The scans ended early (a file that could not be read again):
                // the caller says so; nothing more to make.
                self.frame = self.recording.len();
                break;
            };
            if i != self.frame {
                self.frame = self.recording.len();
                break;
            }
            self.frame += 1;
            let corrected = self.corrected(i, &scan);
            let due = self.snapshot_due(i, &scan);
            match (corrected, due) {
                (Some(c), due) => {
                    self.due = due;
                    return Some(c);
                }
                (None, Some(s)) => return Some(RunOutput::Snapshot(Box::new(s))),
                (None, None) => {}
            }
        }
        if self.finished {
            return None;
        }
        self.finished = true;
        self.last_snapshot()
            .map(|s| RunOutput::Snapshot(Box::new(s)))
    }
}
