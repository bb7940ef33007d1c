//! What became of each jump out over d (Yang & Wang, Sec. III-A, Eq. 3-5):
//! a beam whose neighbour lies more than d beyond it is where a gap may
//! open, and a user after a mirror the detector missed wants to know, at the
//! jump the mirror made, which condition it failed. The rule is the one
//! [`super::reference::gaps_beam_by_beam`] follows, with its reasons kept.

use super::gaps::{far, find_gaps_both_ways, jump_outs, ring, under_half_a_turn};
use super::{EdgeFault, YangWangParams, edge_fault, edges_on_line, gap_line};
use crate::record::Scan;

/// Why a jump out opens no gap read from it (Eq. 3-5), the beams counted
/// as [`super::Gap`] counts them (on past the last through a full turn's seam).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoGap {
    /// No beam of the sweep comes back within d of the jump's range.
    NothingComesBack,
    /// Beam `j` is the first back within d, but the beam before it lies
    /// within d of it too: the ranges come back gradually (a surface seen
    /// obliquely), with no jump back (Eq. 4).
    NoJumpBack {
        /// The first beam back within d.
        j: usize,
    },
    /// Beam `j` comes back with too few beams in between (`min_gap_beams`).
    TooFewBeams {
        /// The beam after the jump back.
        j: usize,
    },
    /// Beam `j` comes back over half a turn on: no line seen from the laser spans that.
    OverHalfATurn {
        /// The beam after the jump back.
        j: usize,
    },
}

/// Eq. 3-5 read on from beam `i`, which jumps out (it returns and the next
/// beam lies more than `jump` beyond it or gives no return): the far beams
/// run to the first beam `j` near `i`'s range again, which must itself stand
/// out from its far neighbour, with more than `min_beams` beams in between,
/// over less than half a turn. `Ok(j)` is the gap `(i, j)`; a full turn is
/// read twice round (beam `n + k` is beam `k`).
pub fn gap_from(scan: &Scan, i: usize, jump: f64, min_beams: usize) -> Result<usize, NoGap> {
    let n = scan.len();
    let len = if ring(scan) { 2 * n } else { n };
    let far_at = |k: usize, reference: f32| far(scan, k % n, reference, jump);
    let r_i = scan.ranges[i];
    let mut j = i + 1;
    while j < len && far_at(j, r_i) {
        j += 1;
    }
    if j >= len {
        Err(NoGap::NothingComesBack)
    } else if !far_at(j - 1, scan.ranges[j % n]) {
        Err(NoGap::NoJumpBack { j })
    } else if j - i <= min_beams {
        Err(NoGap::TooFewBeams { j })
    } else if !under_half_a_turn(scan, j - i) {
        Err(NoGap::OverHalfATurn { j })
    } else {
        Ok(j)
    }
}

/// What became of a jump out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JumpOutFate {
    /// It opens the gap to beam `j` (read from either edge), whose restored
    /// points are checked: the frame's candidates give the verdict.
    Gap {
        /// The beam after the jump back.
        j: usize,
    },
    /// It opens the gap to beam `j`, but the returns beside the gap's edges
    /// lie off the line through them (`edge_collinearity_m`), or its edges
    /// meet: not a hole in one surface, as a mirror in a wall is.
    EdgesOffTheLine {
        /// The beam after the jump back.
        j: usize,
        /// What failed the check.
        fault: EdgeFault,
    },
    /// It opens no gap, read from it; nor does one open there read from
    /// the gap's other edge.
    NoGap(NoGap),
}

/// A jump out over d and what became of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JumpOut {
    /// The beam that jumps out (it returns; the next lies more than d beyond).
    pub beam: usize,
    /// What became of it.
    pub fate: JumpOutFate,
}

