//! Simulating one laser sweep: place each beam (mount, mount yaw, motion),
//! trace it, let the model predict it, draw the measurement.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::beam_trace::{BeamTrace, trace_beam, trace_beam_from};
use super::fan_cast::{fan_directions, first_hits_fan_dirs};
use super::model::SensorModel;
use super::prediction::{Measurement, Prediction};
use super::tracer::Tracer;
use crate::geom::Pose2;
use crate::record::Scan;

/// How far past `range_max` beams are traced, so noise can carry a return across it (m).
const TRACE_MARGIN_M: f64 = 1.0;

/// A sweep's beam geometry and timing, as in `sensor_msgs/msg/LaserScan`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanGeometry {
    /// `header.frame_id`.
    pub frame_id: String,
    /// Angle of beam 0, rad.
    pub angle_min: f32,
    /// Angle step, rad.
    pub angle_increment: f32,
    /// Number of beams.
    pub beams: usize,
    /// Time between beams, s.
    pub time_increment: f32,
    /// Time between sweeps, s.
    pub scan_time: f32,
    /// Shortest valid range, m.
    pub range_min: f32,
    /// Longest valid range, m.
    pub range_max: f32,
}

impl ScanGeometry {
    /// A laser sweeping a full turn in `beams` beams at `hz`, with valid ranges
    /// `range_min..range_max`, beam 0 pointing backwards.
    fn full_turn(beams: usize, hz: f32, range_min: f32, range_max: f32) -> ScanGeometry {
        let scan_time = 1.0 / hz;
        ScanGeometry {
            frame_id: "laser".into(),
            angle_min: -std::f32::consts::PI,
            angle_increment: (std::f64::consts::TAU / beams as f64) as f32,
            beams,
            time_increment: scan_time / beams as f32,
            scan_time,
            range_min,
            range_max,
        }
    }

    /// The default laser: 10 Hz, 720 beams over 360 degrees, range 0.05-12 m.
    pub fn default_laser() -> ScanGeometry {
        Self::full_turn(720, 10.0, 0.05, 12.0)
    }

    /// A SICK-like laser: 180 degrees in 361 beams at 37.5 Hz, range 0.05-20 m.
    pub fn sick_like() -> ScanGeometry {
        let beams = 361;
        let scan_time = (1.0 / 37.5) as f32;
        ScanGeometry {
            frame_id: "laser".into(),
            angle_min: -std::f32::consts::FRAC_PI_2,
            angle_increment: std::f32::consts::PI / 360.0,
            beams,
            // The mirror sweeps a full turn per scan; half of it is the field of view.
            time_increment: scan_time / 720.0,
            scan_time,
            range_min: 0.05,
            range_max: 20.0,
        }
    }

    /// An RPLIDAR A1-like laser: 360 beams over 360 degrees at 5.5 Hz, range
    /// 0.15-12 m. Its beams lie 1 degree apart: 5.2 cm on a mirror 3 m away.
    pub fn rplidar_like() -> ScanGeometry {
        Self::full_turn(360, 5.5, 0.15, 12.0)
    }

    /// The geometry of an existing scan.
    pub fn of(scan: &Scan) -> ScanGeometry {
        ScanGeometry {
            frame_id: scan.frame_id.clone(),
            angle_min: scan.angle_min,
            angle_increment: scan.angle_increment,
            beams: scan.len(),
            time_increment: scan.time_increment,
            scan_time: scan.scan_time,
            range_min: scan.range_min,
            range_max: scan.range_max,
        }
    }

    fn beam_angle(&self, i: usize) -> f64 {
        self.angle_min as f64 + i as f64 * self.angle_increment as f64
    }
}

/// A simulated sweep with what the simulator knows about each beam.
#[derive(Debug, Clone)]
pub struct SimulatedScan {
    /// The scan as a laser would report it (no return = +inf, intensity 0).
    pub scan: Scan,
    /// The traced geometry of every beam.
    pub traces: Vec<BeamTrace>,
    /// The model's prediction for every beam.
    pub predictions: Vec<Prediction>,
}

