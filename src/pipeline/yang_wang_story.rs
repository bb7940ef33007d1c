//! Why Yang & Wang's detector found, or did not find, a mirror on one frame
//! (Sec. III-A, III-B): each gap with its restored points' likelihood and
//! verdict, and each jump out over d with what became of it, so that a
//! mirror the detector missed is traced to the condition its jump failed.
//! For the viewer's side panel and range plot, and `mirrorscope explain`.

use super::FrameData;
use crate::detect::yang_wang::{EdgeFault, JumpOut, JumpOutFate, NoGap, YangWangParams};

/// The lines that explain Yang & Wang's gaps on `data`, found under
/// `params`: one per gap (its beams, restored points, likelihood against
/// `l` and verdict), then, when some jump out opened no gap checked, how
/// many did not and one line each saying why.
pub fn yang_wang_story(data: &FrameData, params: &YangWangParams) -> Vec<String> {
    let mut lines: Vec<String> = data
        .yang_wang
        .iter()
        .map(|c| {
            let verdict = if c.is_mirror { "mirror" } else { "rejected" };
            let map_part = if data.asked_map {
                format!(" (scan alone {:.2})", c.scan_likelihood)
            } else {
                String::new()
            };
            format!(
                "beams {}-{}: {} restored, likelihood {:.2}{map_part} vs l {:.2}: {verdict}",
                c.gap.i,
                // Numbered as the sweep numbers it through the seam of a full turn.
                c.gap.end_beam(data.beam_count),
                c.restored.len(),
                c.likelihood,
                params.min_likelihood,
            )
        })
        .collect();
    if lines.is_empty() {
        lines.push("no gaps on this frame".to_string());
    }
    let missed: Vec<_> = data.jump_outs.iter().filter(|o| !opened_a_gap(o)).collect();
    if !missed.is_empty() {
        lines.push(format!(
            "{} jump(s) out over d ({:.2} m) opened no gap:",
            missed.len(),
            params.gap_jump_m
        ));
        for out in missed {
            lines.push(format!(
                "beam {}: {}",
                out.beam,
                fate_words(data, out, params)
            ));
        }
    }
    lines
}

/// What became of `out`, a jump out of `data`'s frame under `params` (the
/// parameters `data` was found with), in words to follow "beam N jumps out
/// over d: ".
pub fn fate_words(data: &FrameData, out: &JumpOut, params: &YangWangParams) -> String {
    let n = data.beam_count.max(1);
    let range = |k: usize| match data.beam(k % n) {
        Some(b) => format!("{:.2} m", b.range),
        None => "no return".to_string(),
    };
    let d = params.gap_jump_m;
    let i = out.beam;
    match out.fate {
        JumpOutFate::Gap { j } => {
            let verdict = data
                .yang_wang
                .iter()
                .find(|c| c.gap.i == i && c.gap.j == j)
                .map(|c| {
                    let l = params.min_likelihood;
                    if c.is_mirror {
                        format!(
                            "taken for a mirror (likelihood {:.2} >= l {l:.2})",
                            c.likelihood
                        )
                    } else {
                        format!("rejected (likelihood {:.2} < l {l:.2})", c.likelihood)
                    }
                })
                .unwrap_or_else(|| "its restored points checked".to_string());
            format!("opens the gap {i}-{}: {verdict}", j % n)
        }
        JumpOutFate::EdgesOffTheLine { j, fault } => {
            let why = match fault {
                EdgeFault::Off { beam, off_m } => format!(
                    // Millimetres: a return just over the tolerance reads over it.
                    "beam {beam}'s return beside its edges lies {off_m:.3} m off the line \
                     through them, over edge_collinearity_m ({:.3} m)",
                    params.edge_collinearity_m
                ),
                EdgeFault::NoReturnBeside { before: true } => {
                    format!("no beam of the 3 before beam {i} returns")
                }
                EdgeFault::NoReturnBeside { before: false } => {
                    format!("no beam of the 3 after beam {} returns", j % n)
                }
                EdgeFault::EdgesMeet => "its edges are one point: no line runs through them".into(),
            };
            format!(
                "opens the gap {i}-{}, but {why}: not a hole in one surface",
                j % n
            )
        }
        JumpOutFate::NoGap(NoGap::NothingComesBack) => format!(
            "no beam comes back within d ({d:.2} m) of its {} before the sweep ends: no gap",
            range(i)
        ),
        JumpOutFate::NoGap(NoGap::NoJumpBack { j }) => format!(
            "beam {} ({}) is the first back within d ({d:.2} m) of its {}, but beam {} ({}) \
             lies within d of it: the ranges come back gradually, with no jump back (Eq. 4): no gap",
            j % n,
            range(j),
            range(i),
            (j - 1) % n,
            range(j - 1)
        ),
        JumpOutFate::NoGap(NoGap::TooFewBeams { j }) => format!(
            "beam {} comes back after {} beam(s); a gap needs {} (min_gap_beams): no gap",
            j % n,
            j - i - 1,
            params.min_gap_beams
        ),
        JumpOutFate::NoGap(NoGap::OverHalfATurn { j }) => format!(
            "beam {} is the first back, {} beams on: over half a turn, which no line seen \
             from the laser spans: no gap",
            j % n,
            j - i
        ),
    }
}

