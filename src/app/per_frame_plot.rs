//! Detections and timing per frame over the recording, from the last
//! whole-recording run, with the current frame marked; a click on either
//! goes to the frame under it.

use egui_plot::{Legend, Line, Plot, VLine};

use super::frame_click::{clicked_frame, hover_label};
use super::plot_grid::NiceGrid;

use crate::pipeline::MirrorRun;

/// Draws both plots, side by side; returns the frame clicked on either.
pub fn ui(ui: &mut egui::Ui, run: &MirrorRun, frame: usize) -> Option<usize> {
    let len = run.detections.len();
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
        let detections_plot = Plot::new("detections_per_frame")
            .nice_grid()
            .label_formatter(hover_label)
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
        let timing_plot = Plot::new("timing_per_frame")
            .nice_grid()
            .label_formatter(hover_label)
            .legend(Legend::default())
            .x_axis_label("frame")
            .y_axis_label("us")
            .include_y(0.0)
            .show(&mut cols[1], |p| {
                p.line(Line::new("detect + track (us)", timing));
                p.vline(VLine::new("current frame", now));
            });
        let detections = clicked_frame(&detections_plot, "observations per frame", len);
        let timing = clicked_frame(&timing_plot, "detect and track time per frame", len);
        detections.or(timing)
    })
}
