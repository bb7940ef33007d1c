//! The in-memory recording every stage reads: frames in time order, each a
//! laser scan with the robot's pose at that moment, plus the laser mount, the
//! sonar readings, the world when one travels with the data, and every raw
//! message so that a writer can pass untouched channels through byte for byte.

mod deskew;
mod end_points;
mod laser_calibration;
mod pose_track;
mod raw;
mod scan;
mod sonar;
mod world;

pub use deskew::deskewed_scan;
use deskew::laser_motion;
pub use laser_calibration::{
    LaserCalibration, MAX_LATENCY_S, MAX_MOUNT_OFFSET_M, MAX_MOUNT_YAW_DEG, MAX_RANGE_BIAS_M,
    RANGE_SCALES, seconds_to_ns,
};
pub use pose_track::PoseTrack;
pub use raw::{RawChannel, RawMessage, RawStore};
pub use scan::{Directions, INTENSITY_SCALE_MAX, Scan, intensity_scale_for};
pub use sonar::{SonarMount, SonarReading};
pub use world::{Material, Segment, SonarRing, World, WorldError};

use std::borrow::Cow;
use std::sync::Arc;

use crate::geom::Pose2;

/// One laser sweep and what was known at its moment.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The scan's `header.stamp`, nanoseconds since the epoch.
    pub stamp_ns: i64,
    /// The sweep itself.
    pub scan: Scan,
    /// Pose of `base_link` in `map` at `stamp_ns`; `None` when the stamp lies
    /// outside the pose stream (the scan is then shown in the sensor frame).
    pub pose: Option<Pose2>,
    /// The latest reading of each sonar at or before `stamp_ns` (at most one per sonar).
    pub sonar: Vec<SonarReading>,
}

/// Where the scans of a recording too large to hold are (`io` reads them
/// from the file as they are asked for): see [`Recording::scan`].
pub trait ScanSource: Send + Sync + std::fmt::Debug {
    /// Frame `i`'s scan, or why it cannot be read now (the file changed, say).
    fn scan(&self, i: usize) -> Result<Scan, String>;
    /// Whether any scan carries intensities.
    fn has_intensities(&self) -> bool;
    /// The last scan that could not be read, and why (shown beside the
    /// recording's warnings: such a frame shows no beams).
    fn last_problem(&self) -> Option<String>;
}

/// A whole recording, ready for the pipeline.
#[derive(Debug, Clone, Default)]
pub struct Recording {
    /// Where it came from (a file name), used in messages.
    pub source: String,
    /// Frames sorted by `stamp_ns`.
    pub frames: Vec<Frame>,
    /// Topic the scans came from.
    pub scan_topic: String,
    /// Topic the poses came from, if any (`/tf` when they are composed from
    /// the recording's transforms).
    pub pose_topic: Option<String>,
    /// The frames the poses place, when the messages say: (the fixed frame,
    /// the robot's frame), e.g. (`map`, `base_link`), or (`odom`,
    /// `base_footprint`) for wheel odometry.
    pub pose_frames: Option<(String, String)>,
    /// The pose stream itself (for poses between scans, e.g. per beam).
    pub poses: PoseTrack,
    /// `base_link` -> laser, from `/tf_static` (identity when absent), as
    /// the file says it: [`Recording::laser_pose`] applies
    /// [`Recording::laser_calibration`] to it.
    pub laser_mount: Pose2,
    /// Whether `/tf_static` mounts the laser upside down (its z axis down).
    /// Its scans are then held as the upright laser at
    /// [`Recording::laser_mount`] sees them ([`Scan::turn_over`]: beam `i`
    /// keeps its index, its angle negated), and turned back when written
    /// out in the laser's frame (`run --out`'s `/scan_corrected`, `sim --replay`).
    pub laser_upside_down: bool,
    /// What the mount and the ranges get wrong, as detection should undo it
    /// (none unless the parameters say so: see [`Recording::calibrated`]).
    pub laser_calibration: LaserCalibration,
    /// `base_link` -> `sonar_<k>` mounts, from `/tf_static`.
    pub sonar_mounts: Vec<SonarMount>,
    /// The world, when the recording carries one.
    pub world: Option<World>,
    /// Every message of the source, by channel, for pass-through (`run`
    /// keeps only the channels and reads the file again for `--out`).
    pub raw: RawStore,
    /// Whether the messages were read through the file's index (else
    /// linearly): reading it again the same way gives the same messages.
    pub raw_indexed: bool,
    /// Things that were wrong with the input but did not stop loading.
    pub warnings: Vec<String>,
    /// Where the scans are when the frames hold only their metadata (a
    /// recording too large to hold; `None`: each frame holds its scan).
    pub scans: Option<Arc<dyn ScanSource>>,
}

