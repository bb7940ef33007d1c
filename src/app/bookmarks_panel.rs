//! Bookmarks and "next change": frames marked with a note, listed to jump
//! back to; and stepping to the next (or previous) frame where something
//! changed (a mirror appears or is confirmed, a tracked line is dropped or
//! merged, a gap is rejected, the two papers' detectors disagree).

use crate::pipeline::{FrameEvent, next_event};

/// A marked frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Bookmark {
    /// The frame.
    pub frame: usize,
    /// What the user wrote.
    pub note: String,
}

/// The panel's state.
#[derive(Debug, Clone, Default)]
pub struct BookmarksPanel {
    /// Marks, in frame order.
    pub marks: Vec<Bookmark>,
    /// The note field.
    pub note: String,
}

impl BookmarksPanel {
    /// Marks `frame` with `note` (replacing an earlier mark of the same frame).
    pub fn mark(&mut self, frame: usize, note: &str) {
        self.marks.retain(|m| m.frame != frame);
        self.marks.push(Bookmark {
            frame,
            note: note.trim().to_string(),
        });
        self.marks.sort_by_key(|m| m.frame);
    }

    /// The controls; returns the frame to jump to, if one was asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui, frame: usize, events: &[FrameEvent]) -> Option<usize> {
        let mut jump = None;
        ui.horizontal(|ui| {
            let back = next_event(events, frame, false);
            let next = next_event(events, frame, true);
            if ui
                .add_enabled(back.is_some(), egui::Button::new("< change"))
                .on_hover_text(
                    back.map_or("nothing changed before this frame".into(), |e| {
                        format!("frame {}: {}", e.frame, e.describe())
                    }),
                )
                .clicked()
            {
                jump = back.map(|e| e.frame);
            }
            if ui
                .add_enabled(next.is_some(), egui::Button::new("change >"))
                .on_hover_text(next.map_or("nothing changes after this frame".into(), |e| {
                    format!("frame {}: {}", e.frame, e.describe())
                }))
                .clicked()
            {
                jump = next.map(|e| e.frame);
            }
        });
        let here: Vec<String> = events
            .iter()
            .filter(|e| e.frame == frame)
            .map(|e| e.describe())
            .collect();
        if !here.is_empty() {
            ui.label(format!("here: {}", here.join("; ")));
        }
        ui.horizontal(|ui| {
            ui.add(
                egui::TextEdit::singleline(&mut self.note)
                    .hint_text("note")
                    .desired_width(120.0),
            );
            if ui
                .button("Bookmark this frame")
                .on_hover_text("Mark the current frame with the note")
                .clicked()
            {
                let note = std::mem::take(&mut self.note);
                self.mark(frame, &note);
            }
        });
        let mut remove = None;
        for (k, m) in self.marks.iter().enumerate() {
            ui.horizontal(|ui| {
                let label = if m.note.is_empty() {
                    format!("frame {}", m.frame)
                } else {
                    format!("frame {}: {}", m.frame, m.note)
                };
                if ui.link(label).on_hover_text("Jump to this frame").clicked() {
                    jump = Some(m.frame);
                }
                if ui
                    .small_button("remove")
                    .on_hover_text("Remove the bookmark")
                    .clicked()
                {
                    remove = Some(k);
                }
            });
        }
        if let Some(k) = remove {
            self.marks.remove(k);
        }
        jump
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_stay_in_frame_order_one_per_frame() {
        let mut b = BookmarksPanel::default();
        b.mark(30, " door ");
        b.mark(5, "mirror");
        b.mark(30, "door, again");
        assert_eq!(
            b.marks,
            vec![
                Bookmark {
                    frame: 5,
                    note: "mirror".into()
                },
                Bookmark {
                    frame: 30,
                    note: "door, again".into()
                }
            ]
        );
    }
}
