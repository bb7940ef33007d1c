//! What each beam of a scan really did, given the confirmed mirrors: the
//! paths the grid builder inserts and the ranges a corrected LaserScan carries.
//!
//! A beam that returns from beyond a mirror (or returns nothing) passed
//! through it on paper only: the mirror turned it. Zhu et al. Sec. VI cut it
//! at the nearest crossing (Fig. 19): the mirror is the obstacle there. Yang &
//! Wang Sec. V-B reflect it back (mirror symmetry, Eq. 6-7 again): the phantom
//! point restored across the mirror is where the beam really ended, on a real
//! surface, so the turned leg clears real free space and ends on a real hit.

use serde::{Deserialize, Serialize};

use super::mirror_span::mirror_beams;
use crate::detect::Line2;
use crate::geom::{Point2, dist2};
use crate::record::Scan;

/// How beams through a mirror are corrected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CorrectionMode {
    /// Zhu et al. Sec. VI: cut at the mirror.
    #[default]
    Cut,
    /// Yang & Wang Sec. V-B: reflect the phantom back across the mirror.
    Reflect,
}

/// A return this far (metres) beyond a mirror's crossing still counts as the
/// mirror itself (range noise on a head-on hit), not as a phantom behind it.
pub const ON_MIRROR_M: f64 = 0.05;

/// How far past a confirmed mirror's framed ends a beam still counts as
/// through it, metres: a mirror's seen extent stops a centimetre or two short
/// of its frame, and a beam between the two would keep its phantom. Where a
/// wall frames the mirror that beam returns from the wall, at the crossing,
/// and is left alone (see [`ON_MIRROR_M`]). An open end (a free-standing
/// mirror's edge, see [`framed`]) gets no margin: a beam just past it goes by
/// and returns from a real surface beyond.
pub const END_MARGIN_M: f64 = 0.05;

/// How far along a mirror's line beyond its margin [`framed`] looks for
/// beams that stop there, metres: a few beams at a few metres (0.5 deg apart,
/// 3.5 cm at 4 m).
pub const FRAME_PROBE_M: f64 = 0.1;

/// How far behind a mirror's line (seen from the laser) a return past its
/// end still counts as its frame, metres: a frame or wall a few centimetres
/// proud of or recessed from the glass.
pub const FRAME_DEPTH_M: f64 = 0.1;

/// Whether a wall (or anything) frames the mirror from `other` to `end`
/// (laser frame) at `end` in `scan`: some beam of `scan` that crosses the
/// mirror's line from [`END_MARGIN_M`] to [`END_MARGIN_M`] + [`FRAME_PROBE_M`]
/// past `end` returns from before the line or at most [`FRAME_DEPTH_M`]
/// behind it. Then a beam between the mirror's seen end and the frame met
/// the mirror. When the beams there pass the line and return from well
/// beyond it (or return nothing), the end is open: a mirror-clad pillar's
/// edge, past which a beam just beside the mirror goes by; reflecting it
/// would put a phantom of a real surface in the map. With no beam there
/// (outside the sweep, or the line through the laser), framed.
pub fn framed(scan: &Scan, end: Point2, other: Point2) -> bool {
    let Some(line) = Line2::through_points(other, end).map(Line2::facing_away_from_origin) else {
        return true;
    };
    if line.offset <= 0.0 {
        return true;
    }
    // Along the line from `other` through `end` (through_points: not degenerate).
    let d = [end[0] - other[0], end[1] - other[1]];
    let len = d[0].hypot(d[1]);
    let at = |s: f64| [end[0] + d[0] / len * s, end[1] + d[1] / len * s];
    let (a, b) = (at(END_MARGIN_M), at(END_MARGIN_M + FRAME_PROBE_M));
    let dirs = scan.directions();
    let mut probed = false;
    for k in mirror_beams(scan, a, b) {
        if ray_meets_segment([0.0, 0.0], dirs[k], a, b).is_none() {
            continue;
        }
        probed = true;
        if scan.is_return(k) {
            let r = scan.ranges[k] as f64;
            if line.distance([dirs[k][0] * r, dirs[k][1] * r]) <= FRAME_DEPTH_M {
                return true;
            }
        }
    }
    !probed
}

