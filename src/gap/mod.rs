//! The model-gap workflow: a measured recording (with poses and a world)
//! replayed through the world with the current sensor model, beam by beam;
//! where and how much the two disagree; the catalog effect the model lacks,
//! named with its fitted parameters and the evidence; added, and the gap
//! shown shrinking on frames it was not fitted on (../shared/spec/cli.md,
//! `mirrorscope gap`).
//!
//! The gap metric is [`GAP_METRIC`]: excess surprise, in nats per beam.

mod curves;
mod disagreement;
mod fit;
mod laser_calibration;
mod replayed;
mod report;
mod score;
mod search;
mod slices;
mod workflow;
mod world_fit;

pub use disagreement::{Disagreement, disagreement};
pub use fit::Fitter;
pub use laser_calibration::{detection_calibration, params_lines};
pub use replayed::{ReplayedFrame, replay_frames};
pub use report::{Calibration, CandidateScore, Curve, GapReport, Iteration, effect_params};
pub use score::{GAP_METRIC, excess_surprise, gap};
pub use search::{golden, grid_then_golden};
pub use slices::{Slice, describe, rank_slices};
pub use workflow::{FrameGap, GapError, GapOptions, GapOutcome, run_gap, run_gap_until};
pub use world_fit::{WORLD_MISMATCH_SHARE, WorldFit, world_fit};
