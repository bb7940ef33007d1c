//! The mirror segment of Sec. IV without listing every symmetric pair.
//!
//! Each pair's reflection point is where the beam to its far point crosses the
//! candidate line (the far point is the one farther from the laser). Along
//! the beams that cross the line's front, that crossing `s = rho tan(theta -
//! alpha)` grows with the beam angle. So the cluster around the detection
//! point can be grown by walking the beams outward from the head-on beam: a
//! far-side point extends the cluster when it lies within reach
//! ([`super::ClusterReach`]) of the cluster's end and has at least one
//! symmetric partner; the first
//! far-side point beyond that ends the walk in that direction, since every
//! later one lies farther still.
//!
//! A partner lies in a small rectangle of line coordinates around the far
//! point's mirror image (Eq. 6-8 bound its position along the line and its
//! distance from it), so only the beams whose directions pass through that
//! rectangle are looked at: a handful instead of the whole sweep. The result
//! is the same segment as clustering every pair's reflection point
//! ([`super::mirror_cluster`] over [`super::symmetric_pairs`]), bit for bit.

use super::intersections::Intersection;
use super::symmetric_pairs::{LinePoint, is_pair};
use super::{ClusterReach, DetectionPoint, ZhuParams};
use crate::detect::Line2;
use crate::geom::Point2;
use crate::record::Scan;

/// Beams either side of the previous partner tried first.
const HINT_BEAMS: usize = 3;

/// A segment's two end points.
pub type Point2Pair = [Point2; 2];

/// A sweep seen from one candidate line.
struct Sweep<'a> {
    scan: &'a Scan,
    dirs: &'a [[f64; 2]],
    line: &'a Line2,
    full_circle: bool,
}

impl Sweep<'_> {
    /// Beam `k`'s end point in line coordinates (the values `line_points` gives).
    fn line_point(&self, k: usize) -> Option<LinePoint> {
        if !self.scan.is_return(k) {
            return None;
        }
        let r = self.scan.ranges[k] as f64;
        let point = [r * self.dirs[k][0], r * self.dirs[k][1]];
        Some(LinePoint {
            beam: k,
            point,
            s: self.line.along(point),
            d: self.line.distance(point),
        })
    }

    /// The beams whose directions meet the rectangle `s in [s0, s1]`,
    /// `d in [d0, d1]` (line coordinates), as up to three index ranges: all
    /// beams when it holds the laser.
    fn beams_through(&self, s: (f64, f64), d: (f64, f64)) -> [std::ops::Range<usize>; 3] {
        let n = self.scan.len();
        let everything = [0..n, 0..0, 0..0];
        let origin_d = -self.line.offset;
        if !(s.0.is_finite() && s.1.is_finite() && d.0.is_finite() && d.1.is_finite())
            || (s.0 <= 0.0 && 0.0 <= s.1 && d.0 <= origin_d && origin_d <= d.1)
        {
            return everything;
        }
        // The rectangle lies in the disk about its centre through its corners;
        // seen from the laser, outside that disk, the disk spans the bearing of
        // the centre plus or minus asin(radius / distance).
        let (sc, dc) = ((s.0 + s.1) / 2.0, (d.0 + d.1) / 2.0);
        let radius = 0.5 * (s.1 - s.0).hypot(d.1 - d.0);
        let p = self.line.point_at(sc);
        let c = [
            p[0] + dc * self.line.normal[0],
            p[1] + dc * self.line.normal[1],
        ];
        let dist = c[0].hypot(c[1]);
        if dist <= radius * 1.000001 {
            return everything;
        }
        let mid = c[1].atan2(c[0]);
        let half = (radius / dist).asin();
        let (lo, hi) = (-half, half);
        let inc = self.scan.angle_increment as f64;
        let min = self.scan.angle_min as f64;
        // The bearing written in the turn the beam angles start from.
        let mid = min + (mid - min).rem_euclid(std::f64::consts::TAU);
        // Beam indices of the interval's ends, one beam of margin each way.
        let (a, b) = ((mid + lo - min) / inc, (mid + hi - min) / inc);
        let (first, last) = (a.min(b).floor() as i64 - 1, a.max(b).ceil() as i64 + 2);
        let clip =
            |f: i64, l: i64| (f.clamp(0, n as i64) as usize)..(l.clamp(0, n as i64) as usize);
        if !self.full_circle {
            return [clip(first, last), 0..0, 0..0];
        }
        // The interval may be written a turn away from the indices.
        let turn = (std::f64::consts::TAU / inc.abs()).round() as i64;
        [
            clip(first, last),
            clip(first - turn, last - turn),
            clip(first + turn, last + turn),
        ]
    }
}