/// `segment` lengthened by [`END_MARGIN_M`] at each end [`framed`] in `scan`.
pub fn widened(scan: &Scan, segment: [Point2; 2]) -> [Point2; 2] {
    let [a, b] = segment;
    let d = [b[0] - a[0], b[1] - a[1]];
    let len = d[0].hypot(d[1]);
    if len < 1e-9 {
        return segment;
    }
    let u = [d[0] / len * END_MARGIN_M, d[1] / len * END_MARGIN_M];
    let a = if framed(scan, a, b) {
        [a[0] - u[0], a[1] - u[1]]
    } else {
        a
    };
    let b = if framed(scan, b, segment[0]) {
        [b[0] + u[0], b[1] + u[1]]
    } else {
        b
    };
    [a, b]
}

/// Reflections followed at most (facing mirrors send a beam back and forth).
const MAX_BOUNCES: usize = 4;

/// Where a ray from `o` along the unit `d` meets the segment `[a, b]`: the
/// distance along the ray, if it meets it ahead (beyond `1e-9`).
pub fn ray_meets_segment(o: Point2, d: [f64; 2], a: Point2, b: Point2) -> Option<f64> {
    let e = [b[0] - a[0], b[1] - a[1]];
    let denom = d[0] * e[1] - d[1] * e[0];
    if denom.abs() < 1e-12 {
        return None;
    }
    let w = [a[0] - o[0], a[1] - o[1]];
    let t = (w[0] * e[1] - w[1] * e[0]) / denom;
    let u = (w[0] * d[1] - w[1] * d[0]) / denom;
    (t > 1e-9 && (0.0..=1.0).contains(&u)).then_some(t)
}

/// The nearest of `spans` (mirrors lengthened where framed, see
/// [`widened`]) each beam crosses: `(distance, mirror)` per beam.
fn nearest_crossings(
    scan: &Scan,
    dirs: &[[f64; 2]],
    spans: &[[Point2; 2]],
) -> Vec<Option<(f64, usize)>> {
    let mut nearest: Vec<Option<(f64, usize)>> = vec![None; scan.len()];
    for (m, &[a, b]) in spans.iter().enumerate() {
        for k in mirror_beams(scan, a, b) {
            if let Some(t) = ray_meets_segment([0.0, 0.0], dirs[k], a, b)
                && nearest[k].is_none_or(|(best, _)| t < best)
            {
                nearest[k] = Some((t, m));
            }
        }
    }
    nearest
}

/// A scan's mirrors as its beams meet them: each [`widened`] for the scan
/// (judged on the ranges it was made from), and per beam the nearest it
/// crosses, `(distance, mirror)`, whatever the beam returned from. Made once
/// per scan and shared by the corrections that ask: the window cut
/// ([`super::cut_at_windows`]) and then the mirror's.
#[derive(Debug, Clone)]
pub struct MirrorCrossings {
    /// The mirrors, lengthened where framed.
    spans: Vec<[Point2; 2]>,
    /// Per beam, the nearest span its ray crosses.
    nearest: Vec<Option<(f64, usize)>>,
}

impl MirrorCrossings {
    /// The crossings of `scan`'s beams with `mirrors` (laser frame).
    pub fn new(scan: &Scan, mirrors: &[[Point2; 2]]) -> Self {
        let spans: Vec<_> = mirrors.iter().map(|&m| widened(scan, m)).collect();
        let nearest = if spans.is_empty() {
            vec![None; scan.len()]
        } else {
            nearest_crossings(scan, &scan.directions(), &spans)
        };
        MirrorCrossings { spans, nearest }
    }

    /// Per beam, the nearest mirror its ray crosses: `(distance, mirror)`.
    pub fn nearest(&self) -> &[Option<(f64, usize)>] {
        &self.nearest
    }
}

