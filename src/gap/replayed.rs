//! Step 1 of the workflow: every measured frame traced through the world,
//! beam by beam, with what the tracer knows of each beam beside what the
//! laser measured. Tracing depends only on the model's geometry (mount yaw,
//! per-beam time, the mirror and glass physics), so one tracing serves every
//! effect that changes only what a beam reports.

use rayon::prelude::*;

use crate::record::Recording;
use crate::sim::{BeamTrace, Measurement, ScanGeometry, SensorModel, Tracer, trace_scan};

/// One measured frame beside its traced beams.
#[derive(Debug, Clone)]
pub struct ReplayedFrame {
    /// Index of the frame in the recording.
    pub index: usize,
    /// What the laser measured, beam by beam.
    pub measured: Vec<Measurement>,
    /// The laser's `[range_min, range_max]`.
    pub limits: [f64; 2],
    /// The traced beams under the model's geometry.
    pub traces: Vec<BeamTrace>,
    /// Beam angles in the laser frame, rad.
    pub beam_angles: Vec<f64>,
    /// The robot's turn rate around the frame, rad/s (from the poses).
    pub turn_rate: f64,
}

/// The measured beams of `scan`: a range where it returned (within its
/// limits and finite), none elsewhere.
fn measurements(scan: &crate::record::Scan) -> Vec<Measurement> {
    (0..scan.len())
        .map(|i| {
            let range = scan.is_return(i).then(|| scan.ranges[i] as f64);
            Measurement {
                range,
                intensity: scan.intensity(i).map_or(0.0, |v| v as f64),
            }
        })
        .collect()
}

/// The turn rate at frame `i`: the yaw change between its neighbours over their time apart.
fn turn_rate(rec: &Recording, i: usize) -> f64 {
    let a = i.saturating_sub(1);
    let b = (i + 1).min(rec.len().saturating_sub(1));
    match (rec.frames[a].pose, rec.frames[b].pose) {
        (Some(pa), Some(pb)) if b > a => {
            let dt = (rec.frames[b].stamp_ns - rec.frames[a].stamp_ns) as f64 * 1e-9;
            if dt > 0.0 {
                crate::geom::normalize_angle(pb.yaw - pa.yaw) / dt
            } else {
                0.0
            }
        }
        _ => 0.0,
    }
}

/// Traces the frames `frames` (indices into `rec`) under `model`'s geometry;
/// frames without a pose, or whose beam count does not match the traced
/// geometry, are left out.
pub fn replay_frames(
    rec: &Recording,
    tracer: &Tracer,
    model: &SensorModel,
    frames: &[usize],
) -> Vec<ReplayedFrame> {
    let robot_at = |t: i64| rec.poses.at(t);
    frames
        .par_iter()
        .filter_map(|&i| {
            let f = rec.frames.get(i)?;
            f.pose?;
            let scan = rec.file_scan(i);
            let geometry = ScanGeometry::of(&scan);
            let traces = trace_scan(
                tracer,
                model,
                &geometry,
                f.stamp_ns,
                &robot_at,
                rec.laser_mount,
            )?;
            let measured = measurements(&scan);
            if traces.len() != measured.len() {
                return None;
            }
            Some(ReplayedFrame {
                index: i,
                measured,
                limits: [scan.range_min as f64, scan.range_max as f64],
                traces,
                beam_angles: (0..scan.len()).map(|k| scan.beam_angle(k)).collect(),
                turn_rate: turn_rate(rec, i),
            })
        })
        .collect()
}
