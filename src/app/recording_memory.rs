//! What the viewer keeps of each recording it has shown, by path: the frame
//! it was left at, its bookmarks, the laser calibrations of A and B, the
//! topics it is read with and the line picked in it. A
//! calibration belongs to a recording's laser, not to the detectors: opening
//! another file must not turn its mount or deskew its sweeps by what the last
//! file needed. Given back when the recording opens again, in this run or the
//! next (the session keeps it).

use std::collections::BTreeMap;

use super::plots_panel::SelectedMirror;
use crate::io::TopicChoice;
use crate::record::LaserCalibration;

/// One recording's frame, bookmarks, calibrations, topics, line picked and beam pinned.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordingMemory {
    /// The frame shown when another recording opened (it opens there again).
    pub frame: usize,
    /// Bookmarks: (frame, note), in frame order.
    pub bookmarks: Vec<(usize, String)>,
    /// The parameters' laser calibration (A's).
    pub laser: LaserCalibration,
    /// The comparison's second parameter set's (B's).
    pub laser_b: LaserCalibration,
    /// The scan topic and pose source picked (the defaults unless the user
    /// picked others).
    pub topics: TopicChoice,
    /// The mirror or line picked (on the map, in the tracks table), if any:
    /// the next run of the recording takes it to its own line lying there
    /// ([`super::PlotsPanel::follow_run`]).
    pub selected: Option<KeptSelection>,
    /// The beam pinned on the by-beam plots, if any (a beam number is this
    /// recording's laser's: another's beam of that number is another beam).
    pub pinned_beam: Option<usize>,
}

/// A line picked in a recording, kept while another is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeptSelection {
    /// Its id in the run it was last found in, and where it lay then.
    pub line: SelectedMirror,
    /// Whether it is a line of B's run (picked on B's view or in B's table).
    pub in_b: bool,
}

/// Each recording's memory, by its path as shown.
pub type RecordingMemories = BTreeMap<String, RecordingMemory>;
