//! The simulator: worlds traced with parry2d, a sensor model made of named
//! effects that can both sample and score beams.

pub mod beam_trace;
pub mod effects;
mod model;
pub mod prediction;
mod tracer;

pub use beam_trace::{BeamTrace, Outcome, Physics, trace_beam};
pub use model::{Effect, SensorModel};
pub use prediction::{IntensityPrediction, Measurement, MixedRange, Prediction};
pub use tracer::{SurfaceHit, Tracer};
