//! The parameters moved from their defaults (the papers' values), each with
//! a reset of its own, and a reset of them all: after a few sliders a user
//! sees which ones differ, and takes one back without losing the others.

use crate::pipeline::{Params, params_diff};

/// How many changed parameters are listed before "... and N more".
const LISTED: usize = 12;

/// Lists what in `params` differs from the defaults, each with a button
/// that sets it back, then "Reset to the papers' values"; true when
/// `params` changed.
pub fn ui(ui: &mut egui::Ui, params: &mut Params) -> bool {
    let changes = params_diff(&Params::default(), params);
    let mut reset = None;
    if changes.is_empty() {
        ui.label("every parameter is the papers' value (the default)");
    } else {
        ui.label(format!(
            "{} parameter(s) differ from the papers' values:",
            changes.len()
        ));
        for c in changes.iter().take(LISTED) {
            ui.horizontal(|ui| {
                let button = ui
                    .small_button("reset")
                    .on_hover_text(format!("{} back to {}", c.name, c.a));
                // Named for a screen reader (and a test): which one it resets.
                button.widget_info(|| {
                    egui::WidgetInfo::labeled(egui::Role::Button, true, format!("reset {}", c.name))
                });
                if button.clicked() {
                    reset = params.with_default_of(&c.name);
                }
                ui.label(format!("{} = {} (default {})", c.name, c.b, c.a));
            });
        }
        if changes.len() > LISTED {
            ui.label(format!("... and {} more", changes.len() - LISTED));
        }
    }
    let all = ui
        .add_enabled(
            !changes.is_empty(),
            egui::Button::new("Reset to the papers' values"),
        )
        .on_hover_text("Every parameter back to its default")
        .clicked();
    if all {
        reset = Some(Params::default());
    }
    match reset {
        Some(p) => {
            *params = p;
            true
        }
        None => false,
    }
}
