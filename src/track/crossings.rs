//! Mirror or window? Beams that cross a tracked line and return from beyond
//! it either saw a reflection (a mirror: the return, reflected back across the
//! line, lands on a surface the laser sees directly, as in Yang & Wang Sec.
//! III-B) or went through (glass: the return is a real surface behind the
//! pane, and its reflection lands on nothing). Beams that meet the line's
//! middle at a slant and return from the line itself say neither: glass and
//! mirrors return only near normal incidence, so the surface is opaque (a metal
//! face, a painted wall), and beams beyond it pass its ends, not through it.

use std::ops::Range;

use crate::detect::Line2;
use crate::geom::{NearestPoint, Point2};
use crate::record::Scan;

use super::surface_vote::{BeamVote, SurfaceVote};

/// One sweep's verdict on one tracked line.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CrossingTally {
    /// Crossing beams whose reflected returns land on real surfaces.
    pub reflected: usize,
    /// Crossing beams whose reflected returns land on nothing.
    pub passed: usize,
    /// Where the crossing beams meet the line, on average (laser frame; the
    /// origin when none cross).
    pub mean_crossing: Point2,
    /// Beams meeting the middle half of the surface's extent at least
    /// [`OBLIQUE_DEG`] off its normal whose returns lie on the line (within
    /// `BEYOND_M`): what neither glass nor a mirror returns.
    pub opaque: usize,
}

/// Incidence past which glass and mirrors give no return of their own, degrees
/// (the sensor model's near-normal cone is 3 degrees; real panes a few more).
pub const OBLIQUE_DEG: f64 = 10.0;

/// A crossing beam's return must lie this far beyond the line to count
/// (nearer, it may be the pane or the frame itself), metres.
const BEYOND_M: f64 = 0.1;
/// Beams crossing within this distance of the extent's ends are left out
/// (the frame, the wall beside the mirror), metres.
const END_MARGIN_M: f64 = 0.05;

/// Tallies the beams of a sweep (`points`: its end points by beam, NaN without
/// a return; see `Scan::points_by_beam`) that cross `line` between `ends`
/// (laser frame), scoring each reflected return against `real` (the same returns):
/// reflected when its nearest real return (outside the crossing beams) lies
/// within `2 sigma`, where the likelihood field scores above exp(-2). Also
/// counts the [`CrossingTally::opaque`] returns on the middle half of
/// `surface` (the extent the line was seen over, within `ends`). Only the
/// beams of `beams` are looked at: every beam, or [`beams_toward`] `ends`.
pub fn tally_crossings(
    points: &[Point2],
    beams: BeamsToward,
    line: &Line2,
    ends: [Point2; 2],
    surface: [Point2; 2],
    real: &dyn NearestPoint,
    sigma: f64,
) -> CrossingTally {
    tally_crossings_by_beam(points, beams, line, ends, surface, real, sigma, &mut |_| {})
}

