//! What the per-frame detectors saw where a tracked line lies, over frames
//! that did not observe it: Yang & Wang's gaps lying there (Sec. III-A,
//! III-B) by verdict, with the likeliest rejected, and Zhu et al.'s segments
//! there (Sec. IV). A line lost because its gaps' likelihood fell short of
//! `l` shows rejected gaps here; a line out of sight shows nothing. For
//! `explain --track`, under each stretch its life says went unseen.

use serde::Serialize;

use super::Pipeline;
use super::track_story::same_place;
use crate::geom::Point2;
use crate::words::plural;

/// The detectors' findings lying where a line lies, over some frames.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct AtItsPlace {
    /// Frames looked at.
    pub frames: usize,
    /// Frames without a pose (nothing placed in the map).
    pub no_pose: usize,
    /// Yang & Wang gaps lying there taken for a mirror.
    pub gaps_mirror: usize,
    /// Yang & Wang gaps lying there rejected (likelihood < l).
    pub gaps_rejected: usize,
    /// The likeliest of those rejected, `(frame, likelihood)`.
    pub likeliest_rejected: Option<(usize, f64)>,
    /// Zhu segments lying there.
    pub zhu_segments: usize,
}

/// What `pipeline`'s frames `from..=to` found lying where the segment
/// `ends` (map frame) lies (a gap's edges or a Zhu segment
/// within 5 deg of its line and 0.3 m of it).
pub fn at_its_place(pipeline: &Pipeline, ends: [Point2; 2], from: usize, to: usize) -> AtItsPlace {
    let mut at = AtItsPlace::default();
    for i in from..=to {
        let Some(data) = pipeline.frame(i) else {
            continue;
        };
        at.frames += 1;
        let Some(laser) = data.laser_pose else {
            at.no_pose += 1;
            continue;
        };
        for c in &data.yang_wang {
            let edges = [
                laser.transform_point(c.gap.p_i),
                laser.transform_point(c.gap.p_j),
            ];
            if !same_place(edges, ends) {
                continue;
            }
            if c.is_mirror {
                at.gaps_mirror += 1;
            } else {
                at.gaps_rejected += 1;
                if at.likeliest_rejected.is_none_or(|(_, l)| c.likelihood > l) {
                    at.likeliest_rejected = Some((i, c.likelihood));
                }
            }
        }
        at.zhu_segments += data
            .zhu
            .iter()
            .filter_map(|d| d.segment_in_map(&laser))
            .filter(|s| same_place(*s, ends))
            .count();
    }
    at
}

impl AtItsPlace {
    /// In words, `l` being Yang & Wang's `min_likelihood`: `where it lies:
    /// 29 Yang & Wang gaps, all rejected (the likeliest 0.496 at frame 31,
    /// against l 0.50); no Zhu segment`.
    pub fn words(&self, l: f64) -> String {
        let gaps = self.gaps_mirror + self.gaps_rejected;
        let yw = match (gaps, self.gaps_mirror) {
            (0, _) => "no Yang & Wang gap".to_string(),
            (n, 0) => format!(
                "{n} Yang & Wang gap{}, {} rejected",
                plural(n),
                if n == 1 { "it" } else { "all" }
            ),
            (n, m) => format!(
                "{n} Yang & Wang gap{}, {m} taken for a mirror, {} rejected",
                plural(n),
                self.gaps_rejected
            ),
        };
        let likeliest = match self.likeliest_rejected {
            Some((f, lh)) => {
                format!(" (the likeliest rejected {lh:.3} at frame {f}, against l {l:.2})")
            }
            None => String::new(),
        };
        let zhu = match self.zhu_segments {
            0 => "no Zhu segment".to_string(),
            n => format!("{n} Zhu segment{}", plural(n)),
        };
        let no_pose = match self.no_pose {
            0 => String::new(),
            n => format!("; {n} frame{} without a pose", plural(n)),
        };
        format!("where it lies: {yw}{likeliest}; {zhu}{no_pose}")
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::geom::Pose2;
    use crate::pipeline::story_scene::{mirror_room, without_mirror};

    #[test]
    fn the_mirror_rooms_findings_lie_at_the_mirror_by_hand() {
        // Three frames with the mirror (x = 2 m, |y| <= 0.5 m: Yang & Wang's
        // two gaps either side of the saturated head-on beams, taken for a
        // mirror, and Zhu's one segment), then two without, then one with no pose.
        let mut poses = vec![Some(Pose2::IDENTITY); 5];
        poses.push(None);
        let mut rec = mirror_room(&poses);
        without_mirror(&mut rec, 3..5);
        let pipeline = Pipeline::new(Arc::new(rec));
        let mirror = [[2.0, -0.5], [2.0, 0.5]];
        let at = at_its_place(&pipeline, mirror, 0, 5);
        assert_eq!(
            at,
            AtItsPlace {
                frames: 6,
                no_pose: 1,
                gaps_mirror: 6,
                gaps_rejected: 0,
                likeliest_rejected: None,
                zhu_segments: 3,
            }
        );
        assert_eq!(
            at.words(0.5),
            "where it lies: 6 Yang & Wang gaps, 6 taken for a mirror, 0 rejected; 3 Zhu \
             segments; 1 frame without a pose"
        );
        // The wall behind the laser (x = -1 m): nothing lies there.
        let wall = [[-1.0, -0.5], [-1.0, 0.5]];
        let none = at_its_place(&pipeline, wall, 0, 4);
        assert_eq!(
            (none.frames, none.gaps_mirror, none.zhu_segments),
            (5, 0, 0)
        );
        assert_eq!(
            none.words(0.5),
            "where it lies: no Yang & Wang gap; no Zhu segment"
        );
    }
}
