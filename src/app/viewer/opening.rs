//! Opening a file: the load in the background, read with the topics picked
//! for it, with what was kept of it given back (and of the one shown, kept),
//! and its events taken as they come.

use std::path::PathBuf;
use std::sync::Arc;

use super::super::loader::{LoadEvent, LoadState, Loader};
use super::Viewer;
use crate::io::TopicChoice;

impl Viewer {
    /// Starts loading `path` in the background, with its own frame,
    /// bookmarks and laser calibrations ([`crate::app::RecordingMemory`]; none for a
    /// recording not shown before), the shown one's kept for when it opens
    /// again, and shown again if this one cannot be opened.
    pub fn open(&mut self, path: PathBuf, ctx: &egui::Context) {
        self.open_choosing(path, None, ctx);
    }

    /// [`Viewer::open`] reading `path` with `topics` rather than the ones
    /// last picked for it (the command line's flags; a pick in the side
    /// panel reads the file shown again).
    pub fn open_with(&mut self, path: PathBuf, topics: TopicChoice, ctx: &egui::Context) {
        self.open_choosing(path, Some(topics), ctx);
    }

    fn open_choosing(&mut self, path: PathBuf, topics: Option<TopicChoice>, ctx: &egui::Context) {
        self.keep_before_open();
        self.recordings = self.recording_memories();
        self.path = Some(path.clone());
        self.recall_recording();
        if let Some(topics) = topics {
            self.topics = topics;
        }
        let ctx = ctx.clone();
        self.loader = Some(Loader::start(&path, &self.topics, move || {
            ctx.request_repaint()
        }));
        self.top_bar.path_text = path.display().to_string();
        self.state = LoadState::Loading;
    }

    /// Whether a load is in flight (the beginning of the file may already show).
    pub fn is_loading(&self) -> bool {
        self.loader.is_some()
    }

    pub(super) fn poll_loader(&mut self) {
        while let Some(event) = self.loader.as_ref().and_then(|l| l.poll()) {
            match event {
                LoadEvent::Partial(p) => self.show(Arc::new(p)),
                LoadEvent::Done(result) => {
                    let was_showing = self.pipeline().is_some();
                    self.loader = None;
                    match result {
                        Ok(p) => {
                            self.before_open = None;
                            if was_showing {
                                // Keep the frame and camera the user may have moved to meanwhile.
                                self.replace(Arc::new(p));
                            } else {
                                self.show(Arc::new(p));
                            }
                        }
                        Err(e) => self.fail_load(e),
                    }
                }
            }
        }
    }
}
