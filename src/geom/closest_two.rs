//! The nearest point of a run of points and the runner-up's distance, looked
//! at without a branch per point.
//!
//! A search that walks points one by one and keeps the best so far pays for
//! every branch the predictor misses ("is this one nearer?"), about ten
//! nanoseconds a point on a sweep's returns. Computing the squared distance of
//! every point of a short run and keeping the two smallest by minimum and
//! maximum costs about one: for runs of tens of points, looking at them all
//! beats deciding which to look at.

use std::ops::Range;

use super::{Point2, dist2};

/// The nearest of the points looked at so far and the runner-up's squared
/// distance. Of equally near points the one with the lowest index is the
/// nearest (as looking at every point in order with `<` finds); the other
/// then counts as the runner-up, at the same distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestTwo {
    /// Squared distance of the nearest (infinite while none).
    pub best2: f64,
    /// Its index (meaningless while `best2` is infinite).
    pub index: usize,
    /// Squared distance of the runner-up (infinite while none).
    pub next2: f64,
}

impl Default for ClosestTwo {
    fn default() -> Self {
        ClosestTwo {
            best2: f64::INFINITY,
            index: usize::MAX,
            next2: f64::INFINITY,
        }
    }
}

impl ClosestTwo {
    /// Both looked-at sets together. Selects, not branches: which set holds
    /// the nearest is a coin toss (the SSE2 lanes' even and odd points).
    #[inline]
    pub fn merge(self, other: ClosestTwo) -> ClosestTwo {
        let take =
            other.best2 < self.best2 || (other.best2 == self.best2 && other.index < self.index);
        let mask = (take as usize).wrapping_neg();
        // The runner-up: either set's second, or the first of the set that lost.
        ClosestTwo {
            best2: if take { other.best2 } else { self.best2 },
            index: self.index ^ ((self.index ^ other.index) & mask),
            next2: self
                .next2
                .min(other.next2)
                .min(if take { self.best2 } else { other.best2 }),
        }
    }
}

/// Runs of points being looked at for the two nearest to `q`.
pub struct Looking {
    #[cfg(target_arch = "x86_64")]
    lanes: sse2::Lanes,
    #[cfg(not(target_arch = "x86_64"))]
    found: ClosestTwo,
    #[cfg(not(target_arch = "x86_64"))]
    q: Point2,
}

impl Looking {
    /// Nothing looked at yet.
    #[inline]
    pub fn new(q: Point2) -> Self {
        Looking {
            #[cfg(target_arch = "x86_64")]
            lanes: sse2::Lanes::new(q),
            #[cfg(not(target_arch = "x86_64"))]
            found: ClosestTwo::default(),
            #[cfg(not(target_arch = "x86_64"))]
            q,
        }
    }

    /// Looks at `points[run]` less the positions in `exclude` (a range
    /// ending before it starts excludes nothing, as `contains` says; one
    /// running past the last point goes on from the first, as a gap through
    /// the seam of a full turn does), the part of `run` past `points` left
    /// out: what a survey of a window of a sweep less a gap's beams looks at.
    #[inline]
    pub fn look_at_except(&mut self, points: &[Point2], run: Range<usize>, exclude: &Range<usize>) {
        let n = points.len();
        let (a, b) = (run.start, run.end.min(n));
        let (e0, e1) = (exclude.start, exclude.end.max(exclude.start));
        // Left out: e0..e1 up to the last point, and what lies past it
        // counted on from the first (nothing when it ends before the last).
        let (w0, w1) = (e0.saturating_sub(n), e1.saturating_sub(n));
        let (d0, d1) = (e0.min(n), e1.min(n));
        // What is left, in index order.
        for (a, b) in [(a, b.min(w0)), (a.max(w1), b.min(d0)), (a.max(d1), b)] {
            if a < b {
                self.look_at(&points[a..b], a);
            }
        }
    }

    /// Looks at `points`, the first of which has index `first`. Points with
    /// a NaN coordinate (beams without a return) are skipped. Each distance
    /// is [`dist2`] to the bit. Runs must come in the order of their indices:
    /// of equally near points, the one looked at first is the nearest.
    #[inline]
    pub fn look_at(&mut self, points: &[Point2], first: usize) {
        #[cfg(target_arch = "x86_64")]
        self.lanes.look_at(points, first);
        #[cfg(not(target_arch = "x86_64"))]
        {
            self.found = self.found.merge(one_by_one(points, first, self.q));
        }
    }

    /// The nearest of every point looked at, and the runner-up.
    #[inline]
    pub fn finish(self) -> ClosestTwo {
        #[cfg(target_arch = "x86_64")]
        return self.lanes.finish();
        #[cfg(not(target_arch = "x86_64"))]
        return self.found;
    }
}

/// [`Looking`] a point at a time (the portable path, and the oracle of the
/// SSE2 one's test).
#[cfg_attr(target_arch = "x86_64", allow(dead_code))]
pub fn one_by_one(points: &[Point2], first: usize, q: Point2) -> ClosestTwo {
    let mut c = ClosestTwo::default();
    for (k, &p) in points.iter().enumerate() {
        let d2 = dist2(p, q);
        if d2 < c.best2 {
            c.next2 = c.best2;
            (c.best2, c.index) = (d2, first + k);
        } else if d2 < c.next2 {
            c.next2 = d2;
        }
    }
    c
}

