//! Nearest-surface ray queries over a world's segments, through parry2d's BVH.

use parry2d::math::{Point, Vector};
use parry2d::query::Ray;
use parry2d::shape::{CompositeShapeRef, Polyline};

use crate::geom::Point2;
use crate::record::{Material, World};

/// Where a ray met a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHit {
    /// Index of the segment in the world.
    pub segment: usize,
    /// Its material.
    pub material: Material,
    /// Distance from the ray's origin, metres.
    pub distance: f64,
    /// The hit point, map frame.
    pub point: Point2,
    /// Unit normal of the segment, facing the incoming ray.
    pub normal: [f64; 2],
    /// Angle between the ray and the normal, radians (0 = head on).
    pub incidence: f64,
}

/// A world prepared for ray casting.
pub struct Tracer {
    /// The segments in f32, less `centre`.
    polyline: Option<Polyline>,
    /// The middle of the world's bounding box: the BVH holds coordinates
    /// relative to it, so that f32 keeps a world far from the origin (UTM
    /// coordinates, say) as precise as one at it.
    centre: Point2,
    segments: Vec<[Point2; 2]>,
    /// Unit normal of each segment (left of from -> to).
    normals: Vec<[f64; 2]>,
    materials: Vec<Material>,
    reflectivity: Vec<f64>,
}