/// Per beam, the nearest mirror (laser frame) it passed through on paper:
/// `(distance to the crossing, mirror)` when the beam crosses a mirror
/// (reaching [`END_MARGIN_M`] past its framed ends, see [`widened`]) and
/// returned from beyond it, or returned nothing; `None` for every other beam
/// (a return on the mirror itself, within [`ON_MIRROR_M`], or before it).
pub fn through_mirrors(scan: &Scan, mirrors: &[[Point2; 2]]) -> Vec<Option<(f64, usize)>> {
    let crossed = MirrorCrossings::new(scan, mirrors);
    through_crossed(scan, &scan.directions(), mirrors, &crossed)
}

/// [`through_mirrors`] with the crossings made already (`dirs`: `scan`'s
/// beam directions). `scan` may be the one they were made of with ranges
/// cut since (at windows): only its returns are read.
fn through_crossed(
    scan: &Scan,
    dirs: &[[f64; 2]],
    mirrors: &[[Point2; 2]],
    crossed: &MirrorCrossings,
) -> Vec<Option<(f64, usize)>> {
    if crossed.spans.is_empty() {
        return vec![None; scan.len()];
    }
    let crossings = &crossed.nearest;
    let mut through = crossings.clone();
    for (k, c) in through.iter_mut().enumerate() {
        let range = scan.is_return(k).then(|| scan.ranges[k] as f64);
        *c = c.filter(|&(t, _)| range.is_none_or(|r| r > t + ON_MIRROR_M));
    }
    let went_by: Vec<usize> = (0..scan.len())
        .filter(|&k| {
            through[k].is_some_and(|(t, m)| {
                let at = [dirs[k][0] * t, dirs[k][1] * t];
                near_seen_end(mirrors[m], at) && went_by(scan, crossings, &through, k, m)
            })
        })
        .collect();
    for k in went_by {
        through[k] = None;
    }
    through
}

/// How far inside a mirror's seen end a beam through it on paper is checked
/// against its neighbours ([`went_by`]), metres; beams in the margin past a
/// framed end are checked too. A mirror-clad pillar's seen ends overshoot its
/// corners by millimetres, and a beam that grazes a corner there went by.
pub const END_ZONE_M: f64 = 0.03;

/// How near a neighbour's return a beam's must lie to be on the same
/// surface, metres: a few beams apart on a wall met obliquely.
pub const SAME_SURFACE_M: f64 = 0.3;

/// How many times nearer the neighbour that went by a beam's return must lie
/// than the one through the mirror for [`went_by`] to say it went by: where
/// the phantom and the surface past the mirror's end lie at about the same
/// range, the two cannot be told apart and the beam stays through.
const CLEARLY_NEARER: f64 = 3.0;

/// How many beams either side [`went_by`] looks for neighbours.
const NEIGHBOUR_BEAMS: usize = 3;

/// Whether `at`, on the line of `mirror`, lies within [`END_ZONE_M`] of one
/// of its ends or past it.
fn near_seen_end(mirror: [Point2; 2], at: Point2) -> bool {
    let Some(line) = Line2::through_points(mirror[0], mirror[1]) else {
        return false;
    };
    let (a, b) = (line.along(mirror[0]), line.along(mirror[1]));
    let s = line.along(at);
    s < a.min(b) + END_ZONE_M || s > a.max(b) - END_ZONE_M
}