#[cfg(target_arch = "x86_64")]
mod sse2 {
    use super::{ClosestTwo, Point2};
    use std::arch::x86_64::*;

    /// Two lanes, taking points in pairs: each keeps its own nearest (with
    /// its index, held as a double: exact below 2^53, read back as an i32
    /// when both fit one) and runner-up.
    pub struct Lanes {
        qx: __m128d,
        qy: __m128d,
        lo: __m128d,
        hi: __m128d,
        idx: __m128d,
    }

    impl Lanes {
        #[inline]
        pub fn new(q: Point2) -> Self {
            // SAFETY (every intrinsic here): SSE2 is part of x86_64 itself.
            unsafe {
                let inf = _mm_set1_pd(f64::INFINITY);
                Lanes {
                    qx: _mm_set1_pd(q[0]),
                    qy: _mm_set1_pd(q[1]),
                    lo: inf,
                    hi: inf,
                    idx: _mm_set1_pd(-1.0),
                }
            }
        }

        /// Looks at `points`, the first with index `first`.
        #[inline]
        pub fn look_at(&mut self, points: &[Point2], first: usize) {
            // SAFETY: SSE2 is part of x86_64; every load reads within
            // `points` (pairs below `pairs * 2`, then the last one).
            unsafe {
                let (qx, qy) = (self.qx, self.qy);
                let (mut lo, mut hi, mut idx) = (self.lo, self.hi, self.idx);
                let inf = _mm_set1_pd(f64::INFINITY);
                // One pair: `p0` in the first lane, `p1` in the second, `at` their indices.
                let mut pair = |p0: __m128d, p1: __m128d, at: __m128d| {
                    let dx = _mm_sub_pd(_mm_unpacklo_pd(p0, p1), qx);
                    let dy = _mm_sub_pd(_mm_unpackhi_pd(p0, p1), qy);
                    // dist2: dx * dx + dy * dy, in that order.
                    let d = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
                    // minpd returns its second operand when either is NaN: NaN -> inf.
                    let d = _mm_min_pd(d, inf);
                    let nearer = _mm_cmplt_pd(d, lo);
                    hi = _mm_min_pd(hi, _mm_max_pd(lo, d));
                    lo = _mm_min_pd(d, lo);
                    idx = _mm_or_pd(_mm_and_pd(nearer, at), _mm_andnot_pd(nearer, idx));
                };
                let base = points.as_ptr() as *const f64;
                let pairs = points.len() / 2;
                let mut at = _mm_set_pd(first as f64 + 1.0, first as f64);
                let two = _mm_set1_pd(2.0);
                for k in 0..pairs {
                    let p0 = _mm_loadu_pd(base.add(4 * k));
                    let p1 = _mm_loadu_pd(base.add(4 * k + 2));
                    pair(p0, p1, at);
                    at = _mm_add_pd(at, two);
                }
                if points.len() % 2 == 1 {
                    // The last one alone, beside a point that is not there (NaN).
                    let p0 = _mm_loadu_pd(base.add(4 * pairs));
                    pair(p0, _mm_set1_pd(f64::NAN), at);
                }
                (self.lo, self.hi, self.idx) = (lo, hi, idx);
            }
        }