/// Every jump out of `scan` ([`jump_outs`], in beam order) with what became
/// of it under `params`: the gaps [`super::predict`] finds both ways round,
/// their edges checked against the edge line as it checks them, and for a
/// jump out with none the first condition of Eq. 3-5 it failed read from it.
pub fn jump_out_fates(scan: &Scan, params: &YangWangParams) -> Vec<JumpOut> {
    let (jump, min_beams) = (params.gap_jump_m, params.min_gap_beams);
    let gaps = find_gaps_both_ways(scan, jump, min_beams);
    let points = scan.points_by_beam();
    let on_one_surface = |g: &super::Gap| {
        gap_line(g).is_some_and(|line| {
            edges_on_line(&points, ring(scan), g, &line, params.edge_collinearity_m)
        })
    };
    jump_outs(scan, jump)
        .into_iter()
        .map(|beam| {
            let mut at = gaps.iter().filter(|g| g.i == beam);
            let fate = match at.clone().find(|g| on_one_surface(g)) {
                Some(g) => JumpOutFate::Gap { j: g.j },
                None => match at.next() {
                    Some(g) => JumpOutFate::EdgesOffTheLine {
                        j: g.j,
                        // The check failed, so there is a fault; a gap
                        // whose edges meet is the one left.
                        fault: edge_fault(&points, ring(scan), g, params.edge_collinearity_m)
                            .unwrap_or(EdgeFault::EdgesMeet),
                    },
                    None => match gap_from(scan, beam, jump, min_beams) {
                        Err(why) => JumpOutFate::NoGap(why),
                        // Found by the same rule, so among `gaps`: unreachable.
                        Ok(j) => JumpOutFate::Gap { j },
                    },
                },
            };
            JumpOut { beam, fate }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Beams one degree apart, limits 0.05..12 m.
    fn scan(ranges: Vec<f32>) -> Scan {
        Scan {
            angle_min: 0.0,
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 12.0,
            ranges,
            ..Scan::default()
        }
    }

    fn fates(s: &Scan) -> Vec<(usize, JumpOutFate)> {
        jump_out_fates(s, &YangWangParams::default())
            .into_iter()
            .map(|o| (o.beam, o.fate))
            .collect()
    }

    #[test]
    fn each_way_a_jump_out_fails_by_hand() {
        use JumpOutFate::NoGap as No;
        // Beam 1 (2 m) jumps out to 6 m and nothing comes back within 1.5 m
        // of 2 m (3.5 m at most) before the sweep ends.
        let s = scan(vec![2.0, 2.0, 6.0, 6.0, 6.0, 6.0, 6.0]);
        assert_eq!(fates(&s), [(1, No(NoGap::NothingComesBack))]);
        // The far beams come down a slope: 6, 5, 4, 3.4 m; beam 5 (3.4 m)
        // is the first within 1.5 m of 2 m, and beam 4 (4 m) is within
        // 1.5 m of it: no jump back.
        let s = scan(vec![2.0, 2.0, 6.0, 5.0, 4.5, 4.0, 3.4, 3.0]);
        assert_eq!(fates(&s), [(1, No(NoGap::NoJumpBack { j: 6 }))]);
        // Two far beams between 2 m edges: min_gap_beams is 3.
        let s = scan(vec![2.0, 2.0, 6.0, 6.0, 2.0, 2.0]);
        assert_eq!(fates(&s), [(1, No(NoGap::TooFewBeams { j: 4 }))]);
        // Three are a gap, its edges and the beams beside them on one wall
        // (all at 2 m, so nearly on one line a degree apart).
        let s = scan(vec![2.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 2.0, 2.0, 2.0, 2.0]);
        assert_eq!(fates(&s), [(3, JumpOutFate::Gap { j: 7 })]);
        // The same gap, the wall beyond its far edge bent 0.5 m back: off
        // the line through the edges (2 m at 3 and 7 deg: 2 cos 2 deg from the
        // laser, square to 5 deg), farthest at beam 8, 2.5 cos 3 deg along 5 deg.
        let s = scan(vec![2.0, 2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 2.0, 2.5, 2.5, 2.5]);
        match fates(&s).as_slice() {
            [
                (
                    3,
                    JumpOutFate::EdgesOffTheLine {
                        j: 7,
                        fault: EdgeFault::Off { beam, off_m },
                    },
                ),
            ] => {
                assert_eq!(*beam, 8);
                let cos = |deg: f64| deg.to_radians().cos();
                let expected = 2.5 * cos(3.0) - 2.0 * cos(2.0);
                assert!((off_m - expected).abs() < 1e-4, "{off_m} vs {expected}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn round_a_full_turn_by_hand() {
        // 36 ten-degree beams: a pillar at 1 m over beams 0..=2, a room at
        // 5 m all round. From the pillar's edge (beam 2) the first beam back
        // within 1.5 m of 1 m is beam 0 of the next turn (36): 34 beams, 340 deg.
        let mut ranges = vec![5.0; 36];
        ranges[..3].fill(1.0);
        let mut s = scan(ranges);
        s.angle_increment = 10f32.to_radians();
        assert_eq!(
            fates(&s),
            [(2, JumpOutFate::NoGap(NoGap::OverHalfATurn { j: 36 }))]
        );
    }

    #[test]
    fn a_gap_read_from_its_far_edge_is_a_gap_at_its_jump_out_by_hand() {
        // A mirror seen obliquely: its near edge, beam 2, at 2 m, its far
        // edge, beam 7, at 3.6 m, the room behind it at 6 m, the wall coming
        // back towards the laser after it. Read from beam 2, 3.6 m is more
        // than 1.5 m beyond 2 m: the first beam back is beam 8 (3.0 m), and
        // beam 7 lies within 1.5 m of it, no jump back. Read from the far
        // edge backwards, 6 m jumps out from 3.6 m and comes back at 2 m:
        // the gap (2, 7), at beam 2's jump out.
        let s = scan(vec![2.0, 2.0, 2.0, 6.0, 6.0, 6.0, 6.0, 3.6, 3.0, 2.6, 2.3]);
        let forwards = gap_from(&s, 2, 1.5, 3);
        assert_eq!(forwards, Err(NoGap::NoJumpBack { j: 8 }));
        let fate = jump_out_fates(
            &s,
            &YangWangParams {
                edge_collinearity_m: f64::INFINITY,
                ..YangWangParams::default()
            },
        );
        assert_eq!(
            fate,
            [JumpOut {
                beam: 2,
                fate: JumpOutFate::Gap { j: 7 }
            }]
        );
    }
}
