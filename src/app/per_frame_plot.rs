//! Detections and timing per frame over the recording, from the last
//! whole-recording run, with the current frame marked.

use egui_plot::{Legend, Line, Plot, VLine};

use super::plot_grid::NiceGrid;

use crate::pipeline::MirrorRun;

/// Draws both plots, side by side.
pub fn ui(ui: &mut egui::Ui, run: &MirrorRun, frame: usize) {
    let detections: Vec<[f64; 2]> = run
        .detections
        .iter()
        .enumerate()
        .map(|(i, n)| [i as f64, *n as f64])
        .collect();
    let timing: Vec<[f64; 2]> = run
        .frame_us
        .iter()
        .enumerate()
        .map(|(i, t)| [i as f64, *t])
        .collect();
    let now = frame as f64;
    ui.columns(2, |cols| {
        Plot::new("detections_per_frame")
            .nice_grid()
            .legend(Legend::default())
            .x_axis_label("frame")
            .y_axis_label("observations")
            .include_y(0.0)
            .show(&mut cols[0], |p| {
                p.line(Line::new(
                    format!("{} observations", run.detector.name()),
                    detections,
                ));
                p.vline(VLine::new("current frame", now));
            });
        Plot::new("timing_per_frame")
            .nice_grid()
            .legend(Legend::default())
            .x_axis_label("frame")
            .y_axis_label("us")
            .include_y(0.0)
            .show(&mut cols[1], |p| {
                p.line(Line::new("detect + track (us)", timing));
                p.vline(VLine::new("current frame", now));
            });
    });
}
