//! One laser sweep, as in `sensor_msgs/msg/LaserScan`.

use std::cell::RefCell;
use std::rc::Rc;

use super::end_points::end_points;
use crate::geom::Point2;

/// What fixes a sweep's beam directions: angle_min and angle_increment (as
/// bits) and the beam count.
type GeometryKey = (u32, u32, usize);

/// Unit beam directions `(cos, sin)`, shared between sweeps of one geometry.
pub type Directions = Rc<[[f64; 2]]>;

/// The top of the intensity scale the recording contract expects (8 bits;
/// ../shared/spec/recording.md): Zhu et al.'s threshold (250) is on it.
pub const INTENSITY_SCALE_MAX: f32 = 255.0;

/// The factor (`[laser] intensity_scale`) that brings intensities whose
/// largest is `brightest` to the top of the 8-bit scale, when they are off
/// it: past 255, or no more than 1 (a driver reporting 0-1). `None` on the
/// scale, and for no intensity above zero.
pub fn intensity_scale_for(brightest: f32) -> Option<f64> {
    let off = brightest > INTENSITY_SCALE_MAX || (brightest > 0.0 && brightest <= 1.0);
    (off && brightest.is_finite()).then(|| INTENSITY_SCALE_MAX as f64 / brightest as f64)
}

/// A laser sweep in the laser frame.
///
/// Beam `i` points at `angle_min + i * angle_increment` and was measured at
/// `stamp + i * time_increment`. `intensities` is either empty or as long as
/// `ranges` (the reader checks this).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scan {
    /// `header.frame_id` of the scan.
    pub frame_id: String,
    /// Angle of beam 0, radians.
    pub angle_min: f32,
    /// Angle between consecutive beams, radians (non-zero, finite).
    pub angle_increment: f32,
    /// Time between consecutive beams, seconds.
    pub time_increment: f32,
    /// Time between scans, seconds.
    pub scan_time: f32,
    /// Shortest valid range, metres.
    pub range_min: f32,
    /// Longest valid range, metres.
    pub range_max: f32,
    /// Ranges in metres; see [`Scan::is_return`] for what counts as a return.
    pub ranges: Vec<f32>,
    /// Intensities (8-bit scale expected, 0-255), or empty.
    pub intensities: Vec<f32>,
    /// The direction each beam's return (and intensity) was measured along,
    /// radians in the laser frame at the stamp, or empty: along its bearing.
    /// Only a deskewed sweep has them ([`super::deskewed_scan`]): a laser
    /// that moved while it swept measured the return now at bearing `k`
    /// along another direction (turned by the laser's turn, and from where
    /// it was then), and Zhu et al.'s mirror line is perpendicular to that
    /// one (Eq. 2-5). No file holds them.
    pub headings: Vec<f32>,
}

impl Scan {
    /// Number of beams.
    pub fn len(&self) -> usize {
        self.ranges.len()
    }

    /// Whether the scan has no beams.
    pub fn is_empty(&self) -> bool {
        self.ranges.is_empty()
    }

    /// Whether the beams go once round, to within half a beam: beam 0 then
    /// continues the last beam, and the sweep has no edge.
    pub fn covers_full_turn(&self) -> bool {
        let inc = (self.angle_increment as f64).abs();
        self.len() as f64 * inc >= std::f64::consts::TAU - 0.5 * inc
    }

    /// Angle of beam `i` in the laser frame, radians.
    pub fn beam_angle(&self, i: usize) -> f64 {
        self.angle_min as f64 + i as f64 * self.angle_increment as f64
    }

    /// The sweep of a laser mounted upside down (its z axis down) as an
    /// upright laser at the same place and heading sees it: beam `i`, at
    /// `t = angle_min + i * angle_increment` in the laser's own frame, points
    /// at `-t` in the upright one, so both angles are negated (exactly, in
    /// f32). Each beam keeps its index, range, intensity and time; turning it
    /// over twice gives the sweep back.
    pub fn turn_over(&mut self) {
        self.angle_min = -self.angle_min;
        self.angle_increment = -self.angle_increment;
        self.headings.iter_mut().for_each(|h| *h = -*h);
    }

    /// Time of beam `i` relative to the scan's stamp, seconds.
    pub fn beam_time(&self, i: usize) -> f64 {
        i as f64 * self.time_increment as f64
    }

