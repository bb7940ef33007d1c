//! Frames where something changed, for "next change" in the viewer: a mirror
//! or window first seen or confirmed, a tracked line dropped or merged into
//! another, a run of gaps rejected by the likelihood starting, the two
//! papers' detectors starting to disagree.

use super::Params;
use super::report::RunReport;
use super::track_report::{TrackFate, TracksReport};
use crate::detect::yang_wang::{MapContext, MapField, predict_in_map};
use crate::detect::zhu::detect_segments;
use crate::record::Recording;

/// What happened at a frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FrameEventKind {
    /// A confirmed mirror's first observation.
    MirrorSeen(usize),
    /// A mirror's confirmation (its `min_observations`-th observation).
    MirrorConfirmed(usize),
    /// A window's confirmation.
    WindowConfirmed(usize),
    /// A tracked line dropped: unseen while tentative, or diverged.
    TrackDropped {
        /// The line.
        id: usize,
        /// Whether it diverged (else it was unseen before it was confirmed).
        diverged: bool,
    },
    /// A tracked line merged into another.
    TrackMerged {
        /// The line.
        id: usize,
        /// The line it went into.
        into: usize,
    },
    /// The first of a run of frames where Yang & Wang reject a gap (its
    /// restored points land on nothing).
    GapRejected,
    /// The first of a run of frames where one paper's detector sees a mirror
    /// and the other does not.
    DetectorsDisagree {
        /// Zhu's side: a segment this frame.
        zhu: bool,
        /// Yang & Wang's side: a verified gap this frame.
        yang_wang: bool,
    },
}

/// An event at a frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FrameEvent {
    /// The frame.
    pub frame: usize,
    /// What.
    pub kind: FrameEventKind,
}

impl FrameEvent {
    /// A line for the viewer.
    pub fn describe(&self) -> String {
        match &self.kind {
            FrameEventKind::MirrorSeen(id) => format!("mirror #{id} first seen"),
            FrameEventKind::MirrorConfirmed(id) => format!("mirror #{id} confirmed"),
            FrameEventKind::WindowConfirmed(id) => format!("window #{id} confirmed"),
            FrameEventKind::TrackDropped {
                id,
                diverged: false,
            } => {
                format!("track #{id} dropped, unseen before it was confirmed")
            }
            FrameEventKind::TrackDropped { id, diverged: true } => {
                format!("track #{id} dropped, diverged")
            }
            FrameEventKind::TrackMerged { id, into } => format!("track #{id} merged into #{into}"),
            FrameEventKind::GapRejected => {
                "a gap rejected (restored points land on nothing)".into()
            }
            FrameEventKind::DetectorsDisagree { zhu, yang_wang } => format!(
                "detectors disagree: Zhu {}, Yang & Wang {}",
                if *zhu { "sees a mirror" } else { "none" },
                if *yang_wang { "sees a mirror" } else { "none" }
            ),
        }
    }
}

/// Every event of `recording` with `report` (its run), `params` and the run's
/// map so far (Yang & Wang's gaps checked as the run checked them), in frame order.
pub fn frame_events(
    recording: &Recording,
    report: &RunReport,
    params: &Params,
    map_field: Option<&MapField>,
) -> Vec<FrameEvent> {
    let mut events = Vec::new();
    for m in &report.mirrors {
        events.push(FrameEvent {
            frame: m.first_frame,
            kind: FrameEventKind::MirrorSeen(m.id),
        });
        events.push(FrameEvent {
            frame: m.confirmed_frame,
            kind: FrameEventKind::MirrorConfirmed(m.id),
        });
    }
    for w in &report.windows {
        events.push(FrameEvent {
            frame: w.confirmed_frame,
            kind: FrameEventKind::WindowConfirmed(w.id),
        });
    }
    let (mut was_rejecting, mut was_disagreeing) = (false, false);
    for i in 0..recording.len() {
        let scan = recording.scan(i);
        let zhu = detect_segments(&scan, &params.zhu)
            .iter()
            .any(|d| d.segment.is_some());
        let map = MapContext::of_frame(map_field, recording.laser_pose(i), i);
        let candidates = predict_in_map(&scan, &params.yang_wang, map.as_ref());
        let yang_wang = candidates.iter().any(|c| c.is_mirror);
        let rejecting = candidates.iter().any(|c| !c.is_mirror);
        if rejecting && !was_rejecting {
            events.push(FrameEvent {
                frame: i,
                kind: FrameEventKind::GapRejected,
            });
        }
        let disagreeing = zhu != yang_wang;
        if disagreeing && !was_disagreeing {
            events.push(FrameEvent {
                frame: i,
                kind: FrameEventKind::DetectorsDisagree { zhu, yang_wang },
            });
        }
        (was_rejecting, was_disagreeing) = (rejecting, disagreeing);
    }
    events.sort_by_key(|e| e.frame);
    events
}

