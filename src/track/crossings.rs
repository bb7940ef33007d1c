//! Mirror or window? Beams that cross a tracked line and return from beyond
//! it either saw a reflection (a mirror: the return, reflected back across the
//! line, lands on a surface the laser sees directly, as in Yang & Wang Sec.
//! III-B) or went through (glass: the return is a real surface behind the
//! pane, and its reflection lands on nothing).

use crate::detect::Line2;
use crate::geom::{NearestPoint, Point2};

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
}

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
/// within `2 sigma`, where the likelihood field scores above exp(-2).
pub fn tally_crossings(
    points: &[Point2],
    line: &Line2,
    ends: [Point2; 2],
    real: &dyn NearestPoint,
    sigma: f64,
) -> CrossingTally {
    let (a, b) = (line.along(ends[0]), line.along(ends[1]));
    let (lo, hi) = (a.min(b) + END_MARGIN_M, a.max(b) - END_MARGIN_M);
    if lo >= hi || line.offset <= 0.0 {
        return CrossingTally::default();
    }
    let mut sum = [0.0, 0.0];
    let crossing: Vec<(usize, Point2)> = points
        .iter()
        .enumerate()
        .filter_map(|(k, &p)| {
            if p[0].is_nan() {
                return None;
            }
            let t = line.crossing([0.0, 0.0], p)?;
            let at = [p[0] * t, p[1] * t];
            let s = line.along(at);
            let keep = s > lo && s < hi && line.distance(p) > BEYOND_M;
            if keep {
                sum = [sum[0] + at[0], sum[1] + at[1]];
            }
            keep.then_some((k, p))
        })
        .collect();
    let (Some(first), Some(last)) = (crossing.first(), crossing.last()) else {
        return CrossingTally::default();
    };
    let own = first.0..last.0 + 1;
    let n = crossing.len() as f64;
    let mut tally = CrossingTally {
        mean_crossing: [sum[0] / n, sum[1] / n],
        ..CrossingTally::default()
    };
    for (_, p) in &crossing {
        match real.nearest_within_excluding(line.reflect(*p), 2.0 * sigma, own.clone()) {
            Some(_) => tally.reflected += 1,
            None => tally.passed += 1,
        }
    }
    tally
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::BeamIndex;
    use crate::record::Scan;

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
        let points = glass.points_by_beam();
        let t = tally_crossings(&points, &line, ends, &BeamIndex::new(&glass, &points), 0.1);
        assert_eq!(t.reflected, 0);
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
        let points = mirror.points_by_beam();
        let m = tally_crossings(&points, &line, ends, &BeamIndex::new(&mirror, &points), 0.1);
        // Beam a's phantom (2.5, 2.5 tan a) reflects to (1.5, 2.5 tan a); the directly
        // seen wall x = 1.5 starts at y = 1.5 tan(17 deg) = 0.4586, within 2 sigma = 0.2
        // for tan a >= 0.1034, a >= 5.91 deg: beams 6..15 deg on each side reflect.
        assert_eq!((m.reflected, m.passed), (20, 11), "{m:?}");
        // Symmetric about the x axis: the crossings average on it.
        // (The beam angles are f32: symmetric to about 1e-7 rad.)
        assert!((m.mean_crossing[0] - 2.0).abs() < 1e-9 && m.mean_crossing[1].abs() < 1e-5);
    }
}
