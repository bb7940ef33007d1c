//! The plain version of Zhu et al.'s per-frame step, as the paper writes it:
//! every point against every other for the symmetric pairs. Kept for tests
//! and benchmarks; [`super::detect`] must give the same result.

use super::symmetric_pairs::{LinePoint, is_pair};
use super::{ZhuDetection, ZhuParams, detect_with};
use crate::record::Scan;

/// All pairs by two nested loops.
pub fn symmetric_pairs_all(points: &[LinePoint], params: &ZhuParams) -> Vec<(usize, usize)> {
    let tan_bounds = params.pair_tan_bounds();
    let mut pairs = Vec::new();
    for (i, a) in points.iter().enumerate() {
        for (j, b) in points.iter().enumerate() {
            if is_pair(a, b, tan_bounds, params) {
                pairs.push((i, j));
            }
        }
    }
    pairs
}

/// Sec. IV with the plain pair search.
pub fn detect_reference(scan: &Scan, params: &ZhuParams) -> Vec<ZhuDetection> {
    detect_with(scan, params, symmetric_pairs_all)
}
