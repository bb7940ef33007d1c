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
            // As wide as their widest rows: the panels keep the width set
            // here or dragged to, whatever a frame shows in them.
            side_width: 315.0,
            params: true,
            params_width: 364.4375,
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

    /// The "Panels" menu's contents: one switch per panel; returns whether
    /// "reset layout" was clicked (the panels then take the default sizes,
    /// the viewer then forgets the sizes egui kept).
    pub fn ui(&mut self, ui: &mut egui::Ui) -> bool {
        ui.checkbox(&mut self.side, "left panel")
            .on_hover_text("Maps, bookmarks, compare, layers and the simulator");
        ui.checkbox(&mut self.params, "parameter panel")
            .on_hover_text("Every threshold of both papers, the tracker and the maps");
        ui.checkbox(&mut self.plots, "plots panel")
            .on_hover_text("Intensity by beam, per frame, evaluation, mirror history");
        let reset = ui.button("reset layout").clicked();
        if reset {
            *self = PanelLayout::default();
        }
        reset
    }
}

/// The panels.
#[derive(Debug, Clone, Copy)]
pub enum PanelKind {
    /// The left panel.
    Side,
    /// The parameter panel.
    Params,
    /// The plots panel.
    Plots,
}

/// Keeps the panels at the sizes the user gave them ([`PanelLayout`]'s). egui
/// remembers a panel's last size, clamped to the window: a window made small
/// for a moment left the plots panel a sliver when it grew again, and the
/// session kept the sliver. Here a size counts as the user's only when it
/// changes while the window keeps its size (a drag of the panel's edge);
/// when the window changes size and a panel is smaller than its size, the
/// panels are shown afresh (new ids) at their sizes, which egui fits into the
/// window.
#[derive(Debug, Clone, Default)]
pub struct PanelSizes {
    /// Salts the panels' ids: a new one forgets egui's sizes.
    generation: u64,
    /// The window's size this pass.
    screen: Option<egui::Vec2>,
    /// Whether the window changed size since the last pass.
    resized: bool,
    /// Whether a panel was smaller than its size in the last pass.
    short: bool,
    /// Each panel's size last pass.
    last: [f32; 3],
}

impl PanelSizes {
    /// At the start of a pass, with the window's size.
    pub fn begin(&mut self, screen: egui::Vec2) {
        self.resized = self.screen != Some(screen);
        self.screen = Some(screen);
        if self.resized && self.short {
            self.generation += 1;
        }
        self.short = false;
    }

    /// The id salt of panel `name` this pass.
    pub fn id(&self, name: &'static str) -> (&'static str, u64) {
        (name, self.generation)
    }

    /// Panel `kind` was shown at `size` and should be `wanted`: a new size
    /// while the window kept its own is the user's, and becomes `wanted`; so
    /// does a size larger than `wanted` (egui widens a panel to its widest
    /// row).
    pub fn measured(&mut self, kind: PanelKind, wanted: &mut f32, size: f32) {
        let last = std::mem::replace(&mut self.last[kind as usize], size);
        let dragged = !self.resized && (size - last).abs() > 0.5;
        if dragged || size > *wanted + 0.5 {
            *wanted = size;
        }
        if size < *wanted - 0.5 {
            self.short = true;
        }
    }

    /// "reset layout": the panels are shown afresh at the default sizes.
    pub fn reset(&mut self) {
        self.generation += 1;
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
        assert_eq!(s.side_width, 315.0);
        assert_eq!(s.params_width, 364.4375);
        assert_eq!(s.plots_height, 220.0);
        assert!(!s.side, "the switches are kept");
        let fine = PanelLayout {
            side_width: 400.0,
            ..PanelLayout::default()
        };
        assert_eq!(fine.sanitized(), fine);
    }
}
