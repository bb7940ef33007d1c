//! The plain version of Yang & Wang's per-frame step (Sec. III-A to III-C),
//! as the paper writes it: the gaps found beam by beam (Eq. 3-5), each point
//! computed from its range and bearing, and every restored point looking at
//! every return of the sweep for its nearest one, in the likelihood field and
//! in each registration step. Kept for tests and benchmarks; [`super::predict`]
//! must give the same result.

use super::gaps::{far, gaps_at, ring};
use super::jump_out::gap_from;
use super::{Gap, Steps, YangWangCandidate, YangWangParams, predict_with};
use crate::geom::{EveryPoint, Point2};
use crate::record::Scan;

/// Sec. III-A to III-C, nearest points by looking at every return.
pub fn predict_reference(scan: &Scan, params: &YangWangParams) -> Vec<YangWangCandidate> {
    predict_with(
        scan,
        params,
        &Steps {
            gaps: gaps_beam_by_beam,
            points: points_one_by_one,
            field_of: &|by_beam| Box::new(EveryPoint(by_beam)),
            remember: false,
        },
        None,
    )
}

/// Eq. 3-5 beam by beam: beam `i` returns and the next lies far beyond it;
/// the far beams run to the first beam `j` near `i`'s range again, which
/// must itself stand out from its far neighbour; more than `min_beams` beams
/// lie in between, over less than half a turn ([`gap_from`]). Every beam is tried, those
/// inside a gap too. A full turn is read twice round (beam `n + k` is beam
/// `k`), each beam of the first turn tried. What [`super::find_gaps`] finds
/// block by block.
pub fn gaps_beam_by_beam(scan: &Scan, jump: f64, min_beams: usize) -> Vec<Gap> {
    let n = scan.len();
    let len = if ring(scan) { 2 * n } else { n };
    let mut found = Vec::new();
    for i in 0..n.min(len.saturating_sub(1)) {
        if !(scan.is_return(i) && far(scan, (i + 1) % n, scan.ranges[i], jump)) {
            continue;
        }
        if let Ok(j) = gap_from(scan, i, jump, min_beams) {
            found.push((i, j));
        }
    }
    gaps_at(scan, &found)
}

/// Each beam's end point from its range and bearing (NaN without a return).
fn points_one_by_one(scan: &Scan) -> Vec<Point2> {
    (0..scan.len())
        .map(|k| scan.point(k).unwrap_or([f64::NAN; 2]))
        .collect()
}
