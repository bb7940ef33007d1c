//! Nearest hits of a whole fan of rays from one origin (a laser sweep), by
//! walking each segment's angular interval instead of one BVH query per ray.
//! Each segment subtends less than half a turn, so it is tested only against
//! the beams whose angle lies between its end points; a beam's nearest hit is
//! the smallest distance over the segments that cover it.

use super::tracer::{SurfaceHit, Tracer};
use crate::geom::{Point2, normalize_angle, segment_distance};

/// Nearest hits of beams `i = 0..n` at angles `angle0 + i * increment` (map frame)
/// from `origin`, within `max_distance`. Same answers as [`Tracer::first_hit`]
/// per beam (up to which of two segments meeting at a corner is named).
pub fn first_hits_fan(
    tracer: &Tracer,
    origin: Point2,
    angle0: f64,
    increment: f64,
    n: usize,
    max_distance: f64,
) -> Vec<Option<SurfaceHit>> {
    let dirs = fan_directions(angle0, increment, n);
    first_hits_fan_dirs(tracer, origin, angle0, increment, &dirs, max_distance)
}

/// Unit directions at `angle0 + i * increment`, by rotating the first by the
/// step (exact sines and cosines every 32 beams keep the error below 1e-14).
pub fn fan_directions(angle0: f64, increment: f64, n: usize) -> Vec<[f64; 2]> {
    let (s_step, c_step) = increment.sin_cos();
    let mut out = Vec::with_capacity(n);
    let mut d = [0.0, 0.0];
    for i in 0..n {
        if i % 32 == 0 {
            let (s, c) = (angle0 + i as f64 * increment).sin_cos();
            d = [c, s];
        } else {
            d = [d[0] * c_step - d[1] * s_step, d[0] * s_step + d[1] * c_step];
        }
        out.push(d);
    }
    out
}