/// [`tally_crossings`], handing each beam it counts to `vote` as it counts
/// it: the opaque ones in index order, then the crossing ones (reflected or
/// passed) in index order.
#[allow(clippy::too_many_arguments)]
pub fn tally_crossings_by_beam(
    points: &[Point2],
    beams: BeamsToward,
    line: &Line2,
    ends: [Point2; 2],
    surface: [Point2; 2],
    real: &dyn NearestPoint,
    sigma: f64,
    vote: &mut impl FnMut(BeamVote),
) -> CrossingTally {
    let (a, b) = (line.along(ends[0]), line.along(ends[1]));
    let (lo, hi) = (a.min(b) + END_MARGIN_M, a.max(b) - END_MARGIN_M);
    if lo >= hi || line.offset <= 0.0 {
        return CrossingTally::default();
    }
    // The middle half of the surface, and the largest cosine of incidence
    // that is oblique (see `CrossingTally::opaque`).
    let (sa, sb) = (line.along(surface[0]), line.along(surface[1]));
    let quarter = (sa - sb).abs() / 4.0;
    let (mid_lo, mid_hi) = (sa.min(sb) + quarter, sa.max(sb) - quarter);
    let max_cos = OBLIQUE_DEG.to_radians().cos();
    let n = line.normal;
    let (mut sum, mut opaque) = ([0.0, 0.0], 0);
    let mut crossing: Vec<(usize, Point2)> = Vec::new();
    let mut crossing_at: Vec<Point2> = Vec::new();
    let [first_range, second_range] = beams.ranges;
    for k in first_range.chain(second_range) {
        let Some(&p) = points.get(k) else {
            continue;
        };
        // NaN (no return) fails every comparison below.
        let along_normal = n[0] * p[0] + n[1] * p[1];
        if along_normal.is_nan() || along_normal <= 0.0 {
            continue;
        }
        // Where the beam meets the line, and how far beyond it the return lies.
        let t = line.offset / along_normal;
        let at = [p[0] * t, p[1] * t];
        let s = line.along(at);
        let beyond = along_normal - line.offset;
        if beyond > BEYOND_M {
            if s > lo && s < hi {
                sum = [sum[0] + at[0], sum[1] + at[1]];
                crossing.push((k, p));
                crossing_at.push(at);
            }
        } else if beyond >= -BEYOND_M
            && s > mid_lo
            && s < mid_hi
            && along_normal < max_cos * p[0].hypot(p[1])
        {
            opaque += 1;
            vote(BeamVote {
                beam: k,
                vote: SurfaceVote::Opaque,
                at,
            });
        }
    }
    let mut tally = CrossingTally {
        opaque,
        ..CrossingTally::default()
    };
    let Some(own) = own_beams(&crossing, beams.full_turn, points.len()) else {
        return tally;
    };
    let count = crossing.len() as f64;
    tally.mean_crossing = [sum[0] / count, sum[1] / count];
    for (&(beam, p), &at) in crossing.iter().zip(&crossing_at) {
        let verdict = match real.nearest_within_excluding(line.reflect(p), 2.0 * sigma, own.clone())
        {
            Some(_) => {
                tally.reflected += 1;
                SurfaceVote::Reflected
            }
            None => {
                tally.passed += 1;
                SurfaceVote::Passed
            }
        };
        vote(BeamVote {
            beam,
            vote: verdict,
            at,
        });
    }
    tally
}

/// The crossing beams as one range, left out of the field their
/// reflections are scored in: from the first to the last, or, in a full
/// turn of `n` beams whose seam they lie across (the widest space between
/// two of them is not the one round the seam), from the first past that
/// space round to the last before it, running past the last beam (as
/// [`NearestPoint::nearest_within_excluding`] reads it). `None` when none cross.
pub(super) fn own_beams(
    crossing: &[(usize, Point2)],
    full_turn: bool,
    n: usize,
) -> Option<Range<usize>> {
    let mut ks: Vec<usize> = crossing.iter().map(|c| c.0).collect();
    ks.sort_unstable();
    let (first, last) = (*ks.first()?, *ks.last()?);
    let widest = ks.windows(2).max_by_key(|w| w[1] - w[0]);
    match widest {
        Some(w) if full_turn && w[1] - w[0] > first + n - last => Some(w[1]..w[0] + 1 + n),
        _ => Some(first..last + 1),
    }
}

/// The beams [`tally_crossings`] looks at: one or two ranges of a sweep.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BeamsToward {
    /// The ranges, in index order (the second empty when one will do).
    pub ranges: [Range<usize>; 2],
    /// Whether the sweep is a full turn, its last beam beside its first.
    pub full_turn: bool,
}

impl BeamsToward {
    /// Every beam of `scan`.
    pub fn all(scan: &Scan) -> BeamsToward {
        let n = scan.len();
        BeamsToward {
            ranges: [0..n, n..n],
            full_turn: scan.covers_full_turn(),
        }
    }
}

/// The beams of `scan` whose directions can meet the segment `ends` (laser
/// frame), two beams of margin each side, in one or two ranges (two where
/// the segment lies across the start of a full sweep), in index order; every
/// beam when the sweep covers more than a turn or the arc is most of it.
pub fn beams_toward(scan: &Scan, ends: [Point2; 2]) -> BeamsToward {
    BeamsToward {
        ranges: ranges_toward(scan, ends),
        full_turn: scan.covers_full_turn(),
    }
}

