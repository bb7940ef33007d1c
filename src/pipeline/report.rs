//! The `run` report of ../shared/spec/cli.md.

use serde::Serialize;

use super::detector::DetectorKind;
use super::evaluation::{Detected, Evaluation, evaluate, evaluate_windows};
use super::mirror_run::{MirrorRun, RunMap, SurfaceKind, surface_kind};
use super::params::Params;
use crate::detect::Evidence;
use crate::geom::Point2;
use crate::record::{LaserCalibration, Recording};
use crate::track::{MapLine, MapMirror, MirrorTrack, ZhuMirrorMap};

/// One confirmed mirror.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportMirror {
    /// Id.
    pub id: usize,
    /// Start, map frame, metres.
    pub start: Point2,
    /// End, map frame, metres.
    pub end: Point2,
    /// Line `x cos(alpha) + y sin(alpha) = rho`: alpha, radians.
    pub alpha: f64,
    /// rho, metres.
    pub rho: f64,
    /// Covariance over (alpha, rho).
    pub covariance: [[f64; 2]; 2],
    /// Observations merged into it.
    pub observations: usize,
    /// First frame that saw it.
    pub first_frame: usize,
    /// Last frame that saw it.
    pub last_frame: usize,
    /// The frame of its `min_observations`-th observation: from here on the
    /// tool acts on it (the online map correction starts here).
    pub confirmed_frame: usize,
    /// `observations / (observations + min_observations)`: 0.5 when just confirmed, towards 1 with evidence.
    pub confidence: f64,
    /// What the EKF detectors saw of it (absent for Zhu's map).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evidence: Option<TrackEvidence>,
}

/// The evidence behind a tracked mirror or window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrackEvidence {
    /// Zhu segments (intensity + symmetry).
    pub intensity: usize,
    /// Yang & Wang verified gaps.
    pub gap: usize,
    /// Head-on strong returns without symmetric pairs.
    pub head_on: usize,
    /// Those of them above Zhu's intensity threshold (a mirror saturates
    /// head on; glass returns less).
    pub head_on_saturated: usize,
    /// Frames whose beams through it were reflections of real surfaces.
    pub reflected_frames: usize,
    /// Frames whose beams through it saw real surfaces behind it.
    pub see_through_frames: usize,
    /// Frames whose beams met it at a slant and returned nothing (glass onto
    /// open space; see `track::lost_beams`).
    pub lost_frames: usize,
    /// Frames that saw its surface return at a slant, as neither glass nor a mirror does.
    pub opaque_frames: usize,
    /// Sonar readings echoing from it.
    pub sonar_echoes: usize,
    /// Sonar readings answering from beyond it.
    pub sonar_through: usize,
    /// Frames whose beams, bouncing off it and another mirror in a concave
    /// corner, grew it toward the corner (the fused detector's corner pass).
    pub corner_frames: usize,
    /// Times a head-on hit seen past it, where it could not have sent the
    /// beam back, cut it short (the fused detector; see `track::seen_past`).
    pub sightline_cuts: usize,
}

/// Per-frame timing, microseconds.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Timing {
    /// Mean detection time.
    pub detect_mean: f64,
    /// 99th percentile detection time.
    pub detect_p99: f64,
    /// Longest detection time.
    pub detect_max: f64,
    /// Mean detection + tracking time.
    pub frame_mean: f64,
}

/// Which of the recording's topics a run read.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ReportTopics {
    /// The scans'.
    pub scan: String,
    /// The poses' (`/tf` when composed from the transforms); none without poses.
    pub pose: Option<String>,
    /// The frames the poses place, when the messages say: the fixed frame
    /// (`map`, `odom`) and the robot's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pose_frames: Option<[String; 2]>,
}

/// The report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// The recording's file name.
    pub recording: String,
    /// The topics read (a recording may hold several lasers and pose sources).
    pub topics: ReportTopics,
    /// `zhu`, `yang-wang` or `fused`.
    pub detector: String,
    /// Frames processed.
    pub frames: usize,
    /// Confirmed mirrors.
    pub mirrors: Vec<ReportMirror>,
    /// Confirmed tracks the fused detector judged window panes (not mirrors).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub windows: Vec<ReportMirror>,
    /// Timing.
    pub timing_us: Timing,
    /// Against the world, when the recording carries one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evaluation: Option<Evaluation>,
    /// The occupancy maps before and after correction (`run` builds them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub maps: Option<super::MapsReport>,
    /// The laser calibration the run applied (`[laser]` of `--params`;
    /// absent when none was).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub laser: Option<LaserCalibration>,
}

impl ReportMirror {
    /// Its line with the (alpha, rho) covariance, as the tracker holds it.
    pub fn line(&self) -> MapLine {
        let c = self.covariance;
        MapLine {
            alpha: self.alpha,
            rho: self.rho,
            covariance: nalgebra::Matrix2::new(c[0][0], c[0][1], c[1][0], c[1][1]),
        }
    }
}

impl RunReport {
    /// The confirmed mirror or window with id `id`, and which it is.
    pub fn find(&self, id: usize) -> Option<(&ReportMirror, SurfaceKind)> {
        let of = |list: &[ReportMirror]| list.iter().position(|m| m.id == id);
        of(&self.mirrors)
            .map(|k| (&self.mirrors[k], SurfaceKind::Mirror))
            .or_else(|| of(&self.windows).map(|k| (&self.windows[k], SurfaceKind::Window)))
    }

    /// `mirror #id` or `window #id` when the report lists track `id`.
    pub fn surface_name(&self, id: usize) -> Option<String> {
        self.find(id).map(|(_, kind)| match kind {
            SurfaceKind::Window => format!("window #{id}"),
            _ => format!("mirror #{id}"),
        })
    }
}

