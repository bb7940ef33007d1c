//! The desktop GUI (eframe + wgpu). It only paints what `view` builds from
//! the `pipeline`; it computes nothing about the data itself.

mod beam_link;
mod beam_over_frames;
mod bookmarks_panel;
mod changed_params;
mod compare_panel;
mod evaluation_table;
mod file_error;
mod file_picker;
mod frame_click;
mod frame_gaps;
mod gap_panel;
pub mod gap_plots;
mod headless;
mod intensity_plot;
mod keys_help;
mod last_run_at;
mod legend_panel;
mod loader;
mod map_view;
mod maps_panel;
mod mirror_history;
mod paint;
mod panel_layout;
mod param_history;
mod params_panel;
mod per_frame_plot;
mod pick;
mod plot_grid;
mod plots_panel;
mod range_plot;
mod recording_memory;
mod session;
mod side_panel;
mod simulate_panel;
mod timeline;
mod timeline_marks;
mod top_bar;
mod topic_picker;
mod track_life;
mod tracks_table;
mod viewer;

pub use bookmarks_panel::{Bookmark, BookmarksPanel};
pub use compare_panel::{CompareAction, ComparePanel};
pub use file_picker::FilePicker;
pub use gap_panel::{GapAction, GapPanel};
pub use headless::headless_wgpu_setup;
pub use last_run_at::FrameEvidence;
pub use loader::{LoadEvent, LoadState, Loader};
pub use map_view::{Hover, MapView};
pub use maps_panel::{MapShown, MapSource, MapsPanel};
pub use panel_layout::PanelLayout;
pub use param_history::ParamHistory;
pub use params_panel::{ParamsPanel, RecordingRun};
pub use plots_panel::{ByBeam, PlotRuns, PlotTab, PlotsPanel, SelectedMirror};
pub use recording_memory::{KeptSelection, RecordingMemories, RecordingMemory};
pub use session::{
    RecordingLasers, SavedSelection, Session, WhichRun, load_session, read_session, session_path,
};
pub use simulate_panel::{ReplayResult, SimulateAction, SimulatePanel};
pub use timeline::Timeline;
pub use tracks_table::{TracksOrder, TracksTable, TracksTableAction, fate_frame};
pub use viewer::Viewer;

use std::path::PathBuf;

/// The window title.
pub const TITLE: &str = "mirrorscope";

/// Opens the GUI on `path` (read with `topics`; the defaults mean the ones
/// last picked for it) and returns when the window closes.
pub fn run_gui(path: PathBuf, topics: crate::io::TopicChoice) -> Result<(), eframe::Error> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(TITLE)
            .with_inner_size([1280.0, 800.0])
            .with_drag_and_drop(true),
        ..Default::default()
    };
    eframe::run_native(
        TITLE,
        options,
        Box::new(move |cc| {
            let mut viewer = Viewer::new();
            // The last session: layers, parameters, maps, theme, this file's bookmarks.
            // A missing or unreadable one starts afresh (the unreadable one kept).
            let (session, problem, save) =
                session_path().map_or((Session::default(), None, true), |p| load_session(&p));
            viewer.path = Some(path.clone());
            session.apply(&mut viewer);
            // Flags on the command line win over the topics last picked for the file.
            if topics == crate::io::TopicChoice::default() {
                viewer.open(path, &cc.egui_ctx);
            } else {
                viewer.open_with(path, topics, &cc.egui_ctx);
            }
            viewer.top_bar.status = problem;
            Ok(Box::new(MirrorscopeApp {
                viewer,
                session,
                save,
            }))
        }),
    )
}

struct MirrorscopeApp {
    viewer: Viewer,
    session: Session,
    /// Whether the session is written at exit (not over a file that could
    /// not be read nor set aside).
    save: bool,
}

impl eframe::App for MirrorscopeApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.viewer.ui(ui);
    }

    fn on_exit(&mut self) {
        let session = std::mem::take(&mut self.session).capture(&self.viewer);
        if let Some(path) = session_path().filter(|_| self.save) {
            // At exit there is no one left to tell: a session not saved (a
            // read-only home, say) only means the next start uses the defaults.
            let _ = crate::io::write_toml_file(&session, &path);
        }
    }
}
