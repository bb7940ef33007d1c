//! Beams through glass ended at the pane, for the corrected scan when the
//! user asks for it (`correction.cut_at_windows`).
//!
//! Glass lets the beam through (Yang & Wang Sec. I): the laser sees the room
//! behind a window and not the pane. The corrected map holds every confirmed
//! window as an obstacle (a robot must not drive into it), so a localizer that
//! matches the corrected scan against that map wants the beam to stop at the
//! pane too; otherwise the scan's returns from behind the glass meet nothing
//! the map has there. Neither paper cuts at windows: it is an option, off by
//! default, and the map itself is not cut (it keeps the room seen through
//! the glass).

use super::beam_paths::{MirrorCrossings, ON_MIRROR_M, ray_meets_segment};
use super::mirror_span::mirror_beams;
use crate::geom::Point2;
use crate::record::Scan;

/// `scan` with every beam that crosses one of `windows` (laser frame, like
/// the mirrors) and returned from more than [`ON_MIRROR_M`] beyond it, or
/// returned nothing, ended at the nearest pane it crosses. A beam that meets
/// a mirror first (`mirrors`: the mirrors' crossings of `scan`, which the
/// mirror's correction then takes too: [`super::cut_scan_crossed`],
/// [`super::for_each_leg_crossed`]) is left to that correction: its straight
/// line past the mirror is phantom space, where a pane on that line lies in
/// no beam's real path. A beam that returned from the pane itself (a strong
/// head-on return) keeps its range. Intensities are kept. Returns the scan
/// and how many beams were cut.
pub fn cut_at_windows(
    scan: &Scan,
    windows: &[[Point2; 2]],
    mirrors: &MirrorCrossings,
) -> (Scan, usize) {
    let mut out = scan.clone();
    if windows.is_empty() || scan.is_empty() {
        return (out, 0);
    }
    let dirs = scan.directions();
    let mut nearest: Vec<Option<f64>> = vec![None; scan.len()];
    for &[a, b] in windows {
        for k in mirror_beams(scan, a, b) {
            if let Some(t) = ray_meets_segment([0.0, 0.0], dirs[k], a, b)
                && nearest[k].is_none_or(|best| t < best)
            {
                nearest[k] = Some(t);
            }
        }
    }
    let mirror_first = mirrors.nearest();
    let mut cut = 0;
    for (k, pane) in nearest.into_iter().enumerate() {
        let Some(t) = pane else { continue };
        if mirror_first[k].is_some_and(|(at, _)| at < t) {
            continue;
        }
        let beyond = !scan.is_return(k) || scan.ranges[k] as f64 > t + ON_MIRROR_M;
        if beyond {
            out.ranges[k] = t as f32;
            cut += 1;
        }
    }
    (out, cut)
}

