//! The pinned beam over the whole recording: its range, and its intensity
//! with Zhu et al.'s threshold, at every frame. Pinned on "intensity by
//! beam", a beam is watched as the robot moves frame by frame; here the
//! whole recording at a glance: the frames where the beam that faces a
//! mirror turns bright (Sec. IV's intensity peak), or where its range jumps
//! to the phantom room and back. A click goes to the frame under it.
//!
//! The series is read from the recording's scans a few milliseconds per
//! paint (a recording paged from a large file reads each scan from its
//! chunk), so the plot fills in while the view goes on.

use std::sync::{Arc, Weak};
use std::time::{Duration, Instant};

use egui_plot::{HLine, MarkerShape, Points, VLine};

use super::frame_click::{clicked_frame, frames_plot};
use super::paint::to_color32;
use crate::record::{Recording, Scan};
use crate::view::Color;

/// How long one paint reads scans for the series.
const BUDGET: Duration = Duration::from_millis(8);

/// Beam `beam` of one sweep: its range and intensity where it returned,
/// `None` each where it did not (or the sweep has fewer beams).
pub fn beam_sample(scan: &Scan, beam: usize) -> Option<(f32, Option<f32>)> {
    scan.is_return(beam)
        .then(|| (scan.ranges[beam], scan.intensity(beam)))
}

/// One beam's samples over a recording, read a paint at a time.
#[derive(Debug, Default)]
pub struct BeamOverFrames {
    /// The recording and beam the samples are of (held weakly: a recording
    /// replaced is not kept alive by its plot).
    of: Option<(Weak<Recording>, usize)>,
    /// (frame, range) where the beam returned.
    ranges: Vec<[f64; 2]>,
    /// (frame, intensity) where it returned with one.
    intensities: Vec<[f64; 2]>,
    /// Frames where it returned nothing.
    silent: Vec<f64>,
    /// The next frame to read.
    next: usize,
}

impl BeamOverFrames {
    /// Reads on through `recording`'s frames for `beam` (from the start when
    /// either changed) for at most `budget`; whether every frame is read.
    pub fn fill(&mut self, recording: &Arc<Recording>, beam: usize, budget: Duration) -> bool {
        let same = self
            .of
            .as_ref()
            .is_some_and(|(r, b)| *b == beam && std::ptr::eq(r.as_ptr(), Arc::as_ptr(recording)));
        if !same {
            *self = BeamOverFrames {
                of: Some((Arc::downgrade(recording), beam)),
                ..Default::default()
            };
        }
        let start = Instant::now();
        while self.next < recording.len() {
            let i = self.next;
            match beam_sample(&recording.scan(i), beam) {
                Some((range, intensity)) => {
                    self.ranges.push([i as f64, range as f64]);
                    if let Some(v) = intensity {
                        self.intensities.push([i as f64, v as f64]);
                    }
                }
                None => self.silent.push(i as f64),
            }
            self.next += 1;
            if start.elapsed() >= budget {
                break;
            }
        }
        self.next >= recording.len()
    }

    /// The frames read so far.
    pub fn read(&self) -> usize {
        self.next
    }

    /// (frame, range) where the beam returned, of the frames read.
    pub fn ranges(&self) -> &[[f64; 2]] {
        &self.ranges
    }

