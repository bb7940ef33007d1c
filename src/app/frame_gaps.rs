//! The side panel's list of this frame's Yang & Wang gaps: each gap's beams,
//! its restored points' likelihood (with and without the map built so far)
//! and the verdict, so a user sees why a gap was or was not a mirror; then
//! each jump out over d that opened no gap checked, and why.

use super::jump_out_words::{fate_words, opened_a_gap};
use crate::detect::yang_wang::YangWangParams;
use crate::pipeline::FrameData;

/// One line per gap of `data`, found under `params`; what the likelihood
/// was checked against first; one line per jump out with no gap checked.
pub fn ui(ui: &mut egui::Ui, data: &FrameData, params: &YangWangParams) {
    gaps(ui, data, params.min_likelihood);
    let missed: Vec<_> = data.jump_outs.iter().filter(|o| !opened_a_gap(o)).collect();
    if missed.is_empty() {
        return;
    }
    ui.separator();
    ui.label(format!(
        "{} jump(s) out over d ({:.2} m) opened no gap:",
        missed.len(),
        params.gap_jump_m
    ));
    for out in missed {
        ui.label(format!(
            "beam {}: {}",
            out.beam,
            fate_words(data, out, params)
        ));
    }
}

/// One line per gap of `data`; what the likelihood was checked against first.
fn gaps(ui: &mut egui::Ui, data: &FrameData, min_likelihood: f64) {
    ui.label(if data.asked_map {
        "checked against this scan and the map built before this frame"
    } else {
        "checked against this scan (the map so far comes with the whole-recording run)"
    });
    if data.yang_wang.is_empty() {
        ui.weak("no gaps on this frame");
        return;
    }
    for c in &data.yang_wang {
        let verdict = if c.is_mirror { "mirror" } else { "rejected" };
        let map_part = if data.asked_map {
            format!(" (scan alone {:.2})", c.scan_likelihood)
        } else {
            String::new()
        };
        ui.label(format!(
            "beams {}-{}: {} restored, likelihood {:.2}{map_part} vs l {:.2}: {verdict}",
            c.gap.i,
            // Numbered as the sweep numbers it through the seam of a full turn.
            c.gap.end_beam(data.beam_count),
            c.restored.len(),
            c.likelihood,
            min_likelihood,
        ));
    }
}
