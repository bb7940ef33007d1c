//! The keyboard and mouse, listed in one window (F1, or the top bar's "?"):
//! the frame keys, the map's gestures and the plots' clicks are otherwise
//! found only in tooltips, one at a time.

/// What each key or gesture does, by where it acts: (section, [(keys, what)]).
/// Kept beside the handlers' own docs: `Timeline::handle_keys`, the map
/// view, the plots, `ParamHistory` and the viewer's dropped files.
pub const CONTROLS: &[(&str, &[(&str, &str)])] = &[
    (
        "Frames",
        &[
            ("Left / Right", "previous / next frame"),
            ("Shift+Left / Shift+Right", "10 frames back / on"),
            ("PageUp / PageDown", "10 frames back / on"),
            ("Home / End", "first / last frame"),
            ("Space", "play / pause"),
            (
                "[ / ]",
                "previous / next mark on the timeline (said beside the frame number)",
            ),
            (
                "a mark on the timeline",
                "a change of the run or a bookmark: named under the pointer, a click goes there",
            ),
        ],
    ),
    (
        "Map",
        &[
            ("drag", "pan"),
            ("wheel, pinch", "zoom about the pointer"),
            ("double-click", "fit the world and the trajectory (as Fit)"),
            ("F", "follow the robot on / off"),
            (
                "click a line",
                "pick a mirror, window or track: marked, its history on \"mirror history\"",
            ),
            ("click on nothing", "drop the pick"),
            (
                "pointer on a scan point",
                "its beam: range, intensity, angle; its line on the intensity plot",
            ),
        ],
    ),
    (
        "Plots",
        &[
            (
                "pointer at a beam",
                "on \"intensity by beam\" (intensity or range): that beam marked on the map",
            ),
            (
                "click a beam",
                "there: pin it, marked frame after frame (its recording keeps it); again: let go",
            ),
            (
                "\"pinned beam\"",
                "the pinned beam's range and intensity over the recording; click: go to a frame",
            ),
            (
                "pointer at a bright beam",
                "on the intensity plot: what Zhu's detector made of its run",
            ),
            (
                "pointer at a jump out",
                "on the range plot (a triangle): the gap it opened, or why none",
            ),
            (
                "click",
                "on \"per frame\", a mirror's history, the model gap per frame: go to that frame",
            ),
            (
                "click an observation",
                "a mirror's (alpha, rho): go to the frame that observed it",
            ),
            ("drag, wheel", "pan, zoom the plot"),
            ("double-click", "the plot's whole extent again"),
        ],
    ),
    (
        "Parameters",
        &[
            ("Ctrl+Z", "undo the panel's last edit (Cmd+Z on a Mac)"),
            ("Ctrl+Shift+Z", "redo it (Cmd+Shift+Z on a Mac)"),
            (
                "drop a .toml file",
                "load its parameters into the set the sliders edit",
            ),
        ],
    ),
    (
        "Files",
        &[
            ("drop a recording", "open it (MCAP, CARMEN .log / .log.gz)"),
            ("Enter in the path field", "open the file named there"),
        ],
    ),
    ("This window", &[("F1", "show / hide"), ("Esc", "close")]),
];

/// The window's state.
#[derive(Debug, Default)]
pub struct KeysHelp {
    /// Whether the window shows.
    pub open: bool,
}

impl KeysHelp {
    /// Handles F1 and Esc (not while typing in a field: F1 is no letter,
    /// but Esc leaves a field there) and shows the window while open, first
    /// below `button` (the top bar's "?"), right-aligned with it: never over
    /// the button that hides it again.
    pub fn show(&mut self, ctx: &egui::Context, button: egui::Rect) {
        if ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::F1)) {
            self.open = !self.open;
        }
        if self.open
            && !ctx.text_edit_focused()
            && ctx.input_mut(|i| i.consume_key(egui::Modifiers::NONE, egui::Key::Escape))
        {
            self.open = false;
        }
        let mut open = self.open;
        let mut window = egui::Window::new("Keyboard and mouse").open(&mut open);
        if button.is_finite() {
            window = window
                .pivot(egui::Align2::RIGHT_TOP)
                .default_pos(button.right_bottom() + egui::vec2(0.0, 6.0));
        }
        window
            .collapsible(false)
            // Sized by its list (a resizable window starts 420 points tall
            // and scrolls the list in that), which scrolls on a small screen.
            .auto_sized()
            .show(ctx, |ui| self.ui(ui));
        self.open &= open;
    }

    /// The list: one grid, so that every section's keys line up, scrolled
    /// in a window shorter than it.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        // As tall as the screen allows: scrolled only on a small one.
        let tallest = ui.ctx().content_rect().height() - 100.0;
        egui::ScrollArea::vertical()
            .max_height(tallest.max(120.0))
            .show(ui, |ui| {
                egui::Grid::new("keys_help")
                    .num_columns(2)
                    .spacing([16.0, 3.0])
                    .show(ui, |ui| {
                        for (i, (section, rows)) in CONTROLS.iter().enumerate() {
                            ui.vertical(|ui| {
                                if i > 0 {
                                    ui.add_space(6.0);
                                }
                                ui.strong(*section);
                            });
                            ui.end_row();
                            for (keys, what) in *rows {
                                ui.monospace(*keys);
                                ui.label(*what);
                                ui.end_row();
                            }
                        }
                    });
            });
    }
}
