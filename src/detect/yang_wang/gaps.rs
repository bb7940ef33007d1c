//! Yang & Wang 2008, Sec. III-A (Eq. 3-5): a mirror shows in a scan as a run of
//! beams that jump far beyond their neighbours (the phantom room, or no return)
//! between two nearer points, the mirror's edges. The line through those two
//! edge points is a potential mirror.

#[cfg(target_arch = "x86_64")]
mod jump_scan;

use crate::geom::Point2;
use crate::record::Scan;

/// A gap `G_ij`: beams strictly between `i` and `j` lie beyond the line `p_i p_j`.
///
/// In a sweep of a full turn ([`Scan::covers_full_turn`]) the last beam lies
/// beside the first, and a gap may run through that seam: its `j` is then
/// counted on past the last beam (beam `j - n` of `n`), so that `i < j`
/// always and the gap holds `j - i - 1` beams.
#[derive(Debug, Clone, PartialEq)]
pub struct Gap {
    /// The beam before the jump out.
    pub i: usize,
    /// The beam after the jump back (past the last beam through the seam: see [`Gap`]).
    pub j: usize,
    /// End point of beam `i`, laser frame.
    pub p_i: Point2,
    /// End point of beam `j`, laser frame.
    pub p_j: Point2,
}

impl Gap {
    /// Beams inside the gap, counted as `j` is: through the seam of a full
    /// turn they run past the last beam (what [`Gap::beams`] numbers as the
    /// sweep does, and what a [`crate::geom::NearestPoint`] leaves out as it is).
    pub fn inner(&self) -> std::ops::Range<usize> {
        self.i + 1..self.j
    }

    /// The beams inside the gap, in order from `i`, numbered as the sweep
    /// of `n` beams numbers them.
    pub fn beams(&self, n: usize) -> impl DoubleEndedIterator<Item = usize> + Clone + use<> {
        self.inner().map(move |k| sweep_beam(k, n))
    }

    /// The beam after the jump back, numbered as the sweep of `n` beams numbers it.
    pub fn end_beam(&self, n: usize) -> usize {
        sweep_beam(self.j, n)
    }

    /// The gap of `scan` from beam `i` to beam `j` (counted on past the last
    /// beam through the seam), its edges' points the sweep's own; `None`
    /// when an edge did not return.
    pub fn between(scan: &Scan, i: usize, j: usize) -> Option<Gap> {
        Some(Gap {
            i,
            j,
            p_i: scan.point(i)?,
            p_j: scan.point(sweep_beam(j, scan.len()))?,
        })
    }
}

/// Beam `k` (< 2 `n`) of a ring of `n` beams counted on past the last, as
/// the sweep numbers it.
fn sweep_beam(k: usize, n: usize) -> usize {
    if k >= n { k - n } else { k }
}

