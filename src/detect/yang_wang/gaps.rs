//! Yang & Wang 2008, Sec. III-A (Eq. 3-5): a mirror shows in a scan as a run of
//! beams that jump far beyond their neighbours (the phantom room, or no return)
//! between two nearer points, the mirror's edges. The line through those two
//! edge points is a potential mirror.

#[cfg(target_arch = "x86_64")]
mod jump_scan;

use crate::geom::Point2;
use crate::record::Scan;

/// A gap `G_ij`: beams strictly between `i` and `j` lie beyond the line `p_i p_j`.
#[derive(Debug, Clone, PartialEq)]
pub struct Gap {
    /// The beam before the jump out.
    pub i: usize,
    /// The beam after the jump back.
    pub j: usize,
    /// End point of beam `i`, laser frame.
    pub p_i: Point2,
    /// End point of beam `j`, laser frame.
    pub p_j: Point2,
}

impl Gap {
    /// Beams inside the gap.
    pub fn inner(&self) -> std::ops::Range<usize> {
        self.i + 1..self.j
    }
}

/// Whether beam `k` lies "far": it returned more than `jump` beyond `reference`, or not at all.
pub(super) fn far(scan: &Scan, k: usize, reference: f32, jump: f64) -> bool {
    !scan.is_return(k) || (scan.ranges[k] - reference) as f64 > jump
}

/// The largest `f32` at most `jump`: for every `f32` `x`, `x as f64 > jump`
/// exactly when `x > below(jump)` (between two neighbouring `f32`s nothing
/// else lies), so the passes below compare in `f32`, twice as many lanes wide.
fn below(jump: f64) -> f32 {
    let j = jump as f32;
    if j as f64 > jump { j.next_down() } else { j }
}

/// Beams per block of the passes below.
const BLOCK: usize = 16;

/// The first `k` from `from` on for which `hit(r[k], r[k + 1])` holds,
/// testing blocks of beams with `in_block` (which must hold exactly when
/// `hit` holds for one of a block's pairs) and looking inside a block only
/// when it holds a hit: most beams continue their neighbour's surface.
fn first_pair(
    r: &[f32],
    from: usize,
    in_block: impl Fn(&[f32; BLOCK + 1]) -> bool,
    hit: impl Fn(f32, f32) -> bool,
) -> Option<usize> {
    let mut start = from;
    while let Some(block) = r.get(start..start + BLOCK + 1) {
        let block: &[f32; BLOCK + 1] = block.try_into().ok()?;
        if in_block(block) {
            break;
        }
        start += BLOCK;
    }
    let rest = r.get(start..)?;
    (0..rest.len().saturating_sub(1))
        .find(|&k| hit(rest[k], rest[k + 1]))
        .map(|k| start + k)
}

/// Whether `hit` holds for one of a block's pairs, with no early exit (which
/// the compiler vectorises): the portable path, and the oracle of the SSE2 one.
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
fn any_pair(block: &[f32; BLOCK + 1], hit: impl Fn(f32, f32) -> bool) -> bool {
    let mut any = false;
    for k in 0..BLOCK {
        any |= hit(block[k], block[k + 1]);
    }
    any
}

/// The first `k` from `from` on for which `hit(r[k])` holds, block by block as
/// [`first_pair`] does.
fn first_one(r: &[f32], from: usize, hit: impl Fn(f32) -> bool) -> Option<usize> {
    let mut start = from;
    while let Some(block) = r.get(start..start + BLOCK) {
        let block: &[f32; BLOCK] = block.try_into().ok()?;
        if block.iter().fold(false, |any, &x| any | hit(x)) {
            break;
        }
        start += BLOCK;
    }
    r.get(start..)?
        .iter()
        .position(|&x| hit(x))
        .map(|k| start + k)
}

/// Whether a beam of range `a` returns (within `lo..=hi`) while the next,
/// of range `b`, does not or lies more than `jump` beyond it.
fn jumps_out(lo: f32, hi: f32, jump: f32) -> impl Fn(f32, f32) -> bool + Copy {
    move |a, b| Scan::in_limits(a, lo, hi) & (!Scan::in_limits(b, lo, hi) | (b - a > jump))
}

/// The first beam from `from` on that returns while the next one lies more
/// than `jump` beyond it or gives no return: what [`far`] decides, over the
/// ranges alone.
fn next_jump_out(scan: &Scan, from: usize, jump: f32) -> Option<usize> {
    let (lo, hi) = (scan.range_min, scan.range_max);
    let hit = jumps_out(lo, hi, jump);
    #[cfg(target_arch = "x86_64")]
    let in_block = jump_scan::JumpOut::new(lo, hi, jump);
    #[cfg(target_arch = "x86_64")]
    let in_block = |block: &[f32; BLOCK + 1]| in_block.any(block);
    #[cfg(not(target_arch = "x86_64"))]
    let in_block = |block: &[f32; BLOCK + 1]| any_pair(block, hit);
    first_pair(&scan.ranges, from, in_block, hit)
}

