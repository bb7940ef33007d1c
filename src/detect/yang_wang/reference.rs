//! The plain version of Yang & Wang's per-frame step (Sec. III-A to III-C),
//! as the paper writes it: every restored point looks at every return of the
//! sweep for its nearest one, in the likelihood field and in each registration
//! step. Kept for tests and benchmarks; [`super::predict`] must give the same
//! result.

use super::{YangWangCandidate, YangWangParams, predict_with};
use crate::geom::EveryPoint;
use crate::record::Scan;

/// Sec. III-A to III-C, nearest points by looking at every return.
pub fn predict_reference(scan: &Scan, params: &YangWangParams) -> Vec<YangWangCandidate> {
    predict_with(
        scan,
        params,
        &|by_beam| Box::new(EveryPoint(by_beam)),
        false,
        None,
    )
}
