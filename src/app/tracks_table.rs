//! Every line the run tracked, in a table (what `run --tracks` writes): what
//! became of each, when, and buttons to go to that frame or to show its
//! history. The map shows a line only while it stands; the lines that never
//! made it into the report (tentative, dropped, merged) are what explains a
//! mirror that was not found, so they are all listed here.

use serde::{Deserialize, Serialize};

use crate::geom::{Point2, distance};
use crate::pipeline::{TrackFate, TrackLife, TracksReport};

/// What a click in the table asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TracksTableAction {
    /// Go to `frame` and mark line `id`, which stood last at `ends`, on the map.
    GoTo {
        /// The frame of the line's fate ([`fate_frame`]).
        frame: usize,
        /// The line's id.
        id: usize,
        /// Where it stood last (map frame).
        ends: [Point2; 2],
    },
    /// Show the history of line `id`, which stood last at `ends`.
    History {
        /// The line's id.
        id: usize,
        /// Where it stood last (map frame).
        ends: [Point2; 2],
    },
}

/// The table's filter and order (kept in the session).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct TracksTable {
    /// Leave out the lines the report lists (mirrors and windows).
    pub only_unreported: bool,
    /// The column the rows are ordered by (a click on its header).
    pub order: TracksOrder,
}

/// What the table's rows are ordered by. The log of a building holds
/// dozens of lines dropped after one look: the few seen most often, or the
/// longest, are the near misses worth a look, so those two put the largest
/// first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TracksOrder {
    /// By id, as the run numbered them (the order they were first seen).
    #[default]
    Line,
    /// By what became of them: reported first, then judged neither,
    /// tentative, dropped, merged, dropped behind a mirror.
    Fate,
    /// Most observations first.
    Observations,
    /// Longest first (where each stood last).
    Length,
    /// By the frame each was first seen at.
    Frames,
}

impl TracksOrder {
    /// The columns that order the table, with their headers, left to right.
    const HEADERS: [(Option<TracksOrder>, &'static str); 6] = [
        (Some(TracksOrder::Line), "line"),
        (Some(TracksOrder::Observations), "observations"),
        (Some(TracksOrder::Length), "length"),
        (Some(TracksOrder::Frames), "frames"),
        (None, ""),
        (Some(TracksOrder::Fate), "what became of it"),
    ];
}

/// The rank of a fate in [`TracksOrder::Fate`].
fn fate_rank(f: &TrackFate) -> u8 {
    match f {
        TrackFate::Mirror => 0,
        TrackFate::Window => 1,
        TrackFate::Neither => 2,
        TrackFate::Tentative => 3,
        TrackFate::DroppedUnconfirmed { .. } => 4,
        TrackFate::DroppedDiverged { .. } => 5,
        TrackFate::Merged { .. } => 6,
        TrackFate::DroppedBehindMirror { .. } => 7,
    }
}

/// How long line `t` was where it stood last, metres.
fn length(t: &TrackLife) -> f64 {
    distance(t.start, t.end)
}

/// `tracks` in `order`; ties go by id.
pub fn ordered(tracks: &[TrackLife], order: TracksOrder) -> Vec<&TrackLife> {
    let mut rows: Vec<&TrackLife> = tracks.iter().collect();
    rows.sort_by(|a, b| {
        let by = match order {
            TracksOrder::Line => std::cmp::Ordering::Equal,
            TracksOrder::Fate => fate_rank(&a.fate).cmp(&fate_rank(&b.fate)),
            TracksOrder::Observations => b.observations.cmp(&a.observations),
            TracksOrder::Length => length(b).total_cmp(&length(a)),
            TracksOrder::Frames => a.first_frame.cmp(&b.first_frame),
        };
        by.then(a.id.cmp(&b.id))
    });
    rows
}

/// The frame a line's fate happened at: its confirmation for a confirmed
/// line, the frame it went for one that went, its last observation for a
/// tentative one.
pub fn fate_frame(t: &TrackLife) -> usize {
    match t.fate {
        TrackFate::DroppedUnconfirmed { frame }
        | TrackFate::DroppedDiverged { frame }
        | TrackFate::Merged { frame, .. }
        | TrackFate::DroppedBehindMirror { frame, .. } => frame,
        TrackFate::Mirror | TrackFate::Window | TrackFate::Neither => {
            t.confirmed_frame.unwrap_or(t.last_frame)
        }
        TrackFate::Tentative => t.last_frame,
    }
}

/// Whether line `t` stood at the end of frame `frame` (seen by then, not gone).
fn stands_at(t: &TrackLife, frame: usize) -> bool {
    let Some(first) = t.states.first() else {
        return false;
    };
    let gone = t.states.iter().find(|s| s.gone).map(|s| s.frame);
    first.frame <= frame && gone.is_none_or(|g| frame < g)
}

impl TracksTable {
    /// Draws the table of `tracks` at frame `frame`; `zhu_map`: the lines
    /// are the mirrors of Zhu's map, and one folded into another has no
    /// history left to show (every EKF track keeps its own).
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        tracks: &TracksReport,
        frame: usize,
        zhu_map: bool,
    ) -> Option<TracksTableAction> {
        let mut action = None;
        ui.horizontal(|ui| {
            ui.label(tracks.summary());
            ui.checkbox(&mut self.only_unreported, "only the unreported")
                .on_hover_text("Leave out the mirrors and windows the report lists");
        });
        egui::ScrollArea::both()
            .auto_shrink([false, true])
            .show(ui, |ui| {
                egui::Grid::new("tracks_table")
                    .striped(true)
                    .show(ui, |ui| {
                        for (order, h) in TracksOrder::HEADERS {
                            match order {
                                Some(order) => {
                                    let on = self.order == order;
                                    if ui
                                        .selectable_label(on, egui::RichText::new(h).strong())
                                        .on_hover_text(format!("Order the lines by {h}"))
                                        .clicked()
                                    {
                                        self.order = order;
                                    }
                                }
                                None => {
                                    ui.label(h);
                                }
                            }
                        }
                        ui.end_row();
                        for t in ordered(&tracks.tracks, self.order) {
                            let reported = t.fate.is_reported();
                            if self.only_unreported && reported {
                                continue;
                            }
                            let folded = zhu_map && matches!(t.fate, TrackFate::Merged { .. });
                            if let Some(a) = row(ui, t, frame, !folded) {
                                action = Some(a);
                            }
                        }
                    });
            });
        action
    }
}