/// The first beam from `from` on that is near `reference` again (not [`far`]), if any.
fn next_near(scan: &Scan, from: usize, reference: f32, jump: f32) -> Option<usize> {
    let (lo, hi) = (scan.range_min, scan.range_max);
    first_one(&scan.ranges, from, |x| {
        Scan::in_limits(x, lo, hi) & (x - reference <= jump)
    })
}

/// Every gap of a sweep (Eq. 3-5): beam `i` returns, the next beams lie more than
/// `jump` farther (or give no return), and beam `j` returns within `jump` of `i`'s
/// range again; at least `min_beams` beams in between.
pub fn find_gaps(scan: &Scan, jump: f64, min_beams: usize) -> Vec<Gap> {
    let n = scan.len();
    let jump32 = below(jump);
    let mut gaps = Vec::new();
    let mut i = 0;
    while i + 1 < n {
        let Some(next) = next_jump_out(scan, i, jump32) else {
            break;
        };
        i = next;
        let r_i = scan.ranges[i];
        // Through the far beams to the first beam that is near again.
        let j = next_near(scan, i + 1, r_i, jump32).unwrap_or(n);
        // j must also stand out from its own far neighbour (the jump back, Eq. 4).
        let closes = j < n && far(scan, j - 1, scan.ranges[j], jump);
        // j - i - 1 beams lie in between.
        if closes
            && j - i > min_beams
            && let (Some(p_i), Some(p_j)) = (scan.point(i), scan.point(j))
        {
            gaps.push(Gap { i, j, p_i, p_j });
        }
        i = j.max(i + 1);
    }
    gaps
}

#[cfg(test)]
mod tests {
    use super::super::reference::gaps_beam_by_beam;
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The block-wise pass finds the gaps the beam-by-beam definition finds,
        /// whatever the mix of surfaces, jumps, NaN, infinities and out-of-range returns.
        #[test]
        fn blockwise_pass_matches_beam_by_beam(
            ranges in prop::collection::vec(prop_oneof![
                4 => 1.0f32..3.0,
                2 => 4.0f32..9.0,
                1 => Just(f32::NAN),
                1 => Just(f32::INFINITY),
                1 => Just(0.01f32),
                1 => Just(50.0f32),
            ], 0..120),
            jump in 0.5f64..3.0,
            min_beams in 0usize..4,
        ) {
            let s = scan(ranges);
            let got = find_gaps(&s, jump, min_beams);
            prop_assert_eq!(got, gaps_beam_by_beam(&s, jump, min_beams));
        }
    }

    fn scan(ranges: Vec<f32>) -> Scan {
        Scan {
            angle_min: 0.0,
            angle_increment: 0.01,
            range_min: 0.05,
            range_max: 12.0,
            ranges,
            ..Default::default()
        }
    }

    #[test]
    fn the_f32_threshold_decides_as_the_f64_comparison_does() {
        // 1.5 is an f32; 0.1 and 1.3 lie between two f32s; 1e300 beyond them all.
        for jump in [1.5, 0.1, 1.3, 2.0f64.sqrt(), 1e300, 0.0] {
            let j = below(jump);
            assert!(j as f64 <= jump, "{jump}");
            let near = jump as f32;
            for x in [
                near.next_down(),
                near,
                near.next_up(),
                j,
                j.next_up(),
                f32::INFINITY,
            ] {
                assert_eq!(x as f64 > jump, x > j, "x {x} jump {jump}");
            }
        }
    }

    #[test]
    fn a_gap_between_two_edges_by_hand() {
        // Beams 2 and 7 are the mirror's edges at 2 m; 3..6 see the phantom at 5 m or nothing.
        let s = scan(vec![2.0, 2.0, 2.0, 5.0, 5.1, f32::INFINITY, 5.2, 2.05, 2.0]);
        let gaps = find_gaps(&s, 1.5, 3);
        assert_eq!(gaps.len(), 1);
        assert_eq!((gaps[0].i, gaps[0].j), (2, 7));
        assert_eq!(gaps[0].inner(), 3..7);
        // A step that never comes back is no gap; nor is a jump smaller than d.
        assert!(find_gaps(&scan(vec![2.0, 2.0, 5.0, 5.0, 5.0, 5.0]), 1.5, 3).is_empty());
        assert!(find_gaps(&scan(vec![2.0, 3.0, 3.2, 3.1, 3.0, 2.0]), 1.5, 3).is_empty());
        // Too narrow.
        assert!(find_gaps(&scan(vec![2.0, 5.0, 5.0, 2.0]), 1.5, 3).is_empty());
    }
}
