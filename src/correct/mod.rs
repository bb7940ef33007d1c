//! Scan correction: what each beam really did once the mirrors are known
//! (Zhu et al. Sec. VI cuts, Yang & Wang Sec. V-B reflects).

mod beam_paths;
mod mirror_span;
mod window_cut;

pub use beam_paths::{
    CorrectionMode, END_MARGIN_M, FRAME_DEPTH_M, FRAME_PROBE_M, MirrorCrossings, ON_MIRROR_M,
    cut_scan, cut_scan_crossed, for_each_leg, for_each_leg_crossed, framed, ray_meets_segment,
    through_mirrors, widened,
};
pub use mirror_span::mirror_beams;
pub use window_cut::{cut_at_windows, leg_stops_at_window};
