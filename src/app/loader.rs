//! Loading a recording on a background thread, with progress.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::mpsc::{Receiver, TryRecvError, channel};
use std::sync::Arc;

use crate::io::{TopicChoice, read_recording};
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

/// A background load of one file.
pub struct Loader {
    /// The file being loaded.
    pub path: PathBuf,
    progress: Arc<AtomicU32>,
    result: Receiver<Result<Pipeline, String>>,
}

impl Loader {
    /// Starts loading `path`; `repaint` is called when progress moves or the load ends.
    pub fn start(path: &Path, repaint: impl Fn() + Send + 'static) -> Loader {
        let progress = Arc::new(AtomicU32::new(0));
        let (tx, rx) = channel();
        let thread_progress = progress.clone();
        let thread_path = path.to_path_buf();
        std::thread::spawn(move || {
            let report = |f: f32| {
                thread_progress.store(f.to_bits(), Ordering::Relaxed);
                repaint();
            };
            let result = read_recording(&thread_path, &TopicChoice::default(), &report)
                .map(|r| Pipeline::new(Arc::new(r)))
                .map_err(|e| e.to_string());
            // The receiver is gone only when the viewer dropped this load for another.
            let _ = tx.send(result);
            repaint();
        });
        Loader {
            path: path.to_path_buf(),
            progress,
            result: rx,
        }
    }

    /// Fraction read so far, 0..1.
    pub fn progress(&self) -> f32 {
        f32::from_bits(self.progress.load(Ordering::Relaxed))
    }

    /// The outcome, once there is one.
    pub fn poll(&self) -> Option<Result<Pipeline, String>> {
        match self.result.try_recv() {
            Ok(r) => Some(r),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => {
                Some(Err(format!("{}: the loading thread stopped", self.path.display())))
            }
        }
    }
}