/// The jump out of `data` at `beam`, if that beam jumps out.
pub fn jump_out_at(data: &FrameData, beam: usize) -> Option<&JumpOut> {
    data.jump_outs.iter().find(|o| o.beam == beam)
}

/// Whether `out` opened a gap whose restored points were checked.
pub fn opened_a_gap(out: &JumpOut) -> bool {
    matches!(out.fate, JumpOutFate::Gap { .. })
}

#[cfg(test)]
mod tests {
    use super::*;
    /// Frame 0 of a recording of one sweep of one-degree beams (0.05..12 m).
    fn frame_of(ranges: Vec<f32>) -> FrameData {
        frame_of_beams(ranges, 1.0)
    }

    use crate::pipeline::story_scene::one_sweep as frame_of_beams;

    /// Each jump out of `data`, its beam and its words.
    fn said(data: &FrameData) -> Vec<(usize, String)> {
        let params = YangWangParams::default();
        let words = |o: &JumpOut| fate_words(data, o, &params);
        data.jump_outs.iter().map(|o| (o.beam, words(o))).collect()
    }

    #[test]
    fn each_fate_in_words_by_hand() {
        // 2 m, then 6 m to the end of the sweep.
        assert_eq!(
            said(&frame_of(vec![2.0, 2.0, 6.0, 6.0, 6.0])),
            [(
                1,
                "no beam comes back within d (1.50 m) of its 2.00 m before the sweep ends: no gap"
                    .to_string()
            )]
        );
        // Two far beams between 2 m edges.
        assert_eq!(
            said(&frame_of(vec![2.0, 2.0, 6.0, 6.0, 2.0, 2.0])),
            [(
                1,
                "beam 4 comes back after 2 beam(s); a gap needs 3 (min_gap_beams): no gap"
                    .to_string()
            )]
        );
        // A slope back: 6, 5, 4.5, 4 m, then 3.4 m (within 1.5 m of 2 m).
        assert_eq!(
            said(&frame_of(vec![2.0, 2.0, 6.0, 5.0, 4.5, 4.0, 3.4, 3.0])),
            [(
                1,
                "beam 6 (3.40 m) is the first back within d (1.50 m) of its 2.00 m, but beam 5 \
                 (4.00 m) lies within d of it: the ranges come back gradually, with no jump \
                 back (Eq. 4): no gap"
                    .to_string()
            )]
        );
        // A full turn of ten-degree beams: a pillar at 1 m over beams 0-2
        // in a room at 5 m; from beam 2 the first beam back is beam 0 again.
        let mut pillar = vec![5.0; 36];
        pillar[..3].fill(1.0);
        assert_eq!(
            said(&frame_of_beams(pillar, 10.0)),
            [(
                2,
                "beam 0 is the first back, 34 beams on: over half a turn, which no line seen \
                 from the laser spans: no gap"
                    .to_string()
            )]
        );
        // A wall at 2 m with a hole of three beams at 6 m: its far edge's
        // wall bent back 0.5 m is off the edge line, beam 8 farthest, 2.5 cos
        // 3 deg - 2 cos 2 deg = 0.498 m (see jump_out's tests).
        let bent = frame_of(vec![2.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 2.0, 2.5, 2.5, 2.5]);
        assert_eq!(
            said(&bent),
            [(
                3,
                "opens the gap 3-7, but beam 8's return beside its edges lies 0.498 m off the \
                 line through them, over edge_collinearity_m (0.050 m): not a hole in one surface"
                    .to_string()
            )]
        );
        // Nothing returns after the far edge (which itself jumps out to nothing).
        let blind = frame_of(vec![
            2.0,
            2.0,
            2.0,
            2.0,
            6.0,
            6.0,
            6.0,
            2.0,
            f32::INFINITY,
            f32::INFINITY,
            f32::INFINITY,
        ]);
        assert_eq!(
            said(&blind),
            [
                (
                    3,
                    "opens the gap 3-7, but no beam of the 3 after beam 7 returns: not a hole \
                     in one surface"
                        .to_string()
                ),
                (
                    7,
                    "no beam comes back within d (1.50 m) of its 2.00 m before the sweep ends: \
                     no gap"
                        .to_string()
                )
            ]
        );
        // The hole in a straight wall is a gap, checked: the 6 m returns
        // restored across the wall land nowhere the laser sees, rejected.
        let hole = frame_of(vec![2.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 2.0, 2.0, 2.0, 2.0]);
        let [(3, words)] = &said(&hole)[..] else {
            panic!("{:?}", said(&hole));
        };
        let c = &hole.yang_wang[0];
        assert!(!c.is_mirror);
        assert_eq!(
            words,
            &format!(
                "opens the gap 3-7: rejected (likelihood {:.2} < l 0.50)",
                c.likelihood
            )
        );
    }
}
