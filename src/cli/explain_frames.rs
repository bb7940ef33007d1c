//! `mirrorscope explain FILE --frames A..B`: what each detector made of a
//! run of frames, a line per frame and the sum ([`FramesTally`]): which
//! condition failed most where a mirror went unseen. With `--run`, the gaps
//! are checked against the map built before each frame, as the viewer
//! checks them, and each frame's observations to the map are counted.

use serde::Serialize;

use crate::pipeline::{FramesTally, MirrorRun, Pipeline, outcomes_at};

/// What `explain --frames` writes with `--json`.
#[derive(Debug, Serialize)]
pub struct FramesExplanation {
    /// The recording, as given.
    pub file: String,
    /// The first frame counted.
    pub from: usize,
    /// The last frame counted.
    pub to: usize,
    /// The recording's frames.
    pub frames: usize,
    /// The detector the parameters choose.
    pub detector: String,
    /// Each frame's counts, in frame order.
    pub per_frame: Vec<FrameCounts>,
    /// Their sum.
    pub tally: FramesTally,
}

/// One frame's counts.
#[derive(Debug, Serialize)]
pub struct FrameCounts {
    /// The frame.
    pub frame: usize,
    /// Its counts.
    #[serde(flatten)]
    pub tally: FramesTally,
}

/// Frames `from..to` of `pipeline` (its map field set from `run`, if it
/// ran) counted, `file` and `detector` naming them.
pub fn explain_frames(
    file: String,
    detector: String,
    pipeline: &Pipeline,
    run: Option<&MirrorRun>,
    (from, to): (usize, usize),
) -> FramesExplanation {
    let mut tally = FramesTally::default();
    let per_frame: Vec<FrameCounts> = (from..to)
        .filter_map(|i| {
            let data = pipeline.frame(i)?;
            let observations = run.map(|r| outcomes_at(&r.outcomes, i).len());
            let t = FramesTally::of(&data, observations);
            tally.add(&t);
            Some(FrameCounts { frame: i, tally: t })
        })
        .collect();
    FramesExplanation {
        file,
        from,
        to: to - 1,
        frames: pipeline.len(),
        detector,
        per_frame,
        tally,
    }
}

/// The counts as text: a line per frame, then the sum.
/// `l` is Yang & Wang's `min_likelihood`.
pub fn frames_text(e: &FramesExplanation, checked_against_map: bool, l: f64) -> String {
    let mut s = format!(
        "{}, frames {}-{} ({} of {}), detector {}{}\n",
        e.file,
        e.from,
        e.to,
        e.per_frame.len(),
        e.frames,
        e.detector,
        if checked_against_map {
            ", gaps checked against the map built before each frame"
        } else {
            ", gaps checked against each scan alone (--run: the map built before each frame too)"
        }
    );
    for f in &e.per_frame {
        s.push_str(&format!("  frame {}: {}\n", f.frame, f.tally.frame_line()));
    }
    s.push_str(&format!("Over these {} frames:\n", e.per_frame.len()));
    for line in e.tally.words(l) {
        s.push_str(&format!("  {line}\n"));
    }
    s.push_str(&format!(
        "Each frame in full: mirrorscope explain {} --frame N --run\n",
        e.file
    ));
    s
}