/// The middle of the box around every segment's ends (the origin for an empty world).
fn bounding_box_centre(world: &World) -> Point2 {
    let mut ends = world.segments.iter().flat_map(|s| [s.from, s.to]);
    let Some(first) = ends.next() else {
        return [0.0, 0.0];
    };
    let (lo, hi) = ends.fold((first, first), |(lo, hi), p| {
        (
            [lo[0].min(p[0]), lo[1].min(p[1])],
            [hi[0].max(p[0]), hi[1].max(p[1])],
        )
    });
    [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

impl Tracer {
    /// Builds the BVH over `world`'s segments.
    pub fn new(world: &World) -> Tracer {
        let centre = bounding_box_centre(world);
        let local = |p: Point2| Point::new((p[0] - centre[0]) as f32, (p[1] - centre[1]) as f32);
        let mut vertices = Vec::with_capacity(world.segments.len() * 2);
        let mut indices = Vec::with_capacity(world.segments.len());
        for (i, s) in world.segments.iter().enumerate() {
            vertices.push(local(s.from));
            vertices.push(local(s.to));
            indices.push([2 * i as u32, 2 * i as u32 + 1]);
        }
        let polyline = (!indices.is_empty()).then(|| Polyline::new(vertices, Some(indices)));
        Tracer {
            polyline,
            centre,
            segments: world.segments.iter().map(|s| [s.from, s.to]).collect(),
            normals: world
                .segments
                .iter()
                .map(|s| {
                    let (tx, ty) = (s.to[0] - s.from[0], s.to[1] - s.from[1]);
                    let len = tx.hypot(ty);
                    [-ty / len, tx / len]
                })
                .collect(),
            materials: world.segments.iter().map(|s| s.material).collect(),
            reflectivity: world
                .segments
                .iter()
                .map(|s| {
                    s.reflectivity
                        .or(s.material.default_reflectivity())
                        .unwrap_or(0.0)
                })
                .collect(),
        }
    }

    /// Reflectivity of a segment (its own, or its material's default; 0 for mirror and glass).
    pub fn reflectivity(&self, segment: usize) -> f64 {
        self.reflectivity.get(segment).copied().unwrap_or(0.0)
    }

    /// The segments' end points, in world order.
    pub fn segments(&self) -> &[[Point2; 2]] {
        &self.segments
    }

    /// Distance along `dir` from `origin` to segment `k`, if the ray crosses it
    /// (exact, in f64: `origin + t dir = a + u (b - a)`, `t > 0`, `0 <= u <= 1`).
    pub fn intersect(&self, k: usize, origin: Point2, dir: [f64; 2]) -> Option<f64> {
        let [a, b] = self.segments[k];
        let e = [b[0] - a[0], b[1] - a[1]];
        let denom = cross(dir, e);
        if denom == 0.0 {
            return None;
        }
        let ao = [a[0] - origin[0], a[1] - origin[1]];
        let t = cross(ao, e) / denom;
        let u = cross(ao, dir) / denom;
        (t > 0.0 && (0.0..=1.0).contains(&u)).then_some(t)
    }

    /// The hit on segment `k` at distance `t` along the ray, with the segment's
    /// normal turned to face the ray and the incidence angle.
    pub fn surface_hit(&self, k: usize, origin: Point2, dir: [f64; 2], t: f64) -> SurfaceHit {
        let mut normal = self.normals[k];
        let cos = dir[0] * normal[0] + dir[1] * normal[1];
        if cos > 0.0 {
            normal = [-normal[0], -normal[1]];
        }
        SurfaceHit {
            segment: k,
            material: self.materials[k],
            distance: t,
            point: [origin[0] + dir[0] * t, origin[1] + dir[1] * t],
            normal,
            incidence: cos.abs().min(1.0).acos(),
        }
    }

    /// The nearest surface along `dir` (unit vector) from `origin` within
    /// `max_distance`: the BVH finds the segment, the distance is then solved exactly.
    pub fn first_hit(
        &self,
        origin: Point2,
        dir: [f64; 2],
        max_distance: f64,
    ) -> Option<SurfaceHit> {
        let polyline = self.polyline.as_ref()?;
        let ray = Ray::new(
            Point::new(
                (origin[0] - self.centre[0]) as f32,
                (origin[1] - self.centre[1]) as f32,
            ),
            Vector::new(dir[0] as f32, dir[1] as f32),
        );
        let (segment, hit) = CompositeShapeRef(polyline).cast_local_ray_and_get_normal(
            &ray,
            max_distance as f32,
            true,
        )?;
        let k = segment as usize;
        // Near an end point the f32 query and the exact test may disagree by a hair.
        let t = self
            .intersect(k, origin, dir)
            .unwrap_or(hit.time_of_impact as f64);
        if t <= 1e-9 {
            // The ray starts on this segment: look again from a hair further on.
            const STEP: f64 = 1e-7;
            let ahead = [origin[0] + dir[0] * STEP, origin[1] + dir[1] * STEP];
            return self
                .first_hit(ahead, dir, max_distance - STEP)
                .map(|mut h| {
                    h.distance += STEP;
                    h
                });
        }
        if t > max_distance {
            return None;
        }
        let hit = self.surface_hit(k, origin, dir, t);
        // At a grazing hit the f32 query's distance is off by up to centimetres
        // (1.7 cm at 89.8 deg, 8 m coordinates), enough to prefer the grazed
        // segment over a nearer one it crosses: look at every segment exactly.
        if hit.incidence.cos() < GRAZING_COS {
            let nearest = (0..self.segments.len())
                .filter_map(|j| self.intersect(j, origin, dir).map(|t| (j, t)))
                .filter(|(_, t)| *t > 1e-9)
                .min_by(|a, b| a.1.total_cmp(&b.1));
            if let Some((j, t)) = nearest.filter(|(j, _)| *j != k) {
                return (t <= max_distance).then(|| self.surface_hit(j, origin, dir, t));
            }
        }
        Some(hit)
    }
}

/// Below this cosine of the incidence a hit is checked against every segment (about 84 deg).
const GRAZING_COS: f64 = 0.1;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Segment;

    fn wall(from: Point2, to: Point2, material: Material) -> Segment {
        Segment {
            from,
            to,
            material,
            reflectivity: None,
        }
    }

    /// A proptest find: a ray grazing one segment (89.8 deg) just past where
    /// it crosses another that the ray meets squarely 1.4 cm sooner; in f32
    /// the grazing one came out nearer.
    #[test]
    fn a_grazed_segment_does_not_hide_a_nearer_crossing_one() {
        let world = World {
            sonar: None,
            name: String::new(),
            segments: vec![
                wall(
                    [1.0496256365138494, -7.410210600895533],
                    [2.9789536656015096, 0.8568872717860799],
                    Material::Wall,
                ),
                wall(
                    [-6.68478990573172, -7.663694575771111],
                    [3.5874651588580417, 1.3673137966776718],
                    Material::Wall,
                ),
            ],
        };
        let a = -1.325668671855834 + 235.0 * (std::f64::consts::TAU / 720.0);
        let origin = [-1.1710037031009763, -2.845046982836891];
        let hit = Tracer::new(&world)
            .first_hit(origin, [a.cos(), a.sin()], 12.0)
            .unwrap();
        // Worked exactly (f64, by the crossing formula): segment 0 at t = 5.535166,
        // segment 1 at t = 5.548739.
        assert_eq!(hit.segment, 0);
        assert!((hit.distance - 5.535166343678412).abs() < 1e-9);
    }

    #[test]
    fn nearest_hit_normal_and_incidence_by_hand() {
        let world = World {
            sonar: None,
            name: String::new(),
            segments: vec![
                wall([2.0, -5.0], [2.0, 5.0], Material::Wall),
                wall([4.0, -5.0], [4.0, 5.0], Material::Mirror),
            ],
        };
        let t = Tracer::new(&world);
        let h = t.first_hit([0.0, 0.0], [1.0, 0.0], 10.0).unwrap();
        assert_eq!(h.segment, 0);
        assert!((h.distance - 2.0).abs() < 1e-6);
        assert_eq!(h.normal, [-1.0, 0.0]);
        assert!(h.incidence.abs() < 1e-9);
        // 60 degrees off the normal: distance 2 / cos 60 = 4.
        let d = [60f64.to_radians().cos(), 60f64.to_radians().sin()];
        let h = t.first_hit([0.0, 0.0], d, 10.0).unwrap();
        assert!((h.distance - 4.0).abs() < 1e-5, "{}", h.distance);
        assert!((h.incidence - 60f64.to_radians()).abs() < 1e-6);
        assert!(t.first_hit([0.0, 0.0], [-1.0, 0.0], 10.0).is_none());
        assert!(
            t.first_hit([0.0, 0.0], [1.0, 0.0], 1.5).is_none(),
            "beyond max distance"
        );
    }

    /// A world surveyed in UTM-like coordinates, far from the origin: in f32 a
    /// coordinate of 5,000 km is only known to half a metre, so a BVH built on
    /// the raw coordinates cannot tell two walls 4 cm apart.
    #[test]
    fn a_world_far_from_the_origin_traces_as_precisely_as_one_at_it() {
        let (x0, y0) = (500_123.4, 5_000_321.7);
        let world = World {
            sonar: None,
            name: String::new(),
            segments: vec![
                wall([x0 - 1.0, y0 + 1.04], [x0 + 1.0, y0 + 1.04], Material::Wall),
                wall([x0 - 1.0, y0 + 1.0], [x0 + 1.0, y0 + 1.0], Material::Wall),
                wall([x0 + 2.0, y0 - 1.0], [x0 + 2.0, y0 + 2.0], Material::Wall),
            ],
        };
        let t = Tracer::new(&world);
        for (dir, segment, distance) in [
            ([0.0, 1.0], 1, 1.0),
            ([1.0, 0.0], 2, 2.0),
            ([0.6, 0.8], 1, 1.25),
        ] {
            let h = t.first_hit([x0, y0], dir, 10.0).unwrap();
            assert_eq!(h.segment, segment, "{dir:?}");
            assert!(
                (h.distance - distance).abs() < 1e-6,
                "{dir:?}: {}",
                h.distance
            );
        }
    }
}
