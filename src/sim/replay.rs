//! Replaying a recording through the simulator: the same poses, beam geometry
//! and stamps, with a sensor model (how measured and simulated data are compared).

use rayon::prelude::*;

use super::model::SensorModel;
use super::scan_sim::{ScanGeometry, SimulatedScan, frame_rng, simulate_scan};
use super::tracer::Tracer;
use crate::record::{Recording, World};

/// Simulates every frame of `recording` that has a pose, in `world`, with
/// `model`; `None` for frames without a pose. Frames run in parallel; the
/// result does not depend on the thread count.
pub fn replay(
    recording: &Recording,
    world: &World,
    model: &SensorModel,
    seed: u64,
) -> Vec<Option<SimulatedScan>> {
    let tracer = Tracer::new(world);
    let poses = &recording.poses;
    let robot_at = |t: i64| poses.at(t);
    recording
        .frames
        .par_iter()
        .enumerate()
        .map(|(i, f)| {
            let geometry = ScanGeometry::of(&recording.file_scan(i));
            let mut rng = frame_rng(seed, i as u64);
            simulate_scan(
                &tracer,
                model,
                &geometry,
                f.stamp_ns,
                &robot_at,
                recording.laser_mount,
                &mut rng,
            )
        })
        .collect()
}