/// A laser-side partner of `far` (Eq. 6-8), nearer the laser than it. The
/// beams around `hint` (the previous far point's partner: neighbouring far
/// points have neighbouring partners) are tried before the whole rectangle.
fn partner(
    sweep: &Sweep,
    far: &LinePoint,
    far_range: f64,
    hint: Option<usize>,
    tan: (f64, f64),
    p: &ZhuParams,
) -> Option<LinePoint> {
    // n.d lies within the distance mismatch of -far.d (and below -d_min), so
    // dd = far.d - n.d is at most 2 far.d + mismatch, and ds = far.s - n.s lies
    // in (min(0, tan_lo dd_max), max(0, tan_hi dd_max)).
    let mm = p.max_distance_mismatch;
    let dd_max = 2.0 * far.d + mm;
    let s = (
        far.s - (tan.1 * dd_max).max(0.0),
        far.s - (tan.0 * dd_max).min(0.0),
    );
    let d = (-(far.d + mm), (-(far.d - mm)).min(-p.d_min));
    let line = sweep.line;
    let n = sweep.scan.len();
    let try_beam = |k: usize| -> Option<LinePoint> {
        // The cheap test first: most beams through the rectangle end before or after it.
        if !sweep.scan.is_return(k) {
            return None;
        }
        let r = sweep.scan.ranges[k] as f64;
        let point = [r * sweep.dirs[k][0], r * sweep.dirs[k][1]];
        let nd = line.distance(point);
        if nd < d.0 || nd > d.1 {
            return None;
        }
        let near = LinePoint {
            beam: k,
            point,
            s: line.along(point),
            d: nd,
        };
        (is_pair(&near, far, tan, p) && nearer(point, far.point, far_range)).then_some(near)
    };
    if let Some(h) = hint {
        let around = h.saturating_sub(HINT_BEAMS)..(h + HINT_BEAMS + 1).min(n);
        if let Some(found) = around.into_iter().find_map(try_beam) {
            return Some(found);
        }
    }
    sweep
        .beams_through(s, d)
        .into_iter()
        .flatten()
        .find_map(try_beam)
}

/// Whether `a` is nearer the laser than `b` (whose range is `b_range`),
/// decided as `hypot` decides it: squared norms first, `hypot` only in a near tie.
fn nearer(a: Point2, b: Point2, b_range: f64) -> bool {
    let (a2, b2) = (a[0] * a[0] + a[1] * a[1], b[0] * b[0] + b[1] * b[1]);
    if a2 < b2 * (1.0 - 1e-9) {
        true
    } else if a2 > b2 * (1.0 + 1e-9) {
        false
    } else {
        a[0].hypot(a[1]) < b_range
    }
}

/// The segment, and the reflection points that built it (each with one of
/// its pairs, as beam indices), for `detection` with candidate `line`.
pub fn walk_cluster(
    scan: &Scan,
    dirs: &[[f64; 2]],
    detection: &DetectionPoint,
    line: &Line2,
    params: &ZhuParams,
) -> (Option<Point2Pair>, Vec<Intersection>) {
    let n = scan.len();
    let full_circle = scan.covers_full_turn();
    let sweep = Sweep {
        scan,
        dirs,
        line,
        full_circle,
    };
    let tan = params.pair_tan_bounds();
    let reach = ClusterReach::new(params, line, scan.angle_increment);
    let (mut lo, mut hi) = detection.run_extent(scan, line);
    let mut found = Vec::new();
    let rising = scan.angle_increment > 0.0;
    for step in [1isize, -1] {
        // Walking this way the crossings rise when the beam angle does.
        let up = (step > 0) == rising;
        let mut hint: Option<usize> = None;
        let mut k = detection.beam as isize;
        for _ in 1..n {
            k += step;
            if full_circle {
                k = k.rem_euclid(n as isize);
            } else if k < 0 || k >= n as isize {
                break;
            }
            let beam = k as usize;
            let dir = dirs[beam];
            if line.normal[0] * dir[0] + line.normal[1] * dir[1] <= 0.0 {
                break;
            }
            let Some(far) = sweep.line_point(beam) else {
                continue;
            };
            if far.d <= params.d_min {
                continue;
            }
            // The crossing, computed as the pair list computes it.
            let Some(lambda) = line.crossing([0.0, 0.0], far.point) else {
                continue;
            };
            let at = [far.point[0] * lambda, far.point[1] * lambda];
            let s = line.along(at);
            let beyond = if up { s - hi } else { lo - s };
            if beyond > reach.at(s) {
                break;
            }
            let range = far.point[0].hypot(far.point[1]);
            if let Some(near) = partner(&sweep, &far, range, hint, tan, params) {
                hint = Some(near.beam);
                if up {
                    hi = hi.max(s)
                } else {
                    lo = lo.min(s)
                }
                found.push(Intersection {
                    pair: (near.beam, beam),
                    s,
                    point: at,
                });
            }
        }
    }
    let segment = (!found.is_empty()).then(|| [line.point_at(lo), line.point_at(hi)]);
    (segment, found)
}