/// The random stream of frame `frame` under `seed`: independent of the order
/// and the thread in which frames are simulated.
pub fn frame_rng(seed: u64, frame: u64) -> ChaCha8Rng {
    // splitmix64 of the pair, so neighbouring frames get unrelated streams.
    let mut z = seed ^ frame.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ChaCha8Rng::seed_from_u64(z ^ (z >> 31))
}

/// Traces every beam of a sweep stamped `stamp_ns`. `robot_at` gives the robot
/// pose at a time (ns); `mount` is `base_link` -> laser. Beams whose moment has
/// no pose use the pose at the stamp; `None` when even that is missing.
pub fn trace_scan(
    tracer: &Tracer,
    model: &SensorModel,
    geometry: &ScanGeometry,
    stamp_ns: i64,
    robot_at: &dyn Fn(i64) -> Option<Pose2>,
    mount: Pose2,
) -> Option<Vec<BeamTrace>> {
    // A late stamp (`latency`): the sweep began that long before it.
    let stamp_ns = stamp_ns - model.latency_ns();
    let at_stamp = robot_at(stamp_ns)?;
    let physics = model.physics();
    let mount = model.laser_mount(mount);
    let per_beam_time = model.motion_distortion();
    let max_path = geometry.range_max as f64 + TRACE_MARGIN_M;
    if !per_beam_time {
        // Every beam leaves the same origin: one fan query finds all first surfaces.
        let laser = at_stamp.compose(&mount);
        let angle0 = laser.yaw + geometry.angle_min as f64;
        let inc = geometry.angle_increment as f64;
        let dirs = fan_directions(angle0, inc, geometry.beams);
        let origin = [laser.x, laser.y];
        let firsts = first_hits_fan_dirs(tracer, origin, angle0, inc, &dirs, max_path);
        let traces = dirs
            .iter()
            .zip(firsts)
            .map(|(d, first)| trace_beam_from(tracer, origin, *d, max_path, &physics, first))
            .collect();
        return Some(traces);
    }
    let traces = (0..geometry.beams)
        .map(|i| {
            let robot = if per_beam_time {
                let t = stamp_ns + (i as f64 * geometry.time_increment as f64 * 1e9).round() as i64;
                robot_at(t).unwrap_or(at_stamp)
            } else {
                at_stamp
            };
            let laser = robot.compose(&mount);
            let a = laser.yaw + geometry.beam_angle(i);
            trace_beam(
                tracer,
                [laser.x, laser.y],
                [a.cos(), a.sin()],
                max_path,
                &physics,
            )
        })
        .collect();
    Some(traces)
}

/// Simulates one sweep; `rng` should be [`frame_rng`] of the frame.
pub fn simulate_scan(
    tracer: &Tracer,
    model: &SensorModel,
    geometry: &ScanGeometry,
    stamp_ns: i64,
    robot_at: &dyn Fn(i64) -> Option<Pose2>,
    mount: Pose2,
    rng: &mut ChaCha8Rng,
) -> Option<SimulatedScan> {
    let traces = trace_scan(tracer, model, geometry, stamp_ns, robot_at, mount)?;
    let predictions = model.predict_scan(&traces);
    let limits = [geometry.range_min as f64, geometry.range_max as f64];
    let measurements: Vec<Measurement> =
        predictions.iter().map(|p| p.sample(rng, limits)).collect();
    let scan = Scan {
        frame_id: geometry.frame_id.clone(),
        angle_min: geometry.angle_min,
        angle_increment: geometry.angle_increment,
        time_increment: geometry.time_increment,
        scan_time: geometry.scan_time,
        range_min: geometry.range_min,
        range_max: geometry.range_max,
        ranges: measurements
            .iter()
            .map(|m| m.range.map_or(f32::INFINITY, |r| r as f32))
            .collect(),
        intensities: measurements.iter().map(|m| m.intensity as f32).collect(),
        // As a file holds it: `motion_distortion` moves the returns, not the bearings.
        headings: Vec::new(),
    };
    Some(SimulatedScan {
        scan,
        traces,
        predictions,
    })
}
