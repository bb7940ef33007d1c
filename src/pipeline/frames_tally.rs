//! What the two papers' per-frame steps made of a run of frames, counted:
//! Zhu et al.'s detection points and segments (Sec. IV), Yang & Wang's gaps
//! by verdict (Sec. III-B) and every jump out over d by what became of it
//! (Sec. III-A, Eq. 3-5, with the edge check's faults), and, after a
//! whole-recording run, the observations the frames gave the map. A user
//! whose mirror went unseen for a stretch of frames reads here which
//! condition failed most; `explain --frames` prints it, a line per frame
//! and the sum.

use serde::Serialize;

use super::FrameData;
use crate::detect::yang_wang::{EdgeFault, JumpOutFate, NoGap};
use crate::words::plural;

/// Jumps out over d by what became of them.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct JumpOutTally {
    /// Opened a gap whose restored points were checked.
    pub gap: usize,
    /// Opened a gap, but a return beside its edges lay off the line through them.
    pub edges_off_the_line: usize,
    /// Opened a gap, but no beam beside an edge returned.
    pub no_return_beside: usize,
    /// Opened a gap whose edges are one point.
    pub edges_meet: usize,
    /// No beam came back within d before the sweep ended.
    pub nothing_comes_back: usize,
    /// The ranges came back gradually, with no jump back (Eq. 4).
    pub no_jump_back: usize,
    /// Came back with too few beams between (`min_gap_beams`).
    pub too_few_beams: usize,
    /// Came back over half a turn on.
    pub over_half_a_turn: usize,
}

/// What the per-frame steps made of some frames.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct FramesTally {
    /// Frames counted.
    pub frames: usize,
    /// Frames with a Zhu detection point (a beam above the threshold).
    pub zhu_frames: usize,
    /// Zhu detection points.
    pub zhu_points: usize,
    /// Of those, the ones that gave a mirror segment.
    pub zhu_segments: usize,
    /// Yang & Wang gaps taken for a mirror (likelihood >= l).
    pub gaps_mirror: usize,
    /// Yang & Wang gaps rejected (likelihood < l).
    pub gaps_rejected: usize,
    /// The rejected gap of highest likelihood, `(frame, likelihood)`: the
    /// closest call, and how far `l` would have to come down to take it
    /// (said to 3 decimals: a gap just under 0.5 must not read as 0.50).
    pub closest_rejected: Option<(usize, f64)>,
    /// Jumps out over d.
    pub jump_outs: JumpOutTally,
    /// With a whole-recording run: the observations the frames gave the
    /// map (each frame's outcomes); `None` without one.
    pub observations: Option<usize>,
}

impl JumpOutTally {
    /// The jumps out of one frame.
    pub fn of(data: &FrameData) -> Self {
        let mut t = JumpOutTally::default();
        for o in &data.jump_outs {
            let slot = match o.fate {
                JumpOutFate::Gap { .. } => &mut t.gap,
                JumpOutFate::EdgesOffTheLine { fault, .. } => match fault {
                    EdgeFault::Off { .. } => &mut t.edges_off_the_line,
                    EdgeFault::NoReturnBeside { .. } => &mut t.no_return_beside,
                    EdgeFault::EdgesMeet => &mut t.edges_meet,
                },
                JumpOutFate::NoGap(why) => match why {
                    NoGap::NothingComesBack => &mut t.nothing_comes_back,
                    NoGap::NoJumpBack { .. } => &mut t.no_jump_back,
                    NoGap::TooFewBeams { .. } => &mut t.too_few_beams,
                    NoGap::OverHalfATurn { .. } => &mut t.over_half_a_turn,
                },
            };
            *slot += 1;
        }
        t
    }

    /// All of them.
    pub fn total(&self) -> usize {
        self.named().iter().map(|(n, _)| n).sum()
    }

