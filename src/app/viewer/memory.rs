//! What the viewer keeps of each recording it shows, and gives back when
//! the recording opens again ([`RecordingMemory`]).

use super::super::recording_memory::{KeptSelection, RecordingMemories, RecordingMemory};
use super::Viewer;

impl Viewer {
    /// The key the recording shown is kept under: its path.
    pub fn recording_key(&self) -> Option<String> {
        self.path.as_ref().map(|p| p.display().to_string())
    }

    /// What was kept of the recording at `path`, if it was shown before.
    pub(super) fn remembered(&self) -> Option<&RecordingMemory> {
        self.recordings.get(&self.recording_key()?)
    }

    /// [`Viewer::recordings`] with the one shown as the panels hold it.
    pub fn recording_memories(&self) -> RecordingMemories {
        let mut all = self.recordings.clone();
        if let Some(key) = self.recording_key() {
            // Kept even when empty: it tells the session to forget what it had.
            all.insert(key, self.shown_memory());
        }
        all
    }

    /// What the panels hold of the recording shown: its frame, bookmarks,
    /// calibrations, the line picked and the beam pinned.
    pub(super) fn shown_memory(&self) -> RecordingMemory {
        // The timeline's frame and the selection are another file's while this one loads.
        let (frame, selected, pinned_beam) = if self.shown_path == self.path {
            (
                self.timeline.frame,
                self.kept_selection(),
                self.plots.beams.pinned,
            )
        } else {
            self.remembered()
                .map_or((0, None, None), |m| (m.frame, m.selected, m.pinned_beam))
        };
        RecordingMemory {
            frame,
            bookmarks: self
                .bookmarks
                .marks
                .iter()
                .map(|m| (m.frame, m.note.clone()))
                .collect(),
            laser: self.params.params.laser,
            laser_b: self.compare.b.params.laser,
            topics: self.topics.clone(),
            selected,
            pinned_beam,
        }
    }

    /// The line picked, as the recording keeps it.
    fn kept_selection(&self) -> Option<KeptSelection> {
        Some(KeptSelection {
            line: self.plots.selected?,
            in_b: self.plots.selected_in_b,
        })
    }

    /// Picks `kept` again (none: nothing picked), as a recording shown
    /// again had it; the map marks it where it lay until the recording's
    /// run finishes and names its own line there.
    pub(super) fn recall_selection(&mut self, kept: Option<KeptSelection>) {
        self.plots.selected = kept.map(|k| k.line);
        self.plots.selected_in_b = kept.is_some_and(|k| k.in_b);
    }

    /// Gives the panels what was kept of the recording at `path`: its
    /// bookmarks and calibrations, or none. (Its frame is given to the
    /// timeline when its frames arrive.)
    pub fn recall_recording(&mut self) {
        let memory = self.remembered().cloned().unwrap_or_default();
        self.recall(&memory);
    }

    /// Gives the panels `memory`'s bookmarks, calibrations and pinned beam
    /// (a beam pinned on another recording is let go: another laser's beam
    /// of that number is another beam), and the loader its topics.
    pub(super) fn recall(&mut self, memory: &RecordingMemory) {
        self.plots.beams.pinned = memory.pinned_beam;
        self.bookmarks.marks.clear();
        for (frame, note) in &memory.bookmarks {
            self.bookmarks.mark(*frame, note);
        }
        self.params.params.laser = memory.laser;
        self.compare.b.params.laser = memory.laser_b;
        self.topics = memory.topics.clone();
    }
}
