//! Yang & Wang 2008, "Dealing with Laser Scanner Failure: Mirrors and Windows",
//! Sec. III: gaps in a sweep give potential mirror lines (III-A); the returns in
//! a gap, reflected across the line, must land on surfaces the laser also sees
//! directly (III-B); then the line's covariance (III-C) and tracking (Sec. IV).

mod gaps;
mod icp;
mod observation;
mod params;
mod restore;

pub use gaps::{Gap, find_gaps};
pub use icp::{LineRegistration, register_line};
pub use observation::gap_observation;
pub use params::YangWangParams;
pub use restore::{FIELD_REACH_SIGMAS, gap_line, likelihood, restore};

use crate::detect::{Line2, LineObservation};
use crate::geom::{Point2, PointGrid};
use crate::record::Scan;

/// A gap with its restoration and verdict (laser frame).
#[derive(Debug, Clone, PartialEq)]
pub struct YangWangCandidate {
    /// The gap.
    pub gap: Gap,
    /// The potential mirror line through its edges.
    pub line: Line2,
    /// The gap's returns reflected across the line, with their beams.
    pub restored: Vec<(usize, Point2)>,
    /// Their mean likelihood under the field of the real scan.
    pub likelihood: f64,
    /// Whether the gap is predicted to be a mirror (likelihood >= `min_likelihood`).
    pub is_mirror: bool,
    /// For a predicted mirror: the registered line with its covariance and seen extent (Sec. III-C).
    pub observation: Option<LineObservation>,
}

/// Sec. III-A to III-C on one sweep.
pub fn predict(scan: &Scan, params: &YangWangParams) -> Vec<YangWangCandidate> {
    let gaps = find_gaps(scan, params.gap_jump_m, params.min_gap_beams);
    if gaps.is_empty() {
        return Vec::new();
    }
    // One field for the sweep, indexed by beam, so each gap can leave its own returns out.
    let by_beam: Vec<Point2> = (0..scan.len())
        .map(|k| scan.point(k).unwrap_or([f64::NAN; 2]))
        .collect();
    let reach = (FIELD_REACH_SIGMAS * params.likelihood_sigma_m).max(params.icp_max_distance_m);
    let real = PointGrid::new(&by_beam, reach);
    gaps.into_iter()
        .filter_map(|gap| {
            let line = gap_line(&gap)?;
            let restored = restore(scan, &gap, &line);
            let l = likelihood(&restored, &real, gap.inner(), params.likelihood_sigma_m);
            let is_mirror = !restored.is_empty() && l >= params.min_likelihood;
            let observation = if is_mirror {
                gap_observation(scan, &gap, &line, &real, params)
            } else {
                None
            };
            Some(YangWangCandidate {
                is_mirror,
                gap,
                line,
                restored,
                likelihood: l,
                observation,
            })
        })
        .collect()
}
