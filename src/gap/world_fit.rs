//! Whether the world explains the measured scans at all: the share of
//! held-out beams the final model disagrees with ([`disagreement`]). The
//! catalog's effects are small departures from a world that fits (a noise, a
//! bias, a mount turned by a degree or two); when most beams still disagree
//! after the workflow, the gap left is no small missing effect: most likely
//! the wrong world (or poses in another frame than the world's), or an effect
//! far outside the catalog; the report says so instead of letting "no missing
//! effect" read as "the model fits".

use serde::Serialize;

use super::disagreement::{Disagreement, disagreement};
use super::replayed::ReplayedFrame;
use super::score::predictions;
use crate::sim::SensorModel;

/// Above this share of disagreeing beams, after the workflow, the world is
/// reported as not explaining the recording. Measured on the independent
/// recordings (`tests/gap_independent.rs`): a world that fits leaves
/// 0.24-0.28% (every recording in its own world, hidden_mount_yaw once its
/// yaw is found); a world from elsewhere leaves 80% (hidden_none in
/// yw_corridor's world) to 99% (the Intel log in hidden_none's). A large
/// effect the model lacks disagrees as much (a 2 deg mount yaw: 64%), which
/// is why the share is judged only after the catalog has been tried. One
/// value with the replay's warning, so that the two never tell a user
/// different things about one recording.
pub const WORLD_MISMATCH_SHARE: f64 = crate::sim::OFF_SHARE_WARNING;

/// The beams of the held-out frames by how the final model sees them.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct WorldFit {
    /// Beams looked at.
    pub beams: usize,
    /// The laser returned where the model gives a return under 5% chance.
    pub only_measured: usize,
    /// The laser returned nothing where the model gives a return over 95% chance.
    pub only_model: usize,
    /// Both returned, more than 3 sigma apart (outside a mixed-pixel span).
    pub range_off: usize,
    /// The three together over `beams` (0 without beams).
    pub disagreeing_share: f64,
    /// Whether `disagreeing_share` is above [`WORLD_MISMATCH_SHARE`].
    pub world_mismatch: bool,
}

/// [`WorldFit`] of `frames` under `model`.
pub fn world_fit(model: &SensorModel, frames: &[ReplayedFrame]) -> WorldFit {
    let mut fit = WorldFit::default();
    for frame in frames {
        let preds = predictions(model, frame);
        for (p, m) in preds.iter().zip(&frame.measured) {
            fit.beams += 1;
            match disagreement(m, p, frame.limits) {
                Some(Disagreement::OnlyMeasured) => fit.only_measured += 1,
                Some(Disagreement::OnlyModel) => fit.only_model += 1,
                Some(Disagreement::RangeOff) => fit.range_off += 1,
                None => {}
            }
        }
    }
    let off = fit.only_measured + fit.only_model + fit.range_off;
    fit.disagreeing_share = off as f64 / fit.beams.max(1) as f64;
    fit.world_mismatch = fit.disagreeing_share > WORLD_MISMATCH_SHARE;
    fit
}

impl WorldFit {
    /// What a user should read into a fit that is not there, for the summary and the report.
    pub fn warning(&self, world: &str, recording: &str) -> Option<String> {
        self.world_mismatch.then(|| {
            format!(
                "{world} does not explain {recording}: {:.0}% of the held-out beams disagree with the model \
                 even after the workflow ({} returns the model does not expect, {} missing returns, \
                 {} ranges off), where a world that fits leaves under 1%; no effect of the catalog \
                 accounts for that: check that the recording was made in this world and that its poses \
                 are in the world's frame",
                100.0 * self.disagreeing_share,
                self.only_measured,
                self.only_model,
                self.range_off
            )
        })
    }
}
