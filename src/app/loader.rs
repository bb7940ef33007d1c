//! Loading a recording on a background thread, with progress.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};

use crate::io::{TopicChoice, open_paged_with, paged_from_bytes, read_recording_progressive};
use crate::pipeline::Pipeline;

/// Where loading stands.
pub enum LoadState {
    /// Nothing opened yet.
    Empty,
    /// Reading; the fraction done is in the loader.
    Loading,
    /// Ready.
    Loaded(Arc<Pipeline>),
    /// The file could not be read; the message names the file and the problem.
    Failed(String),
}

/// What the loading thread reports.
pub enum LoadEvent {
    /// The beginning of the file, to show while the rest loads.
    Partial(Pipeline),
    /// The whole file, or why it could not be read.
    Done(Result<Pipeline, String>),
}

/// A background load of one file.
pub struct Loader {
    /// The file being loaded.
    pub path: PathBuf,
    progress: Arc<AtomicU32>,
    events: Receiver<LoadEvent>,
}

impl Loader {
    /// Starts loading `path` with `topics`; `repaint` is called when progress
    /// moves or the load ends.
    pub fn start(path: &Path, topics: &TopicChoice, repaint: impl Fn() + Send + 'static) -> Loader {
        let progress = Arc::new(AtomicU32::new(0));
        let (tx, rx) = channel();
        let thread_progress = progress.clone();
        let thread_path = path.to_path_buf();
        let topics = topics.clone();
        std::thread::spawn(move || {
            let report = |f: f32| {
                thread_progress.store(f.to_bits(), Ordering::Relaxed);
                repaint();
            };
            let large =
                std::fs::metadata(&thread_path).is_ok_and(|m| m.len() >= paged_from_bytes());
            if large {
                // The beginning at once, as for a file held whole.
                let mut first = |partial| {
                    let _ = tx.send(LoadEvent::Partial(Pipeline::new(Arc::new(partial))));
                    repaint();
                };
                let paged = open_paged_with(&thread_path, &topics, &report, &mut first);
                let done = match paged {
                    Ok(Some(r)) => Some(Ok(Pipeline::new(Arc::new(r)))),
                    Ok(None) => None,
                    Err(e) => Some(Err(e.to_string())),
                };
                if let Some(done) = done {
                    let _ = tx.send(LoadEvent::Done(done));
                    repaint();
                    return;
                }
            }
            // The receiver is gone only when the viewer dropped this load for another.
            let mut first = |partial| {
                let _ = tx.send(LoadEvent::Partial(Pipeline::new(Arc::new(partial))));
                repaint();
            };
            let result = read_recording_progressive(&thread_path, &topics, &report, &mut first)
                .map(|mut r| {
                    // The viewer never writes the recording back (`run --out` reads the
                    // file itself): the messages' bytes, as much memory again as the
                    // file, are let go once the frames are built.
                    r.raw.messages = Vec::new();
                    Pipeline::new(Arc::new(r))
                })
                .map_err(|e| e.to_string());
            let _ = tx.send(LoadEvent::Done(result));
            repaint();
        });
        Loader {
            path: path.to_path_buf(),
            progress,
            events: rx,
        }
    }

    /// Fraction read so far, 0..1.
    pub fn progress(&self) -> f32 {
        f32::from_bits(self.progress.load(Ordering::Relaxed))
    }

    /// The next event, if there is one.
    pub fn poll(&self) -> Option<LoadEvent> {
        match self.events.try_recv() {
            Ok(e) => Some(e),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => Some(LoadEvent::Done(Err(format!(
                "{}: the loading thread stopped",
                self.path.display()
            )))),
        }
    }
}
