//! A sweep's end points by beam, four beams at a time.
//!
//! Every frame with a gap turns all of its ranges into points (the index the
//! nearest-return searches walk). Written beam by beam, the loop took 12.6
//! instructions a beam (callgrind, corridor60): each range is tested,
//! widened to a double and broadcast to both coordinates on its own. With
//! SSE2 a block of four ranges is tested against the limits at once, widened
//! in pairs and multiplied into the directions: 8.3 a beam.

use crate::geom::Point2;

/// `ranges[k] * dirs[k]` for every beam (as many as the shorter of the two
/// has), NaN in both coordinates where the range lies outside `lo..=hi` or
/// is NaN. `lo` and `hi` must be finite or the range test is the wrong one:
/// pass [`super::Scan`]'s limits with infinities made the largest finite
/// floats (what `Scan::in_limits` tests). Each point is `[r * d[0], r * d[1]]`
/// with `r` the range widened to `f64`, to the bit.
pub fn end_points(ranges: &[f32], dirs: &[Point2], lo: f32, hi: f32) -> Vec<Point2> {
    let n = ranges.len().min(dirs.len());
    let mut out = Vec::with_capacity(n);
    #[cfg(target_arch = "x86_64")]
    sse2::extend(&mut out, &ranges[..n], &dirs[..n], lo, hi);
    let done = out.len();
    out.extend(
        ranges[done..n]
            .iter()
            .zip(&dirs[done..n])
            .map(|(&r, d)| one(r, *d, lo, hi)),
    );
    out
}

/// One beam's end point (the portable path, the tail of the SSE2 one, and
/// the oracle of its test).
#[inline]
fn one(r: f32, d: Point2, lo: f32, hi: f32) -> Point2 {
    let r = if (r >= lo) & (r <= hi) {
        r as f64
    } else {
        f64::NAN
    };
    [r * d[0], r * d[1]]
}

#[cfg(target_arch = "x86_64")]
mod sse2 {
    use super::Point2;
    use std::arch::x86_64::*;

    /// Appends the points of the whole blocks of four beams of `ranges`
    /// (`dirs` as long) to `out`, which has room for them.
    pub fn extend(out: &mut Vec<Point2>, ranges: &[f32], dirs: &[Point2], lo: f32, hi: f32) {
        let blocks = ranges.len() / 4;
        let start = out.len();
        let spare = out.spare_capacity_mut();
        assert!(spare.len() >= 4 * blocks && dirs.len() >= 4 * blocks);
        let dst = spare.as_mut_ptr() as *mut f64;
        // SAFETY: SSE2 is part of x86_64. Block b reads ranges[4b..4b + 4]
        // and dirs[4b..4b + 4], and writes the spare slots 4b..4b + 4: all
        // within the slices (checked above). Those slots then hold
        // initialised points, so the length may cover them.
        unsafe {
            let (lo4, hi4) = (_mm_set1_ps(lo), _mm_set1_ps(hi));
            let nan4 = _mm_set1_ps(f32::NAN);
            let r_ptr = ranges.as_ptr();
            let d_ptr = dirs.as_ptr() as *const f64;
            for b in 0..blocks {
                let k = 4 * b;
                let r = _mm_loadu_ps(r_ptr.add(k));
                // In the limits (NaN fails both), else NaN: widened, NaN stays NaN.
                let ok = _mm_and_ps(_mm_cmpge_ps(r, lo4), _mm_cmple_ps(r, hi4));
                let r = _mm_or_ps(_mm_and_ps(ok, r), _mm_andnot_ps(ok, nan4));
                let r01 = _mm_cvtps_pd(r);
                let r23 = _mm_cvtps_pd(_mm_movehl_ps(r, r));
                let beam = |i: usize, rr: __m128d| {
                    let d = _mm_loadu_pd(d_ptr.add(2 * (k + i)));
                    _mm_storeu_pd(dst.add(2 * (k + i)), _mm_mul_pd(rr, d));
                };
                beam(0, _mm_unpacklo_pd(r01, r01));
                beam(1, _mm_unpackhi_pd(r01, r01));
                beam(2, _mm_unpacklo_pd(r23, r23));
                beam(3, _mm_unpackhi_pd(r23, r23));
            }
            out.set_len(start + 4 * blocks);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn end_points_by_hand() {
        // Five beams (one block of four and a tail): in range, too short,
        // NaN, too long, in range; directions +x, +y, -x, -y, (0.6, 0.8).
        let ranges = [2.0, 0.01, f32::NAN, 40.0, 5.0];
        let dirs = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0], [0.6, 0.8]];
        let p = end_points(&ranges, &dirs, 0.05, 30.0);
        assert_eq!(p.len(), 5);
        assert_eq!(p[0], [2.0, 0.0]);
        assert!(p[1..4].iter().all(|p| p[0].is_nan() && p[1].is_nan()));
        assert_eq!(p[4], [5.0 * 0.6, 5.0 * 0.8]);
        // The limits themselves are returns; a range of 0.1 is 0.1f32 widened.
        let p = end_points(&[0.05, 30.0, 0.1, 1.0], &dirs[..4], 0.05, 30.0);
        assert_eq!(p[0], [0.05f32 as f64, 0.0]);
        assert_eq!(p[1], [0.0, 30.0]);
        assert_eq!(p[2], [-(0.1f32 as f64), 0.0]);
        // Mismatched lengths: as many as the shorter.
        assert_eq!(end_points(&ranges, &dirs[..2], 0.05, 30.0).len(), 2);
        assert!(end_points(&[], &dirs, 0.05, 30.0).is_empty());
    }

    proptest! {
        /// Four at a time or one at a time, the same points to the bit.
        #[test]
        fn blocks_match_one_beam_at_a_time(
            beams in prop::collection::vec((
                prop_oneof![0.0f32..40.0, Just(f32::NAN), Just(f32::INFINITY), Just(0.05f32), Just(30.0f32)],
                -4.0f64..4.0,
            ), 0..40),
        ) {
            let ranges: Vec<f32> = beams.iter().map(|b| b.0).collect();
            let dirs: Vec<Point2> = beams.iter().map(|b| [b.1.cos(), b.1.sin()]).collect();
            let got = end_points(&ranges, &dirs, 0.05, 30.0);
            prop_assert_eq!(got.len(), beams.len());
            for (k, p) in got.iter().enumerate() {
                let want = one(ranges[k], dirs[k], 0.05, 30.0);
                let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                prop_assert!(same(p[0], want[0]) && same(p[1], want[1]), "beam {}: {:?} {:?}", k, p, want);
            }
        }
    }
}