/// The frames where lines of `tracks` went (dropped or merged), as events
/// to add to [`frame_events`]' (the drops after the last frame are no
/// frame's), in the order of `tracks`.
pub fn track_events(tracks: &TracksReport) -> Vec<FrameEvent> {
    let event = |t: &super::TrackLife| {
        let (frame, kind) = match t.fate {
            TrackFate::DroppedUnconfirmed { frame } => (
                frame,
                FrameEventKind::TrackDropped {
                    id: t.id,
                    diverged: false,
                },
            ),
            TrackFate::DroppedDiverged { frame } => (
                frame,
                FrameEventKind::TrackDropped {
                    id: t.id,
                    diverged: true,
                },
            ),
            TrackFate::Merged { frame, into } => {
                (frame, FrameEventKind::TrackMerged { id: t.id, into })
            }
            _ => return None,
        };
        Some(FrameEvent { frame, kind })
    };
    tracks.tracks.iter().filter_map(event).collect()
}

/// The first event after `frame`, or the last before it (`forward` false).
pub fn next_event(events: &[FrameEvent], frame: usize, forward: bool) -> Option<&FrameEvent> {
    if forward {
        events.iter().find(|e| e.frame > frame)
    } else {
        events.iter().rev().find(|e| e.frame < frame)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_and_previous_by_hand() {
        let e = |frame| FrameEvent {
            frame,
            kind: FrameEventKind::GapRejected,
        };
        let events = [e(3), e(3), e(10)];
        assert_eq!(next_event(&events, 0, true).map(|e| e.frame), Some(3));
        assert_eq!(next_event(&events, 3, true).map(|e| e.frame), Some(10));
        assert_eq!(next_event(&events, 10, true), None);
        assert_eq!(next_event(&events, 10, false).map(|e| e.frame), Some(3));
        assert_eq!(next_event(&events, 3, false), None);
    }

    #[test]
    fn a_line_dropped_while_tentative_is_an_event_at_its_drop() {
        use crate::geom::Pose2;
        use crate::pipeline::story_scene::{mirror_room, without_mirror};
        use crate::pipeline::{DetectorKind, run_mirrors, tracks_report};
        // The room's mirror seen at frame 0 only: its track is dropped 30
        // frames later (max_unseen_frames), which is the event.
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 32]);
        without_mirror(&mut rec, 1..);
        let params = Params {
            detector: DetectorKind::YangWang,
            ..Params::default()
        };
        let run = run_mirrors(&rec, &params);
        let report = super::super::run_report("room", &rec, &run, &params);
        let events = track_events(&tracks_report(&run, &report, 3));
        assert_eq!(
            events,
            [FrameEvent {
                frame: 30,
                kind: FrameEventKind::TrackDropped {
                    id: 0,
                    diverged: false
                }
            }]
        );
        assert_eq!(
            events[0].describe(),
            "track #0 dropped, unseen before it was confirmed"
        );
    }
}
