//! Zhu et al. 2024, Sec. VI (Eq. 18-21): the beams of the current scan that a
//! confirmed mirror covers, from the bearings of its two end points.

use crate::geom::Point2;
use crate::record::Scan;

/// The beams whose bearings lie between the bearings of `a` and `b` (laser
/// frame), both end beams included: Eq. 18-21's index range
/// `(theta - angle_min) / angle_increment` of each end, taken the short way
/// round (a segment not through the laser subtends less than 180 deg) and
/// wrapped for a sweep that covers the full turn. Beams a hair outside are
/// included (the exact crossing test follows). Empty when the segment passes
/// through the laser or lies outside the sweep.
pub fn mirror_beams(scan: &Scan, a: Point2, b: Point2) -> Vec<usize> {
    let n = scan.len();
    let inc = scan.angle_increment as f64;
    if n == 0 || !inc.is_finite() || inc == 0.0 {
        return Vec::new();
    }
    let (ta, tb) = (a[1].atan2(a[0]), b[1].atan2(b[0]));
    let cross = a[0] * b[1] - a[1] * b[0];
    if !(ta.is_finite() && tb.is_finite()) || cross == 0.0 {
        return Vec::new();
    }
    // Counter-clockwise from `lo` by `span` (< pi) reaches the other end.
    let (lo, span) = if cross > 0.0 {
        (ta, (tb - ta).rem_euclid(std::f64::consts::TAU))
    } else {
        (tb, (ta - tb).rem_euclid(std::f64::consts::TAU))
    };
    let turn = std::f64::consts::TAU / inc.abs();
    let full = n as f64 >= turn - 0.5;
    // Fractional beam index of a bearing, unwrapped to [0, turn) from angle_min.
    let index = |theta: f64| {
        let steps = (theta - scan.angle_min as f64) / inc;
        steps.rem_euclid(turn)
    };
    let (start, end) = if inc > 0.0 {
        (index(lo), index(lo) + span / inc)
    } else {
        (index(lo + span), index(lo + span) + span / inc.abs())
    };
    let (first, last) = ((start - 1e-9).ceil() as i64, (end + 1e-9).floor() as i64);
    let n = n as i64;
    if full {
        // A full turn has n >= turn - 0.5 slots, and span < pi: under n / 2 + 2 steps.
        return (first..=last).map(|k| k.rem_euclid(n) as usize).collect();
    }
    // A partial sweep: only the slots of its beams, [0, n) and one turn on,
    // [turn, turn + n), hold beams. Walking just those keeps a degenerate
    // increment (a turn of 1e30 slots, found by the fuzzer) from walking them all.
    let turn = turn.round() as i64;
    let this_turn = first.max(0)..=last.min(n - 1);
    let next_turn = first.max(turn)..=last.min(turn.saturating_add(n - 1));
    this_turn
        .chain(next_turn.map(|k| k - turn))
        .map(|k| k as usize)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_degenerate_increment_answers_at_once() {
        let sweep = |inc: f32| Scan {
            angle_min: -3.0 * inc,
            angle_increment: inc,
            range_min: 0.05,
            range_max: 12.0,
            ranges: vec![1.0; 8],
            ..Default::default()
        };
        // 1e-6 rad per beam: a turn of 6.3 million slots, 8 beams around 0 rad,
        // all under a mirror spanning +-0.46 rad; only the sweep's own slots are walked.
        let beams = mirror_beams(&sweep(1e-6), [1.0, -0.5], [1.0, 0.5]);
        assert_eq!(beams, (0..8).collect::<Vec<_>>());
        assert!(mirror_beams(&sweep(1e-6), [1.0, 0.5], [1.0, 1.5]).is_empty());
        // 1e-30 rad (the fuzzer's): a turn of 6e30 slots, beyond i64 indices; the
        // answer is at once and names only real beams.
        let beams = mirror_beams(&sweep(1e-30), [1.0, -0.5], [1.0, 0.5]);
        assert!(
            beams.len() <= 8 && beams.iter().all(|&k| k < 8),
            "{beams:?}"
        );
    }

    fn scan(angle_min: f32, inc_deg: f32, n: usize) -> Scan {
        Scan {
            angle_min,
            angle_increment: inc_deg.to_radians(),
            range_min: 0.1,
            range_max: 10.0,
            ranges: vec![5.0; n],
            ..Default::default()
        }
    }

    #[test]
    fn spans_by_hand() {
        // One beam per degree from -90 deg. A mirror at x = 2 from y = -1 to
        // y = 1 spans bearings -26.57 .. 26.57 deg: beams 64 (-26) to 116 (26).
        let s = scan(-90f32.to_radians(), 1.0, 181);
        let beams = mirror_beams(&s, [2.0, -1.0], [2.0, 1.0]);
        assert_eq!(beams.first(), Some(&64));
        assert_eq!(beams.last(), Some(&116));
        assert_eq!(beams.len(), 53);
        // Ends given the other way round: the same beams.
        assert_eq!(mirror_beams(&s, [2.0, 1.0], [2.0, -1.0]), beams);
        // Behind the laser, outside this half sweep: none.
        assert!(mirror_beams(&s, [-2.0, -1.0], [-2.0, 1.0]).is_empty());
        // Through the laser: none.
        assert!(mirror_beams(&s, [-1.0, 0.0], [1.0, 0.0]).is_empty());
    }

    #[test]
    fn full_sweeps_wrap_and_clockwise_sweeps_count_down() {
        // A full turn from -180 deg, 2 deg a beam: a mirror behind the laser at
        // x = -2 over y in [-1, 1] spans 153.43 .. 180 and -180 .. -153.43 deg:
        // beams 0..=13 (-180 .. -154) and 167..=179 (154 .. 178).
        let s = scan(-180f32.to_radians(), 2.0, 180);
        let mut beams = mirror_beams(&s, [-2.0, -1.0], [-2.0, 1.0]);
        beams.sort();
        let want: Vec<usize> = (0..=13).chain(167..=179).collect();
        assert_eq!(beams, want);
        // Clockwise from +90 deg, one beam per degree: bearing = 90 - k, so the
        // mirror at x = 2 (bearings -26.57 .. 26.57) is beams 64 ..= 116 again.
        let cw = scan(90f32.to_radians(), -1.0, 181);
        let mut beams = mirror_beams(&cw, [2.0, -1.0], [2.0, 1.0]);
        beams.sort();
        assert_eq!(
            (beams[0], *beams.last().unwrap(), beams.len()),
            (64, 116, 53)
        );
    }
}