    /// Whether beam `i` returned: finite and within `[range_min, range_max]`.
    pub fn is_return(&self, i: usize) -> bool {
        self.ranges
            .get(i)
            .is_some_and(|&r| Scan::in_limits(r, self.range_min, self.range_max))
    }

    /// Whether range `r` is a return of a sweep whose limits are `lo..=hi`:
    /// finite and within them. Branch-free, so the passes over a sweep's
    /// ranges that ask it vectorise; two comparisons per range, as the
    /// infinite limits become the largest finite ones (which is the same
    /// test: NaN fails every comparison, and an infinite range then lies
    /// outside either limit), and a pass hoists that out of its loop.
    #[inline]
    pub fn in_limits(r: f32, lo: f32, hi: f32) -> bool {
        let (lo, hi) = Scan::finite_limits(lo, hi);
        (r >= lo) & (r <= hi)
    }

    /// The limits `lo..=hi` with an infinite one made the largest finite
    /// `f32` of its sign: what [`Scan::in_limits`] compares against, for the
    /// passes that compare many ranges at once.
    #[inline]
    pub fn finite_limits(lo: f32, hi: f32) -> (f32, f32) {
        let lo = if lo == f32::NEG_INFINITY {
            f32::MIN
        } else {
            lo
        };
        let hi = if hi == f32::INFINITY { f32::MAX } else { hi };
        (lo, hi)
    }

    /// The longest range among the returned beams, metres (0 when none returned).
    pub fn longest_return(&self) -> f64 {
        (0..self.len())
            .filter(|&k| self.is_return(k))
            .map(|k| self.ranges[k] as f64)
            .fold(0.0, f64::max)
    }

    /// Intensity of beam `i`, if the scan has intensities.
    pub fn intensity(&self, i: usize) -> Option<f32> {
        self.intensities.get(i).copied()
    }

    /// Whether the scan carries intensities.
    pub fn has_intensities(&self) -> bool {
        !self.intensities.is_empty()
    }

    /// The least and greatest finite intensity, if any: whether the sensor
    /// reports on the 8-bit scale Zhu et al.'s threshold is on
    /// ([`INTENSITY_SCALE_MAX`]).
    pub fn intensity_range(&self) -> Option<[f32; 2]> {
        self.intensities
            .iter()
            .filter(|x| x.is_finite())
            .fold(None, |r, &x| match r {
                None => Some([x, x]),
                Some([lo, hi]) => Some([lo.min(x), hi.max(x)]),
            })
    }

    /// The end point of beam `i` in the laser frame, when it returned.
    pub fn point(&self, i: usize) -> Option<Point2> {
        if !self.is_return(i) {
            return None;
        }
        let r = self.ranges[i] as f64;
        let (s, c) = self.beam_angle(i).sin_cos();
        Some([r * c, r * s])
    }

    /// Every beam's unit direction `(cos, sin)`, laser frame. Sweeps of one
    /// recording share their geometry, so the table is computed once per
    /// geometry and thread (the same values [`Scan::point`] computes).
    pub fn directions(&self) -> Directions {
        thread_local! {
            static LAST: RefCell<Option<(GeometryKey, Directions)>> =
                const { RefCell::new(None) };
        }
        let key = (
            self.angle_min.to_bits(),
            self.angle_increment.to_bits(),
            self.len(),
        );
        LAST.with(|last| {
            let mut last = last.borrow_mut();
            if let Some((k, table)) = last.as_ref()
                && *k == key
            {
                return table.clone();
            }
            let table: Directions = (0..self.len())
                .map(|i| {
                    let (s, c) = self.beam_angle(i).sin_cos();
                    [c, s]
                })
                .collect();
            *last = Some((key, table.clone()));
            table
        })
    }

    /// Every beam's end point by beam index, NaN where a beam did not return
    /// (what the nearest-return searches index).
    pub fn points_by_beam(&self) -> Vec<Point2> {
        // What `is_return` decides, the limits made finite once for the whole sweep.
        let (lo, hi) = Scan::finite_limits(self.range_min, self.range_max);
        end_points(&self.ranges, &self.directions(), lo, hi)
    }

    /// The returned beams with their end points (as [`Scan::point`] gives them).
    pub fn returns(&self) -> Vec<(usize, Point2)> {
        let dirs = self.directions();
        (0..self.len())
            .filter_map(|i| self.point_along(&dirs, i).map(|p| (i, p)))
            .collect()
    }

