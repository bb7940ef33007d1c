//! The top bar: open by dialog or by path, fit the view.

use std::path::{Path, PathBuf};

use super::file_picker::FilePicker;

/// What the user asked for in the top bar.
#[derive(Debug, Clone, PartialEq)]
pub enum TopBarAction {
    /// Open this file.
    Open(PathBuf),
    /// Fit the view to the content.
    Fit,
    /// Render the main view with `mirrorscope snapshot`'s renderer to a PNG.
    ExportPng,
    /// Put the `mirrorscope snapshot` command that reproduces the view on the clipboard.
    CopySnapshotCommand,
    /// The panels' sizes were reset (the layout already holds the defaults).
    ResetLayout,
    /// Show or hide the keyboard and mouse help.
    ToggleKeysHelp,
}

/// Top bar state.
#[derive(Debug)]
pub struct TopBar {
    /// The path field's text.
    pub path_text: String,
    /// What the last export or copy did (or why it failed).
    pub status: Option<String>,
    /// "Open…"'s chooser of recordings.
    pub picker: FilePicker,
    /// How tall the bar's rows were last drawn, points.
    height: f32,
    /// Where the "?" button was last drawn (the help opens below it).
    pub help_button: egui::Rect,
}

impl Default for TopBar {
    fn default() -> Self {
        Self {
            path_text: String::new(),
            status: None,
            picker: FilePicker::new("recordings", &["mcap", "log", "gz"]),
            height: 0.0,
            help_button: egui::Rect::NOTHING,
        }
    }
}

impl TopBar {
    /// Draws the bar (with the theme switch, `light`, the view's "follow
    /// robot" switch, `follow`, and the panel switches, `layout`); returns
    /// what was asked for.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        light: &mut bool,
        follow: &mut bool,
        layout: &mut super::panel_layout::PanelLayout,
    ) -> Option<TopBarAction> {
        let mut action = None;
        // Wrapped: a narrow window gets a second row rather than losing the last controls.
        let rows = ui.horizontal_wrapped(|ui| {
            ui.strong("mirrorscope");
            ui.separator();
            if ui
                .button("Open…")
                .on_hover_text("Choose a recording (MCAP, CARMEN .log/.log.gz)")
                .clicked()
            {
                // Starting beside the file in the field (the one shown, or a typo of it).
                if let Some(p) = self.picker.start(Path::new(self.path_text.trim())) {
                    action = Some(TopBarAction::Open(p));
                }
            }
            let field = ui.add(
                egui::TextEdit::singleline(&mut self.path_text)
                    .hint_text("path to a recording")
                    .desired_width(240.0),
            );
            let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if (ui
                .button("Load path")
                .on_hover_text("Open the file named in the field")
                .clicked()
                || enter)
                && !self.path_text.trim().is_empty()
            {
                action = Some(TopBarAction::Open(PathBuf::from(self.path_text.trim())));
            }
            ui.separator();
            if ui
                .button("Fit")
                .on_hover_text(
                    "Fit the view to the world and trajectory (or double-click the view)",
                )
                .clicked()
            {
                action = Some(TopBarAction::Fit);
            }
            ui.checkbox(follow, "follow robot").on_hover_text(
                "Move the view with the robot from frame to frame (zoom in, then step through); key F",
            );
            let panels = ui.menu_button("Panels", |ui| layout.ui(ui));
            if panels.inner == Some(true) {
                action = Some(TopBarAction::ResetLayout);
            }
            panels
                .response
                .on_hover_text("Show or hide the side panels");
            ui.separator();
            if ui
                .button("Export view as PNG")
                .on_hover_text(
                    "The main view of this frame, rendered as `mirrorscope snapshot` renders it",
                )
                .clicked()
            {
                action = Some(TopBarAction::ExportPng);
            }
            if ui
                .button("Copy snapshot command")
                .on_hover_text(
                    "The command line that renders this view headless (for golden-image tests)",
                )
                .clicked()
            {
                action = Some(TopBarAction::CopySnapshotCommand);
            }
            ui.checkbox(light, "light theme")
                .on_hover_text("Light panels (the map keeps its dark canvas)");
            let help = ui
                .button("?")
                .on_hover_text("The keyboard and the mouse: what each key and gesture does (F1)");
            help.widget_info(|| {
                egui::WidgetInfo::labeled(egui::Role::Button, true, "keyboard and mouse")
            });
            self.help_button = help.rect;
            if help.clicked() {
                action = Some(TopBarAction::ToggleKeysHelp);
            }
            if let Some(s) = &self.status {
                ui.label(s);
            }
        });
        // A window made narrower wraps the bar onto another row, which the
        // pass that found it drew clipped to the panel's old height: blank
        // until the next input. Such a pass is drawn again at once.
        let height = rows.response.rect.height();
        if height != self.height {
            ui.ctx().request_discard("the top bar's rows changed");
            self.height = height;
        }
        if let Some(p) = self.picker.show(ui.ctx()) {
            action = Some(TopBarAction::Open(p));
        }
        action
    }
}
