//! Choosing a file: the desktop's own dialog where it has one, else a dialog
//! drawn in the window.
//!
//! The desktop's dialog (rfd: the XDG portal, else zenity) returns nothing
//! at once when the desktop has neither, which on a minimal desktop, over
//! `ssh -X` or under Xvfb left "Open…" doing nothing at all. A dialog that
//! returns nothing within [`FilePicker::NO_DIALOG_WITHIN`] was never shown
//! (nobody opens and cancels a dialog that fast), so the picker then draws
//! its own ([`egui_file`]).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A file chooser for one kind of file.
pub struct FilePicker {
    /// What the files are, for the dialogs' filter ("recordings").
    what: &'static str,
    /// The file name endings offered (without the dot).
    extensions: &'static [&'static str],
    /// Try the desktop's dialog first. Off: always the one drawn in the
    /// window (tests, where a desktop dialog would wait for a person; and
    /// `MIRRORSCOPE_FILE_DIALOG=builtin`).
    pub native: bool,
    /// The dialog drawn in the window, while it is open.
    dialog: Option<egui_file::FileDialog>,
}

impl std::fmt::Debug for FilePicker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FilePicker")
            .field("what", &self.what)
            .field("native", &self.native)
            .field("open", &self.is_open())
            .finish()
    }
}

impl FilePicker {
    /// A desktop dialog that gives nothing back sooner than this was not shown.
    pub const NO_DIALOG_WITHIN: Duration = Duration::from_millis(300);

    /// A picker for files ending in one of `extensions`, called `what`.
    ///
    /// ```
    /// let picker = mirrorscope::app::FilePicker::new("parameters", &["toml"]);
    /// assert!(!picker.is_open());
    /// ```
    pub fn new(what: &'static str, extensions: &'static [&'static str]) -> Self {
        Self {
            what,
            extensions,
            native: std::env::var("MIRRORSCOPE_FILE_DIALOG").map_or(true, |v| v != "builtin"),
            dialog: None,
        }
    }

    /// Whether the dialog drawn in the window is open.
    pub fn is_open(&self) -> bool {
        self.dialog.as_ref().is_some_and(|d| d.visible())
    }

    /// Asks for a file, starting in the folder of `near` (or the working
    /// folder when that is none): the desktop's choice at once, or none while
    /// the dialog drawn in the window is open ([`FilePicker::show`] gives its
    /// choice).
    pub fn start(&mut self, near: &Path) -> Option<PathBuf> {
        let folder = near
            .parent()
            .filter(|d| d.is_dir())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        if self.native {
            let asked = Instant::now();
            let chosen = rfd::FileDialog::new()
                .add_filter(self.what, self.extensions)
                .set_directory(&folder)
                .pick_file();
            if chosen.is_some() || asked.elapsed() >= Self::NO_DIALOG_WITHIN {
                return chosen;
            }
        }
        let extensions = self.extensions;
        let offered = move |p: &Path| {
            p.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| extensions.iter().any(|x| x.eq_ignore_ascii_case(e)))
        };
        let mut dialog = egui_file::FileDialog::open_file()
            .title(&format!("Open {}", self.what))
            .initial_path(folder)
            .show_files_filter(Box::new(offered))
            .show_new_folder(false)
            .show_rename(false);
        dialog.open();
        self.dialog = Some(dialog);
        None
    }

    /// Draws the dialog drawn in the window while it is open; the file once
    /// one is chosen.
    pub fn show(&mut self, ctx: &egui::Context) -> Option<PathBuf> {
        let dialog = self.dialog.as_mut()?;
        let chosen = dialog
            .show(ctx)
            .selected()
            .then(|| dialog.path().map(Path::to_path_buf))
            .flatten();
        if chosen.is_some() || !dialog.visible() {
            self.dialog = None;
        }
        chosen
    }
}
