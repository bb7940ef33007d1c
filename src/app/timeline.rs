//! The timeline: frame slider (marked where the run changed something and
//! where the user bookmarked), steps of 1 and 10, play/pause at a chosen
//! speed, keyboard shortcuts, frame number and time.

use egui::{Key, Modifiers};

use super::timeline_marks::{self, Rail, TimelineMark};

/// Playback speeds offered, times real time.
pub const SPEEDS: [f64; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];

/// Timeline state.
#[derive(Debug, Clone, PartialEq)]
pub struct Timeline {
    /// Current frame index.
    pub frame: usize,
    /// Whether playback runs.
    pub playing: bool,
    /// Playback speed, times real time.
    pub speed: f64,
    /// Recording time reached by playback, seconds since the first frame.
    play_time: f64,
    /// The wall time playback last advanced at (egui's input time, seconds)
    /// and the frame it left shown; none while paused. Playing starts from
    /// the frame shown, and a frame the user moved to while it played
    /// (a bookmark, a key) is played on from, not snapped back from.
    played_at: Option<(f64, usize)>,
    /// The frame of the timeline mark a press began on, held until the
    /// button is released (or the press becomes a drag).
    pressed_mark: Option<usize>,
}

impl Default for Timeline {
    fn default() -> Self {
        Self {
            frame: 0,
            playing: false,
            speed: 1.0,
            play_time: 0.0,
            played_at: None,
            pressed_mark: None,
        }
    }
}

/// The most wall time one step of playback counts, seconds: after a stall
/// (a suspended laptop, a blocked window) playback goes on from where it was
/// instead of jumping ahead.
const MAX_PLAY_STEP_S: f64 = 1.0;

impl Timeline {
    /// Moves by `delta` frames, clamped to `0..len`.
    pub fn step(&mut self, delta: i64, len: usize) {
        let last = len.saturating_sub(1) as i64;
        self.frame = (self.frame as i64 + delta).clamp(0, last.max(0)) as usize;
    }