/// Whether beam `k`, through mirror `m` on paper near one of its ends
/// (`crossings`: each beam's nearest mirror crossed; `through`: those that
/// returned from beyond it), went by the mirror instead: its return lies on
/// the surface of the nearest beam that does not cross the mirror (which went
/// by it, or met its frame) nor pass through another, within [`SAME_SURFACE_M`], and
/// [`CLEARLY_NEARER`] times nearer it than the return of the nearest other
/// beam through the mirror (a phantom). The surface a beam meets continues
/// into its neighbours': the far wall for one that went by a pillar's
/// corner, the phantom room for one that met the mirror. Without both
/// neighbours within [`NEIGHBOUR_BEAMS`] beams, through.
fn went_by(
    scan: &Scan,
    crossings: &[Option<(f64, usize)>],
    through: &[Option<(f64, usize)>],
    k: usize,
    m: usize,
) -> bool {
    let Some(p) = scan.point(k) else {
        return false;
    };
    let nearest = |wanted: &dyn Fn(usize) -> bool| {
        (1..=NEIGHBOUR_BEAMS)
            .flat_map(|d| [k.checked_sub(d), Some(k + d)])
            .flatten()
            .filter(|&j| j < scan.len() && wanted(j))
            .find_map(|j| scan.point(j))
    };
    // A neighbour through another mirror (the next face of a mirror-clad
    // column, past their shared corner) met a mirror too: it went by nothing.
    let outside = nearest(&|j| through[j].is_none() && crossings[j].is_none_or(|(_, n)| n != m));
    let inside = nearest(&|j| through[j].is_some_and(|(_, n)| n == m));
    match (outside, inside) {
        (Some(o), Some(i)) => {
            let near = dist2(p, o);
            near < SAME_SURFACE_M * SAME_SURFACE_M
                && near * CLEARLY_NEARER * CLEARLY_NEARER < dist2(p, i)
        }
        _ => false,
    }
}

/// Calls `leg(from, to, hit)` for every straight leg of every beam of `scan`
/// (laser frame; `mirrors` in the laser frame too): free space from `from` to
/// `to`, and an obstacle at `to` when `hit`. A beam without a return clears
/// `no_return_m` along its path (nothing when 0). Returns how many beams were
/// corrected (passed a mirror).
pub fn for_each_leg(
    scan: &Scan,
    mirrors: &[[Point2; 2]],
    mode: CorrectionMode,
    no_return_m: f64,
    leg: impl FnMut(Point2, Point2, bool),
) -> usize {
    let crossed = MirrorCrossings::new(scan, mirrors);
    for_each_leg_crossed(scan, mirrors, &crossed, mode, no_return_m, leg)
}

/// [`for_each_leg`] with the crossings made already, of `scan` as it was
/// recorded when its ranges have been cut since (at windows).
pub fn for_each_leg_crossed(
    scan: &Scan,
    mirrors: &[[Point2; 2]],
    crossed: &MirrorCrossings,
    mode: CorrectionMode,
    no_return_m: f64,
    mut leg: impl FnMut(Point2, Point2, bool),
) -> usize {
    let dirs = scan.directions();
    let through = through_crossed(scan, &dirs, mirrors, crossed);
    // A turned beam meets the next mirror by the same spans as the first.
    let spans = &crossed.spans;
    let mut corrected = 0;
    for (k, d) in dirs.iter().enumerate() {
        let range = scan.is_return(k).then(|| scan.ranges[k] as f64);
        let reach = range.unwrap_or(no_return_m);
        let Some((t, m)) = through[k] else {
            if reach > 0.0 {
                leg([0.0, 0.0], [d[0] * reach, d[1] * reach], range.is_some());
            }
            continue;
        };
        corrected += 1;
        let at = [d[0] * t, d[1] * t];
        match mode {
            CorrectionMode::Cut => leg([0.0, 0.0], at, true),
            CorrectionMode::Reflect => {
                leg([0.0, 0.0], at, false);
                reflect_on(at, *d, reach - t, m, spans, range.is_some(), &mut leg);
            }
        }
    }
    corrected
}

