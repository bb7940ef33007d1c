//! Drawing a legend: swatches and the intensity colour bar.

use egui::{Rect, Sense, vec2};

use super::paint::to_color32;
use crate::view::Legend;

/// Draws `legend`.
pub fn ui(ui: &mut egui::Ui, legend: &Legend) {
    if let Some(bar) = &legend.color_bar {
        ui.label(&bar.label);
        let (rect, _) = ui.allocate_exact_size(vec2(200.0, 12.0), Sense::hover());
        let n = bar.stops.len().max(1) as f32;
        for (k, c) in bar.stops.iter().enumerate() {
            let x0 = rect.left() + rect.width() * k as f32 / n;
            let x1 = rect.left() + rect.width() * (k + 1) as f32 / n;
            ui.painter().rect_filled(
                Rect::from_min_max(egui::pos2(x0, rect.top()), egui::pos2(x1, rect.bottom())),
                0.0,
                to_color32(*c),
            );
        }
        ui.horizontal(|ui| {
            ui.label(format!("{}", bar.min));
            ui.add_space(150.0);
            ui.label(format!("{}", bar.max));
        });
    }
    for e in &legend.entries {
        ui.horizontal(|ui| {
            let (rect, _) = ui.allocate_exact_size(vec2(14.0, 14.0), Sense::hover());
            ui.painter().rect_filled(rect, 2.0, to_color32(e.color));
            ui.label(&e.label);
        });
    }
}