fn timing(detect: &[f64], frame: &[f64]) -> Timing {
    let mean = |v: &[f64]| {
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let mut sorted = detect.to_vec();
    sorted.sort_by(f64::total_cmp);
    let p99 = sorted
        .get(((sorted.len() as f64 * 0.99).ceil() as usize).saturating_sub(1))
        .copied()
        .unwrap_or(0.0);
    Timing {
        detect_mean: mean(detect),
        detect_p99: p99,
        detect_max: sorted.last().copied().unwrap_or(0.0),
        frame_mean: mean(frame),
    }
}

fn zhu_mirrors(map: &ZhuMirrorMap, k: usize) -> Vec<ReportMirror> {
    map.mirrors
        .iter()
        .filter(|m| m.observations >= k)
        .map(|m| zhu_mirror(m, k))
        .collect()
}

/// Zhu's mirror `m` as the report lists it (or would, were it reported),
/// confirmed at `k` observations.
pub fn zhu_mirror(m: &MapMirror, k: usize) -> ReportMirror {
    ReportMirror {
        id: m.id,
        start: m.ends[0],
        end: m.ends[1],
        alpha: m.fit.alpha(),
        rho: m.fit.rho(),
        covariance: m.fit.covariance,
        observations: m.observations,
        first_frame: m.frames.0,
        last_frame: m.frames.1,
        confirmed_frame: m.frame_of_observation(k).unwrap_or(m.frames.1),
        confidence: m.observations as f64 / (m.observations + k) as f64,
        evidence: None,
    }
}

/// A covariance as the report writes it, row by row.
pub(super) fn covariance_rows(c: &nalgebra::Matrix2<f64>) -> [[f64; 2]; 2] {
    [[c[(0, 0)], c[(0, 1)]], [c[(1, 0)], c[(1, 1)]]]
}

/// Track `t` as the report would list it were it reported, confirmed at `k`
/// observations: for the history of a track the report left out (never
/// confirmed, dropped, merged, or judged neither mirror nor window).
pub fn track_mirror(t: &MirrorTrack, k: usize) -> ReportMirror {
    let (first, last) = t.frames();
    let crossings = t.crossing_counts();
    ReportMirror {
        id: t.id,
        start: t.ends[0],
        end: t.ends[1],
        alpha: t.state.alpha,
        rho: t.state.rho,
        covariance: covariance_rows(&t.state.covariance),
        observations: t.observations(),
        first_frame: first,
        last_frame: last,
        confirmed_frame: t.history.get(k.saturating_sub(1)).map_or(last, |s| s.frame),
        confidence: t.observations() as f64 / (t.observations() + k) as f64,
        evidence: Some(TrackEvidence {
            intensity: t.count(Evidence::Intensity),
            gap: t.count(Evidence::Gap),
            head_on: t.count(Evidence::HeadOn),
            head_on_saturated: t.saturated_head_on,
            reflected_frames: crossings.0,
            see_through_frames: crossings.1,
            lost_frames: t.lost_frames(),
            opaque_frames: t.opaque_frames,
            sonar_echoes: t.sonar.0,
            sonar_through: t.sonar.1,
            corner_frames: t.corner_frames,
            sightline_cuts: t.sightline_cuts,
        }),
    }
}

/// The report of `run` over `recording` (named `name`): confirmed mirrors
/// (for `fused`, the confirmed tracks judged mirrors; the ones judged windows
/// go to `windows`), timing, and the evaluation when there is a world.
pub fn run_report(
    name: &str,
    recording: &Recording,
    run: &MirrorRun,
    params: &Params,
) -> RunReport {
    let k = params.map.min_observations;
    let (mirrors, windows) = match &run.map {
        RunMap::Zhu(map) => (zhu_mirrors(map, k), Vec::new()),
        RunMap::Tracks(map) => {
            let fused = run.detector == DetectorKind::Fused;
            let kind = |t: &MirrorTrack| {
                if fused {
                    surface_kind(t, &params.track)
                } else {
                    SurfaceKind::Mirror
                }
            };
            let (mut mirrors, mut windows) = (Vec::new(), Vec::new());
            for t in map.confirmed(k) {
                match kind(t) {
                    SurfaceKind::Mirror => mirrors.push(track_mirror(t, k)),
                    SurfaceKind::Window => windows.push(track_mirror(t, k)),
                    SurfaceKind::Unknown => {}
                }
            }
            (mirrors, windows)
        }
    };
    let as_detected = |found: &[ReportMirror]| -> Vec<Detected> {
        found
            .iter()
            .map(|m| Detected {
                id: m.id,
                ends: [m.start, m.end],
            })
            .collect()
    };
    let evaluation = recording.world.as_ref().map(|w| {
        let mut e = evaluate(w, &as_detected(&mirrors));
        if run.detector == DetectorKind::Fused {
            e.windows = Some(evaluate_windows(w, &as_detected(&windows)));
        }
        e
    });
    RunReport {
        recording: name.to_string(),
        topics: ReportTopics {
            scan: recording.scan_topic.clone(),
            pose: recording.pose_topic.clone(),
            pose_frames: recording.pose_frames.clone().map(|(a, b)| [a, b]),
        },
        detector: run.detector.name().into(),
        frames: recording.len(),
        mirrors,
        windows,
        timing_us: timing(&run.detect_us, &run.frame_us),
        evaluation,
        maps: None,
        laser: (!params.laser.is_none()).then_some(params.laser),
    }
}
