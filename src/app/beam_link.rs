//! The beam the by-beam plots (intensity, range) and the map point at
//! together: the beam under the pointer on the map is a vertical line on the
//! plot, the beam pointed at on the plot is marked on the map, and a click
//! on the plot pins a beam, marked from frame to frame to watch one beam's
//! return as the robot moves.

use egui_plot::{PlotResponse, PlotUi, VLine};

use super::frame_click::name_figure;
use super::paint::to_color32;
use super::pick::nearest_within;
use crate::pipeline::{BeamPoint, FrameData};
use crate::view::Color;

/// How near a plotted beam the pointer must be to point at it, pixels.
const POINT_AT_PX: f32 = 8.0;

/// The beams the plot and the map point at together (beam indices).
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

    /// What the link points at on `data`'s frame, in words to follow the
    /// plot's own line ("; beam 340: 2.31 m, intensity 252 (...)"), or
    /// nothing.
    pub fn words(&self, data: &FrameData) -> String {
        let beam = |i: Option<usize>| i.and_then(|i| beam_of(data, i));
        match (beam(self.on_plot), beam(self.pinned), beam(self.on_map)) {
            (Some(b), pinned, _) => {
                let click = if pinned.is_some_and(|p| p.index == b.index) {
                    "click: let go"
                } else {
                    "click: pin it"
                };
                format!("; {} (marked on the map; {click})", beam_words(b))
            }
            (None, Some(b), _) => {
                format!("; pinned: {} (click it again to let go)", beam_words(b))
            }
            (None, None, Some(b)) => {
                format!("; under the pointer on the map: {}", beam_words(b))
            }
            (None, None, None) => match self.pinned {
                // Pinned, but no return on this frame.
                Some(i) => format!("; pinned: beam {i}, no return on this frame"),
                None => String::new(),
            },
        }
    }

    /// Draws the map's and the pinned beam (of `data`) as vertical lines.
    /// Unnamed, so out of the legend, which would grow and shrink as the
    /// pointer crosses the map: the plot's line above names them.
    pub fn lines(&self, p: &mut PlotUi<'_>, data: &FrameData) {
        for b in [self.on_map, self.pinned].into_iter().flatten() {
            if beam_of(data, b).is_some() {
                p.vline(VLine::new("", b as f64).color(to_color32(Color::SELECTED)));
            }
        }
    }

    /// Takes the pointer on `plot` (x axis: beams; `plotted`, the beams
    /// drawn): the beam it is at, and on a click the beam pinned or let go.
    /// The plot is named for a screen reader (and a test) by `what` it
    /// plots of each beam, and what the pointer does there.
    pub fn point<'a, R>(
        &mut self,
        plot: &PlotResponse<R>,
        what: &str,
        plotted: impl Iterator<Item = &'a BeamPoint>,
    ) {
        name_figure(
            &plot.response,
            format!("{what} of each beam (point at one to mark it on the map, click to pin it)"),
        );
        let at = plot.response.hover_pos().and_then(|pos| {
            let x = |b: &BeamPoint| plot.transform.position_from_point_x(b.index as f64);
            nearest_within(
                plotted.map(|b| (b.index, (x(b) - pos.x).abs())),
                POINT_AT_PX,
            )
        });
        if plot.response.clicked() {
            self.pinned = if at == self.pinned { None } else { at };
        }
        self.on_plot = at;
    }
}

/// A by-beam plot's line above it: `lead` (the plot's switches), then
/// `text` on the same row, cut short with its whole on hover where the row
/// is too narrow. Never wrapped nor widening the panel: the words change
/// as the pointer moves over the plot, and a plot that grew or moved with
/// them would move under the pointer.
pub fn header(ui: &mut egui::Ui, lead: impl FnOnce(&mut egui::Ui), text: String) {
    ui.horizontal(|ui| {
        lead(ui);
        ui.add(egui::Label::new(text).truncate());
    });
}

/// `words` beside the pointer on a by-beam plot (`response`), what the beam
/// pointed at is part of: the line above the plot is too short for them, and
/// must not grow (see [`header`]).
pub fn say_beside_the_pointer(response: egui::Response, words: String) {
    response.on_hover_ui_at_pointer(|ui| {
        ui.set_max_width(ui.spacing().tooltip_width);
        ui.label(words);
    });
}

/// Beam `index` of `data`, if it returned.
pub fn beam_of(data: &FrameData, index: usize) -> Option<&BeamPoint> {
    data.beam(index)
}

/// A beam in words: its index, range and intensity.
fn beam_words(b: &BeamPoint) -> String {
    match b.intensity {
        Some(i) => format!("beam {}: {:.2} m, intensity {i:.0}", b.index, b.range),
        None => format!("beam {}: {:.2} m", b.index, b.range),
    }
}