    /// Handles the keyboard: Left/Right step 1, Shift+Left/Right or PageUp/PageDown
    /// step 10, Space plays or pauses, Home/End jump to the ends. Keys are left
    /// alone while a text field has the focus.
    pub fn handle_keys(&mut self, ctx: &egui::Context, len: usize) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let mut steps: Vec<i64> = Vec::new();
        ctx.input_mut(|i| {
            if i.consume_key(Modifiers::SHIFT, Key::ArrowRight)
                || i.consume_key(Modifiers::NONE, Key::PageDown)
            {
                steps.push(10);
            }
            if i.consume_key(Modifiers::SHIFT, Key::ArrowLeft)
                || i.consume_key(Modifiers::NONE, Key::PageUp)
            {
                steps.push(-10);
            }
            if i.consume_key(Modifiers::NONE, Key::ArrowRight) {
                steps.push(1);
            }
            if i.consume_key(Modifiers::NONE, Key::ArrowLeft) {
                steps.push(-1);
            }
            if i.consume_key(Modifiers::NONE, Key::Home) {
                steps.push(i64::MIN / 2);
            }
            if i.consume_key(Modifiers::NONE, Key::End) {
                steps.push(i64::MAX / 2);
            }
            if i.consume_key(Modifiers::NONE, Key::Space) {
                self.playing = !self.playing;
            }
        });
        for s in steps {
            self.playing = false;
            self.step(s, len);
        }
    }

    /// Goes to the next mark of `marks` (in frame order) after the current
    /// frame, or (`forward` false) the previous one before it; nowhere past
    /// the first or last.
    pub fn step_to_mark(&mut self, marks: &[TimelineMark], forward: bool) {
        let now = self.frame;
        let to = if forward {
            marks.iter().find(|m| m.frame > now)
        } else {
            marks.iter().rev().find(|m| m.frame < now)
        };
        if let Some(m) = to {
            self.frame = m.frame;
            self.playing = false;
        }
    }

    /// Handles "[" and "]": the previous and next mark of `marks` (not while
    /// a text field has the focus).
    fn handle_mark_keys(&mut self, ctx: &egui::Context, marks: &[TimelineMark]) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (back, on) = ctx.input_mut(|i| {
            (
                i.consume_key(Modifiers::NONE, Key::OpenBracket),
                i.consume_key(Modifiers::NONE, Key::CloseBracket),
            )
        });
        if back {
            self.step_to_mark(marks, false);
        }
        if on {
            self.step_to_mark(marks, true);
        }
    }

    /// Advances playback to wall time `now` (seconds, egui's input time);
    /// `times` are the frames' seconds since the first frame (sorted).
    /// Returns, while it plays, the wall time until the next frame is due,
    /// seconds: the window need not be drawn again before then (a 10 Hz
    /// recording played at 1x is drawn 10 times a second, not at the
    /// display's rate).
    pub fn advance(&mut self, now: f64, times: &[f64]) -> Option<f64> {
        let last = self.played_at.take();
        if !self.playing || times.is_empty() {
            return None;
        }
        let last_frame = times.len() - 1;
        let dt = match last {
            Some((t, frame)) if frame == self.frame => (now - t).clamp(0.0, MAX_PLAY_STEP_S),
            // Moved by the user while it plays: on from the frame shown.
            Some(_) => {
                self.play_time = times[self.frame.min(last_frame)];
                0.0
            }
            // Just started: from the frame shown, or from the first when the
            // last is shown (played to the end, it plays again).
            None => {
                if self.frame >= last_frame {
                    self.frame = 0;
                }
                self.play_time = times[self.frame];
                0.0
            }
        };
        let current = times[self.frame.min(last_frame)];
        self.play_time = self.play_time.max(current) + dt * self.speed;
        let next = times
            .partition_point(|&t| t <= self.play_time)
            .saturating_sub(1);
        self.frame = next.max(self.frame);
        let Some(t) = times.get(self.frame + 1) else {
            self.playing = false;
            return None;
        };
        self.played_at = Some((now, self.frame));
        Some(((t - self.play_time) / self.speed).max(0.0))
    }

    /// The timeline bar, its rail marked with `marks`.
    pub fn ui(&mut self, ui: &mut egui::Ui, len: usize, time_s: f64, marks: &[TimelineMark]) {
        self.handle_mark_keys(ui.ctx(), marks);
        ui.horizontal(|ui| {
            let last = len.saturating_sub(1);
            for (label, delta, tip) in [
                ("|<", i64::MIN / 2, "First frame (Home)"),
                ("-10", -10, "Back 10 frames (Shift+Left, PageUp)"),
                ("-1", -1, "Previous frame (Left)"),
            ] {
                if ui.button(label).on_hover_text(tip).clicked() {
                    self.playing = false;
                    self.step(delta, len);
                }
            }
            let play_label = if self.playing { "Pause" } else { "Play" };
            if ui
                .button(play_label)
                .on_hover_text("Play or pause (Space)")
                .clicked()
            {
                self.playing = !self.playing;
            }
            for (label, delta, tip) in [
                ("+1", 1, "Next frame (Right)"),
                ("+10", 10, "Forward 10 frames (Shift+Right, PageDown)"),
                (">|", i64::MAX / 2, "Last frame (End)"),
            ] {
                if ui.button(label).on_hover_text(tip).clicked() {
                    self.playing = false;
                    self.step(delta, len);
                }
            }
            egui::ComboBox::from_id_salt("speed")
                .selected_text(format!("{}x", self.speed))
                .width(60.0)
                .show_ui(ui, |ui| {
                    for s in SPEEDS {
                        ui.selectable_value(&mut self.speed, s, format!("{s}x"));
                    }
                })
                .response
                .on_hover_text("Playback speed, times real time");
            ui.label(format!(
                "frame {} / {}   t = {:.3} s",
                self.frame, last, time_s
            ));
            // The mark of this frame, in words (a screen reader gets the
            // rail's marks one by one with "[" and "]" this way).
            if let Some(m) = marks.iter().find(|m| m.frame == self.frame) {
                ui.add(egui::Label::new(format!("marked: {}", m.words.join("; "))).truncate());
            }
        });
        ui.spacing_mut().slider_width = ui.available_width() - 120.0;
        let rail_width = ui.spacing().slider_width;
        // The slider's thickness (egui's `SliderCore::desired_size`), which
        // sets its handle's radius and so where each frame lies on it.
        let thickness = ui
            .text_style_height(&egui::TextStyle::Body)
            .max(ui.spacing().interact_size.y);
        let mut f = self.frame;
        let slider = egui::Slider::new(&mut f, 0..=len.saturating_sub(1)).text("frame");
        let response = ui.add_enabled(len > 0, slider);
        let rail = Rail {
            left: response.rect.left(),
            width: rail_width,
            thickness,
        };
        timeline_marks::paint(ui.painter(), &rail, response.rect.center().y, len, marks);
        let near = |x: f32| rail.near(marks, len, x);

        let hovered = response.hover_pos().and_then(|p| near(p.x));
        // A press on a mark, before any drag, goes to the mark's frame rather
        // than to the frame a pixel off it. egui sets the handle where the
        // pointer is at every frame the button is down, the release's too,
        // so the mark pressed is kept until then; a drag lets it go.
        let (still, origin) =
            ui.input(|i| (!i.pointer.is_decidedly_dragging(), i.pointer.press_origin()));
        let down = response.is_pointer_button_down_on();
        if !still {
            self.pressed_mark = None;
        } else if down && self.pressed_mark.is_none() {
            self.pressed_mark = origin.and_then(|p| near(p.x)).map(|m| m.frame);
        }
        let snap = self
            .pressed_mark
            .filter(|_| down || response.drag_stopped());
        if !down {
            self.pressed_mark = None;
        }
        let response = match hovered {
            Some(m) => response.on_hover_ui(|ui| {
                ui.label(format!("frame {}:", m.frame));
                for w in &m.words {
                    ui.label(w);
                }
                ui.weak("click: go there");
            }),
            None => response.on_hover_text(
                "Drag to scrub through the frames; the marks are the run's changes and your bookmarks",
            ),
        };
        if response.changed() {
            self.frame = f;
            self.playing = false;
        }
        if let Some(f) = snap {
            self.frame = f;
            self.playing = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_clamp_to_the_recording() {
        let mut t = Timeline::default();
        t.step(-1, 10);
        assert_eq!(t.frame, 0);
        t.step(10, 10);
        assert_eq!(t.frame, 9);
        t.step(-3, 10);
        assert_eq!(t.frame, 6);
        t.step(5, 0);
        assert_eq!(t.frame, 0);
    }

    /// `frames` frames 0.1 s apart, and a timeline playing them at `speed`.
    fn playing(frames: usize, speed: f64) -> (Vec<f64>, Timeline) {
        let times = (0..frames).map(|i| i as f64 * 0.1).collect();
        let t = Timeline {
            playing: true,
            speed,
            ..Default::default()
        };
        (times, t)
    }

    #[test]
    fn brackets_step_from_mark_to_mark_and_stop_at_the_ends() {
        let mark = |frame: usize| TimelineMark {
            frame,
            color: egui::Color32::WHITE,
            rank: 0,
            words: vec![format!("mark at {frame}")],
        };
        let marks = [mark(5), mark(12), mark(40)];
        let mut t = Timeline {
            frame: 12,
            playing: true,
            ..Default::default()
        };
        t.step_to_mark(&marks, true);
        assert_eq!((t.frame, t.playing), (40, false));
        t.step_to_mark(&marks, true);
        assert_eq!(t.frame, 40, "no mark after the last");
        t.frame = 13;
        t.step_to_mark(&marks, false);
        assert_eq!(t.frame, 12);
        t.step_to_mark(&marks, false);
        assert_eq!(t.frame, 5);
        t.step_to_mark(&marks, false);
        assert_eq!(t.frame, 5, "no mark before the first");
        t.step_to_mark(&[], true);
        assert_eq!(t.frame, 5);
    }

    #[test]
    fn playback_follows_recording_time() {
        let (times, mut t) = playing(20, 2.0);
        // The first step starts the clock: nothing has played yet, and the
        // next frame, 0.1 s of recording on, is due in 0.05 s at 2x.
        assert_eq!(t.advance(3.0, &times), Some(0.05));
        assert_eq!(t.frame, 0);
        // 0.25 s later: 0.5 s of recording, frame 5; frame 6 in 0.05 s.
        let wait = t.advance(3.25, &times).expect("still playing");
        assert_eq!(t.frame, 5);
        assert!((wait - 0.05).abs() < 1e-9, "{wait}");
        // A stall of 10 s counts as one second: 2 s of recording, to the
        // last frame (1.9 s), where playback stops.
        assert_eq!(t.advance(13.25, &times), None);
        assert_eq!(t.frame, 19);
        assert!(!t.playing, "stops at the end");
    }

    #[test]
    fn a_stall_counts_as_a_second_and_a_pause_stops_the_clock() {
        let (times, mut t) = playing(100, 1.0);
        t.advance(0.0, &times);
        t.advance(30.0, &times); // 30 s without a frame: one second plays
        assert_eq!(t.frame, 10);
        t.playing = false;
        assert_eq!(t.advance(31.0, &times), None);
        // Paused for 60 s, then played: from frame 10, not 60 s on.
        t.playing = true;
        t.advance(91.0, &times);
        assert_eq!(t.frame, 10);
        t.advance(91.35, &times);
        assert_eq!(t.frame, 13);
    }

    #[test]
    fn playback_goes_on_from_the_frame_the_user_moved_to() {
        let (times, mut t) = playing(100, 1.0);
        t.advance(0.0, &times);
        t.advance(0.55, &times);
        assert_eq!(t.frame, 5);
        // Paused (Space), back to the first frame (Home), played again (Space):
        // from frame 0, not from where playback had got to.
        t.playing = false;
        t.advance(0.6, &times);
        t.frame = 0;
        t.playing = true;
        t.advance(0.7, &times);
        assert_eq!(t.frame, 0);
        t.advance(0.95, &times);
        assert_eq!(t.frame, 2);
        // A bookmark clicked while it plays: on from there.
        t.frame = 40;
        t.advance(1.0, &times);
        assert_eq!(t.frame, 40);
        t.advance(1.2, &times);
        assert_eq!(t.frame, 42);
        t.frame = 20;
        t.advance(1.3, &times);
        assert_eq!(t.frame, 20, "snapped back to where it had played to");
        // Played to the end, it stops; played again, it starts over.
        t.frame = 99;
        assert_eq!(t.advance(1.4, &times), None);
        assert!(!t.playing);
        t.playing = true;
        assert!(t.advance(1.5, &times).is_some());
        assert_eq!(t.frame, 0);
        assert!(t.playing);
    }
}
