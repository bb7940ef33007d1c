//! The viewer's exports: the current view as a PNG through the snapshot
//! renderer, the `mirrorscope snapshot` command line that reproduces it, and
//! the `mirrorscope explain` command line that tells a frame's or a tracked
//! line's story in a terminal (for a bug report).

use super::super::maps_panel::MapShown;
use super::Viewer;

impl Viewer {
    /// What `mirrorscope snapshot` needs to render the current view.
    pub(super) fn snapshot_request(&self) -> crate::snapshot::SnapshotRequest {
        // Side by side, the view is both maps; comparing, both views and their titles.
        let comparing = self.compare.enabled;
        let side_by_side = self.maps.side_by_side && !comparing;
        let r = if comparing {
            self.map
                .last_rect
                .union(self.compare.view.last_rect)
                .union(self.compare.title_rect.unwrap_or(egui::Rect::NOTHING))
        } else if side_by_side {
            self.map.last_rect.union(self.map_right.last_rect)
        } else {
            self.map.last_rect
        };
        let size = if r.is_positive() {
            [
                r.width().round().max(16.0) as u32,
                r.height().round().max(16.0) as u32,
            ]
        } else {
            [1024, 768]
        };
        crate::snapshot::SnapshotRequest {
            frame: self.timeline.frame,
            size,
            layers: Some(self.layers.0.iter().copied().collect()),
            params: self.params.params.clone(),
            map: self.maps.shown,
            side_by_side,
            params_b: comparing.then(|| self.compare.b.params.clone()),
            view: crate::snapshot::ViewChoice::Camera(self.map.camera),
            follow: self.map.follow,
            mark: self.map.marked.map(|(id, _)| id),
            mark_in_b: comparing && self.plots.selected_in_b,
        }
    }

    /// The file name stem exports use: the recording's, and the frame.
    pub(super) fn export_stem(&self) -> String {
        let name = self
            .path
            .as_ref()
            .and_then(|p| p.file_stem())
            .map_or("view".to_string(), |s| {
                s.to_string_lossy().replace(".log", "")
            });
        format!("{name}_frame{:06}", self.timeline.frame)
    }

    /// Renders the current view with the snapshot renderer into `export_dir`.
    pub fn export_png(&mut self) -> String {
        let Some(p) = self.pipeline().cloned() else {
            return "nothing to export: no recording is open".into();
        };
        let request = self.snapshot_request();
        let out = self.export_dir.join(format!("{}.png", self.export_stem()));
        let shot = match crate::snapshot::render(p.recording().clone(), &request) {
            Ok(s) => s,
            Err(e) => return format!("export failed: {e}"),
        };
        let mut png = Vec::new();
        if let Err(e) = shot
            .image
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        {
            return format!("export failed: {e}");
        }
        // Exported again (after a slider moved, say): beside the last one, not over it.
        match crate::io::write_new(&out, &png) {
            Ok(written) => format!("exported {}", written.display()),
            Err(e) => e.to_string(),
        }
    }

    /// The `mirrorscope snapshot` command line that renders the current view
    /// (parameters other than the defaults are saved beside the export first,
    /// never over the file an earlier command names).
    pub fn snapshot_command(&mut self) -> Result<String, String> {
        let Some(path) = self.path.clone() else {
            return Err("this recording is not a file (simulated here): save it first".into());
        };
        let request = self.snapshot_request();
        let stem = self.export_stem();
        let layers: Vec<&str> = self.layers.0.iter().map(|k| k.name()).collect();
        let map = match request.map {
            MapShown::Off => "off",
            MapShown::Before => "before",
            MapShown::After => "after",
            MapShown::Difference => "difference",
        };
        let mut cmd = format!(
            "mirrorscope snapshot {} --frame {} --out {} --size {}x{} --layers {} --map {map}",
            quote(&path.display().to_string()),
            request.frame,
            quote(
                &self
                    .export_dir
                    .join(format!("{stem}.png"))
                    .display()
                    .to_string()
            ),
            request.size[0],
            request.size[1],
            layers.join(","),
        );
        cmd.push_str(&self.topic_flags());
        // The GUI's view is always its camera; `{}` writes the shortest text
        // that reads back to the same f64.
        if let crate::snapshot::ViewChoice::Camera(c) = request.view {
            cmd.push_str(&format!(
                " --view {},{},{}",
                c.center[0], c.center[1], c.px_per_m
            ));
        }
        if request.follow {
            cmd.push_str(" --follow");
        }
        if let Some(id) = request.mark {
            let flag = if request.mark_in_b {
                "--mark-b"
            } else {
                "--mark"
            };
            cmd.push_str(&format!(" {flag} {id}"));
        }
        if request.side_by_side {
            cmd.push_str(" --side-by-side");
        }
        cmd.push_str(&self.params_flag(&self.params.params, &format!("{stem}_params.toml"))?);
        // B is always written out: its file says what B is even when it is the defaults.
        if let Some(b) = &request.params_b {
            let file = self.export_dir.join(format!("{stem}_params_b.toml"));
            let file = crate::io::write_new_or_same(&file, b.to_toml_string().as_bytes())
                .map_err(|e| e.to_string())?;
            cmd.push_str(&format!(
                " --params-b {}",
                quote(&file.display().to_string())
            ));
        }
        Ok(cmd)
    }

