//! The side panel's list of this frame's Yang & Wang gaps: each gap's beams,
//! its restored points' likelihood (with and without the map built so far)
//! and the verdict, so a user sees why a gap was or was not a mirror; then
//! each jump out over d that opened no gap checked, and why
//! ([`yang_wang_story`]).

use crate::detect::yang_wang::YangWangParams;
use crate::pipeline::{FrameData, yang_wang_story};

/// What the likelihood was checked against, then the story of `data`'s
/// gaps, found under `params`, a line each.
pub fn ui(ui: &mut egui::Ui, data: &FrameData, params: &YangWangParams) {
    ui.label(if data.asked_map {
        "checked against this scan and the map built before this frame"
    } else {
        "checked against this scan (the map so far comes with the whole-recording run)"
    });
    for line in yang_wang_story(data, params) {
        ui.label(line);
    }
}
