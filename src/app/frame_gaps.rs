//! The side panel's list of this frame's Yang & Wang gaps: each gap's beams,
//! its restored points' likelihood (with and without the map built so far)
//! and the verdict, so a user sees why a gap was or was not a mirror.

use crate::pipeline::FrameData;

/// One line per gap of `data`; what the likelihood was checked against first.
pub fn ui(ui: &mut egui::Ui, data: &FrameData, min_likelihood: f64) {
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
