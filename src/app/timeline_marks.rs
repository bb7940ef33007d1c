//! Marks along the timeline's rail where the whole-recording run changed
//! something ("< change" / "change >"'s events: a mirror seen or confirmed, a
//! window confirmed, a line dropped or merged, a gap rejected, the detectors
//! disagreeing) and where the user bookmarked a frame: the whole recording's
//! story at a glance, each mark named under the pointer and a click away.

use std::sync::Arc;

use egui::{Color32, Stroke, pos2};

use super::bookmarks_panel::Bookmark;
use super::paint::to_color32;
use super::params_panel::RecordingRun;
use super::pick::nearest_within;
use crate::pipeline::{FrameEvent, FrameEventKind};
use crate::record::Material;
use crate::view::{Color, material_color};

/// How near a mark the pointer must be to name it or go to it, points.
pub const NEAR_PX: f32 = 4.0;

/// What happened at one frame, as marked on the rail.
#[derive(Debug, Clone, PartialEq)]
pub struct TimelineMark {
    /// The frame.
    pub frame: usize,
    /// The colour of the most telling of its events.
    pub color: Color32,
    /// How telling that event is (a bookmark most): drawn over the less
    /// telling where marks crowd into the same points.
    pub rank: u8,
    /// Each event (and the bookmark's note) in words.
    pub words: Vec<String>,
}

/// How telling an event is (higher is drawn, and so coloured): what the
/// run decided first, what it merely noted last.
fn rank(kind: &FrameEventKind) -> (u8, Color) {
    match kind {
        FrameEventKind::MirrorConfirmed(_) => (6, material_color(Material::Mirror)),
        FrameEventKind::WindowConfirmed(_) => (5, material_color(Material::Glass)),
        FrameEventKind::MirrorSeen(_) => (4, material_color(Material::Mirror).with_alpha(150)),
        FrameEventKind::DetectorsDisagree { .. } => (3, Color::ZHU_BEAM),
        FrameEventKind::GapRejected => (2, Color::YW_REJECTED),
        FrameEventKind::TrackDropped { .. } | FrameEventKind::TrackMerged { .. } => {
            (1, Color::OBS_UNKNOWN)
        }
    }
}

/// The marks of `events` and `bookmarks`, one per frame, in frame order; a
/// bookmark's mark is white (the user's own), whatever else happened there.
pub fn timeline_marks(events: &[FrameEvent], bookmarks: &[Bookmark]) -> Vec<TimelineMark> {
    let mut by_frame: std::collections::BTreeMap<usize, (u8, Color, Vec<String>)> =
        Default::default();
    for e in events {
        let (r, c) = rank(&e.kind);
        let entry = by_frame.entry(e.frame).or_insert((0, c, Vec::new()));
        if r > entry.0 {
            (entry.0, entry.1) = (r, c);
        }
        entry.2.push(e.describe());
    }
    for b in bookmarks {
        let entry = by_frame
            .entry(b.frame)
            .or_insert((0, Color::ROBOT, Vec::new()));
        (entry.0, entry.1) = (u8::MAX, Color::ROBOT);
        let note = if b.note.is_empty() {
            "(no note)"
        } else {
            &b.note
        };
        entry.2.insert(0, format!("bookmark: {note}"));
    }
    by_frame
        .into_iter()
        .map(|(frame, (rank, c, words))| TimelineMark {
            frame,
            color: to_color32(c),
            rank,
            words,
        })
        .collect()
}

/// The marks of the last run and the bookmarks, made again only when
/// either changed (a recording's thousands of events are not worded anew at
/// every paint).
#[derive(Default)]
pub struct MarksCache {
    /// The run the marks were made from.
    run: Option<Arc<RecordingRun>>,
    /// The bookmarks they were made from.
    bookmarks: Vec<Bookmark>,
    /// The marks.
    marks: Vec<TimelineMark>,
}

impl MarksCache {
    /// The marks of `run`'s events and of `bookmarks`.
    pub fn get(
        &mut self,
        run: Option<&Arc<RecordingRun>>,
        bookmarks: &[Bookmark],
    ) -> &[TimelineMark] {
        let same_run = match (run, &self.run) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        if !same_run || self.bookmarks != bookmarks {
            let events = run.map_or(&[][..], |r| &r.events[..]);
            self.marks = timeline_marks(events, bookmarks);
            self.run = run.cloned();
            self.bookmarks = bookmarks.to_vec();
        }
        &self.marks
    }
}

