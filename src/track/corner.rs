//! Two mirrors meeting in a concave corner (the mirrored walls of a lift, a
//! gym's mirror walls): a beam that meets one of them near the corner bounces
//! to the other and back into the room. Its return is a phantom reflected
//! twice, which neither paper's symmetry explains: Zhu's pairs (Sec. IV-B)
//! and Yang & Wang's restored points (Sec. III-B, Eq. 6-7) reflect once. So
//! both mirrors are found only as far as single reflections reach, short of
//! their corner, and the corner's phantoms stay in the map.
//!
//! Here a beam is restored through both lines, Eq. 6-7 applied twice: it
//! meets the first line at `X` (at range `t1`), goes on reflected about it
//! and meets the second at `Y` (`t2` further), and goes on reflected again
//! for the rest of its range, to `P`:
//!
//! ```text
//! X = t1 u,  u' = u - 2 (n1 . u) n1,  Y = X + t2 u',
//! u'' = u' - 2 (n2 . u') n2,  P = Y + (r - t1 - t2) u''
//! ```
//!
//! `P` is verified as Yang & Wang verify a restored point: a real return lies
//! within `2 sigma` of it (where the likelihood field scores above exp(-2),
//! as [`super::tally_crossings`] scores a reflection). Each line is traced
//! over its seen extent grown to the corner; the part between its seen end
//! and the corner is what a verified bounce may add.

use super::crossings::{beams_toward, own_beams};
use crate::detect::Line2;
use crate::geom::{NearestPoint, Point2};
use crate::record::Scan;

/// A mirror as the corner pass sees it (laser frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerMirror {
    /// Its line, the normal pointing away from the laser.
    pub line: Line2,
    /// Its seen extent: two points on the line.
    pub ends: [Point2; 2],
}

impl CornerMirror {
    /// The seen extent as positions along the line.
    fn extent(&self) -> (f64, f64) {
        let (a, b) = (self.line.along(self.ends[0]), self.line.along(self.ends[1]));
        (a.min(b), a.max(b))
    }

    /// The extent grown to take in position `s`.
    fn grown_to(&self, s: f64) -> (f64, f64) {
        let (lo, hi) = self.extent();
        (lo.min(s), hi.max(s))
    }
}

/// The beams of `scan` toward either of `mirrors` grown to `corner`
/// ([`beams_toward`] each grown extent), in index order: a beam
/// [`corner_bounces`] finds bouncing meets one of them first, so the others
/// need no tracing.
pub fn beams_toward_corner(scan: &Scan, mirrors: [&CornerMirror; 2], corner: Point2) -> Vec<usize> {
    let mut beams: Vec<usize> = mirrors
        .iter()
        .flat_map(|m| {
            let (lo, hi) = m.grown_to(m.line.along(corner));
            beams_toward(scan, [m.line.point_at(lo), m.line.point_at(hi)]).ranges
        })
        .flatten()
        .collect();
    beams.sort_unstable();
    beams.dedup();
    beams
}

/// Corners sharper than this (the lines within this angle of parallel) are
/// left alone, degrees: two nearly parallel mirrors meet far away, and their
/// meeting point moves metres with a tenth of a degree.
pub const MIN_CORNER_DEG: f64 = 20.0;

/// Where lines `a` and `b` meet; `None` within [`MIN_CORNER_DEG`] of parallel.
pub fn lines_meet(a: &Line2, b: &Line2) -> Option<Point2> {
    let (na, nb) = (a.normal, b.normal);
    let cross = na[0] * nb[1] - na[1] * nb[0];
    if cross.abs() < MIN_CORNER_DEG.to_radians().sin() {
        return None;
    }
    // n_a . c = rho_a and n_b . c = rho_b, by Cramer's rule.
    let (ra, rb) = (a.offset, b.offset);
    Some([
        (ra * nb[1] - rb * na[1]) / cross,
        (na[0] * rb - nb[0] * ra) / cross,
    ])
}

/// Where the lines of `a` and `b` meet, when that point lies within `reach`
/// (metres, along each line) of both seen extents, beyond at least one of
/// them, and in front of the laser on both (the laser inside the corner).
pub fn corner_point(a: &CornerMirror, b: &CornerMirror, reach: f64) -> Option<Point2> {
    if !(a.line.offset > 0.0 && b.line.offset > 0.0) {
        return None;
    }
    let c = lines_meet(&a.line, &b.line)?;
    let beyond = |m: &CornerMirror| {
        let (lo, hi) = m.extent();
        let s = m.line.along(c);
        (lo - s).max(s - hi)
    };
    let (da, db) = (beyond(a), beyond(b));
    (da.max(db) > 0.0 && da <= reach && db <= reach).then_some(c)
}