    /// The tab: the pinned beam's plots, or how to pin one; the frame
    /// clicked, if one was.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        recording: &Arc<Recording>,
        pinned: Option<usize>,
        frame: usize,
        threshold: f32,
    ) -> Option<usize> {
        let Some(beam) = pinned else {
            ui.label(
                "pin a beam to follow it over the recording: click it on \"intensity by beam\"",
            );
            return None;
        };
        if !self.fill(recording, beam, BUDGET) {
            ui.ctx().request_repaint();
        }
        let len = recording.len();
        let returned = self.ranges.len();
        ui.label(format!(
            "beam {beam}: returned on {returned} of {} frames read{}",
            self.next,
            if self.next < len {
                format!(" (reading, {} of {len})", self.next)
            } else {
                String::new()
            }
        ));
        let now = frame as f64;
        let with_intensity = !self.intensities.is_empty();
        let columns = if with_intensity { 2 } else { 1 };
        ui.columns(columns, |cols| {
            let ranges = frames_plot("pinned_beam_range", "range (m)")
                .include_x(0.0)
                .include_x(len.saturating_sub(1) as f64)
                .show(&mut cols[0], |p| {
                    p.points(
                        Points::new("range", self.ranges.clone())
                            .radius(1.5)
                            .color(egui::Color32::from_gray(190)),
                    );
                    let silent: Vec<[f64; 2]> = self.silent.iter().map(|&f| [f, 0.0]).collect();
                    p.points(
                        Points::new("no return", silent)
                            .shape(MarkerShape::Cross)
                            .radius(2.5)
                            .color(to_color32(Color::YW_REJECTED)),
                    );
                    p.vline(VLine::new("current frame", now));
                });
            let name = format!("range of beam {beam} per frame");
            let mut clicked = clicked_frame(&ranges, &name, len);
            if with_intensity {
                let intensities = frames_plot("pinned_beam_intensity", "intensity")
                    .include_x(0.0)
                    .include_x(len.saturating_sub(1) as f64)
                    .show(&mut cols[1], |p| {
                        // Above the threshold, a candidate beam of Zhu's (Eq. 1).
                        let (above, below): (Vec<[f64; 2]>, Vec<[f64; 2]>) = self
                            .intensities
                            .iter()
                            .partition(|p| p[1] > threshold as f64);
                        p.points(
                            Points::new("intensity", below)
                                .radius(1.5)
                                .color(egui::Color32::from_gray(190)),
                        );
                        p.points(
                            Points::new("above the threshold", above)
                                .radius(2.5)
                                .color(to_color32(Color::ZHU_BEAM)),
                        );
                        p.hline(
                            HLine::new("threshold", threshold as f64)
                                .color(to_color32(Color::YW_REJECTED)),
                        );
                        p.vline(VLine::new("current frame", now));
                    });
                let name = format!("intensity of beam {beam} per frame");
                clicked = clicked.or(clicked_frame(&intensities, &name, len));
            }
            clicked
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Frame;

    fn sweep(ranges: Vec<f32>, intensities: Vec<f32>) -> Scan {
        Scan {
            range_min: 0.1,
            range_max: 10.0,
            ranges,
            intensities,
            ..Scan::default()
        }
    }

    #[test]
    fn a_beam_is_read_frame_after_frame_and_again_for_another() {
        // Beam 1: 2 m bright, then beyond range_max, then 3 m with no intensities.
        let frames = [
            sweep(vec![1.0, 2.0], vec![10.0, 252.0]),
            sweep(vec![1.0, 11.0], vec![10.0, 0.0]),
            sweep(vec![1.0, 3.0], vec![]),
            sweep(vec![1.0], vec![]),
        ];
        let rec = Arc::new(Recording {
            frames: frames
                .into_iter()
                .map(|scan| Frame {
                    stamp_ns: 0,
                    scan,
                    pose: None,
                    sonar: Vec::new(),
                })
                .collect(),
            ..Default::default()
        });
        let mut s = BeamOverFrames::default();
        assert!(s.fill(&rec, 1, Duration::from_secs(5)));
        assert_eq!(s.ranges(), [[0.0, 2.0], [2.0, 3.0]]);
        assert_eq!(s.intensities, [[0.0, 252.0]]);
        // Frame 3's sweep has no beam 1.
        assert_eq!(s.silent, [1.0, 3.0]);
        // No time at all still reads one frame per paint.
        let mut slow = BeamOverFrames::default();
        assert!(!slow.fill(&rec, 0, Duration::ZERO));
        assert_eq!(slow.read(), 1);
        while !slow.fill(&rec, 0, Duration::ZERO) {}
        assert_eq!(slow.ranges().len(), 4);
        // Another beam starts over.
        assert!(s.fill(&rec, 0, Duration::from_secs(5)));
        assert_eq!(s.ranges().len(), 4);
        assert!(s.silent.is_empty());
    }
}
