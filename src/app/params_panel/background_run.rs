//! The whole-recording run the parameter panel starts in the background
//! after each change (a newer change cancels an older run), and what a
//! finished run gives the viewer.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::sync::mpsc::channel;

use super::ParamsPanel;
use crate::pipeline::{
    MirrorRun, Params, RunReport, TracksReport, run_mirrors_until, run_report, tracks_report,
};
use crate::record::Recording;

/// A finished whole-recording run.
pub struct RecordingRun {
    /// The run.
    pub run: MirrorRun,
    /// Its report (with the evaluation when the recording has a world).
    pub report: RunReport,
    /// The parameters it ran with.
    pub params: Params,
    /// Frames where something changed (for "next change").
    pub events: Vec<crate::pipeline::FrameEvent>,
    /// Every line the run tracked and what became of it.
    pub tracks: TracksReport,
}

impl RecordingRun {
    /// `recording` run whole with `params` here and now, for headless
    /// rendering: the run and its report, without the "next change" events
    /// (only the bookmarks panel shows them, and finding them runs both
    /// detectors over the recording once more).
    pub fn finished(recording: &Recording, params: &Params) -> Arc<RecordingRun> {
        // `run_mirrors` calibrates the laser itself; the report reads no pose.
        let run = crate::pipeline::run_mirrors(recording, params);
        let report = run_report(&recording.file_name(), recording, &run, params);
        let tracks = tracks_report(&run, &report, params.map.min_observations);
        Arc::new(RecordingRun {
            run,
            report,
            params: params.clone(),
            events: Vec::new(),
            tracks,
        })
    }
}

impl ParamsPanel {
    /// Whether a whole-recording run is in flight.
    pub fn is_running(&self) -> bool {
        self.pending.is_some()
    }

    /// Starts a background run over `recording` with the current parameters,
    /// superseding any older one.
    pub fn start_run(&mut self, recording: Arc<Recording>, repaint: impl Fn() + Send + 'static) {
        let generation = self.generation.fetch_add(1, Ordering::SeqCst) + 1;
        let (tx, rx) = channel();
        let (params, current, progress) = (
            self.params.clone(),
            self.generation.clone(),
            self.progress.clone(),
        );
        progress.store(0, Ordering::Relaxed);
        let frames = recording.len();
        std::thread::spawn(move || {
            // The report's and the events' frames must stand where the run's did.
            let recording = recording.calibrated_arc(&params.laser);
            let mut keep_going = |i: usize| {
                progress.store(i, Ordering::Relaxed);
                current.load(Ordering::SeqCst) == generation
            };
            if let Some(run) = run_mirrors_until(&recording, &params, &mut keep_going) {
                let report = run_report(&recording.file_name(), &recording, &run, &params);
                // The receiver is gone when a newer run replaced this one.
                let mut events = crate::pipeline::frame_events(
                    &recording,
                    &report,
                    &params,
                    run.map_field.as_deref(),
                );
                let tracks = tracks_report(&run, &report, params.map.min_observations);
                events.extend(crate::pipeline::track_events(&tracks));
                events.sort_by_key(|e| e.frame);
                let _ = tx.send(RecordingRun {
                    run,
                    report,
                    params,
                    events,
                    tracks,
                });
                repaint();
            }
        });
        self.pending = Some((generation, frames, rx));
    }

    /// Takes the background run's result when it has finished.
    pub fn poll(&mut self) {
        if let Some((_, _, rx)) = &self.pending
            && let Ok(done) = rx.try_recv()
        {
            self.last_run = Some(Arc::new(done));
            self.pending = None;
        }
    }
}
