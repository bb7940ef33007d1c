//! Mirror maps built over time from per-frame detections.

pub mod line_fit;
pub mod zhu_map;

pub use line_fit::{LineFit, fit_line};
pub use zhu_map::{MapMirror, MergeOutcome, ZhuMirrorMap};