/// Whether a sweep is read as a ring, its last beam beside its first: a
/// full turn ([`Scan::covers_full_turn`]) of two beams or more.
pub(super) fn ring(scan: &Scan) -> bool {
    scan.len() >= 2 && scan.covers_full_turn()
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

/// Every beam that jumps out (Eq. 3): it returns while the next one lies
/// more than `jump` beyond it or gives no return, in beam order; in a ring
/// (a full turn) the last beam is followed by the first. Where a gap may
/// open, whether or not one does: a jump out with no jump back within half a
/// turn, or too few beams before it, opens none (the viewer's range plot
/// marks them beside the gaps found).
pub fn jump_outs(scan: &Scan, jump: f64) -> Vec<usize> {
    let n = scan.len();
    let r = &scan.ranges;
    let hit = jumps_out(scan.range_min, scan.range_max, below(jump));
    let mut out: Vec<usize> = (0..n.saturating_sub(1))
        .filter(|&k| hit(r[k], r[k + 1]))
        .collect();
    if ring(scan) && hit(r[n - 1], r[0]) {
        out.push(n - 1);
    }
    out
}

/// Every gap of a sweep (Eq. 3-5): beam `i` returns, the next beams lie more than
/// `jump` farther (or give no return), and beam `j` returns within `jump` of `i`'s
/// range again; at least `min_beams` beams in between, over less than half
/// a turn (a line seen from the laser spans less). Each beam that jumps out is tried, the
/// beams inside a gap too, so every gap is found, nested or not. A full
/// turn ([`Scan::covers_full_turn`]) is read as a ring, its first beam
/// after its last: a gap may run through the seam, and a laser turned on its
/// robot, its seam pointing elsewhere, sees the gaps it saw upright.
pub fn find_gaps(scan: &Scan, jump: f64, min_beams: usize) -> Vec<Gap> {
    gaps_at(scan, &gaps_in_line(scan, jump, min_beams, ring(scan)))
}

/// The gaps `(i, j)` of a reading (`j` past the last beam through the seam
/// of a full turn) as gaps of `scan`, the edges' points `scan`'s own.
pub(super) fn gaps_at(scan: &Scan, found: &[(usize, usize)]) -> Vec<Gap> {
    found
        .iter()
        .filter_map(|&(i, j)| Gap::between(scan, i, j))
        .collect()
}

/// Whether `beams` steps of a sweep turn less than half a turn: a line
/// seen from the laser spans less, so the beams of a gap over half a turn
/// or more cannot all meet the line through its edges (with no increment
/// known, as for a sweep read back with no bearings, every gap passes).
pub(super) fn under_half_a_turn(scan: &Scan, beams: usize) -> bool {
    let turned = beams as f64 * (scan.angle_increment as f64).abs();
    turned < std::f64::consts::PI || turned.is_nan()
}

/// Eq. 3-5 over the beams of `scan` in order, block by block (what
/// [`super::reference::gaps_beam_by_beam`] does beam by beam); in a `ring`
/// the last beam is followed by the first, and a far edge past the last
/// beam is counted on (`j >= n`).
fn gaps_in_line(scan: &Scan, jump: f64, min_beams: usize, ring: bool) -> Vec<(usize, usize)> {
    let n = scan.len();
    let r = &scan.ranges;
    let at = |k: usize| sweep_beam(k, n);
    let jump32 = below(jump);
    let seam_jumps_out = ring && jumps_out(scan.range_min, scan.range_max, jump32)(r[n - 1], r[0]);
    let mut gaps = Vec::new();
    let mut i = 0;
    while i < n {
        // The jump out from the last beam to the first comes last.
        let Some(next) = next_jump_out(scan, i, jump32).or(seam_jumps_out.then_some(n - 1)) else {
            break;
        };
        i = next;
        let r_i = r[i];
        // Through the far beams to the first beam that is near again (in a
        // ring on from beam 0, where beam i itself is near at the latest).
        let far_edge = next_near(scan, i + 1, r_i, jump32)
            .or_else(|| ring.then(|| next_near(scan, 0, r_i, jump32).map(|k| k + n))?);
        // j must also stand out from its own far neighbour (the jump back, Eq. 4).
        if let Some(j) = far_edge
            && far(scan, at(j - 1), r[at(j)], jump)
            && j - i > min_beams
            && under_half_a_turn(scan, j - i)
        {
            // j - i - 1 beams lie in between.
            gaps.push((i, j));
        }
        // On from the next beam, not from j: a beam inside may open a gap of
        // its own (a mirror seen far off through an open door).
        i += 1;
    }
    gaps
}

/// Every gap of a sweep whichever way round it is read: [`find_gaps`]'s
/// (or `gaps`') in the order the beams are numbered, and those of the same
/// rule read from the last beam back. Eq. 3-5 measure the gap from its first
/// edge: a mirror seen obliquely, its far edge more than `jump` beyond its
/// near one, gives a gap only when read from the far edge, so the same
/// mirror was found by a laser sweeping one way and missed by one sweeping
/// the other (mounted upside down); the lab swept clockwise gave 188 and 82
/// observations of its mirrors where anticlockwise gave 239 and 133. Sorted
/// by `(i, j)`, each gap once.
pub fn gaps_both_ways(
    gaps: fn(&Scan, f64, usize) -> Vec<Gap>,
    scan: &Scan,
    jump: f64,
    min_beams: usize,
) -> Vec<Gap> {
    let mut found = gaps(scan, jump, min_beams);
    let n = scan.len();
    // The same increment, so that a full turn is read as a ring both ways.
    let backwards = Scan {
        range_min: scan.range_min,
        range_max: scan.range_max,
        angle_increment: scan.angle_increment,
        ranges: scan.ranges.iter().rev().copied().collect(),
        ..Scan::default()
    };
    // The edges' points are the sweep's own (the reversed copy's bearings are not).
    found.extend(
        gaps(&backwards, jump, min_beams)
            .into_iter()
            .filter_map(|g| {
                // Backwards beam k is beam n - 1 - k; g.j (< 2 n) may run
                // past the last, and the gap keeps its length.
                let i = (2 * n - 1 - g.j) % n;
                Gap::between(scan, i, i + (g.j - g.i))
            }),
    );
    found.sort_by_key(|g| (g.i, g.j));
    found.dedup_by_key(|g| (g.i, g.j));
    found
}

/// [`gaps_both_ways`] with [`find_gaps`].
pub fn find_gaps_both_ways(scan: &Scan, jump: f64, min_beams: usize) -> Vec<Gap> {
    gaps_both_ways(find_gaps, scan, jump, min_beams)
}

#[cfg(test)]
mod tests {
    use super::super::reference::gaps_beam_by_beam;
    use super::*;

    /// The reference's gaps read both ways round.
    fn gaps_beam_by_beam_both_ways(s: &Scan, jump: f64, min_beams: usize) -> Vec<Gap> {
        gaps_both_ways(gaps_beam_by_beam, s, jump, min_beams)
    }
    use proptest::prelude::*;

    proptest! {
        /// The block-wise pass finds the gaps the beam-by-beam definition finds,
        /// whatever the mix of surfaces, jumps, NaN, infinities and out-of-range
        /// returns, on part of a turn and on a full turn read as a ring, both
        /// ways round.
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
            full_turn in any::<bool>(),
        ) {
            let mut s = scan(ranges);
            if full_turn {
                s.angle_increment = std::f32::consts::TAU / s.len().max(1) as f32;
            }
            prop_assert_eq!(s.covers_full_turn(), full_turn && !s.is_empty());
            let got = find_gaps(&s, jump, min_beams);
            prop_assert_eq!(&got, &gaps_beam_by_beam(&s, jump, min_beams));
            // Each gap opens at a jump out, by the same comparison.
            let outs = jump_outs(&s, jump);
            for g in &got {
                prop_assert!(g.i < s.len() && g.i < g.j && g.j < g.i + s.len());
                prop_assert!(outs.contains(&g.i), "gap {:?} not at a jump out {:?}", g, outs);
            }
            prop_assert!(outs.windows(2).all(|w| w[0] < w[1]));
            let both = find_gaps_both_ways(&s, jump, min_beams);
            prop_assert_eq!(&both, &gaps_beam_by_beam_both_ways(&s, jump, min_beams));
            // Every jump out is told a gap (checked or not) exactly when a gap
            // opens there read either way; and every gap, read either way,
            // opens at a jump out.
            let params = super::super::YangWangParams {
                gap_jump_m: jump,
                min_gap_beams: min_beams,
                ..Default::default()
            };
            let fates = super::super::jump_out_fates(&s, &params);
            prop_assert_eq!(fates.iter().map(|o| o.beam).collect::<Vec<_>>(), outs);
            for o in &fates {
                let opens = both.iter().any(|g| g.i == o.beam);
                let told = !matches!(o.fate, super::super::JumpOutFate::NoGap(_));
                prop_assert_eq!(opens, told, "{:?} among {:?}", o, both);
            }
            prop_assert!(both.iter().all(|g| fates.iter().any(|o| o.beam == g.i)));
        }
    }

    #[test]
    fn jump_outs_by_hand() {
        // 1.0 -> 4.0 jumps out by 3 m; 4.0 -> 1.0 comes nearer, no jump out;
        // 1.0 -> 2.4 is 1.4 m, under 1.5; 2.4 -> 20 m is past range_max
        // (12): no return, a jump out; 20 m returns nothing, so opens none.
        let s = scan(vec![1.0, 1.0, 4.0, 4.0, 1.0, 2.4, 20.0, 1.0]);
        assert_eq!(jump_outs(&s, 1.5), [1, 5]);
        // Exactly 1.5 m further is no jump "more than" 1.5 m.
        assert_eq!(jump_outs(&scan(vec![1.0, 2.5]), 1.5), Vec::<usize>::new());
        // A full turn: the last beam (1 m) is followed by the first (5 m).
        let mut ring = scan(vec![5.0, 5.0, 5.0, 1.0]);
        ring.angle_increment = std::f32::consts::TAU / 4.0;
        assert_eq!(jump_outs(&ring, 1.5), [3]);
        assert!(jump_outs(&scan(vec![]), 1.5).is_empty());
    }

    #[test]
    fn no_jump_out_hides_a_gap_inside_it_by_hand() {
        // Beam 2 at 3.2 m, then an open room at 8 m: every beam up to 12
        // lies over 1.5 m beyond it, and beam 12 (4.6 m) is near 3.2 again
        // but continues its neighbour's surface: beam 2 opens no gap. Inside
        // it a mirror seen far off: its edges at 6.4 m (beam 5) and 5.0 m
        // (beam 10), the room behind it at 8.2 m. As in the lab's frame 139,
        // where the mirror was lost until the search went on from beam 3.
        let s = scan(vec![
            3.2, 3.2, 3.2, 8.1, 8.1, 6.4, 8.2, 8.2, 8.2, 8.2, 5.0, 4.8, 4.6, 4.4,
        ]);
        let gaps = find_gaps(&s, 1.5, 3);
        assert_eq!(
            gaps.iter().map(|g| (g.i, g.j)).collect::<Vec<_>>(),
            [(5, 10)]
        );
        assert_eq!(gaps_beam_by_beam(&s, 1.5, 3), gaps);
        // Nor does one that opens a gap: a doorway at 4 m between edges at
        // 1 m (beams 2 and 13), and through it a mirror at 4 m showing 7 m
        // (beams 5 and 9 its edges). Both are gaps.
        let nested = scan(vec![
            1.0, 1.0, 1.0, 4.0, 4.0, 4.0, 7.0, 7.0, 7.0, 4.0, 4.0, 4.0, 4.0, 1.0, 1.0,
        ]);
        let both = find_gaps(&nested, 1.5, 3);
        assert_eq!(
            both.iter().map(|g| (g.i, g.j)).collect::<Vec<_>>(),
            [(2, 13), (5, 9)]
        );
        assert_eq!(gaps_beam_by_beam(&nested, 1.5, 3), both);
    }

    #[test]
    fn a_gap_over_half_a_turn_is_none_and_hides_none_by_hand() {
        // A full turn of 36 ten-degree beams: a pillar at 1 m over beams
        // 0..=2, a room at 5 m, and in its wall a mirror over beams 10..=14
        // showing 9 m. Round from the pillar's edge (beam 2) to its other
        // edge (beam 0, counted on as 36) lie 34 beams, 340 deg: no line
        // seen from the laser spans that, so no gap; the mirror's is (9, 15).
        let mut ranges = vec![5.0; 36];
        ranges[..3].fill(1.0);
        ranges[10..15].fill(9.0);
        let mut s = scan(ranges);
        s.angle_increment = 10f32.to_radians();
        let gaps = find_gaps_both_ways(&s, 1.5, 3);
        assert_eq!(
            gaps.iter().map(|g| (g.i, g.j)).collect::<Vec<_>>(),
            [(9, 15)]
        );
        assert_eq!(gaps_beam_by_beam(&s, 1.5, 3), find_gaps(&s, 1.5, 3));
        // 17 steps of 10 deg are under half a turn; 19 are not (18 lie
        // within rounding of it: 10 deg in f32 is a little short).
        assert!(under_half_a_turn(&s, 17) && !under_half_a_turn(&s, 19));
    }

    #[test]
    fn a_gap_through_the_seam_of_a_full_turn_by_hand() {
        // Twelve 30-degree beams: a wall at 2 m with a mirror over beams
        // 10, 11, 0 and 1 (the phantom at 5 m). Beam 11 is beside beam 0.
        let mut s = scan(vec![
            5.0, 5.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 5.0, 5.0,
        ]);
        s.angle_increment = 30f32.to_radians();
        let gaps = find_gaps(&s, 1.5, 3);
        // From beam 9 round to beam 2, counted on as 14: beams 10, 11, 0, 1.
        assert_eq!(
            gaps.iter().map(|g| (g.i, g.j)).collect::<Vec<_>>(),
            [(9, 14)]
        );
        let g = &gaps[0];
        assert_eq!(g.end_beam(12), 2);
        assert_eq!(g.beams(12).collect::<Vec<_>>(), [10, 11, 0, 1]);
        assert_eq!((Some(g.p_i), Some(g.p_j)), (s.point(9), s.point(2)));
        // Read back, the same gap, once.
        assert_eq!(find_gaps_both_ways(&s, 1.5, 3), gaps);
        // Jumping out at the last beam: beam 11 to beam 0.
        let mut last = scan(vec![
            5.0, 5.0, 5.0, 5.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0,
        ]);
        last.angle_increment = 30f32.to_radians();
        let g = find_gaps(&last, 1.5, 3);
        assert_eq!(g.iter().map(|g| (g.i, g.j)).collect::<Vec<_>>(), [(11, 16)]);
        assert_eq!(g[0].beams(12).collect::<Vec<_>>(), [0, 1, 2, 3]);
        // Half a turn has an edge there: no gap.
        s.angle_increment = 15f32.to_radians();
        assert_eq!(find_gaps_both_ways(&s, 1.5, 3), []);
        last.angle_increment = 15f32.to_radians();
        assert_eq!(find_gaps_both_ways(&last, 1.5, 3), []);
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
    fn a_gap_measured_from_its_far_edge_is_found_reading_back() {
        // A mirror's near edge at 1 m (beam 3), four beams of the room behind
        // it at 5 m, its far edge at 2.7 m (beam 8) and the wall going on
        // beyond it. Read forwards (Eq. 3-5 from beam 3) no beam is within
        // 1.5 m of 1 m again; read back from beam 8, beam 3 is (1 - 2.7 <=
        // 1.5), and beam 7 stands out from it: the gap 3..8.
        let ranges = vec![1.0, 1.0, 1.0, 1.0, 5.0, 5.0, 5.0, 5.0, 2.7, 2.8, 2.9, 3.0];
        let s = scan(ranges.clone());
        assert_eq!(find_gaps(&s, 1.5, 3), []);
        let both = find_gaps_both_ways(&s, 1.5, 3);
        assert_eq!(both.len(), 1, "{both:?}");
        let g = &both[0];
        assert_eq!((g.i, g.j), (3, 8));
        assert_eq!((Some(g.p_i), Some(g.p_j)), (s.point(3), s.point(8)));
        // Numbered the other way (beam k is the other's 11 - k), the same
        // beams give the same gap.
        let mut back = scan(ranges.into_iter().rev().collect());
        back.angle_min = 0.11;
        back.angle_increment = -0.01;
        let b = find_gaps_both_ways(&back, 1.5, 3);
        assert_eq!(b.iter().map(|g| (g.i, g.j)).collect::<Vec<_>>(), [(3, 8)]);
        let d = |p: Point2, q: Point2| (p[0] - q[0]).hypot(p[1] - q[1]);
        // Its beam 3 is the other's beam 8.
        assert!(d(b[0].p_i, g.p_j) < 1e-6 && d(b[0].p_j, g.p_i) < 1e-6);
        // A gap found both ways is listed once.
        let flush = scan(vec![1.0, 1.0, 1.0, 1.0, 5.0, 5.0, 5.0, 5.0, 1.0, 1.0, 1.0]);
        assert_eq!(
            find_gaps_both_ways(&flush, 1.5, 3),
            find_gaps(&flush, 1.5, 3)
        );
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
