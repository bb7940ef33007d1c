//! Undo and redo of the parameter panel's edits: a user who moved three
//! sliders and made the detection worse takes the moves back one at a time
//! (buttons, Ctrl+Z and Ctrl+Shift+Z), each rerunning the recording.
//!
//! An edit is kept as the parameters it changed, by name, with their values
//! before and after; undoing it sets those back and leaves every other
//! parameter as it is now. Parameters also change from outside the panel
//! (a recording opened with its own laser calibration, a file dropped on the
//! window), and undoing a slider's move must not undo those.

use crate::pipeline::{Params, params_diff};

/// Moves of the same parameters this close together (seconds) are one edit:
/// a slider dragged changes its value on every frame of the drag.
const SAME_GESTURE_S: f64 = 0.5;

/// How many edits are kept to undo.
const KEPT: usize = 100;

/// One edit: the parameters it changed, with all of them before and after.
#[derive(Debug, Clone)]
struct ParamEdit {
    /// The dotted names of the parameters it changed (`zhu.intensity_threshold`).
    names: Vec<String>,
    /// The parameters before it.
    before: Params,
    /// The parameters after it.
    after: Params,
    /// When it was last extended (the input's time, seconds).
    at: f64,
}

impl ParamEdit {
    /// In words, for a button's tooltip: `zhu.intensity_threshold 250.0 -> 240.0`.
    fn words(&self, undo: bool) -> String {
        let (from, to) = if undo {
            (&self.after, &self.before)
        } else {
            (&self.before, &self.after)
        };
        params_diff(from, to)
            .iter()
            .map(|c| format!("{} {} -> {}", c.name, c.a, c.b))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The edits to undo and to redo.
#[derive(Debug, Clone, Default)]
pub struct ParamHistory {
    undo: Vec<ParamEdit>,
    redo: Vec<ParamEdit>,
}

impl ParamHistory {
    /// Keeps the edit from `before` to `after` made at time `now` (seconds);
    /// nothing when no parameter changed. A further move of the same
    /// parameters within `SAME_GESTURE_S` (0.5 s) of the last extends that edit.
    /// A new edit drops what there was to redo.
    pub fn record(&mut self, before: &Params, after: &Params, now: f64) {
        let names: Vec<String> = params_diff(before, after)
            .into_iter()
            .map(|c| c.name)
            .collect();
        if names.is_empty() {
            return;
        }
        self.redo.clear();
        if let Some(last) = self.undo.last_mut()
            && last.names == names
            && now - last.at < SAME_GESTURE_S
        {
            last.after = after.clone();
            last.at = now;
            return;
        }
        self.undo.push(ParamEdit {
            names,
            before: before.clone(),
            after: after.clone(),
            at: now,
        });
        if self.undo.len() > KEPT {
            self.undo.remove(0);
        }
    }

    /// Whether there is an edit to undo.
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is an edit to redo.
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Undoes the last edit in `params` (its parameters back as they were
    /// before it, the rest as they are); false when there is none.
    pub fn undo(&mut self, params: &mut Params) -> bool {
        let Some(edit) = self.undo.pop() else {
            return false;
        };
        *params = set_as_in(params, &edit.names, &edit.before);
        self.redo.push(edit);
        true
    }

    /// Redoes the last edit undone; false when there is none.
    pub fn redo(&mut self, params: &mut Params) -> bool {
        let Some(edit) = self.redo.pop() else {
            return false;
        };
        *params = set_as_in(params, &edit.names, &edit.after);
        self.undo.push(edit);
        true
    }

    /// The "Undo" and "Redo" buttons, and Ctrl+Z / Ctrl+Shift+Z (Cmd on a
    /// Mac) while no text field takes the keys; true when `params` changed.
    pub fn ui(&mut self, ui: &mut egui::Ui, params: &mut Params) -> bool {
        let ctx = ui.ctx().clone();
        // A text field undoes its own typing; a slider just dragged keeps
        // the focus, and Ctrl+Z right after the drag must take it back.
        let keys = !ctx.text_edit_focused();
        let shift_cmd = egui::Modifiers::COMMAND | egui::Modifiers::SHIFT;
        let key = |m: egui::Modifiers| keys && ctx.input_mut(|i| i.consume_key(m, egui::Key::Z));
        // Shift first: consume_key matches Ctrl+Z also when Shift is down.
        let (mut redo, mut undo) = (key(shift_cmd), key(egui::Modifiers::COMMAND));
        ui.horizontal(|ui| {
            // The tooltips name the edit, worked out only while one shows
            // (each compares two parameter sets by their file's form).
            let (last_undo, last_redo) = (self.undo.last(), self.redo.last());
            undo |= ui
                .add_enabled(last_undo.is_some(), egui::Button::new("Undo"))
                .on_hover_ui(|ui| {
                    let words = last_undo.map(|e| e.words(true)).unwrap_or_default();
                    ui.label(format!("Ctrl+Z: {words}"));
                })
                .on_disabled_hover_text("no parameter edit to undo")
                .clicked();
            redo |= ui
                .add_enabled(last_redo.is_some(), egui::Button::new("Redo"))
                .on_hover_ui(|ui| {
                    let words = last_redo.map(|e| e.words(false)).unwrap_or_default();
                    ui.label(format!("Ctrl+Shift+Z: {words}"));
                })
                .on_disabled_hover_text("no undone edit to redo")
                .clicked();
        });
        (undo && self.undo(params)) || (redo && self.redo(params))
    }
}

/// `params` with each of `names` set as in `from`.
fn set_as_in(params: &Params, names: &[String], from: &Params) -> Params {
    names.iter().fold(params.clone(), |p, name| {
        p.with_value_of(name, from).unwrap_or(p)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn threshold(t: f32) -> Params {
        let mut p = Params::default();
        p.zhu.intensity_threshold = t;
        p
    }

    #[test]
    fn a_drag_is_one_edit_and_undo_takes_back_only_what_it_changed() {
        let mut h = ParamHistory::default();
        // A drag 250 -> 245 -> 240 over 0.2 s, then the gap jump 1.5 -> 2.5 a second later.
        h.record(&threshold(250.0), &threshold(245.0), 10.0);
        h.record(&threshold(245.0), &threshold(240.0), 10.2);
        let mut jumped = threshold(240.0);
        jumped.yang_wang.gap_jump_m = 2.5;
        h.record(&threshold(240.0), &jumped, 11.2);
        // Meanwhile a recording with its own calibration opened: not an edit.
        let mut p = jumped.clone();
        p.laser.mount_yaw_deg = 1.5;
        assert!(h.undo(&mut p));
        assert_eq!(p.yang_wang.gap_jump_m, 1.5);
        assert_eq!(p.zhu.intensity_threshold, 240.0);
        assert!(h.undo(&mut p));
        // The whole drag at once, back to where it began.
        assert_eq!(p.zhu.intensity_threshold, 250.0);
        assert_eq!(
            p.laser.mount_yaw_deg, 1.5,
            "the calibration is not the panel's edit"
        );
        assert!(!h.undo(&mut p), "nothing more to undo");
        assert!(h.redo(&mut p));
        assert_eq!(p.zhu.intensity_threshold, 240.0);
        assert_eq!(p.yang_wang.gap_jump_m, 1.5);
        // A new edit drops the redo of the gap jump.
        let mut q = p.clone();
        q.zhu.k_min = -1.2;
        h.record(&p, &q, 20.0);
        assert!(!h.can_redo());
        assert!(!h.redo(&mut q));
    }

    #[test]
    fn the_same_slider_moved_again_later_is_another_edit() {
        let mut h = ParamHistory::default();
        h.record(&threshold(250.0), &threshold(240.0), 0.0);
        h.record(&threshold(240.0), &threshold(230.0), 0.0 + SAME_GESTURE_S);
        // And a change that changes nothing is none.
        h.record(&threshold(230.0), &threshold(230.0), 5.0);
        let mut p = threshold(230.0);
        assert!(h.undo(&mut p));
        assert_eq!(p.zhu.intensity_threshold, 240.0);
        assert_eq!(
            h.undo.last().map(|e| e.words(true)).as_deref(),
            Some("zhu.intensity_threshold 240.0 -> 250.0")
        );
        assert!(h.undo(&mut p));
        assert_eq!(p.zhu.intensity_threshold, 250.0);
    }
}