/// [`first_hits_fan`] with the beam directions already computed (`dirs[i]` at
/// `angle0 + i * increment`).
pub fn first_hits_fan_dirs(
    tracer: &Tracer,
    origin: Point2,
    angle0: f64,
    increment: f64,
    dirs: &[[f64; 2]],
    max_distance: f64,
) -> Vec<Option<SurfaceHit>> {
    let n = dirs.len() as i64;
    let mut best: Vec<(f64, usize)> = vec![(f64::INFINITY, usize::MAX); dirs.len()];
    if n == 0 || increment == 0.0 || !increment.is_finite() {
        return Vec::new();
    }
    let step = increment.abs();
    let full_circle = step * n as f64 >= std::f64::consts::TAU - 0.5 * step;
    for (k, [a, b]) in tracer.segments().iter().enumerate() {
        // Segments entirely beyond reach cannot be hit.
        if segment_distance(*a, *b, origin) > max_distance {
            continue;
        }
        let pa = (a[1] - origin[1]).atan2(a[0] - origin[0]);
        let pb = (b[1] - origin[1]).atan2(b[0] - origin[0]);
        let width = normalize_angle(pb - pa);
        let start = if width >= 0.0 { pa } else { pb };
        // The interval's low end in the sweep's own sense, as a turn fraction from
        // beam 0 in [0, 2 pi); widened by a beam each way so rounding never loses one.
        let lo_angle = if increment > 0.0 {
            start
        } else {
            start + width.abs()
        };
        let rel = ((lo_angle - angle0) * increment.signum()).rem_euclid(std::f64::consts::TAU);
        let lo = (rel / step).floor() as i64 - 1;
        let hi = ((rel + width.abs()) / step).ceil() as i64 + 1;
        // Past a full turn the interval continues from beam 0 (partial sweeps).
        let turn = std::f64::consts::TAU / step;
        let wrapped = (!full_circle && (rel + width.abs()) / step + 1.0 > turn)
            .then(|| -1..((rel + width.abs()) / step - turn).ceil() as i64 + 2);
        for j in (lo..=hi).chain(wrapped.into_iter().flatten()) {
            let i = if full_circle { j.rem_euclid(n) } else { j };
            if i < 0 || i >= n {
                continue;
            }
            let i = i as usize;
            if let Some(t) = tracer.intersect(k, origin, dirs[i])
                && t < best[i].0
                && t <= max_distance
            {
                best[i] = (t, k);
            }
        }
    }
    best.iter()
        .zip(dirs)
        .map(|(&(t, k), d)| (k != usize::MAX).then(|| tracer.surface_hit(k, origin, *d, t)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{Material, Segment, World};
    use proptest::prelude::*;

    fn world_of(segs: &[(f64, f64, f64, f64, u8)]) -> World {
        let materials = [
            Material::Wall,
            Material::Mirror,
            Material::Glass,
            Material::Dark,
        ];
        World {
            name: String::new(),
            sonar: None,
            segments: segs
                .iter()
                .filter(|(x0, y0, x1, y1, _)| (x1 - x0).hypot(y1 - y0) > 1e-3)
                .map(|&(x0, y0, x1, y1, m)| Segment {
                    from: [x0, y0],
                    to: [x1, y1],
                    material: materials[m as usize % 4],
                    reflectivity: None,
                })
                .collect(),
        }
    }

    #[test]
    fn rotated_directions_stay_exact() {
        let d = fan_directions(-3.0, 0.0087, 720);
        for (i, v) in d.iter().enumerate() {
            let a = -3.0 + i as f64 * 0.0087;
            assert!(
                (v[0] - a.cos()).abs() < 1e-13 && (v[1] - a.sin()).abs() < 1e-13,
                "beam {i}"
            );
        }
    }

    proptest! {
        /// The fan and the BVH (two independent algorithms) find the same nearest
        /// distance for every beam, for full and partial sweeps in either direction.
        #[test]
        fn fan_matches_one_query_per_beam(
            segs in proptest::collection::vec((-8.0..8.0f64, -8.0..8.0f64, -8.0..8.0f64, -8.0..8.0f64, 0u8..4), 1..40),
            ox in -3.0..3.0f64, oy in -3.0..3.0f64,
            angle0 in -4.0..4.0f64,
            (n, span_deg) in prop_oneof![(Just(720usize), Just(360.0)), (Just(361usize), Just(180.0)), (Just(541usize), Just(270.0)), (Just(37usize), Just(30.0))],
            reverse in any::<bool>(),
        ) {
            let world = world_of(&segs);
            prop_assume!(!world.segments.is_empty());
            let tracer = Tracer::new(&world);
            let full = span_deg == 360.0;
            let span = f64::to_radians(span_deg);
            let inc = if full { span / n as f64 } else { span / (n - 1) as f64 } * if reverse { -1.0 } else { 1.0 };
            let fan = first_hits_fan(&tracer, [ox, oy], angle0, inc, n, 12.0);
            for (i, f) in fan.iter().enumerate() {
                let a = angle0 + i as f64 * inc;
                let one = tracer.first_hit([ox, oy], [a.cos(), a.sin()], 12.0);
                match (f, one) {
                    (Some(f), Some(o)) => {
                        let near = if f.distance < o.distance { f } else { &o };
                        // The BVH picks its segment in f32: a grazing hit's distance is off
                        // by about 1e-5 / cos(incidence) there (cross products of 8 m
                        // coordinates over the sine of the grazing angle), so where two
                        // segments cross at a grazing beam it may keep the farther one.
                        // Seen: 2.5e-5 / cos at 89.2 deg (fan 0.8227, BVH 0.8245, the
                        // segments crossing 0.8245 along the beam), so twice that.
                        let f32_slack = 5e-5 / near.incidence.cos().abs().max(1e-9);
                        prop_assert!(
                            (f.distance - o.distance).abs() < 1e-4 + f32_slack || edge_case(&tracer, near, [ox, oy], a),
                            "beam {i}: fan {} bvh {}", f.distance, o.distance
                        )
                    }
                    (None, None) => {}
                    // A ray grazing an end point, or running along a segment, may be caught
                    // by one and missed by the other (the BVH works in f32).
                    (Some(f), None) => prop_assert!(f.distance > 11.999 || edge_case(&tracer, f, [ox, oy], a), "beam {i}: only the fan hits ({f:?})"),
                    (None, Some(o)) => prop_assert!(o.distance > 11.999 || edge_case(&tracer, &o, [ox, oy], a), "beam {i}: only the bvh hits ({o:?})"),
                }
            }
        }
    }

    /// Whether a hit is one the two algorithms may legitimately see differently:
    /// the ray passes within a hair of an end point, or runs almost along the segment.
    fn edge_case(tracer: &Tracer, hit: &SurfaceHit, o: Point2, a: f64) -> bool {
        let d = [a.cos(), a.sin()];
        let near_end = tracer.segments()[hit.segment].iter().any(|p| {
            let v = [p[0] - o[0], p[1] - o[1]];
            (v[0] * d[1] - v[1] * d[0]).abs() < 1e-4
        });
        // An origin within a tenth of a millimetre of the segment's line may
        // lie on its other side for the BVH's f32 test: a hit a hair ahead for
        // one, behind the origin for the other (seen: 6.5e-7 m off it head on,
        // 3.2e-5 m off it at 88.6 deg, the f32 hit 1.9 mm ahead).
        let [p, q] = tracer.segments()[hit.segment];
        let e = [q[0] - p[0], q[1] - p[1]];
        let off_line = ((o[0] - p[0]) * e[1] - (o[1] - p[1]) * e[0]).abs() / e[0].hypot(e[1]);
        near_end || hit.incidence > 89.5f64.to_radians() || off_line < 1e-4
    }
}
