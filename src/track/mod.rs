//! Mirror maps built over time from per-frame detections.

pub mod corner;
pub mod crossings;
pub mod ekf;
pub mod ekf_map;
pub mod hidden_ends;
pub mod line_fit;
pub mod lost_beams;
pub mod map_frame;
pub mod params;
pub mod seen_past;
pub mod sonar_echo;
pub mod surface_kind;
pub mod surface_vote;
pub mod uncertainty;
pub mod vertices;
pub mod zhu_map;

pub use corner::{
    CornerBounce, CornerMirror, beams_toward_corner, corner_bounces, corner_growth, corner_point,
};
pub use crossings::{
    BeamsToward, CrossingTally, OBLIQUE_DEG, beams_toward, tally_crossings, tally_crossings_by_beam,
};
pub use ekf::{Anchor, MirrorTrack, TrackStep};
pub use ekf_map::{DropReason, EkfMirrorMap, TrackOutcome};
pub use line_fit::{LineFit, fit_line};
pub use lost_beams::{LostBeams, lost_beams, lost_beams_by_beam};
pub use map_frame::{MapLine, to_map};
pub use params::TrackParams;
pub use seen_past::seen_through;
pub use sonar_echo::{SonarVerdict, sonar_verdict};
pub use surface_kind::{KindReason, SurfaceEvidence, SurfaceKind, surface_kind};
pub use surface_vote::{BeamVote, SurfaceVote};
pub use zhu_map::{Absorbed, MapMirror, MergeOutcome, ZhuMirrorMap};