    /// Each count with its name, in the order of the gap search.
    fn named(&self) -> [(usize, &'static str); 8] {
        [
            (self.gap, "opened a gap"),
            (self.edges_off_the_line, "edges off the line"),
            (self.no_return_beside, "no return beside an edge"),
            (self.edges_meet, "edges meet"),
            (self.nothing_comes_back, "nothing comes back"),
            (self.no_jump_back, "no jump back"),
            (self.too_few_beams, "too few beams"),
            (self.over_half_a_turn, "over half a turn"),
        ]
    }

    /// The counts that are not 0: `3 opened a gap, 12 no jump back`.
    pub fn words(&self) -> String {
        let said: Vec<String> = self
            .named()
            .iter()
            .filter(|(n, _)| *n > 0)
            .map(|(n, what)| format!("{n} {what}"))
            .collect();
        if said.is_empty() {
            "none".into()
        } else {
            said.join(", ")
        }
    }

    fn add(&mut self, o: &Self) {
        self.gap += o.gap;
        self.edges_off_the_line += o.edges_off_the_line;
        self.no_return_beside += o.no_return_beside;
        self.edges_meet += o.edges_meet;
        self.nothing_comes_back += o.nothing_comes_back;
        self.no_jump_back += o.no_jump_back;
        self.too_few_beams += o.too_few_beams;
        self.over_half_a_turn += o.over_half_a_turn;
    }
}

impl FramesTally {
    /// One frame's, with the observations the run took from it (if it ran).
    pub fn of(data: &FrameData, observations: Option<usize>) -> Self {
        let segments = data.zhu.iter().filter(|d| d.segment.is_some()).count();
        let mirrors = data.yang_wang.iter().filter(|c| c.is_mirror).count();
        let closest = data
            .yang_wang
            .iter()
            .filter(|c| !c.is_mirror)
            .map(|c| c.likelihood)
            .max_by(f64::total_cmp);
        FramesTally {
            frames: 1,
            zhu_frames: usize::from(!data.zhu.is_empty()),
            zhu_points: data.zhu.len(),
            zhu_segments: segments,
            gaps_mirror: mirrors,
            gaps_rejected: data.yang_wang.len() - mirrors,
            closest_rejected: closest.map(|l| (data.frame, l)),
            jump_outs: JumpOutTally::of(data),
            observations,
        }
    }

    /// Adds `o`'s counts.
    pub fn add(&mut self, o: &Self) {
        self.frames += o.frames;
        self.zhu_frames += o.zhu_frames;
        self.zhu_points += o.zhu_points;
        self.zhu_segments += o.zhu_segments;
        self.gaps_mirror += o.gaps_mirror;
        self.gaps_rejected += o.gaps_rejected;
        // The first frame keeps a tie.
        self.closest_rejected = match (self.closest_rejected, o.closest_rejected) {
            (Some(a), Some(b)) if b.1 > a.1 => Some(b),
            (a, b) => a.or(b),
        };
        self.jump_outs.add(&o.jump_outs);
        self.observations = match (self.observations, o.observations) {
            (Some(a), Some(b)) => Some(a + b),
            (a, b) => a.or(b),
        };
    }

    /// A frame's tally in a line: `Zhu 1 point, 1 segment; Yang & Wang 1
    /// gap (1 mirror); jumps out: 1 opened a gap, 2 no jump back; 2
    /// observations`.
    pub fn frame_line(&self) -> String {
        let zhu = match (self.zhu_points, self.zhu_segments) {
            (0, _) => "Zhu no detection point".to_string(),
            (p, s) => format!("Zhu {p} point{}, {s} segment{}", plural(p), plural(s)),
        };
        let yw = match (self.gaps_mirror, self.gaps_rejected) {
            (0, 0) => "Yang & Wang no gap".to_string(),
            (m, r) => format!(
                "Yang & Wang {} gap{} ({m} mirror{}, {r} rejected{})",
                m + r,
                plural(m + r),
                plural(m),
                match self.closest_rejected {
                    Some((_, l)) if r == 1 => format!(" at likelihood {l:.3}"),
                    Some((_, l)) => format!(", the likeliest at {l:.3}"),
                    None => String::new(),
                }
            ),
        };
        let mut line = format!("{zhu}; {yw}; jumps out: {}", self.jump_outs.words());
        if let Some(n) = self.observations {
            line.push_str(&format!("; {n} observation{}", plural(n)));
        }
        line
    }