/// One beam traced through both mirrors of a corner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerBounce {
    /// The beam.
    pub beam: usize,
    /// Which mirror it met first (0: the first given, 1: the second).
    pub first: usize,
    /// Where it met the first mirror, then the second (laser frame).
    pub hits: [Point2; 2],
    /// Its return restored through both (`P` above).
    pub restored: Point2,
    /// Whether a real return lies within `2 sigma` of `restored`.
    pub verified: bool,
}

/// A return must lie this far past the path's last mirror to be a bounce
/// (nearer, it may be the pane or the frame itself), metres.
const BEYOND_M: f64 = 0.1;

/// Where the ray from `o` along `u` meets `line` within `(lo, hi)` along it:
/// the distance along the ray and the point; `None` when it runs away from
/// the line, along it, or meets it outside.
fn meet(o: Point2, u: [f64; 2], line: &Line2, (lo, hi): (f64, f64)) -> Option<(f64, Point2)> {
    let nu = line.normal[0] * u[0] + line.normal[1] * u[1];
    let t = -line.distance(o) / nu;
    if !(t > 1e-9 && nu.abs() > 1e-6) {
        return None;
    }
    let p = [o[0] + t * u[0], o[1] + t * u[1]];
    let s = line.along(p);
    (s >= lo && s <= hi).then_some((t, p))
}

/// `u` reflected about a line of unit normal `n`.
fn reflected(u: [f64; 2], n: [f64; 2]) -> [f64; 2] {
    let d = 2.0 * (n[0] * u[0] + n[1] * u[1]);
    [u[0] - d * n[0], u[1] - d * n[1]]
}

/// The beams of `beams` (of a sweep whose end points by beam are `points`,
/// NaN without a return; laser frame) that meet one of `mirrors`, grown to
/// `corner`, bounce to the other within its grown extent, and return from
/// beyond it; each restored through both and scored against `real` (the
/// sweep's returns, the bouncing beams left out).
pub fn corner_bounces(
    points: &[Point2],
    beams: impl IntoIterator<Item = usize>,
    mirrors: [&CornerMirror; 2],
    corner: Point2,
    real: &dyn NearestPoint,
    sigma: f64,
    full_turn: bool,
) -> Vec<CornerBounce> {
    let grown = mirrors.map(|m| m.grown_to(m.line.along(corner)));
    let mut bounces = Vec::new();
    for k in beams {
        let Some(&p) = points.get(k) else {
            continue;
        };
        let r = p[0].hypot(p[1]);
        if !(r.is_finite() && r > 0.0) {
            continue;
        }
        let u = [p[0] / r, p[1] / r];
        // The mirror the beam meets first, where it meets it.
        let first = (0..2)
            .filter_map(|m| meet([0.0, 0.0], u, &mirrors[m].line, grown[m]).map(|h| (m, h)))
            .min_by(|a, b| a.1.0.total_cmp(&b.1.0));
        let Some((m1, (t1, x))) = first else {
            continue;
        };
        let m2 = 1 - m1;
        let u1 = reflected(u, mirrors[m1].line.normal);
        let Some((t2, y)) = meet(x, u1, &mirrors[m2].line, grown[m2]) else {
            continue;
        };
        let rest = r - t1 - t2;
        if rest <= BEYOND_M {
            continue;
        }
        let u2 = reflected(u1, mirrors[m2].line.normal);
        bounces.push(CornerBounce {
            beam: k,
            first: m1,
            hits: [x, y],
            restored: [y[0] + rest * u2[0], y[1] + rest * u2[1]],
            verified: false,
        });
    }
    let crossing: Vec<(usize, Point2)> = bounces.iter().map(|b| (b.beam, b.restored)).collect();
    if let Some(own) = own_beams(&crossing, full_turn, points.len()) {
        for b in &mut bounces {
            b.verified = real
                .nearest_within_excluding(b.restored, 2.0 * sigma, own.clone())
                .is_some();
        }
    }
    bounces
}

