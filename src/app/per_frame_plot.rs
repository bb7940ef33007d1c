//! Detections and timing per frame over the recording, from the last
//! whole-recording run (A's and B's together when comparing), with the
//! current frame marked; a click on either goes to the frame under it.

use egui_plot::{Line, VLine};

use super::frame_click::{clicked_frame, frames_plot};

use crate::pipeline::MirrorRun;

/// A run to plot, and what its curves are called before their own names
/// ("A: ", "B: "; nothing when it is the only one).
pub type NamedRun<'r> = (&'static str, &'r MirrorRun);

/// One curve per frame of `values`, as plot points.
fn per_frame<T: Copy>(values: &[T], y: impl Fn(T) -> f64) -> Vec<[f64; 2]> {
    values
        .iter()
        .enumerate()
        .map(|(i, v)| [i as f64, y(*v)])
        .collect()
}

/// Draws both plots, side by side, a curve per run of `runs` in each;
/// returns the frame clicked on either.
pub fn ui(ui: &mut egui::Ui, runs: &[NamedRun<'_>], frame: usize) -> Option<usize> {
    let len = runs
        .iter()
        .map(|(_, r)| r.detections.len())
        .max()
        .unwrap_or(0);
    let now = frame as f64;
    ui.columns(2, |cols| {
        let detections_plot =
            frames_plot("detections_per_frame", "observations").show(&mut cols[0], |p| {
                for (name, run) in runs {
                    p.line(Line::new(
                        format!("{name}{} observations", run.detector.name()),
                        per_frame(&run.detections, |n| n as f64),
                    ));
                }
                p.vline(VLine::new("current frame", now));
            });
        let timing_plot = frames_plot("timing_per_frame", "us").show(&mut cols[1], |p| {
            for (name, run) in runs {
                p.line(Line::new(
                    format!("{name}detect + track (us)"),
                    per_frame(&run.frame_us, |t| t),
                ));
            }
            p.vline(VLine::new("current frame", now));
        });
        let detections = clicked_frame(&detections_plot, "observations per frame", len);
        let timing = clicked_frame(&timing_plot, "detect and track time per frame", len);
        detections.or(timing)
    })
}