impl Recording {
    /// Number of frames.
    pub fn len(&self) -> usize {
        self.frames.len()
    }

    /// Whether the recording has no frames.
    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    /// The last part of `source` (the file name), for reports and titles.
    pub fn file_name(&self) -> String {
        std::path::Path::new(&self.source)
            .file_name()
            .map_or_else(|| self.source.clone(), |n| n.to_string_lossy().into_owned())
    }

    /// Frame `i`'s scan as the pipeline reads it: [`Recording::file_scan`]
    /// calibrated by [`Recording::calibrate_scan`].
    pub fn scan(&self, i: usize) -> Cow<'_, Scan> {
        self.calibrate_scan(i, self.file_scan(i))
    }

    /// `scan`, frame `i`'s as the file holds it, calibrated by
    /// [`Recording::laser_calibration`]: its ranges corrected first (they are
    /// each beam's own), then, when it deskews, each beam placed by the
    /// laser's pose at its own moment ([`deskewed_scan`]; the same stamps as
    /// the simulator's `motion_distortion`). A beam whose moment lies past
    /// the pose stream keeps the stamp's pose, as the simulator's does.
    pub fn calibrate_scan<'a>(&self, i: usize, scan: Cow<'a, Scan>) -> Cow<'a, Scan> {
        let scan = self.laser_calibration.corrected(scan);
        let dt = scan.time_increment as f64;
        let (Some((measured_ns, robot)), true) =
            (self.robot_when_measured(i), self.laser_calibration.deskew)
        else {
            return scan;
        };
        if !dt.is_finite() || dt == 0.0 {
            return scan;
        }
        let mount = self.laser_calibration.corrected_mount(self.laser_mount);
        let moved = laser_motion(&self.poses, measured_ns, dt, scan.len(), robot, mount);
        let moved = |k: usize| moved[k];
        Cow::Owned(deskewed_scan(&scan, moved))
    }

    /// Frame `i`'s scan as the file holds it (what the simulator's replay
    /// and the model-gap workflow compare with): the frame's own, or read
    /// from [`Recording::scans`] (a sweep with no beams when that fails: the
    /// frame then shows nothing).
    pub fn file_scan(&self, i: usize) -> Cow<'_, Scan> {
        let own = &self.frames[i].scan;
        match &self.scans {
            None => Cow::Borrowed(own),
            Some(source) => source.scan(i).map_or(Cow::Borrowed(own), Cow::Owned),
        }
    }

    /// Whether any scan gives its beams' times (a `time_increment`), so that
    /// `[laser] deskew` has something to undo (CARMEN logs give none).
    pub fn has_beam_times(&self) -> bool {
        // A streamed recording's frames hold their scans' metadata, times included.
        self.frames.iter().any(|f| f.scan.time_increment != 0.0)
    }

    /// Whether any scan carries intensities.
    pub fn has_intensities(&self) -> bool {
        match &self.scans {
            None => self.frames.iter().any(|f| f.scan.has_intensities()),
            Some(source) => source.has_intensities(),
        }
    }

    /// Pose of the laser in `map` for frame `i`: the robot's pose composed
    /// with the mount, corrected by [`Recording::laser_calibration`].
    pub fn laser_pose(&self, i: usize) -> Option<Pose2> {
        let (_, pose) = self.robot_when_measured(i)?;
        Some(pose.compose(&self.laser_calibration.corrected_mount(self.laser_mount)))
    }

    /// When frame `i`'s sweep was measured (ns) and the robot's pose then:
    /// its stamp and the frame's pose, or, with a calibrated latency, that
    /// long before the stamp and the pose stream interpolated there (none
    /// when the stream does not reach it, or the frame has no pose).
    fn robot_when_measured(&self, i: usize) -> Option<(i64, Pose2)> {
        let frame = self.frames.get(i)?;
        let pose = frame.pose?;
        let latency = self.laser_calibration.latency_ns();
        if latency == 0 {
            return Some((frame.stamp_ns, pose));
        }
        let measured = frame.stamp_ns - latency;
        Some((measured, self.poses.at(measured)?))
    }

    /// [`Recording::laser_mount`] in words, for the viewer and `info`:
    /// "0.100, 0.000 m, 0.0 deg", with ", upside down" when it is.
    pub fn laser_mount_text(&self) -> String {
        let m = self.laser_mount;
        format!(
            "{:.3}, {:.3} m, {:.1} deg{}",
            m.x,
            m.y,
            m.yaw.to_degrees(),
            if self.laser_upside_down {
                ", upside down"
            } else {
                ""
            }
        )
    }

    /// Where the poses come from in words, for the viewer and `info`:
    /// "/tf (map -> base_link)", the topic alone when its messages name no
    /// frames, "none" without poses.
    pub fn pose_source_text(&self) -> String {
        match (&self.pose_topic, &self.pose_frames) {
            (Some(t), Some((fixed, body))) if !fixed.is_empty() => {
                format!("{t} ({fixed} -> {body})")
            }
            (Some(t), _) => t.clone(),
            (None, _) => "none".into(),
        }
    }

    /// This recording with its laser calibrated by `calibration` (borrowed
    /// when it already is; else a copy, whose mount is still the file's).
    pub fn calibrated(&self, calibration: &LaserCalibration) -> Cow<'_, Recording> {
        if self.laser_calibration == *calibration {
            return Cow::Borrowed(self);
        }
        Cow::Owned(Recording {
            laser_calibration: *calibration,
            ..self.clone()
        })
    }

    /// [`Recording::calibrated`] for a shared recording: the same one when
    /// nothing changes.
    pub fn calibrated_arc(self: &Arc<Self>, calibration: &LaserCalibration) -> Arc<Recording> {
        match self.calibrated(calibration) {
            Cow::Borrowed(_) => Arc::clone(self),
            Cow::Owned(r) => Arc::new(r),
        }
    }

    /// Frame `i`'s valid sonar readings (a range within the reading's own
    /// min and max, from a sonar whose mount is known) with each sonar's pose
    /// in `map`; nothing for a frame without a pose.
    pub fn sonar_readings(&self, i: usize) -> impl Iterator<Item = (Pose2, &SonarReading)> {
        self.placed_sonar_readings(i, SonarReading::is_valid)
    }

    /// Frame `i`'s sonar readings that heard no echo within their max range
    /// ([`SonarReading::heard_nothing`]), each with its sonar's pose, as
    /// [`Recording::sonar_readings`] places them.
    pub fn silent_sonar_readings(&self, i: usize) -> impl Iterator<Item = (Pose2, &SonarReading)> {
        self.placed_sonar_readings(i, SonarReading::heard_nothing)
    }

    /// Frame `i`'s readings that `keep` keeps, from sonars whose mount is
    /// known, each with its sonar's pose in `map`.
    fn placed_sonar_readings(
        &self,
        i: usize,
        keep: fn(&SonarReading) -> bool,
    ) -> impl Iterator<Item = (Pose2, &SonarReading)> {
        let frame = self.frames.get(i);
        let robot = frame.and_then(|f| f.pose);
        frame
            .into_iter()
            .flat_map(|f| f.sonar.iter())
            .filter(move |r| keep(r))
            .filter_map(move |r| Some((robot?.compose(&self.sonar_mount(r)?.pose), r)))
    }

    /// The mount of the sonar that took `reading`, if `/tf_static` gave it.
    fn sonar_mount(&self, reading: &SonarReading) -> Option<&SonarMount> {
        self.sonar_mounts
            .iter()
            .find(|m| m.frame_id == reading.frame_id)
    }

    /// Seconds from the first frame to frame `i`.
    pub fn seconds_since_start(&self, i: usize) -> f64 {
        match (self.frames.first(), self.frames.get(i)) {
            (Some(first), Some(f)) => (f.stamp_ns - first.stamp_ns) as f64 * 1e-9,
            _ => 0.0,
        }
    }

    /// Duration from the first to the last frame, seconds.
    pub fn duration_s(&self) -> f64 {
        self.seconds_since_start(self.frames.len().saturating_sub(1))
    }

    /// Number of frames that have a pose.
    pub fn frames_with_pose(&self) -> usize {
        self.frames.iter().filter(|f| f.pose.is_some()).count()
    }
}
