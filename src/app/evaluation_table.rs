//! The evaluation against the truth, like the papers' tables.

use crate::pipeline::{RunReport, TrueMirrorResult};

/// One row: the true segment (named with `what`), what found it, the errors.
fn row(ui: &mut egui::Ui, what: &str, found_as: &str, r: &TrueMirrorResult) {
    let opt = |v: Option<f64>, unit: &str| v.map_or("-".to_string(), |x| format!("{x:.3} {unit}"));
    ui.label(format!(
        "{what}({:.2}, {:.2})-({:.2}, {:.2})",
        r.from[0], r.from[1], r.to[0], r.to[1]
    ));
    ui.label(
        r.detected_id
            .map_or("-".into(), |id| format!("{found_as}{id}")),
    );
    ui.label(format!("{:.1}%", 100.0 * r.length_accuracy));
    ui.label(format!("{:.1}%", 100.0 * r.coverage));
    ui.label(opt(r.endpoint_error_m, "m"));
    ui.label(opt(r.angle_error_deg, "deg"));
    ui.label(opt(r.offset_error_m, "m"));
    ui.end_row();
}

/// Draws the table (a note when the recording has no world).
pub fn ui(ui: &mut egui::Ui, report: &RunReport) {
    let Some(e) = &report.evaluation else {
        ui.label("the recording carries no world: nothing to evaluate against");
        return;
    };
    let t = &report.timing_us;
    ui.label(format!(
        "{}: {} confirmed mirror(s), {} window(s); false mirrors {}, glass as mirror {}; \
         detect mean {:.1} us, p99 {:.1} us",
        report.detector,
        report.mirrors.len(),
        report.windows.len(),
        e.false_mirrors,
        e.glass_as_mirror,
        t.detect_mean,
        t.detect_p99
    ));
    egui::Grid::new("evaluation_table")
        .striped(true)
        .show(ui, |ui| {
            for h in [
                "true mirror",
                "found as",
                "length accuracy",
                "coverage",
                "end error",
                "angle error",
                "offset error",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for r in &e.true_mirrors {
                row(ui, "", "#", r);
            }
            if let Some(w) = &e.windows {
                for r in &w.true_windows {
                    row(ui, "pane ", "window #", r);
                }
            }
        });
    if let Some(w) = &e.windows {
        ui.label(format!("false windows {}", w.false_windows));
    }
}
