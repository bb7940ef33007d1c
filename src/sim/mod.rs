//! The simulator: worlds traced with parry2d, a sensor model made of named
//! effects that can both sample and score beams.

mod agreement;
pub mod beam_trace;
pub mod effects;
mod fan_cast;
mod model;
pub mod prediction;
mod replay;
mod run;
mod scan_sim;
pub mod sonar;
mod tracer;
mod trajectory;

pub use agreement::{Agreement, OFF_SHARE_WARNING, agreement};
pub use beam_trace::{BeamTrace, Outcome, Physics, trace_beam};
pub use fan_cast::{fan_directions, first_hits_fan, first_hits_fan_dirs};
pub use model::{Effect, SensorModel};
pub use prediction::{IntensityPrediction, Measurement, MixedRange, Prediction};
pub use replay::replay;
pub use run::{LASER_MOUNT, START_NS, SimFrame, SimRun, simulate_run, sonar_mounts};
pub use scan_sim::{ScanGeometry, SimulatedScan, frame_rng, simulate_scan, trace_scan};
pub use tracer::{SurfaceHit, Tracer};
pub use trajectory::{LaserPreset, MAX_DURATION_S, MotionSample, Trajectory};