/// Where a turned leg of a beam (reflected by a mirror at `from`, on to
/// `to`, its real end; laser frame, like `windows`) first crosses one of
/// `windows`, when that is more than [`ON_MIRROR_M`] before `to`: with the
/// cut asked for, the reflected beam ends on that pane as a straight one
/// does ([`cut_at_windows`]). `None` when it crosses none before its end.
pub fn leg_stops_at_window(from: Point2, to: Point2, windows: &[[Point2; 2]]) -> Option<Point2> {
    let d = [to[0] - from[0], to[1] - from[1]];
    let len = d[0].hypot(d[1]);
    // (A leg of NaN ends is no leg.)
    if len.is_nan() || len <= ON_MIRROR_M {
        return None;
    }
    let u = [d[0] / len, d[1] / len];
    windows
        .iter()
        .filter_map(|&[a, b]| ray_meets_segment(from, u, a, b))
        .filter(|&t| t + ON_MIRROR_M < len)
        .min_by(f64::total_cmp)
        .map(|t| [from[0] + u[0] * t, from[1] + u[1] * t])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`cut_at_windows`] with `mirrors` (laser frame) crossed by `scan`.
    fn cut(scan: &Scan, windows: &[[Point2; 2]], mirrors: &[[Point2; 2]]) -> (Scan, usize) {
        cut_at_windows(scan, windows, &MirrorCrossings::new(scan, mirrors))
    }

    /// One beam per degree from -45 to 45 deg. A window on x = 2 over
    /// |y| <= 0.5 with the room behind it (a wall at x = 6 seen through it);
    /// beside the pane the wall x = 2 it sits in: the mirror cut's corridor,
    /// glass where its mirror was.
    fn window_in_a_wall() -> (Scan, [[Point2; 2]; 1]) {
        super::super::beam_paths::tests::corridor()
    }

    #[test]
    fn beams_through_the_pane_end_on_it_and_the_rest_stay_by_hand() {
        // atan(0.5 / 2) = 14.04 deg: beams -14 .. 14 pass the pane, 29 of them.
        let (scan, windows) = window_in_a_wall();
        let (out, n) = cut(&scan, &windows, &[]);
        assert_eq!(n, 29);
        for (k, d) in (-45i32..=45).enumerate() {
            let a = (d as f64).to_radians();
            let want = if d.abs() <= 14 {
                2.0 / a.cos()
            } else {
                scan.ranges[k] as f64
            };
            assert!((out.ranges[k] as f64 - want).abs() < 1e-5, "{d} deg");
        }
        // The head-on beam returned from the pane itself (2.03 m, range noise):
        // kept as it was; one that returned nothing ends on the pane.
        let mut scan = scan;
        scan.ranges[45] = 2.03;
        scan.ranges[46] = f32::INFINITY;
        let (out, n) = cut(&scan, &windows, &[]);
        assert_eq!(n, 28);
        assert_eq!(out.ranges[45], 2.03);
        assert!((out.ranges[46] as f64 - 2.0 / 1f64.to_radians().cos()).abs() < 1e-5);
        assert_eq!(out.intensities, scan.intensities);
    }

    #[test]
    fn a_mirror_before_the_pane_keeps_its_beams() {
        // A mirror at x = 1 over -0.01 <= y <= 0.5 in front of the window
        // (its end just below the 0 deg beam, not on it): the beams 0 .. 14
        // deg meet it first (the phantom is the mirror's to cut or reflect),
        // the beams -14 .. -1 deg still end on the pane. Both its ends are
        // open (the beams just past them return from well beyond), so no
        // margin lengthens it.
        let (scan, windows) = window_in_a_wall();
        let mirror = [[[1.0, -0.01], [1.0, 0.5]]];
        let (out, n) = cut(&scan, &windows, &mirror);
        assert_eq!(n, 14);
        for (k, d) in (-45i32..=45).enumerate() {
            let a = (d as f64).to_radians();
            let want = if (-14..0).contains(&d) {
                2.0 / a.cos()
            } else {
                scan.ranges[k] as f64
            };
            assert!((out.ranges[k] as f64 - want).abs() < 1e-5, "{d} deg");
        }
        // A mirror behind the pane (x = 4) is no reason to keep a beam.
        let behind = [[[4.0, -0.5], [4.0, 0.5]]];
        assert_eq!(cut(&scan, &windows, &behind).1, 29);
    }

    #[test]
    fn a_reflected_leg_ends_on_the_first_pane_it_crosses_by_hand() {
        // Reflected at (3, 0) back to (0.5, 0): panes at x = 2 and x = 1
        // (|y| <= 1) are crossed 1 and 2 m along; the nearer one ends it.
        let panes = [[[1.0, -1.0], [1.0, 1.0]], [[2.0, -1.0], [2.0, 1.0]]];
        let end = leg_stops_at_window([3.0, 0.0], [0.5, 0.0], &panes).unwrap();
        assert!(
            (end[0] - 2.0).abs() < 1e-12 && end[1].abs() < 1e-12,
            "{end:?}"
        );
        // A pane it does not reach, or one its end lies on (range noise), or
        // one beside it: the leg is left as it is.
        assert_eq!(leg_stops_at_window([3.0, 0.0], [2.5, 0.0], &panes), None);
        assert_eq!(leg_stops_at_window([3.0, 0.0], [2.03, 0.0], &panes), None);
        let beside = [[[2.0, 0.5], [2.0, 1.0]]];
        assert_eq!(leg_stops_at_window([3.0, 0.0], [0.5, 0.0], &beside), None);
        // At a slant: from (3, 0) to (0, 3) crosses x = 2 at (2, 1).
        let end = leg_stops_at_window([3.0, 0.0], [0.0, 3.0], &panes[1..]).unwrap();
        assert!(
            (end[0] - 2.0).abs() < 1e-12 && (end[1] - 1.0).abs() < 1e-12,
            "{end:?}"
        );
    }
}
