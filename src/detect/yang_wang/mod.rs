//! Yang & Wang 2008, "Dealing with Laser Scanner Failure: Mirrors and Windows",
//! Sec. III: gaps in a sweep give potential mirror lines (III-A); the returns in
//! a gap, reflected across the line, must land on surfaces the laser also sees
//! directly (III-B); then the line's covariance (III-C) and tracking (Sec. IV).

mod gaps;
mod params;
mod restore;

pub use gaps::{Gap, find_gaps};
pub use params::YangWangParams;
pub use restore::{gap_line, likelihood, restore};

use crate::detect::Line2;
use crate::geom::Point2;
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
}

/// Sec. III-A and III-B on one sweep.
pub fn predict(scan: &Scan, params: &YangWangParams) -> Vec<YangWangCandidate> {
    let gaps = find_gaps(scan, params.gap_jump_m, params.min_gap_beams);
    if gaps.is_empty() {
        return Vec::new();
    }
    gaps.into_iter()
        .filter_map(|gap| {
            let line = gap_line(&gap)?;
            let restored = restore(scan, &gap, &line);
            // The field is built from the returns outside this gap.
            let real: Vec<Point2> = (0..scan.len())
                .filter(|k| !gap.inner().contains(k))
                .filter_map(|k| scan.point(k))
                .collect();
            let l = likelihood(&restored, &real, params.likelihood_sigma_m);
            Some(YangWangCandidate {
                is_mirror: !restored.is_empty() && l >= params.min_likelihood,
                gap,
                line,
                restored,
                likelihood: l,
            })
        })
        .collect()
}
