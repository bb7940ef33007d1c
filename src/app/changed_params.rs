//! The parameters moved from their defaults (the papers' values), each with
//! a reset of its own, and a reset of them all: after a few sliders a user
//! sees which ones differ, and takes one back without losing the others.

use crate::pipeline::{Params, params_diff};

/// How many changed parameters are listed before "show the other N".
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
        // Past a dozen (a parameter file from another robot), the rest on
        // asking: each with its own reset, as the first.
        let all_id = ui.scope_id().with("changed_params_all");
        let all = ui.data(|d| d.get_temp::<bool>(all_id)).unwrap_or(false);
        let listed = if all { changes.len() } else { LISTED };
        for c in changes.iter().take(listed) {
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
            let words = if all {
                "show the first 12 only".to_string()
            } else {
                format!("show the other {}", changes.len() - LISTED)
            };
            if ui.small_button(words).clicked() {
                ui.data_mut(|d| d.insert_temp(all_id, !all));
            }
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
