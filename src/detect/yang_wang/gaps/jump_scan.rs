//! Whether a block of sixteen beams holds a jump out (SSE2): four beams at a
//! time, the returns tested against the limits and their neighbours' ranges
//! against the jump, with one mask for the block. Every frame's gap pass
//! tests every beam so; on corridor60 (callgrind) the pass went from 2.28M to
//! 2.04M instructions against the compiler's own vectorisation of the
//! beam-by-beam test ([`super::any_pair`], the portable path and this one's oracle).

use std::arch::x86_64::*;

use super::BLOCK;
use crate::record::Scan;

/// The test of [`super::next_jump_out`] for whole blocks: some beam `k`
/// returns (within `lo..=hi`) while beam `k + 1` does not or lies more than
/// `jump` beyond it, in `f32` as the beam-by-beam test computes it.
pub(super) struct JumpOut {
    lo: __m128,
    hi: __m128,
    jump: __m128,
}

// The blocks are read four beams at a time.
const _: () = assert!(BLOCK.is_multiple_of(4));

impl JumpOut {
    /// The test for a sweep's limits `lo..=hi` (made finite as
    /// `Scan::in_limits` makes them) and `jump`.
    pub(super) fn new(lo: f32, hi: f32, jump: f32) -> Self {
        let (lo, hi) = Scan::finite_limits(lo, hi);
        // SAFETY: SSE2 is part of x86_64.
        unsafe {
            JumpOut {
                lo: _mm_set1_ps(lo),
                hi: _mm_set1_ps(hi),
                jump: _mm_set1_ps(jump),
            }
        }
    }

    /// Whether a beam of `block[..BLOCK]` jumps out to its successor.
    #[inline]
    pub(super) fn any(&self, block: &[f32; BLOCK + 1]) -> bool {
        let p = block.as_ptr();
        // SAFETY: SSE2 is part of x86_64; the loads read block[k..k + 4] and
        // block[k + 1..k + 5] for k + 4 <= BLOCK, within its BLOCK + 1 floats.
        unsafe {
            let within = |r: __m128| _mm_and_ps(_mm_cmpge_ps(r, self.lo), _mm_cmple_ps(r, self.hi));
            let mut any = _mm_setzero_ps();
            for k in (0..BLOCK).step_by(4) {
                let a = _mm_loadu_ps(p.add(k));
                let b = _mm_loadu_ps(p.add(k + 1));
                // NaN fails every comparison, as in the scalar test.
                let far = _mm_or_ps(
                    _mm_andnot_ps(within(b), _mm_castsi128_ps(_mm_set1_epi32(-1))),
                    _mm_cmpgt_ps(_mm_sub_ps(b, a), self.jump),
                );
                any = _mm_or_ps(any, _mm_and_ps(within(a), far));
            }
            _mm_movemask_ps(any) != 0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{any_pair, jumps_out};
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_block_jumps_out_where_one_beam_does_by_hand() {
        let test = JumpOut::new(0.05, 12.0, 1.5);
        let mut block = [2.0f32; BLOCK + 1];
        assert!(!test.any(&block));
        // The last pair (beam 15 to the 17th range, read only as a neighbour).
        block[BLOCK] = 4.0;
        assert!(test.any(&block));
        // A return beside no return jumps out; no return beside anything does not.
        block[BLOCK] = 2.0;
        block[6] = f32::NAN;
        assert!(test.any(&block));
        block[5] = 50.0;
        block[6] = 2.0;
        assert!(test.any(&block), "beam 4 to an out-of-range 5");
        // 3.0 then 4.5 onwards: a jump of 1.5, out only for a threshold under it.
        let mut block = [4.5f32; BLOCK + 1];
        block[0] = 3.0;
        assert!(!JumpOut::new(0.05, 12.0, 1.5).any(&block));
        assert!(JumpOut::new(0.05, 12.0, 1.4).any(&block));
        // Beams without a return beside each other never jump out, nor do the
        // returns after them that continue their surface.
        let mut block = [2.0f32; BLOCK + 1];
        block[..9].copy_from_slice(&[
            f32::NAN,
            50.0,
            f32::INFINITY,
            0.01,
            f32::NAN,
            50.0,
            50.0,
            f32::NAN,
            0.0,
        ]);
        assert!(!JumpOut::new(0.05, 12.0, 1.5).any(&block));
        assert!(!JumpOut::new(0.05, 12.0, 1.5).any(&[f32::NAN; BLOCK + 1]));
        // Infinite limits: every finite range returns, an infinite one does not.
        block[9] = f32::INFINITY;
        assert!(JumpOut::new(f32::NEG_INFINITY, f32::INFINITY, 1.5).any(&block));
    }

    proptest! {
        /// The block's mask holds exactly when one of its pairs jumps out,
        /// beam by beam, whatever the ranges and limits.
        #[test]
        fn the_mask_is_the_beam_by_beam_test(
            block in prop::array::uniform17(prop_oneof![
                4 => 1.0f32..3.0,
                2 => 4.0f32..9.0,
                1 => Just(f32::NAN),
                1 => Just(f32::INFINITY),
                1 => Just(f32::NEG_INFINITY),
                1 => Just(0.01f32),
                1 => Just(50.0f32),
            ]),
            limits in prop_oneof![Just((0.05f32, 12.0f32)), Just((f32::NEG_INFINITY, f32::INFINITY)), Just((0.0, 8.0))],
            jump in 0.5f32..3.0,
        ) {
            let (lo, hi) = limits;
            prop_assert_eq!(JumpOut::new(lo, hi, jump).any(&block), any_pair(&block, jumps_out(lo, hi, jump)));
        }

        /// Blocks that mostly do not jump out: beams without a return, then
        /// returns continuing one surface, or the other way round (which
        /// jumps out once, at the last return).
        #[test]
        fn the_mask_holds_no_false_jump(
            lost in prop::collection::vec(prop_oneof![Just(f32::NAN), Just(f32::INFINITY), Just(0.01f32), Just(50.0f32)], 0..=BLOCK + 1),
            surface in prop::array::uniform17(2.0f32..2.4),
            returns_first in any::<bool>(),
        ) {
            let mut block = surface;
            let k = lost.len();
            if returns_first {
                block[BLOCK + 1 - k..].copy_from_slice(&lost);
            } else {
                block[..k].copy_from_slice(&lost);
            }
            let want = any_pair(&block, jumps_out(0.05, 12.0, 0.5));
            prop_assert_eq!(JumpOut::new(0.05, 12.0, 0.5).any(&block), want);
            prop_assert_eq!(want, returns_first && k > 0 && k <= BLOCK);
        }
    }
}
