//! Intensity by beam index on the current frame, with Zhu et al.'s threshold.
//! The plot and the map point at the same beam: the beam under the pointer
//! on the map is a vertical line here, and the beam pointed at here is marked
//! on the map (see [`BeamLink`]). The pointer at a beam of a run above the
//! threshold says beside it what Zhu's detector made of the run.

use egui_plot::{HLine, Legend, Plot, Points};

use super::beam_link::{BeamLink, header, say_beside_the_pointer};
use super::paint::to_color32;
use super::plot_grid::NiceGrid;
use crate::pipeline::{FrameData, detection_story};
use crate::record::intensity_scale_for;
use crate::view::Color;

/// Draws the plot (nothing to plot when the scan has no intensities) with
/// `link`'s beams marked and said (`lead` drawn before on the same row),
/// and gives `link` what the pointer does on it.
pub fn ui(
    ui: &mut egui::Ui,
    data: &FrameData,
    threshold: f32,
    lead: impl FnOnce(&mut egui::Ui),
    link: &mut BeamLink,
) {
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
        header(ui, lead, "this scan carries no intensities".into());
        link.on_plot = None;
        return;
    }
    let pointed = link.words(data);
    let text = format!(
        "frame {}: {} beams above the threshold {threshold:.0}{pointed}",
        data.frame,
        above.len()
    );
    header(ui, lead, text);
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
            link.lines(p, data);
        });
    link.point(
        &plot,
        "intensity",
        data.beams.iter().filter(|b| b.intensity.is_some()),
    );
    // What Zhu's detector made of the run the beam pointed at lies in, beside the pointer.
    let n = data.beam_count;
    let run = link.on_plot.and_then(|beam| {
        let k = data
            .zhu
            .iter()
            .position(|z| z.detection.run_beams(n).any(|b| b == beam))?;
        Some((beam, k))
    });
    if let Some((beam, k)) = run {
        let words = format!(
            "beam {beam} is in the run of Zhu's detection point {}",
            detection_story(data, k, threshold)
        );
        say_beside_the_pointer(plot.response, words);
    }
}
