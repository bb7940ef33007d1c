//! A file dropped on the window: a parameter file (TOML) loads into the
//! set the sliders edit, as "Load params" would, and reruns it; anything
//! else opens as a recording.

use std::path::{Path, PathBuf};

use super::Viewer;

impl Viewer {
    /// Handles the file dropped on the window this pass, if any.
    pub(super) fn take_dropped(&mut self, ctx: &egui::Context) {
        let dropped: Option<PathBuf> = ctx.input(|i| {
            i.raw.dropped_files.iter().find_map(|f| {
                let p = f.path();
                (!p.as_os_str().is_empty()).then(|| p.to_path_buf())
            })
        });
        let Some(path) = dropped else { return };
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("toml"))
        {
            self.load_dropped_params(&path, ctx.input(|i| i.time));
        } else {
            self.open(path, ctx);
        }
    }

    /// Loads the parameter file at `path` into A, or into B while the sliders
    /// edit B, and reruns that set when its parameters changed. What is wrong
    /// with the file (a world file, say) shows under the parameter file's
    /// field, the parameters and the recording shown left as they were; the
    /// parameter panel opens so that it can be read. Undo takes the load
    /// back (dropped at `now`, seconds), as it does "Load params".
    fn load_dropped_params(&mut self, path: &Path, now: f64) {
        let editing_b = self.compare.enabled && self.compare.editing_b;
        let panel = if editing_b {
            &mut self.compare.b
        } else {
            &mut self.params
        };
        panel.file_text = path.display().to_string();
        let before = panel.params.clone();
        let loaded = panel.load(path);
        if loaded {
            panel.history.record(&before, &panel.params, now);
        }
        let rerun = loaded && panel.params.validate().is_ok();
        self.layout.params = true;
        if !rerun {
            return;
        }
        if editing_b {
            self.rerun_b();
        } else if let Some(p) = self.pipeline().cloned() {
            self.replace(p);
        }
    }
}