    /// [`Scan::point`] with the beam's direction from `dirs`
    /// ([`Scan::directions`]): the same point, without a sine and cosine.
    #[inline]
    pub fn point_along(&self, dirs: &[Point2], i: usize) -> Option<Point2> {
        self.is_return(i).then(|| {
            let r = self.ranges[i] as f64;
            [r * dirs[i][0], r * dirs[i][1]]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intensities_off_the_8_bit_scale_get_the_factor_that_brings_them_to_255() {
        assert_eq!(intensity_scale_for(1.0), Some(255.0));
        assert_eq!(intensity_scale_for(0.5), Some(510.0));
        assert_eq!(intensity_scale_for(4000.0), Some(255.0 / 4000.0));
        for on_the_scale in [1.5, 200.0, 255.0, 0.0, -3.0, f32::NAN, f32::INFINITY] {
            assert_eq!(intensity_scale_for(on_the_scale), None, "{on_the_scale}");
        }
    }

    #[test]
    fn the_intensity_range_skips_what_is_not_finite_by_hand() {
        let scan = |intensities: Vec<f32>| Scan {
            ranges: vec![1.0; intensities.len()],
            intensities,
            ..Default::default()
        };
        assert_eq!(scan(vec![]).intensity_range(), None);
        assert_eq!(scan(vec![f32::NAN, f32::INFINITY]).intensity_range(), None);
        assert_eq!(
            scan(vec![7.0, f32::NAN, 3.0, 4000.0, f32::NEG_INFINITY]).intensity_range(),
            Some([3.0, 4000.0])
        );
    }

    #[test]
    fn a_return_is_finite_and_within_the_limits_whatever_the_limits() {
        let special = [
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MAX,
            f32::MIN,
            0.0,
            -0.0,
            0.05,
            1.0,
            30.0,
            f32::MIN_POSITIVE,
        ];
        for r in special {
            for lo in special {
                for hi in special {
                    // The definition, spelled out.
                    let want = r.is_finite() && r >= lo && r <= hi;
                    assert_eq!(Scan::in_limits(r, lo, hi), want, "{r} in {lo}..={hi}");
                }
            }
        }
    }

    #[test]
    fn returns_are_the_points_bit_for_bit() {
        let s = Scan {
            angle_min: -2.1,
            angle_increment: 0.0123,
            range_min: 0.1,
            range_max: 30.0,
            ranges: (0..300)
                .map(|i| {
                    if i % 7 == 0 {
                        f32::NAN
                    } else {
                        1.0 + i as f32 * 0.01
                    }
                })
                .collect(),
            ..Default::default()
        };
        let r = s.returns();
        assert_eq!(r.len(), 300 - 43);
        for (i, p) in r {
            assert_eq!(Some(p), s.point(i));
        }
        // Another geometry gets its own table.
        let t = Scan {
            angle_increment: 0.5,
            ranges: vec![1.0; 3],
            ..s.clone()
        };
        assert_eq!(t.returns()[2].1, t.point(2).unwrap());
    }

    fn scan(ranges: Vec<f32>) -> Scan {
        Scan {
            angle_min: -std::f32::consts::FRAC_PI_2,
            angle_increment: std::f32::consts::FRAC_PI_2,
            range_min: 0.1,
            range_max: 10.0,
            ranges,
            ..Default::default()
        }
    }

    #[test]
    fn no_return_rules() {
        let s = scan(vec![
            f32::NAN,
            f32::INFINITY,
            0.05,
            10.5,
            3.0,
            f32::NEG_INFINITY,
        ]);
        let returns: Vec<bool> = (0..7).map(|i| s.is_return(i)).collect();
        assert_eq!(returns, [false, false, false, false, true, false, false]);
    }

    #[test]
    fn beam_points_by_hand() {
        let s = scan(vec![2.0, 1.0, 3.0]);
        // beam 0 at -90 deg, beam 1 at 0 deg, beam 2 at +90 deg
        let p0 = s.point(0).unwrap();
        let p1 = s.point(1).unwrap();
        let p2 = s.point(2).unwrap();
        assert!(p0[0].abs() < 1e-6 && (p0[1] + 2.0).abs() < 1e-6);
        assert!((p1[0] - 1.0).abs() < 1e-6 && p1[1].abs() < 1e-6);
        assert!(p2[0].abs() < 1e-6 && (p2[1] - 3.0).abs() < 1e-6);
    }
}
