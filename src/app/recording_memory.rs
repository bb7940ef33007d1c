//! What the viewer keeps of each recording it has shown, by path: the frame
//! it was left at, its bookmarks, the laser calibrations of A and B and the
//! topics it is read with. A
//! calibration belongs to a recording's laser, not to the detectors: opening
//! another file must not turn its mount or deskew its sweeps by what the last
//! file needed. Given back when the recording opens again, in this run or the
//! next (the session keeps it).

use std::collections::BTreeMap;

use crate::io::TopicChoice;
use crate::record::LaserCalibration;

/// One recording's frame, bookmarks and calibrations.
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
}

/// Each recording's memory, by its path as shown.
pub type RecordingMemories = BTreeMap<String, RecordingMemory>;
