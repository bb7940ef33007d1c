//! The model-gap workflow's plots (egui_plot): a curve of an iteration
//! (measured, model before, model after against the effect's feature), the
//! gap per iteration and the gap per held-out frame. The GUI's model-gap
//! panel and `mirrorscope gap --plots` (through the headless renderer) draw
//! them with this same code.

use egui_plot::{Legend, Line, Plot, PlotPoints, PlotResponse, Points};

use super::plot_grid::NiceGrid;

use crate::gap::{Curve, FrameGap, GapReport};

/// The points of `y` against `x`, NaN bins left out.
fn points(x: &[f64], y: &[f64]) -> Vec<[f64; 2]> {
    x.iter()
        .zip(y)
        .filter(|(_, v)| v.is_finite())
        .map(|(a, b)| [*a, *b])
        .collect()
}

/// One curve of an iteration, filling the space given.
pub fn curve_plot(ui: &mut egui::Ui, id: &str, curve: &Curve) {
    ui.label(&curve.title);
    Plot::new(id)
        .nice_grid()
        .legend(Legend::default())
        .x_axis_label(curve.x_label.as_str())
        .y_axis_label(curve.y_label.as_str())
        .allow_scroll(false)
        .show(ui, |p| {
            if !curve.measured.is_empty() {
                let m = points(&curve.x, &curve.measured);
                p.points(Points::new("measured", PlotPoints::from(m.clone())).radius(3.0));
                p.line(Line::new("measured", m).width(1.0));
            }
            p.line(Line::new("model before", points(&curve.x, &curve.before)).width(2.0));
            p.line(Line::new("model after", points(&curve.x, &curve.after)).width(2.0));
        });
}

/// The held-out gap at the start and after each named effect.
pub fn gap_per_iteration_plot(ui: &mut egui::Ui, id: &str, report: &GapReport) {
    ui.label("gap per iteration (held-out frames)");
    let mut pts = vec![[0.0, report.gap_initial]];
    for (k, it) in report.iterations.iter().enumerate() {
        pts.push([(k + 1) as f64, it.gap_after]);
    }
    Plot::new(id)
        .nice_grid()
        .legend(Legend::default())
        .x_axis_label("effects added")
        .y_axis_label("gap (excess surprise, nats per beam)")
        .include_y(0.0)
        .allow_scroll(false)
        .show(ui, |p| {
            p.points(Points::new("gap", PlotPoints::from(pts.clone())).radius(4.0));
            p.line(Line::new("gap", pts));
        });
}

/// The held-out gap frame by frame, under the starting model and the final
/// one: where in the recording the model disagreed with the laser, and where
/// it still does (the frames to step to). Returns the plot's response (the
/// GUI goes to the frame clicked).
pub fn gap_per_frame_plot(ui: &mut egui::Ui, id: &str, per_frame: &[FrameGap]) -> PlotResponse<()> {
    ui.label("gap per held-out frame");
    let side = |f: fn(&FrameGap) -> f64| -> Vec<[f64; 2]> {
        per_frame
            .iter()
            .map(|g| [g.frame as f64, f(g)])
            .filter(|p| p[1].is_finite())
            .collect()
    };
    // Headroom above the highest frame for the legend, which would hide it.
    let top = per_frame
        .iter()
        .flat_map(|g| [g.before, g.after])
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    Plot::new(id)
        .nice_grid()
        .legend(Legend::default())
        .x_axis_label("frame")
        .y_axis_label("gap (excess surprise, nats per beam)")
        .include_y(0.0)
        .include_y(1.6 * top)
        .allow_scroll(false)
        .show(ui, |p| {
            p.points(Points::new("model before", side(|g| g.before)).radius(2.0));
            p.points(Points::new("model after", side(|g| g.after)).radius(2.0));
        })
}