/// Where along a slider's rail the handle of each value stands: the rail
/// from `left`, `width` wide, inset at both ends by the handle's radius,
/// `thickness / 2.5` (egui's `SliderGeometry::position_range`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rail {
    /// The rail's left end, points.
    pub left: f32,
    /// The rail's width, points.
    pub width: f32,
    /// The widget's thickness across the rail, points.
    pub thickness: f32,
}

impl Rail {
    /// Screen x of frame `frame` of `len` frames.
    pub fn x(&self, frame: usize, len: usize) -> f32 {
        let r = self.thickness / 2.5;
        let last = len.saturating_sub(1).max(1) as f32;
        self.left + r + (frame as f32 / last) * (self.width - 2.0 * r)
    }

    /// The mark of `marks` nearest screen x `x`, within [`NEAR_PX`].
    pub fn near<'m>(
        &self,
        marks: &'m [TimelineMark],
        len: usize,
        x: f32,
    ) -> Option<&'m TimelineMark> {
        let distances = marks.iter().map(|m| (m, (self.x(m.frame, len) - x).abs()));
        nearest_within(distances, NEAR_PX)
    }
}

/// Paints `marks` across the rail, centred on `center_y`: a thin tick each,
/// a little taller than the rail, so that it shows beside the handle too.
pub fn paint(
    painter: &egui::Painter,
    rail: &Rail,
    center_y: f32,
    len: usize,
    marks: &[TimelineMark],
) {
    let half = 7.0;
    // Least telling first, so that the most telling lies on top where
    // marks crowd into the same points.
    let mut order: Vec<&TimelineMark> = marks.iter().collect();
    order.sort_by_key(|m| m.rank);
    for m in order {
        let x = rail.x(m.frame, len);
        painter.line_segment(
            [pos2(x, center_y - half), pos2(x, center_y + half)],
            Stroke::new(2.0, m.color),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn event(frame: usize, kind: FrameEventKind) -> FrameEvent {
        FrameEvent { frame, kind }
    }

    #[test]
    fn one_mark_per_frame_coloured_by_its_most_telling_event_and_bookmarks_white() {
        let events = [
            event(3, FrameEventKind::MirrorSeen(0)),
            event(
                10,
                FrameEventKind::TrackDropped {
                    id: 4,
                    diverged: false,
                },
            ),
            event(10, FrameEventKind::MirrorConfirmed(0)),
            event(10, FrameEventKind::GapRejected),
            event(20, FrameEventKind::GapRejected),
        ];
        let marks = [Bookmark {
            frame: 20,
            note: "look here".into(),
        }];
        let got = timeline_marks(&events, &marks);
        assert_eq!(got.iter().map(|m| m.frame).collect::<Vec<_>>(), [3, 10, 20]);
        assert_eq!(got[1].color, to_color32(material_color(Material::Mirror)));
        assert_eq!(
            got[1].words,
            [
                "track #4 dropped, unseen before it was confirmed",
                "mirror #0 confirmed",
                "a gap rejected (restored points land on nothing)"
            ]
        );
        assert_eq!(got[2].color, to_color32(Color::ROBOT));
        assert_eq!(got[2].words[0], "bookmark: look here");
        assert_eq!(got[2].words.len(), 2);
    }

    #[test]
    fn the_rail_puts_the_first_and_last_frames_a_handle_radius_in_from_its_ends() {
        // 200 points from x = 10, 20 thick: radius 8, frames from 18 to 202.
        let rail = Rail {
            left: 10.0,
            width: 200.0,
            thickness: 20.0,
        };
        assert_eq!(rail.x(0, 93), 18.0);
        assert_eq!(rail.x(92, 93), 202.0);
        assert_eq!(rail.x(46, 93), 110.0);
        // One frame: at the left end, as egui puts the handle of 0..=0.
        assert_eq!(rail.x(0, 1), 18.0);
        let marks = timeline_marks(
            &[
                event(46, FrameEventKind::GapRejected),
                event(50, FrameEventKind::GapRejected),
            ],
            &[],
        );
        // Frame 50 lies at 118: 4 points right of it is near, 5 is not.
        assert_eq!(rail.near(&marks, 93, 121.5).map(|m| m.frame), Some(50));
        assert_eq!(rail.near(&marks, 93, 113.0).map(|m| m.frame), Some(46));
        assert_eq!(rail.near(&marks, 93, 123.5), None);
    }
}