/// One line's row; returns what its buttons ask for.
fn row(ui: &mut egui::Ui, t: &TrackLife, frame: usize, history: bool) -> Option<TracksTableAction> {
    let mut action = None;
    let id = format!("#{}", t.id);
    if stands_at(t, frame) {
        ui.strong(id).on_hover_text("standing at this frame");
    } else {
        ui.label(id);
    }
    ui.label(t.observations.to_string());
    ui.label(format!("{:.2} m", length(t)));
    ui.label(format!("{}-{}", t.first_frame, t.last_frame));
    ui.horizontal(|ui| {
        let at = fate_frame(t);
        if ui
            .button(format!("frame {at}"))
            .on_hover_text(format!(
                "Go to frame {at}, where {}, and mark it on the map",
                fate_words(t)
            ))
            .clicked()
        {
            action = Some(TracksTableAction::GoTo {
                frame: at,
                id: t.id,
                ends: [t.start, t.end],
            });
        }
        if history
            && ui
                .button(format!("history #{}", t.id))
                .on_hover_text("Show its observations and covariance over its life")
                .clicked()
        {
            action = Some(TracksTableAction::History {
                id: t.id,
                ends: [t.start, t.end],
            });
        }
    });
    // Last: the longest cell, which a narrow window cuts (the buttons stay in reach).
    ui.label(&t.words);
    ui.end_row();
    action
}