        #[inline]
        pub fn finish(self) -> ClosestTwo {
            let mut lanes = [[0.0; 2]; 3];
            let mut index = [0i32; 4];
            // SAFETY: SSE2 is part of x86_64; each store fills one [f64; 2]
            // or the [i32; 4].
            let small = unsafe {
                _mm_storeu_pd(lanes[0].as_mut_ptr(), self.lo);
                _mm_storeu_pd(lanes[1].as_mut_ptr(), self.hi);
                _mm_storeu_pd(lanes[2].as_mut_ptr(), self.idx);
                // Both indices at once, truncated (they are whole numbers):
                // one instruction where `as usize` takes a saturating
                // sequence per lane, when both fit an i32 (a sweep's beams do).
                _mm_storeu_si128(
                    index.as_mut_ptr() as *mut __m128i,
                    _mm_cvttpd_epi32(self.idx),
                );
                _mm_movemask_pd(_mm_cmpge_pd(self.idx, _mm_set1_pd(i32::MAX as f64))) == 0
            };
            // -1 (nothing nearer than infinity) becomes 0; best2 is infinite then.
            let lane = |l: usize| ClosestTwo {
                best2: lanes[0][l],
                index: if small {
                    index[l].max(0) as usize
                } else {
                    lanes[2][l] as usize
                },
                next2: lanes[1][l],
            };
            lane(0).merge(lane(1))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The nearest of `points` (the first with index `first`) and the runner-up.
    fn of(points: &[Point2], first: usize, q: Point2) -> ClosestTwo {
        let mut l = Looking::new(q);
        l.look_at(points, first);
        l.finish()
    }

    #[test]
    fn by_hand() {
        // Distances from the origin: 3, NaN, 1, 2, 1 (a tie with index 2), 5.
        let pts = [
            [3.0, 0.0],
            [f64::NAN, 0.0],
            [0.0, 1.0],
            [0.0, -2.0],
            [-1.0, 0.0],
            [3.0, 4.0],
        ];
        let c = of(&pts, 10, [0.0, 0.0]);
        assert_eq!((c.best2, c.index, c.next2), (1.0, 12, 1.0));
        // Without the tie: the runner-up is 2^2.
        let c = of(&pts[..4], 10, [0.0, 0.0]);
        assert_eq!((c.best2, c.index, c.next2), (1.0, 12, 4.0));
        // One point, and none.
        let c = of(&pts[3..4], 0, [0.0, 0.0]);
        assert_eq!((c.best2, c.index, c.next2), (4.0, 0, f64::INFINITY));
        let c = of(&pts[1..2], 0, [0.0, 0.0]);
        assert_eq!((c.best2, c.next2), (f64::INFINITY, f64::INFINITY));
        // Two runs: the earlier index wins the tie.
        let mut l = Looking::new([0.0, 0.0]);
        l.look_at(&pts[..3], 0);
        l.look_at(&pts[3..], 3);
        let c = l.finish();
        assert_eq!((c.best2, c.index, c.next2), (1.0, 2, 1.0));
        // Indices past an i32 (numbered from 3e9): the nearest's is still exact.
        let c = of(&pts, 3_000_000_000, [0.0, 0.0]);
        assert_eq!((c.best2, c.index), (1.0, 3_000_000_002));
        // The first past it, 2^31 (an i32 would wrap it), and the last within it.
        let c = of(&pts[..3], (1 << 31) - 2, [0.0, 0.0]);
        assert_eq!(c.index, 1 << 31);
        let c = of(&pts[..4], (1 << 31) - 3, [0.0, 0.0]);
        assert_eq!(c.index, (1 << 31) - 1);
    }

    #[test]
    fn long_runs_by_hand() {
        // Twelve points from the origin: distances 9 - k for k = 0..12 but
        // for a NaN at 4 and the nearest, 0.5, twice: at 6 (one lane) and at
        // 9 (the other).
        let mut pts: Vec<Point2> = (0..12).map(|k| [9.0 - k as f64, 0.0]).collect();
        pts[4] = [f64::NAN, 0.0];
        pts[6] = [0.0, 0.5];
        pts[9] = [-0.5, 0.0];
        pts[11] = [0.0, -3.0];
        // The first of the two equally near is the nearest, the other the runner-up.
        let c = of(&pts, 100, [0.0, 0.0]);
        assert_eq!((c.best2, c.index, c.next2), (0.25, 106, 0.25));
        // Without the tie, and with a point 0.7 away added at 12, the
        // runner-up is 0.49; numbered past 2^31.
        pts[9] = [3.0, 3.0];
        pts.extend([[0.0, 0.7], [f64::NAN, 1.0]]);
        let c = of(&pts, 1 << 31, [0.0, 0.0]);
        assert_eq!((c.best2, c.index), (0.25, (1 << 31) + 6));
        assert!((c.next2 - 0.49).abs() < 1e-15, "{}", c.next2);
        // A tie within one lane: points 1 and 5.
        let mut pts = vec![[5.0, 5.0]; 8];
        pts[1] = [0.5, 0.0];
        pts[5] = [0.0, 0.5];
        let c = of(&pts, 0, [0.0, 0.0]);
        assert_eq!((c.best2, c.index, c.next2), (0.25, 1, 0.25));
    }

    proptest! {
        /// The same nearest, index and runner-up as one point at a time, on
        /// runs of every length with returns missing and ties on a grid.
        #[test]
        fn looks_as_one_point_at_a_time_does(
            pts in prop::collection::vec(
                prop_oneof![
                    (-4i32..4, -4i32..4).prop_map(|(x, y)| [x as f64 * 0.5, y as f64 * 0.5]),
                    (-3.0f64..3.0, -3.0f64..3.0).prop_map(|(x, y)| [x, y]),
                    Just([f64::NAN, f64::NAN]),
                ],
                0..40,
            ),
            first in 0usize..1000,
            // From the grid too, where equally near points abound.
            q in prop_oneof![
                (-3.0f64..3.0, -3.0f64..3.0),
                (-4i32..4, -4i32..4).prop_map(|(x, y)| (x as f64 * 0.5, y as f64 * 0.5)),
            ],
        ) {
            let q = [q.0, q.1];
            // In two runs, as a window split by an excluded gap is looked at.
            let cut = pts.len() / 3;
            let mut l = Looking::new(q);
            l.look_at(&pts[..cut], first);
            l.look_at(&pts[cut..], first + cut);
            let c = l.finish();
            let want = one_by_one(&pts, first, q);
            prop_assert_eq!(c.best2.to_bits(), want.best2.to_bits());
            prop_assert_eq!(c.next2.to_bits(), want.next2.to_bits());
            if want.best2.is_finite() {
                prop_assert_eq!(c.index, want.index);
            }
        }
    }
}