/// The beam turned by mirror `m` at `at` (travelling along `d` before it),
/// with `left` metres to go: its reflected legs, bouncing off further
/// mirrors (their `spans`, lengthened where framed as for the first
/// crossing, see [`widened`]) up to [`MAX_BOUNCES`] times; the last ends in a
/// hit when `hit`.
fn reflect_on(
    mut at: Point2,
    mut d: [f64; 2],
    mut left: f64,
    mut m: usize,
    spans: &[[Point2; 2]],
    hit: bool,
    leg: &mut impl FnMut(Point2, Point2, bool),
) {
    for bounce in 0..MAX_BOUNCES {
        if left <= 0.0 {
            return;
        }
        let [a, b] = spans[m];
        let Some(line) = Line2::through_points(a, b) else {
            return;
        };
        // Turn the direction: reflect the point one step ahead, relative to `at`.
        let ahead = line.reflect([at[0] + d[0], at[1] + d[1]]);
        d = [ahead[0] - at[0], ahead[1] - at[1]];
        let next = spans
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != m)
            .filter_map(|(j, &[a, b])| ray_meets_segment(at, d, a, b).map(|t| (t, j)))
            .filter(|&(t, _)| t + ON_MIRROR_M < left)
            .min_by(|x, y| x.0.total_cmp(&y.0));
        match next {
            Some((t, j)) if bounce + 1 < MAX_BOUNCES => {
                let to = [at[0] + d[0] * t, at[1] + d[1] * t];
                leg(at, to, false);
                (at, left, m) = (to, left - t, j);
            }
            _ => {
                leg(at, [at[0] + d[0] * left, at[1] + d[1] * left], hit);
                return;
            }
        }
    }
}

/// Zhu et al. Sec. VI on a LaserScan: every beam whose ray crosses a mirror
/// (laser frame) before its return, or that returned nothing, cut at the
/// nearest crossing; everything else as it was. Returns the scan and how many
/// beams were cut.
pub fn cut_scan(scan: &Scan, mirrors: &[[Point2; 2]]) -> (Scan, usize) {
    cut_scan_crossed(scan, mirrors, &MirrorCrossings::new(scan, mirrors))
}