/// [`beams_toward`]'s ranges.
fn ranges_toward(scan: &Scan, ends: [Point2; 2]) -> [Range<usize>; 2] {
    let n = scan.len();
    let all = [0..n, n..n];
    let inc = scan.angle_increment as f64;
    if !(inc.is_finite() && inc != 0.0) || ends.iter().flatten().any(|v| !v.is_finite()) {
        return all;
    }
    let turn = std::f64::consts::TAU / inc.abs();
    if turn < 16.0 || n as f64 > turn + 0.5 {
        return all;
    }
    // A bearing as a fractional beam index along the sweep, in [0, turn).
    let index = |p: Point2| ((p[1].atan2(p[0]) - scan.angle_min as f64) / inc).rem_euclid(turn);
    let (t0, t1) = (index(ends[0]), index(ends[1]));
    let d = (t1 - t0).rem_euclid(turn);
    // The short way round: the segment faces the laser, so it spans under half a turn.
    let (start, len) = if d <= turn / 2.0 {
        (t0, d)
    } else {
        (t1, turn - d)
    };
    let (first, last) = (start.floor() - 2.0, (start + len).ceil() + 2.0);
    if last - first + 1.0 >= n as f64 {
        return all;
    }
    let clamp = |a: f64, b: f64| -> Range<usize> {
        let (a, b) = (a.max(0.0), (b + 1.0).min(n as f64));
        if a < b { a as usize..b as usize } else { n..n }
    };
    let main = clamp(first, last);
    let wrapped = if first < 0.0 {
        clamp((first + turn).floor(), n as f64)
    } else if last >= turn {
        clamp(0.0, (last - turn).floor())
    } else {
        n..n
    };
    if wrapped.start < main.start {
        [wrapped, main]
    } else {
        [main, wrapped]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::BeamIndex;
    use crate::record::Scan;

    /// The tally of every beam of `scan` on `line` between `ends`, `surface` its seen extent.
    fn tally_all(
        scan: &Scan,
        line: &Line2,
        ends: [Point2; 2],
        surface: [Point2; 2],
    ) -> CrossingTally {
        let points = scan.points_by_beam();
        let real = BeamIndex::new(scan, &points);
        tally_crossings(
            &points,
            BeamsToward::all(scan),
            line,
            ends,
            surface,
            &real,
            0.1,
        )
    }

    /// Beams from -30 to 30 deg, one per degree, with ranges `range(angle)`.
    fn scan_of(range: impl Fn(f64) -> f64) -> Scan {
        let angles: Vec<f64> = (-30..=30).map(|d| (d as f64).to_radians()).collect();
        Scan {
            angle_min: angles[0] as f32,
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 12.0,
            ranges: angles.iter().map(|a| range(*a) as f32).collect(),
            ..Default::default()
        }
    }

    #[test]
    fn beams_through_glass_pass_and_beams_off_a_mirror_reflect() {
        let line = Line2::through([2.0, 0.0], [1.0, 0.0]);
        let ends = [[2.0, -0.6], [2.0, 0.6]];
        // Glass: the beams through the pane (|y| < 0.6 at x = 2, |a| < 16.7 deg) see the
        // wall x = 4 behind; the others see the wall x = 2 beside the pane. Reflected
        // to x = 0, the far returns land on nothing.
        let glass = scan_of(|a| if (2.0 * a.tan()).abs() < 0.6 { 4.0 } else { 2.0 } / a.cos());
        let t = tally_all(&glass, &line, ends, ends);
        assert_eq!((t.reflected, t.opaque), (0, 0));
        // 2 tan(a) within 0.55 of 0 (the 5 cm margins): |a| <= 15 deg, 31 beams.
        assert_eq!(t.passed, 31);
        // A mirror on the same line whose phantoms are the reflection of a real wall
        // x = 1.5 ... the laser sees that wall directly through its outer beams
        // (|a| > 16.7 deg hit x = 1.5 here instead of a wall at 2): the reflected
        // phantoms land within a beam spacing of it.
        let real_wall = 1.5;
        let mirror = scan_of(|a| {
            if (2.0 * a.tan()).abs() < 0.6 {
                (4.0 - real_wall) / a.cos()
            } else {
                real_wall / a.cos()
            }
        });
        let m = tally_all(&mirror, &line, ends, ends);
        // Beam a's phantom (2.5, 2.5 tan a) reflects to (1.5, 2.5 tan a); the directly
        // seen wall x = 1.5 starts at y = 1.5 tan(17 deg) = 0.4586, within 2 sigma = 0.2
        // for tan a >= 0.1034, a >= 5.91 deg: beams 6..15 deg on each side reflect.
        assert_eq!((m.reflected, m.passed), (20, 11), "{m:?}");
        // Symmetric about the x axis: the crossings average on it.
        // (The beam angles are f32: symmetric to about 1e-7 rad.)
        assert!((m.mean_crossing[0] - 2.0).abs() < 1e-9 && m.mean_crossing[1].abs() < 1e-5);
        assert_eq!(m.opaque, 0);
    }

    #[test]
    fn a_mirror_across_the_seam_of_a_full_turn_reflects_as_anywhere_else() {
        // The room |x|, |y| <= 3 with a mirror over |y| <= 0.5 in the wall
        // x = -3: beams within 9 deg of 180 deg see the wall x = 3 through it.
        // With the sweep's first beam at -180 deg they lie either side of its
        // seam (beams 351..=359 and 0..=9).
        let line = Line2::through([-3.0, 0.0], [-1.0, 0.0]);
        let ends = [[-3.0, -0.5], [-3.0, 0.5]];
        let tally = |first_deg: f32| {
            let scan = crate::detect::yang_wang::tests::room_with_a_mirror_at_180_deg(first_deg);
            let points = scan.points_by_beam();
            let real = BeamIndex::new(&scan, &points);
            let beams = beams_toward(&scan, ends);
            (
                beams.clone(),
                tally_crossings(&points, beams, &line, ends, ends, &real, 0.1),
            )
        };
        let (beams, seam) = tally(-180.0);
        assert_eq!(beams.ranges, [0..12, 348..360]);
        assert!(beams.full_turn);
        // 3 tan(a) within 0.45 of 0 (the 5 cm margins): 8 deg each side and
        // 180 itself, 17 beams; each phantom reflects onto the wall x = 3,
        // within half its beam spacing of a return there.
        assert_eq!((seam.reflected, seam.passed), (17, 0), "{seam:?}");
        // The seam behind the laser: the same.
        let (_, upright) = tally(0.0);
        assert_eq!((upright.reflected, upright.passed), (17, 0), "{upright:?}");
        // Left out as one range from the first beam past the seam round to
        // the last before it; the beams between are the field's.
        let crossing: Vec<(usize, Point2)> =
            [0, 8, 352, 359].iter().map(|&k| (k, [0.0; 2])).collect();
        assert_eq!(own_beams(&crossing, true, 360), Some(352..369));
        assert_eq!(own_beams(&crossing[..2], true, 360), Some(0..9));
        // A sweep short of a turn has no seam to run through.
        assert_eq!(own_beams(&crossing, false, 360), Some(0..360));
        assert_eq!(own_beams(&[], true, 360), None);
    }

    #[test]
    fn a_solid_face_returns_at_a_slant_and_beams_past_its_ends_are_not_through_it() {
        // A metal face x = 2, |y| <= 0.6, standing free in front of a wall x = 4:
        // beams within 16.7 deg return from the face, the others pass its ends.
        let line = Line2::through([2.0, 0.0], [1.0, 0.0]);
        let face = [[2.0, -0.6], [2.0, 0.6]];
        let solid = scan_of(|a| if (2.0 * a.tan()).abs() <= 0.6 { 2.0 } else { 4.0 } / a.cos());
        // Widened by 1 m each way (a head-on-only track's margin): the beams past
        // the ends pass, as through glass...
        let wide = [[2.0, -1.6], [2.0, 1.6]];
        let t = tally_all(&solid, &line, wide, face);
        // ... 2 tan(a) in (0.6, 1.55): a from 17 to 30 deg (the sweep's edge), 14 a side.
        assert_eq!((t.reflected, t.passed), (0, 28), "{t:?}");
        // but the face's middle half (|y| < 0.3, |a| < 8.53 deg) returns from the line
        // itself at 10 deg and more off its normal: none; at 0.3 m off the middle...
        assert_eq!(t.opaque, 0);
        // ... so seen from 1 m to the side (the laser at y = -1: the face at y 0.4 to
        // 1.6 in its frame, 11.3 deg to past the sweep's 30), the middle half (y 0.7
        // to 1.3: 19.3 to 33 deg off the normal) holds beams 20..=30: eleven, each
        // on the line.
        let side = scan_of(|a| {
            let y = -1.0 + 2.0 * a.tan();
            (if y.abs() <= 0.6 { 2.0 } else { 4.0 }) / a.cos()
        });
        let from_side = |p: Point2| [p[0], p[1] + 1.0];
        let t = tally_all(&side, &line, wide.map(from_side), face.map(from_side));
        assert_eq!(t.opaque, 11, "{t:?}");
        // Glass there instead: no return from the pane at a slant, so none.
        let glass = scan_of(|a| 4.0 / a.cos());
        let t = tally_all(&glass, &line, wide.map(from_side), face.map(from_side));
        assert_eq!(t.opaque, 0);
    }

    proptest::proptest! {
        /// The beams toward a segment hold every beam that crosses it or
        /// returns from it: the tally over them is the tally over all beams,
        /// on full and partial sweeps either way round.
        #[test]
        fn the_beams_toward_a_segment_tally_what_every_beam_does(
            ranges in proptest::collection::vec(0.3f32..8.0, 40..400),
            angle_min in -4.0f32..4.0,
            full in proptest::bool::ANY,
            clockwise in proptest::bool::ANY,
            a in (-6.0f64..6.0, -6.0f64..6.0),
            b in (-6.0f64..6.0, -6.0f64..6.0),
        ) {
            let n = ranges.len();
            let span = if full { std::f32::consts::TAU } else { 3.5 };
            let inc = if clockwise { -span / n as f32 } else { span / n as f32 };
            let scan = Scan { angle_min, angle_increment: inc, range_min: 0.1, range_max: 10.0, ranges, ..Default::default() };
            let (a, b) = ([a.0, a.1], [b.0, b.1]);
            let Some(line) = Line2::through_points(a, b).map(Line2::facing_away_from_origin) else {
                return Ok(());
            };
            let points = scan.points_by_beam();
            let real = BeamIndex::new(&scan, &points);
            let surface = [
                [a[0] + 0.2 * (b[0] - a[0]), a[1] + 0.2 * (b[1] - a[1])],
                [a[0] + 0.8 * (b[0] - a[0]), a[1] + 0.8 * (b[1] - a[1])],
            ];
            let near = tally_crossings(&points, beams_toward(&scan, [a, b]), &line, [a, b], surface, &real, 0.1);
            let all = tally_crossings(&points, BeamsToward::all(&scan), &line, [a, b], surface, &real, 0.1);
            proptest::prop_assert_eq!(near, all);
        }
    }

    #[test]
    fn the_beams_toward_a_segment_by_hand() {
        // 360 beams of 1 deg from 0 deg: the segment from (1, -1) to (1, 1)
        // spans -45..45 deg, beams 315..360 and 0..=45, two of margin each side.
        let scan = Scan {
            angle_increment: 1f32.to_radians(),
            ranges: vec![1.0; 360],
            ..Default::default()
        };
        let r = beams_toward(&scan, [[1.0, -1.0], [1.0, 1.0]]).ranges;
        assert_eq!(r, [0..48, 313..360]);
        // From 0 to 90 deg (90 deg is 90.00001 beams of the f32 increment: up to
        // beam 91), the margin before beam 0 wrapping round to 358 and 359.
        let r = beams_toward(&scan, [[1.0, 0.0], [0.0, 1.0]]).ranges;
        assert_eq!(r, [0..94, 358..360]);
        // A partial sweep (beams 0..100 only) has no beams to wrap to.
        let part = Scan {
            ranges: vec![1.0; 100],
            ..scan
        };
        assert_eq!(
            beams_toward(&part, [[1.0, 0.0], [0.0, 1.0]]).ranges,
            [0..94, 100..100]
        );
    }
}
