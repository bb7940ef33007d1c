//! Which side panels are open and how large they are: switched from the top
//! bar's "Panels" menu (or by dragging a panel's edge shut), kept in the session.

use serde::{Deserialize, Serialize};

/// The panels' layout (outer sizes in points, as egui's panels measure them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PanelLayout {
    /// The left panel (maps, bookmarks, compare, layers, simulate) is open.
    pub side: bool,
    /// Its width.
    pub side_width: f32,
    /// The parameter panel (right) is open.
    pub params: bool,
    /// Its width.
    pub params_width: f32,
    /// The plots under the map are open.
    pub plots: bool,
    /// Their height.
    pub plots_height: f32,
}

impl Default for PanelLayout {
    fn default() -> Self {
        PanelLayout {
            side: true,
            side_width: 260.0,
            params: true,
            params_width: 280.0,
            plots: true,
            plots_height: 220.0,
        }
    }
}

/// Sizes outside this range (a hand-edited or foreign session) fall back to the default.
const SIZES: std::ops::RangeInclusive<f32> = 60.0..=4000.0;

impl PanelLayout {
    /// The layout with every size that is not a sensible panel size replaced
    /// by the default (a session file must never make a panel vanish or swallow the window).
    pub fn sanitized(self) -> Self {
        let d = PanelLayout::default();
        let ok = |v: f32, fallback: f32| if SIZES.contains(&v) { v } else { fallback };
        PanelLayout {
            side_width: ok(self.side_width, d.side_width),
            params_width: ok(self.params_width, d.params_width),
            plots_height: ok(self.plots_height, d.plots_height),
            ..self
        }
    }

    /// The "Panels" menu's contents: one switch per panel.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.checkbox(&mut self.side, "left panel")
            .on_hover_text("Maps, bookmarks, compare, layers and the simulator");
        ui.checkbox(&mut self.params, "parameter panel")
            .on_hover_text("Every threshold of both papers, the tracker and the maps");
        ui.checkbox(&mut self.plots, "plots panel")
            .on_hover_text("Intensity by beam, per frame, evaluation, mirror history");
        if ui.button("reset layout").clicked() {
            *self = PanelLayout::default();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nonsense_sizes_fall_back_to_the_defaults() {
        let bad = PanelLayout {
            side_width: f32::NAN,
            params_width: -5.0,
            plots_height: 1e9,
            side: false,
            ..PanelLayout::default()
        };
        let s = bad.sanitized();
        assert_eq!(s.side_width, 260.0);
        assert_eq!(s.params_width, 280.0);
        assert_eq!(s.plots_height, 220.0);
        assert!(!s.side, "the switches are kept");
        let fine = PanelLayout {
            side_width: 400.0,
            ..PanelLayout::default()
        };
        assert_eq!(fine.sanitized(), fine);
    }
}