/// What happened at [`fate_frame`], for its button's hover.
fn fate_words(t: &TrackLife) -> &'static str {
    match t.fate {
        TrackFate::Mirror | TrackFate::Window | TrackFate::Neither => "it was confirmed",
        TrackFate::Tentative => "it was last seen",
        TrackFate::DroppedUnconfirmed { .. } | TrackFate::DroppedDiverged { .. } => {
            "it was dropped"
        }
        TrackFate::Merged { .. } => "it was merged",
        TrackFate::DroppedBehindMirror { .. } => "the run ended (it was dropped after)",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{TrackLife, TracksReport};

    fn line(id: usize, fate: TrackFate, states: &[(usize, bool)]) -> TrackLife {
        let state = |&(frame, gone): &(usize, bool)| crate::pipeline::StateRecord {
            frame,
            alpha: 0.0,
            rho: 2.0,
            covariance: [[1e-4, 0.0], [0.0, 1e-4]],
            start: [2.0, -0.5],
            end: [2.0, 0.5],
            observations: 1,
            confirmed: false,
            gone,
        };
        TrackLife {
            id,
            fate,
            words: String::new(),
            start: [2.0, -0.5],
            end: [2.0, 0.5],
            alpha: 0.0,
            rho: 2.0,
            covariance: [[1e-4, 0.0], [0.0, 1e-4]],
            observations: 1,
            first_frame: states[0].0,
            last_frame: 12,
            confirmed_frame: Some(7),
            evidence: None,
            end_of_run: Vec::new(),
            states: states.iter().map(state).collect(),
        }
    }

    #[test]
    fn a_line_stands_from_its_first_state_until_the_frame_it_went() {
        let dropped = line(
            0,
            TrackFate::DroppedUnconfirmed { frame: 40 },
            &[(10, false), (40, true)],
        );
        assert!(!stands_at(&dropped, 9));
        assert!(stands_at(&dropped, 10) && stands_at(&dropped, 39));
        assert!(!stands_at(&dropped, 40));
        let kept = line(1, TrackFate::Mirror, &[(5, false), (8, false)]);
        assert!(stands_at(&kept, 5) && stands_at(&kept, 10_000));
        assert_eq!(fate_frame(&dropped), 40);
        assert_eq!(fate_frame(&kept), 7, "confirmed at 7");
        let tentative = line(2, TrackFate::Tentative, &[(5, false)]);
        assert_eq!(fate_frame(&tentative), 12, "last seen at 12");
    }

    #[test]
    fn the_rows_are_ordered_by_the_column_chosen_ties_by_id() {
        let with = |id, fate, observations, first: usize, ends: [[f64; 2]; 2]| TrackLife {
            observations,
            start: ends[0],
            end: ends[1],
            ..line(id, fate, &[(first, false)])
        };
        let dropped = TrackFate::DroppedUnconfirmed { frame: 40 };
        let tracks = vec![
            // 0.5 m, 3 observations, from frame 30.
            with(0, dropped, 3, 30, [[0.0, 0.0], [0.3, 0.4]]),
            // 2 m, 9 observations, from frame 10.
            with(1, TrackFate::Mirror, 9, 10, [[1.0, 1.0], [1.0, 3.0]]),
            // A point, 1 observation, from frame 20.
            with(
                2,
                TrackFate::Merged { frame: 25, into: 1 },
                1,
                20,
                [[5.0, 5.0]; 2],
            ),
            // 5 m (3-4-5), 3 observations, from frame 5.
            with(3, TrackFate::Tentative, 3, 5, [[0.0, 0.0], [3.0, 4.0]]),
        ];
        let ids = |order| -> Vec<usize> { ordered(&tracks, order).iter().map(|t| t.id).collect() };
        assert_eq!(ids(TracksOrder::Line), [0, 1, 2, 3]);
        assert_eq!(ids(TracksOrder::Fate), [1, 3, 0, 2]);
        // 3 and 3 tie: by id.
        assert_eq!(ids(TracksOrder::Observations), [1, 0, 3, 2]);
        assert_eq!(ids(TracksOrder::Length), [3, 1, 0, 2]);
        assert_eq!(ids(TracksOrder::Frames), [3, 1, 2, 0]);
        assert_eq!(length(&tracks[3]), 5.0);
    }

    #[test]
    fn the_count_line_names_each_fate_once() {
        let report = |tracks| TracksReport {
            recording: "r".into(),
            detector: "fused".into(),
            frames: 50,
            min_observations: 3,
            tracks,
        };
        let some = report(vec![
            line(0, TrackFate::Mirror, &[(0, false)]),
            line(
                1,
                TrackFate::DroppedUnconfirmed { frame: 40 },
                &[(1, false)],
            ),
            line(2, TrackFate::Mirror, &[(2, false)]),
            line(3, TrackFate::Merged { frame: 9, into: 0 }, &[(3, false)]),
        ]);
        assert_eq!(
            some.summary(),
            "4 lines tracked: mirror 2, dropped unconfirmed 1, merged 1"
        );
        assert_eq!(report(Vec::new()).summary(), "no line tracked");
    }
}
