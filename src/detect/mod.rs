//! Mirror detection from single scans. Each paper's per-frame step lives in
//! its own folder, one query per file, named as in the paper.

pub mod beam_index;
pub mod line;
pub mod observation;
pub mod yang_wang;
pub mod zhu;

pub use beam_index::BeamIndex;
pub use line::Line2;
pub use observation::{Evidence, LineObservation, ObservedEndBeams};