/// How far each of `mirrors` grows into the corner on this sweep: to the
/// farthest verified hit on its part beyond its seen extent, when at least
/// `min_beams` of the bounces meeting that part are verified and they are at
/// least half of them (Yang & Wang's l = 0.5 over the beams, each scored 1
/// or 0). `None` for a mirror the bounces do not grow.
pub fn corner_growth(
    bounces: &[CornerBounce],
    mirrors: [&CornerMirror; 2],
    min_beams: usize,
) -> [Option<Point2>; 2] {
    [0, 1].map(|m| {
        let mirror = mirrors[m];
        let (lo, hi) = mirror.extent();
        let mut verified = 0;
        let mut all = 0;
        let mut farthest: Option<(f64, Point2)> = None;
        for b in bounces {
            let hit = b.hits[if b.first == m { 0 } else { 1 }];
            let s = mirror.line.along(hit);
            let past = (lo - s).max(s - hi);
            if past <= 0.0 {
                continue;
            }
            all += 1;
            if b.verified {
                verified += 1;
                if farthest.is_none_or(|(f, _)| past > f) {
                    farthest = Some((past, hit));
                }
            }
        }
        (verified >= min_beams.max(1) && 2 * verified >= all)
            .then_some(farthest.map(|f| f.1))
            .flatten()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::EveryPoint;

    /// A on the line y = -2 seen over x in [-1, 1]; B on x = 3 seen over
    /// y in [-1, 1]; the laser at the origin, inside their corner (3, -2).
    fn corner() -> (CornerMirror, CornerMirror) {
        let a = CornerMirror {
            line: Line2::through([0.0, -2.0], [0.0, -1.0]),
            ends: [[-1.0, -2.0], [1.0, -2.0]],
        };
        let b = CornerMirror {
            line: Line2::through([3.0, 0.0], [1.0, 0.0]),
            ends: [[3.0, -1.0], [3.0, 1.0]],
        };
        (a, b)
    }

    #[test]
    fn the_corner_is_where_the_lines_meet_within_reach_of_both() {
        let (a, b) = corner();
        // (3, -2) lies 2 m past A's end (x = 1) and 1 m past B's (y = -1).
        assert_eq!(corner_point(&a, &b, 2.5), Some([3.0, -2.0]));
        assert_eq!(corner_point(&b, &a, 2.0), Some([3.0, -2.0]));
        assert_eq!(corner_point(&a, &b, 1.9), None);
        // Parallel lines never meet; 10 degrees apart is too sharp a corner.
        let across = CornerMirror {
            line: Line2::through([0.0, 2.0], [0.0, 1.0]),
            ends: [[-1.0, 2.0], [1.0, 2.0]],
        };
        assert_eq!(corner_point(&a, &across, 10.0), None);
        let t = 10f64.to_radians();
        let steep = CornerMirror {
            line: Line2::through([0.0, -2.0], [t.sin(), -t.cos()]),
            ends: [[0.0, -2.0], [1.0, -2.0 + t.tan()]],
        };
        assert_eq!(corner_point(&a, &steep, 100.0), None);
        // Both ends already at the corner: nothing to grow.
        let at = CornerMirror {
            ends: [[1.0, -2.0], [3.0, -2.0]],
            ..a
        };
        let bt = CornerMirror {
            ends: [[3.0, -2.0], [3.0, 1.0]],
            ..b
        };
        assert_eq!(corner_point(&at, &bt, 1.0), None);
    }

    /// The sweep: beams toward A at x = 1.8, 2.0 and 2.2 (each returning 2.5
    /// times as far as A), then the real returns their double reflections
    /// land on. Two mirrors at right angles reflect a point twice to its
    /// mirror image through the corner: P = 2 C - p.
    fn sweep(real_at_restored: bool) -> Vec<Point2> {
        let c = [3.0, -2.0];
        let phantoms: Vec<Point2> = [1.8, 2.0, 2.2].iter().map(|&x| [2.5 * x, -5.0]).collect();
        let mut points = phantoms.clone();
        for p in &phantoms {
            let restored = [2.0 * c[0] - p[0], 2.0 * c[1] - p[1]];
            points.push(if real_at_restored {
                restored
            } else {
                [restored[0], restored[1] + 1.0]
            });
        }
        points
    }

    /// `points` (beams 0..) traced through `mirrors` and their corner (3, -2),
    /// scored against the same returns with sigma 10 cm.
    fn traced(points: &[Point2], mirrors: [&CornerMirror; 2]) -> Vec<CornerBounce> {
        let real = EveryPoint(points);
        corner_bounces(
            points,
            0..points.len(),
            mirrors,
            [3.0, -2.0],
            &real,
            0.1,
            false,
        )
    }

    #[test]
    fn a_beam_bounced_off_both_mirrors_is_restored_through_both_by_hand() {
        let (a, b) = corner();
        let bounces = traced(&sweep(true), [&a, &b]);
        // The three phantoms bounce; the real returns (in front of both) do not.
        assert_eq!(
            bounces.iter().map(|b| b.beam).collect::<Vec<_>>(),
            vec![0, 1, 2]
        );
        // The beam to (5, -5): A at (2, -2) after 2 sqrt 2, up and right to B
        // at (3, -1) after sqrt 2, then up and left for the last 2 sqrt 2 to (1, 1).
        let m = bounces[1];
        assert_eq!(m.first, 0);
        let close = |p: Point2, q: Point2| (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-12;
        assert!(close(m.hits[0], [2.0, -2.0]), "{:?}", m.hits);
        assert!(close(m.hits[1], [3.0, -1.0]), "{:?}", m.hits);
        assert!(close(m.restored, [1.0, 1.0]), "{:?}", m.restored);
        assert!(bounces.iter().all(|b| b.verified));
        // From x = 1.8, B is met at y = -2 + 2 (1.2) / 1.8; from 2.2, at -2 + 1.6 / 2.2.
        assert!(close(bounces[0].hits[1], [3.0, -2.0 + 2.4 / 1.8]));
        assert!(close(bounces[2].hits[1], [3.0, -2.0 + 1.6 / 2.2]));
        // Seen from B's side first (the mirrors given the other way round), the same.
        let swapped = traced(&sweep(true), [&b, &a]);
        assert_eq!(swapped[1].first, 1);
        assert!(close(swapped[1].restored, [1.0, 1.0]));
    }

    #[test]
    fn verified_bounces_grow_a_mirror_to_the_farthest_past_its_end() {
        let (a, b) = corner();
        let bounces = traced(&sweep(true), [&a, &b]);
        // All three meet A past x = 1; the farthest at x = 2.2. Only the last
        // meets B past y = -1 (at -1.27): one beam, fewer than three.
        let [ga, gb] = corner_growth(&bounces, [&a, &b], 3);
        let ga = ga.expect("A grows");
        assert!(
            (ga[0] - 2.2).abs() < 1e-12 && (ga[1] + 2.0).abs() < 1e-12,
            "{ga:?}"
        );
        assert_eq!(gb, None);
        assert_eq!(corner_growth(&bounces, [&a, &b], 4), [None, None]);
        // One unverified bounce of four still grows A; three of six do; three of seven do not.
        let mut more = bounces.clone();
        more.push(CornerBounce {
            verified: false,
            ..bounces[0]
        });
        assert!(corner_growth(&more, [&a, &b], 3)[0].is_some());
        more.extend([more[3], more[3]]);
        assert!(corner_growth(&more, [&a, &b], 3)[0].is_some());
        more.push(more[3]);
        assert_eq!(corner_growth(&more, [&a, &b], 3)[0], None);
    }

    #[test]
    fn returns_that_do_not_land_on_real_surfaces_grow_nothing() {
        // A doorway beside the mirror: what lies beyond is real, and its double
        // reflection lands a metre from any return.
        let (a, b) = corner();
        let bounces = traced(&sweep(false), [&a, &b]);
        assert_eq!(bounces.len(), 3);
        assert!(bounces.iter().all(|b| !b.verified));
        assert_eq!(corner_growth(&bounces, [&a, &b], 1), [None, None]);
    }

    #[test]
    fn only_the_beams_toward_the_grown_mirrors_are_traced() {
        // A full turn of 1-degree beams from -180 degrees. A grown to the corner
        // spans bearings atan2(-2, -1) = -116.6 to atan2(-2, 3) = -33.7 degrees,
        // B grown spans -33.7 to atan2(1, 3) = 18.4: beams 63.4 to 198.4, and
        // beams_toward's 2 beams of margin either side.
        let (a, b) = corner();
        let scan = Scan {
            angle_min: -std::f32::consts::PI,
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 30.0,
            ranges: vec![5.0; 360],
            ..Default::default()
        };
        let beams = beams_toward_corner(&scan, [&a, &b], [3.0, -2.0]);
        assert_eq!(beams, (61..=201).collect::<Vec<_>>());
        // Every bounce of a sweep is among them: the whole turn traced finds the same.
        let points = scan.points_by_beam();
        let real = EveryPoint(&points);
        let trace = |beams: Vec<usize>| {
            corner_bounces(&points, beams, [&a, &b], [3.0, -2.0], &real, 0.1, true)
        };
        let all = trace((0..360).collect());
        assert!(!all.is_empty());
        assert_eq!(trace(beams), all);
    }

    #[test]
    fn a_single_reflection_or_a_short_return_is_no_bounce() {
        let (a, b) = corner();
        // Straight down: A at (0, -2), back up, never meeting B; toward (2, -2)
        // returning from just past B's line (5 cm on): no bounce either.
        let short = 2.0 * 2f64.sqrt() + 2f64.sqrt() + 0.05;
        let u = std::f64::consts::FRAC_1_SQRT_2;
        let points = vec![[0.0, -6.0], [short * u, -short * u], [f64::NAN, f64::NAN]];
        let bounces = traced(&points, [&a, &b]);
        assert!(bounces.is_empty(), "{bounces:?}");
    }
}