    /// The `mirrorscope explain` command line that prints what the viewer
    /// tells of `what`: a frame's story (Zhu's points, Yang & Wang's gaps,
    /// the run at the frame, as the side panel has them) or a tracked line's
    /// life (as its history lists it), with the parameters shown (saved
    /// beside the exports when not the defaults; `--detector` when only the
    /// detector is not) and the topics picked.
    pub fn explain_command(&mut self, what: Explained) -> Result<String, String> {
        let Some(path) = self.path.clone() else {
            return Err("this recording is not a file (simulated here): save it first".into());
        };
        let stem = self.export_stem();
        let (which, params, file) = match what {
            Explained::Frame(frame) => (
                format!("--frame {frame} --run"),
                &self.params.params,
                format!("{stem}_params.toml"),
            ),
            Explained::Track { id, in_b: false } => (
                format!("--track {id}"),
                &self.params.params,
                format!("{stem}_params.toml"),
            ),
            // B's run numbers its own lines: told with B's parameters.
            Explained::Track { id, in_b: true } => (
                format!("--track {id}"),
                &self.compare.b.params,
                format!("{stem}_params_b.toml"),
            ),
        };
        let mut cmd = format!(
            "mirrorscope explain {} {which}",
            quote(&path.display().to_string())
        );
        cmd.push_str(&self.topic_flags());
        // Only the detector picked: said with `--detector`, no file to save.
        let defaults_but_detector = crate::pipeline::Params {
            detector: params.detector,
            ..Default::default()
        };
        if *params != crate::pipeline::Params::default() && *params == defaults_but_detector {
            cmd.push_str(&format!(" --detector {}", params.detector.name()));
        } else {
            cmd.push_str(&self.params_flag(params, &file)?);
        }
        Ok(cmd)
    }

    /// Copies the explain command for `what` and says so in the top bar (or
    /// why there is none).
    pub(super) fn copy_explain_command(&mut self, ctx: &egui::Context, what: Explained) {
        self.top_bar.status = Some(match self.explain_command(what) {
            Ok(cmd) => {
                ctx.copy_text(cmd.clone());
                self.last_explain_command = Some(cmd);
                "explain command copied".into()
            }
            Err(e) => e,
        });
    }

    /// The topics picked in the side panel, as the file is read with them:
    /// ` --scan-topic T --pose-topic P` (each only when picked).
    fn topic_flags(&self) -> String {
        [
            ("--scan-topic", &self.topics.scan),
            ("--pose-topic", &self.topics.pose),
        ]
        .iter()
        .filter_map(|(flag, topic)| topic.as_ref().map(|t| format!(" {flag} {}", quote(t))))
        .collect()
    }

    /// ` --params FILE` when `params` are not the defaults: saved as `name`
    /// in `export_dir` first, never over the file an earlier command names
    /// (the same text is the same file).
    fn params_flag(&self, params: &crate::pipeline::Params, name: &str) -> Result<String, String> {
        if *params == crate::pipeline::Params::default() {
            return Ok(String::new());
        }
        let file = self.export_dir.join(name);
        let file = crate::io::write_new_or_same(&file, params.to_toml_string().as_bytes())
            .map_err(|e| e.to_string())?;
        Ok(format!(" --params {}", quote(&file.display().to_string())))
    }
}

/// What an explain command tells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Explained {
    /// Frame N's story, with the whole-recording run.
    Frame(usize),
    /// A tracked line's life.
    Track {
        /// Its id in the run.
        id: usize,
        /// Whether it is a line of B's run (comparing), told with B's parameters.
        in_b: bool,
    },
}

/// `s` as one shell word: as it is when it holds only safe characters, else
/// in single quotes.
fn quote(s: &str) -> String {
    if s.chars()
        .all(|c| c.is_ascii_alphanumeric() || "/._-=,".contains(c))
    {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', "'\\''"))
    }
}
