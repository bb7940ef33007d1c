//! Intensity by beam index on the current frame, with Zhu et al.'s threshold.
//! The plot and the map point at the same beam: the beam under the pointer
//! on the map is a vertical line here, and the beam pointed at here is marked
//! on the map (by the viewer, from what this returns).

use egui_plot::{HLine, Legend, Plot, PlotTransform, Points, VLine};

use super::paint::to_color32;
use super::plot_grid::NiceGrid;
use crate::pipeline::{BeamPoint, FrameData};
use crate::record::intensity_scale_for;
use crate::view::Color;

/// How near a plotted beam the pointer must be to point at it, pixels.
const POINT_AT_PX: f32 = 8.0;

/// Draws the plot (nothing to plot when the scan has no intensities), with
/// `on_map`, the beam under the pointer on the map, marked, and said with
/// `on_plot`, the beam this returned at the last paint. Returns the beam the
/// pointer is at on the plot.
pub fn ui(
    ui: &mut egui::Ui,
    data: &FrameData,
    threshold: f32,
    on_map: Option<usize>,
    on_plot: Option<usize>,
) -> Option<usize> {
    let (mut below, mut above) = (Vec::new(), Vec::new());
    for b in &data.beams {
        if let Some(i) = b.intensity {
            let p = [b.index as f64, i as f64];
            if i > threshold {
                above.push(p)
            } else {
                below.push(p)
            }
        }
    }
    if below.is_empty() && above.is_empty() {
        ui.label("this scan carries no intensities");
        return None;
    }
    let beam = |i: Option<usize>| i.and_then(|i| data.beams.iter().find(|b| b.index == i));
    let pointed = match (beam(on_plot), beam(on_map)) {
        (Some(b), _) => format!("; {} (marked on the map)", beam_words(b)),
        (None, Some(b)) => format!("; under the pointer on the map: {}", beam_words(b)),
        (None, None) => String::new(),
    };
    ui.label(format!(
        "frame {}: {} beams above the threshold {threshold:.0}{pointed}",
        data.frame,
        above.len()
    ));
    // A driver on another scale (0-1, 16 bits) shows here first: a flat line
    // at zero, or every beam above the threshold.
    let brightest = below
        .iter()
        .chain(&above)
        .map(|p| p[1])
        .fold(f64::NEG_INFINITY, f64::max);
    if intensity_scale_for(brightest as f32).is_some() {
        let text = if brightest <= 1.0 {
            format!(
                "these intensities reach only {brightest:.3}, a fraction of the 0-255 scale the \
                 threshold is on: for a driver reporting 0-1, the Laser section's intensity \
                 scale at 255 puts them on it"
            )
        } else {
            format!(
                "these intensities reach {brightest:.0}, past the 0-255 scale the threshold is \
                 on: the Laser section's intensity scale at 255 / the laser's saturation puts \
                 them on it (0.003891 for 16-bit values)"
            )
        };
        ui.colored_label(ui.visuals().warn_fg_color, text);
    }
    let plot = Plot::new("intensity_by_beam")
        .nice_grid()
        .legend(Legend::default())
        .x_axis_label("beam")
        .y_axis_label("intensity")
        .include_y(0.0)
        .include_y(255.0)
        .show(ui, |p| {
            p.points(
                Points::new("returns", below)
                    .radius(1.5)
                    .color(egui::Color32::from_gray(170)),
            );
            p.points(
                Points::new("above the threshold", above)
                    .radius(3.0)
                    .color(to_color32(Color::ZHU_BEAM)),
            );
            p.hline(
                HLine::new("threshold", threshold as f64).color(to_color32(Color::YW_REJECTED)),
            );
            if let Some(b) = beam(on_map) {
                // Unnamed, so out of the legend (which would grow and shrink
                // as the pointer crosses the map): the line above names it.
                p.vline(VLine::new("", b.index as f64).color(to_color32(Color::SELECTED)));
            }
        });
    plot.response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::Role::Figure,
            true,
            "intensity of each beam (point at one to mark it on the map)",
        )
    });
    let x = plot.response.hover_pos()?.x;
    let plotted = data.beams.iter().filter(|b| b.intensity.is_some());
    nearest_beam(plotted, &plot.transform, x)
}

/// The beam of `beams` plotted nearest screen x `x` on `transform`'s plot,
/// if within [`POINT_AT_PX`] of it.
fn nearest_beam<'a>(
    beams: impl Iterator<Item = &'a BeamPoint>,
    transform: &PlotTransform,
    x: f32,
) -> Option<usize> {
    beams
        .map(|b| {
            (
                b.index,
                (transform.position_from_point_x(b.index as f64) - x).abs(),
            )
        })
        .filter(|(_, d)| *d <= POINT_AT_PX)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// A beam in words: its index, range and intensity.
fn beam_words(b: &BeamPoint) -> String {
    match b.intensity {
        Some(i) => format!("beam {}: {:.2} m, intensity {i:.0}", b.index, b.range),
        None => format!("beam {}: {:.2} m", b.index, b.range),
    }
}
