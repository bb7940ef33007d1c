//! Intensity by beam index on the current frame, with Zhu et al.'s threshold.
//! The plot and the map point at the same beam: the beam under the pointer
//! on the map is a vertical line here, and the beam pointed at here is marked
//! on the map (by the viewer, from [`BeamLink`]). A click pins a beam: it
//! stays marked from frame to frame, to watch one beam's return as the
//! robot moves.

use egui_plot::{HLine, Legend, Plot, PlotTransform, Points, VLine};

use super::paint::to_color32;
use super::plot_grid::NiceGrid;
use crate::pipeline::{BeamPoint, FrameData};
use crate::record::intensity_scale_for;
use crate::view::Color;

/// How near a plotted beam the pointer must be to point at it, pixels.
const POINT_AT_PX: f32 = 8.0;

/// The beams the intensity plot and the map point at together (beam indices).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BeamLink {
    /// The beam under the pointer on the map; the viewer sets it before each paint.
    pub on_map: Option<usize>,
    /// The beam the pointer is at on the plot, at the last paint.
    pub on_plot: Option<usize>,
    /// The beam clicked on the plot, marked at every frame until it is
    /// clicked again (or the plot is clicked away from every beam).
    pub pinned: Option<usize>,
}

impl BeamLink {
    /// The beam the map marks: the one pointed at on the plot, else the pinned one.
    pub fn marked(&self) -> Option<usize> {
        self.on_plot.or(self.pinned)
    }
}

/// Draws the plot (nothing to plot when the scan has no intensities) with
/// `link`'s beams marked and said, and sets what the pointer does on it:
/// the beam it is at, and, on a click, the beam pinned.
pub fn ui(ui: &mut egui::Ui, data: &FrameData, threshold: f32, link: &mut BeamLink) {
    link.on_plot = plot(ui, data, threshold, link);
}

/// The plot; returns the beam the pointer is at, and pins or lets go of
/// it on a click.
fn plot(ui: &mut egui::Ui, data: &FrameData, threshold: f32, link: &mut BeamLink) -> Option<usize> {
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
    let pointed = match (beam(link.on_plot), beam(link.pinned), beam(link.on_map)) {
        (Some(b), pinned, _) => {
            let click = if pinned.is_some_and(|p| p.index == b.index) {
                "click: let go"
            } else {
                "click: pin it"
            };
            format!("; {} (marked on the map; {click})", beam_words(b))
        }
        (None, Some(b), _) => format!("; pinned: {} (click it again to let go)", beam_words(b)),
        (None, None, Some(b)) => format!("; under the pointer on the map: {}", beam_words(b)),
        (None, None, None) => match link.pinned {
            // Pinned, but no return on this frame.
            Some(i) => format!("; pinned: beam {i}, no return on this frame"),
            None => String::new(),
        },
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
            // Unnamed, so out of the legend (which would grow and shrink as
            // the pointer crosses the map): the line above names them.
            for b in [beam(link.on_map), beam(link.pinned)].into_iter().flatten() {
                p.vline(VLine::new("", b.index as f64).color(to_color32(Color::SELECTED)));
            }
        });
    plot.response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::Role::Figure,
            true,
            "intensity of each beam (point at one to mark it on the map, click to pin it)",
        )
    });
    let x = plot.response.hover_pos()?.x;
    let plotted = data.beams.iter().filter(|b| b.intensity.is_some());
    let at = nearest_beam(plotted, &plot.transform, x);
    if plot.response.clicked() {
        link.pinned = if at == link.pinned { None } else { at };
    }
    at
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