/// [`cut_scan`] with the crossings made already, of `scan` as it was
/// recorded when its ranges have been cut since (at windows).
pub fn cut_scan_crossed(
    scan: &Scan,
    mirrors: &[[Point2; 2]],
    crossed: &MirrorCrossings,
) -> (Scan, usize) {
    let mut out = scan.clone();
    let mut cut = 0;
    let through = through_crossed(scan, &scan.directions(), mirrors, crossed);
    for (k, c) in through.into_iter().enumerate() {
        if let Some((t, _)) = c {
            out.ranges[k] = t as f32;
            cut += 1;
        }
    }
    (out, cut)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// One beam per degree from -45 to 45 deg; a mirror at x = 2 over |y| <= 0.5
    /// shows the wall x = -2 behind the laser as phantoms at x = 6. (The window
    /// cut's tests take it as a pane in that wall with the room behind it.)
    pub(in crate::correct) fn corridor() -> (Scan, [[Point2; 2]; 1]) {
        mirror_at_2_beside(2.0)
    }

    /// One beam per degree from -45 to 45 deg; a free-standing mirror at x = 2
    /// over |y| <= 0.5 (a mirror-clad pillar's face) shows the wall x = -2
    /// behind the laser as phantoms at x = 6; beams beside it meet the wall x = 5.
    fn pillar() -> (Scan, [[Point2; 2]; 1]) {
        mirror_at_2_beside(5.0)
    }

    /// One beam per degree from -45 to 45 deg, a mirror at x = 2 over
    /// |y| <= 0.5 showing phantoms at x = 6, and beside it the surface x = `beside`.
    fn mirror_at_2_beside(beside: f64) -> (Scan, [[Point2; 2]; 1]) {
        let ranges = (-45..=45)
            .map(|d| {
                let a = (d as f64).to_radians();
                let x = if (2.0 * a.tan()).abs() <= 0.5 {
                    6.0
                } else {
                    beside
                };
                (x / a.cos()) as f32
            })
            .collect();
        let scan = Scan {
            angle_min: -45f32.to_radians(),
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 12.0,
            ranges,
            ..Default::default()
        };
        (scan, [[[2.0, -0.5], [2.0, 0.5]]])
    }

    #[test]
    fn a_wall_frames_a_mirror_in_it_and_a_pillars_edge_is_open_by_hand() {
        let (scan, [[a, b]]) = corridor();
        // Past y = 0.5: beams at 16 and 17 deg cross x = 2 at y = 0.573 and
        // 0.611, inside the probe (0.55 to 0.65), and return from the wall on the line.
        assert!(framed(&scan, b, a) && framed(&scan, a, b));
        let (pillar, _) = pillar();
        // The same beams go by and return from x = 5, 3 m behind the line.
        assert!(!framed(&pillar, b, a) && !framed(&pillar, a, b));
        // A frame recessed 3 cm (the wall at x = 2.03 beside the mirror) still frames it.
        let (recessed, _) = mirror_at_2_beside(2.03);
        assert!(framed(&recessed, b, a));
        // A mirror reaching past the sweep's last beam (45 deg): no beam
        // probes past its end there, which keeps the margin.
        assert!(framed(&scan, [2.0, 2.1], [2.0, 1.0]));
    }

    #[test]
    fn a_beam_just_past_a_pillars_mirror_goes_by_and_one_short_of_a_frame_met_the_mirror() {
        // Beams -14 .. 14 deg meet the mirror; 15 deg crosses x = 2 at y =
        // 0.536, within the margin, but the pillar's edge is open: it went by
        // and its return on the wall x = 5 stays as it is, in both modes.
        let (scan, mirrors) = pillar();
        let (cut, n) = cut_scan(&scan, &mirrors);
        assert_eq!(n, 29);
        let k15 = 60;
        assert_eq!(cut.ranges[k15], scan.ranges[k15]);
        let mut ends = Vec::new();
        for_each_leg(
            &scan,
            &mirrors,
            CorrectionMode::Reflect,
            0.0,
            |_, to, hit| ends.push((to, hit)),
        );
        // 62 beams in one leg (beside the mirror, on x = 5), 29 in two.
        assert_eq!(ends.len(), 62 + 2 * 29);
        assert_eq!(
            ends.iter()
                .filter(|(p, _)| (p[0] - 5.0).abs() < 1e-5)
                .count(),
            62
        );
        // A mirror in a wall seen 2 cm short of its ends (|y| <= 0.48): the
        // beam at 14 deg (y = 0.4987) met the mirror beyond the seen end,
        // and the wall frames it, so the margin cuts it too.
        let (scan, _) = corridor();
        let seen = [[[2.0, -0.48], [2.0, 0.48]]];
        let (cut, n) = cut_scan(&scan, &seen);
        assert_eq!(n, 29);
        assert!((cut.ranges[59] as f64 - 2.0 / 14f64.to_radians().cos()).abs() < 1e-5);
    }

    #[test]
    fn a_turned_beam_meets_the_next_mirror_short_of_its_frame_by_hand() {
        // Facing mirrors at x = 2 (|y| <= 1) and x = -2, the second seen only
        // up to y = 0.18 though its frame, the wall x = -2, starts later (the
        // laser sees it at 171-173 deg, y = 0.32-0.46). The beam at 2 deg
        // meets the first mirror at y = 2 tan 2 = 0.070 and the second at
        // 6 tan 2 = 0.210, within the margin past its seen end, and returns
        // at 9 / cos 2: 2 to the first, 4 back, 3 out again, to x = 1.
        let mut ranges = vec![f32::NAN; 360];
        for k in [171usize, 172, 173] {
            ranges[k] = (2.0 / (k as f64).to_radians().cos().abs()) as f32;
        }
        ranges[2] = (9.0 / 2f64.to_radians().cos()) as f32;
        let scan = Scan {
            angle_min: 0.0,
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 20.0,
            ranges,
            ..Default::default()
        };
        let mirrors = [[[2.0, -1.0], [2.0, 1.0]], [[-2.0, -1.0], [-2.0, 0.18]]];
        let mut turned_hits = Vec::new();
        for_each_leg(
            &scan,
            &mirrors,
            CorrectionMode::Reflect,
            0.0,
            |f, t, hit| {
                if hit && (f[0] != 0.0 || f[1] != 0.0) {
                    turned_hits.push((f, t));
                }
            },
        );
        // One turned leg ends in a hit: from the second mirror out to x = 1
        // (y = 9 tan 2 = 0.314), not past the second mirror to x = -5.
        assert_eq!(turned_hits.len(), 1, "{turned_hits:?}");
        let (from, to) = turned_hits[0];
        assert!((from[0] + 2.0).abs() < 1e-9, "{from:?}");
        assert!(
            (to[0] - 1.0).abs() < 1e-5 && (to[1] - 9.0 * 2f64.to_radians().tan()).abs() < 1e-5,
            "{to:?}"
        );
    }

    #[test]
    fn a_beam_grazing_a_pillars_corner_inside_its_seen_end_went_by_by_hand() {
        // The pillar's face seen 4 cm too long (y up to 0.54, an open end):
        // the beam at 15 deg crosses x = 2 at y = 0.536, inside the seen
        // extent, but returns at (5, 5 tan 15) = (5, 1.340): 9.4 cm from
        // its outer neighbour's return on the same wall (16 deg, (5, 1.434))
        // and 1.01 m from its inner neighbour's phantom (14 deg, (6, 1.496)).
        let (scan, _) = pillar();
        let seen = [[[2.0, -0.5], [2.0, 0.54]]];
        let (cut, n) = cut_scan(&scan, &seen);
        assert_eq!(n, 29);
        assert_eq!(cut.ranges[60], scan.ranges[60]);
        // The phantom at 14 deg, inside the checked zone too, stays through:
        // 1.01 m from the wall past the corner, 11 cm from the phantom at 13 deg.
        assert!((cut.ranges[59] as f64 - 2.0 / 14f64.to_radians().cos()).abs() < 1e-5);
        // Its reflection comes back to the real wall x = -2; the beam that
        // went by ends on x = 5, as measured.
        let mut ends = Vec::new();
        for_each_leg(&scan, &seen, CorrectionMode::Reflect, 0.0, |_, to, hit| {
            if hit {
                ends.push(to)
            }
        });
        assert_eq!(
            ends.iter().filter(|p| (p[0] + 2.0).abs() < 1e-5).count(),
            29
        );
        assert_eq!(
            ends.iter().filter(|p| (p[0] - 5.0).abs() < 1e-5).count(),
            62
        );
    }

    #[test]
    fn rays_meet_segments_by_hand() {
        assert_eq!(
            ray_meets_segment([0.0; 2], [1.0, 0.0], [2.0, -1.0], [2.0, 1.0]),
            Some(2.0)
        );
        assert_eq!(
            ray_meets_segment([0.0; 2], [-1.0, 0.0], [2.0, -1.0], [2.0, 1.0]),
            None
        );
        assert_eq!(
            ray_meets_segment([0.0; 2], [1.0, 0.0], [2.0, 0.5], [2.0, 1.0]),
            None
        );
        assert_eq!(
            ray_meets_segment([0.0; 2], [0.0, 1.0], [-1.0, 0.0], [1.0, 0.0]),
            None
        );
    }

    #[test]
    fn cut_stops_the_phantoms_at_the_mirror() {
        let (scan, mirrors) = corridor();
        let (cut, n) = cut_scan(&scan, &mirrors);
        // Beams -14 .. 14 deg cross the mirror (2 tan 14 = 0.499): 29 of them,
        // cut to 2 / cos(a); the rest untouched.
        assert_eq!(n, 29);
        for k in 0..scan.len() {
            let a = scan.beam_angle(k);
            let want = if (2.0 * a.tan()).abs() <= 0.5 {
                2.0 / a.cos()
            } else {
                scan.ranges[k] as f64
            };
            assert!((cut.ranges[k] as f64 - want).abs() < 1e-5, "beam {k}");
        }
        // Legs: each crossing beam one leg ending in a hit on x = 2.
        let mut ends = Vec::new();
        let m = for_each_leg(&scan, &mirrors, CorrectionMode::Cut, 0.0, |_, to, hit| {
            ends.push((to, hit))
        });
        assert_eq!((m, ends.len()), (29, 91));
        // The other beams meet the wall beside the mirror, also at x = 2 (f32 ranges).
        assert!(
            ends.iter()
                .all(|(p, hit)| *hit && (p[0] - 2.0).abs() < 1e-5)
        );
    }

    #[test]
    fn reflect_restores_the_phantoms_onto_the_real_wall() {
        let (scan, mirrors) = corridor();
        let mut legs = Vec::new();
        let n = for_each_leg(&scan, &mirrors, CorrectionMode::Reflect, 0.0, |f, t, h| {
            legs.push((f, t, h))
        });
        assert_eq!(n, 29);
        // 62 untouched beams in one leg, 29 in two: to the mirror (no hit), then
        // turned back to the real wall x = -2 (hit), 4 m from the mirror.
        assert_eq!(legs.len(), 62 + 2 * 29);
        let turned: Vec<_> = legs
            .iter()
            .filter(|(f, _, _)| f[0] != 0.0 || f[1] != 0.0)
            .collect();
        assert_eq!(turned.len(), 29);
        for (from, to, hit) in turned {
            assert!((from[0] - 2.0).abs() < 1e-9 && *hit);
            assert!((to[0] + 2.0).abs() < 1e-5, "{to:?}");
            // Mirror symmetry: y of the restored point = y of the phantom.
            assert!((to[1] - 3.0 * from[1]).abs() < 1e-5, "{from:?} {to:?}");
        }
    }

    #[test]
    fn facing_mirrors_bounce_and_returns_on_the_mirror_stay() {
        // Mirrors at x = 2 and x = -2 (|y| <= 1); a beam along +x returned at
        // 9 m: it went 2 to the first, 4 back to the second, 3 out again: ends at
        // x = -2 + 3 = 1 after two bounces.
        let scan = Scan {
            angle_min: 0.0,
            angle_increment: 0.01,
            range_min: 0.05,
            range_max: 20.0,
            ranges: vec![9.0, 2.02],
            ..Default::default()
        };
        let mirrors = [[[2.0, -1.0], [2.0, 1.0]], [[-2.0, -1.0], [-2.0, 1.0]]];
        let mut legs = Vec::new();
        let n = for_each_leg(&scan, &mirrors, CorrectionMode::Reflect, 0.0, |f, t, h| {
            legs.push((f, t, h))
        });
        // Beam 1 returned 2 cm past the mirror: the mirror itself, untouched.
        assert_eq!(n, 1);
        let beam0: Vec<_> = legs.iter().take(3).collect();
        assert!((beam0[0].1[0] - 2.0).abs() < 1e-9 && !beam0[0].2);
        assert!((beam0[1].1[0] + 2.0).abs() < 1e-9 && !beam0[1].2);
        assert!((beam0[2].1[0] - 1.0).abs() < 1e-9 && beam0[2].2);
        assert!((legs[3].1[0] - 2.02 * 0.01f64.cos()).abs() < 1e-6 && legs[3].2);
        // No return: cut gives a hit at the mirror; reflect clears the rest of
        // `no_return_m` past it without a hit.
        let blind = Scan {
            ranges: vec![f32::NAN],
            ..scan.clone()
        };
        let (cut, n) = cut_scan(&blind, &mirrors[..1]);
        assert_eq!((n, cut.ranges[0]), (1, 2.0));
        let mut legs = Vec::new();
        for_each_leg(
            &blind,
            &mirrors[..1],
            CorrectionMode::Reflect,
            5.0,
            |f, t, h| legs.push((f, t, h)),
        );
        assert_eq!(legs.len(), 2);
        assert!((legs[1].1[0] + 1.0).abs() < 1e-9 && !legs[1].2);
    }
}