    /// The sum in words, a line per detector (and the run's, if it ran);
    /// `l` is Yang & Wang's `min_likelihood`.
    pub fn words(&self, l: f64) -> Vec<String> {
        let mut lines = vec![
            format!(
                "Zhu et al.: detection points on {} of the {} frames: {} point{}, {} segment{}",
                self.zhu_frames,
                self.frames,
                self.zhu_points,
                plural(self.zhu_points),
                self.zhu_segments,
                plural(self.zhu_segments)
            ),
            format!(
                "Yang & Wang gaps: {} mirror{}, {} rejected{}",
                self.gaps_mirror,
                plural(self.gaps_mirror),
                self.gaps_rejected,
                match self.closest_rejected {
                    Some((f, lh)) =>
                        format!(" (the likeliest rejected: {lh:.3} at frame {f}, against l {l:.2})"),
                    None => String::new(),
                }
            ),
            format!(
                "Yang & Wang jumps out over d: {}: {}",
                self.jump_outs.total(),
                self.jump_outs.words()
            ),
        ];
        if let Some(n) = self.observations {
            lines.push(format!(
                "the run: {n} observation{} from these frames",
                plural(n)
            ));
        }
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::story_scene::one_sweep;

    fn frame_of(ranges: Vec<f32>) -> FrameData {
        one_sweep(ranges, 1.0)
    }

    #[test]
    fn jumps_out_counted_by_their_fate_by_hand() {
        // A wall at 2 m with a hole of three beams at 6 m (beams 4-6), its
        // far side bent 0.5 m back: beam 3's jump out opens the gap 3-7 but
        // lies off the line; then two far beams between 2 m walls (beams
        // 12-13: too few); then a slope coming back (no jump back).
        let mut r = vec![2.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 2.0, 2.5, 2.5, 2.5];
        r.extend([2.5, 6.0, 6.0, 2.5, 2.5]);
        r.extend([6.0, 5.0, 4.5, 4.0, 3.4, 3.0]);
        let t = FramesTally::of(&frame_of(r), None);
        assert_eq!(
            t.jump_outs,
            JumpOutTally {
                edges_off_the_line: 1,
                too_few_beams: 1,
                no_jump_back: 1,
                ..JumpOutTally::default()
            }
        );
        assert_eq!(t.jump_outs.total(), 3);
        assert_eq!((t.gaps_mirror, t.gaps_rejected, t.zhu_points), (0, 0, 0));
        assert_eq!(
            t.frame_line(),
            "Zhu no detection point; Yang & Wang no gap; jumps out: 1 edges off the line, 1 \
             no jump back, 1 too few beams"
        );
        // The straight wall's hole is a gap, rejected (its restored 6 m
        // returns land nowhere the laser sees).
        let hole = frame_of(vec![2.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 2.0, 2.0, 2.0, 2.0]);
        let h = FramesTally::of(&hole, Some(0));
        assert_eq!((h.jump_outs.gap, h.gaps_rejected), (1, 1));
        let mut sum = t;
        sum.add(&h);
        assert_eq!(sum.frames, 2);
        assert_eq!(sum.jump_outs.total(), 4);
        assert_eq!(sum.observations, Some(0));
        let c = hole.yang_wang[0].likelihood;
        assert_eq!(h.closest_rejected, Some((0, c)));
        assert_eq!(
            h.frame_line(),
            format!(
                "Zhu no detection point; Yang & Wang 1 gap (0 mirrors, 1 rejected at likelihood \
                 {c:.3}); jumps out: 1 opened a gap; 0 observations"
            )
        );
        assert_eq!(
            sum.words(0.5)[1],
            format!(
                "Yang & Wang gaps: 0 mirrors, 1 rejected (the likeliest rejected: {c:.3} at frame 0, against l 0.50)"
            )
        );
        assert_eq!(
            sum.words(0.5)[2],
            "Yang & Wang jumps out over d: 4: 1 opened a gap, 1 edges off the line, 1 no jump \
             back, 1 too few beams"
        );
    }
}
