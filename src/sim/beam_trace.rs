//! Following one laser beam through mirrors and glass to the surface that
//! returns it (the geometry the sensor model's effects start from).

use super::tracer::{SurfaceHit, Tracer};
use crate::geom::Point2;
use crate::record::Material;

/// How far past a surface a continuing beam restarts, so it does not meet the
/// same surface again (metres; added to the path).
const RESTART_M: f64 = 1e-5;

/// How near a normal-incidence window's edge (rad) an incidence counts as on
/// the edge, which is outside: the spec's windows hold incidences *below*
/// their angle. A beam meant to meet a pane at exactly the window's angle (a
/// beam at a whole multiple of a round increment, the robot's yaw exactly 0)
/// comes out a few 1e-8 rad either side of it from the f32 rounding of the
/// scan's `angle_min` alone; without the tolerance that rounding, not the
/// physics, decides whether the pane returns the beam or lets it through.
/// 1e-6 rad (0.00006 deg) is far above the rounding and far below anything
/// a real sensor resolves.
pub const WINDOW_EDGE_TOLERANCE_RAD: f64 = 1e-6;

/// Whether `incidence` lies inside the normal-incidence `window` (both rad):
/// below it by more than [`WINDOW_EDGE_TOLERANCE_RAD`].
pub fn inside_window(incidence: f64, window: f64) -> bool {
    incidence < window - WINDOW_EDGE_TOLERANCE_RAD
}

/// The specular and transparent behaviour the model asks for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Physics {
    /// Mirrors reflect (`mirror_reflection` is in the model); otherwise they return like walls.
    pub mirrors_reflect: bool,
    /// Bounces after which the beam is lost.
    pub max_bounces: u32,
    /// Intensity factor per bounce.
    pub mirror_attenuation: f64,
    /// Glass transmits (`glass_transmission` is in the model); otherwise it returns like a wall.
    pub glass_transmits: bool,
    /// Intensity factor per pane crossed.
    pub glass_attenuation: f64,
    /// Below this incidence (rad) a mirror returns its own range (`normal_incidence_return`).
    pub mirror_window: Option<f64>,
    /// Below this incidence (rad) glass returns its own range.
    pub glass_window: Option<f64>,
}

/// What finally happened to the beam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Returned by a diffuse (or polished) surface, or a mirror/glass treated as one.
    Diffuse,
    /// A mirror met near normal incidence returned its own range.
    MirrorNormal,
    /// A pane met near normal incidence returned its own range.
    GlassNormal,
    /// More bounces than allowed.
    TooManyBounces,
    /// Nothing within range.
    NoSurface,
}

/// Everything the tracer knows about one beam.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamTrace {
    /// Where the beam started.
    pub origin: Point2,
    /// Its unit direction at the start.
    pub dir: [f64; 2],
    /// What happened.
    pub outcome: Outcome,
    /// Whole travelled distance to the returning surface (the reported range), metres.
    pub path: f64,
    /// The first surface met.
    pub first: Option<SurfaceHit>,
    /// The surface that returned the beam (or where it was lost).
    pub last: Option<SurfaceHit>,
    /// Reflectivity of the returning surface.
    pub reflectivity: f64,
    /// Mirror bounces.
    pub bounces: u32,
    /// Panes crossed.
    pub transmissions: u32,
    /// Product of the per-bounce and per-pane intensity factors.
    pub attenuation: f64,
}

impl BeamTrace {
    /// Whether a surface returned the beam.
    pub fn returned(&self) -> bool {
        matches!(
            self.outcome,
            Outcome::Diffuse | Outcome::MirrorNormal | Outcome::GlassNormal
        )
    }

    /// Where the sensor believes the return is: along the original beam at the
    /// whole path (behind the mirror for a reflected beam).
    pub fn apparent_point(&self) -> Point2 {
        [
            self.origin[0] + self.dir[0] * self.path,
            self.origin[1] + self.dir[1] * self.path,
        ]
    }

    /// Incidence at the returning surface, radians.
    pub fn last_incidence(&self) -> f64 {
        self.last.map_or(0.0, |h| h.incidence)
    }
}

fn reflect(d: [f64; 2], n: [f64; 2]) -> [f64; 2] {
    let k = 2.0 * (d[0] * n[0] + d[1] * n[1]);
    [d[0] - k * n[0], d[1] - k * n[1]]
}

/// Follows a beam from `origin` along unit `dir` for at most `max_path` metres.
pub fn trace_beam(
    tracer: &Tracer,
    origin: Point2,
    dir: [f64; 2],
    max_path: f64,
    physics: &Physics,
) -> BeamTrace {
    let first = tracer.first_hit(origin, dir, max_path);
    trace_beam_from(tracer, origin, dir, max_path, physics, first)
}

/// [`trace_beam`] with the first surface already found (e.g. by a fan query).
pub fn trace_beam_from(
    tracer: &Tracer,
    origin: Point2,
    dir: [f64; 2],
    max_path: f64,
    physics: &Physics,
    first: Option<SurfaceHit>,
) -> BeamTrace {
    let mut trace = BeamTrace {
        origin,
        dir,
        outcome: Outcome::NoSurface,
        path: 0.0,
        first: None,
        last: None,
        reflectivity: 0.0,
        bounces: 0,
        transmissions: 0,
        attenuation: 1.0,
    };
    let (mut from, mut d) = (origin, dir);
    let mut pending = Some(first);
    loop {
        let next = match pending.take() {
            Some(known) => known,
            None => tracer.first_hit(from, d, max_path - trace.path),
        };
        let Some(hit) = next else {
            return trace;
        };
        trace.first.get_or_insert(hit);
        trace.last = Some(hit);
        trace.path += hit.distance;
        let continue_along = |dir: [f64; 2]| {
            [
                hit.point[0] + dir[0] * RESTART_M,
                hit.point[1] + dir[1] * RESTART_M,
            ]
        };
        match hit.material {
            Material::Mirror if physics.mirrors_reflect => {
                if physics
                    .mirror_window
                    .is_some_and(|w| inside_window(hit.incidence, w))
                {
                    trace.outcome = Outcome::MirrorNormal;
                    return trace;
                }
                trace.bounces += 1;
                if trace.bounces > physics.max_bounces {
                    trace.outcome = Outcome::TooManyBounces;
                    return trace;
                }
                trace.attenuation *= physics.mirror_attenuation;
                d = reflect(d, hit.normal);
            }
            Material::Glass if physics.glass_transmits => {
                if physics
                    .glass_window
                    .is_some_and(|w| inside_window(hit.incidence, w))
                {
                    trace.outcome = Outcome::GlassNormal;
                    return trace;
                }
                trace.transmissions += 1;
                trace.attenuation *= physics.glass_attenuation;
            }
            _ => {
                trace.outcome = Outcome::Diffuse;
                trace.reflectivity = tracer.reflectivity(hit.segment).max(match hit.material {
                    // A mirror or pane taken as a plain surface (the model lacks the effect).
                    Material::Mirror | Material::Glass => {
                        Material::Wall.default_reflectivity().unwrap_or(0.55)
                    }
                    _ => 0.0,
                });
                return trace;
            }
        }
        from = continue_along(d);
        trace.path += RESTART_M;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{Segment, World};

    fn physics() -> Physics {
        Physics {
            mirrors_reflect: true,
            max_bounces: 4,
            mirror_attenuation: 0.9,
            glass_transmits: true,
            glass_attenuation: 0.85,
            mirror_window: Some(1.5f64.to_radians()),
            glass_window: Some(3f64.to_radians()),
        }
    }

    fn seg(from: Point2, to: Point2, material: Material) -> Segment {
        Segment {
            from,
            to,
            material,
            reflectivity: None,
        }
    }

    /// A tracer over a world of `segments` alone.
    fn tracer_of(segments: Vec<Segment>) -> Tracer {
        Tracer::new(&World {
            sonar: None,
            name: String::new(),
            segments,
        })
    }

    fn unit(deg: f64) -> [f64; 2] {
        [deg.to_radians().cos(), deg.to_radians().sin()]
    }

    /// A mirror on y = 0 from x = -5 to 5, a wall on y = 3 (the room the mirror shows).
    fn mirror_room() -> Tracer {
        tracer_of(vec![
            seg([-5.0, 0.0], [5.0, 0.0], Material::Mirror),
            seg([-10.0, 3.0], [10.0, 3.0], Material::Wall),
        ])
    }

    #[test]
    fn head_on_mirror_returns_its_own_range() {
        let t = trace_beam(&mirror_room(), [0.0, 1.0], [0.0, -1.0], 20.0, &physics());
        assert_eq!(t.outcome, Outcome::MirrorNormal);
        assert!((t.path - 1.0).abs() < 1e-6);
    }

    #[test]
    fn thirty_degrees_off_the_mirror_gives_the_reflected_path_and_the_phantom() {
        // From (0, 1), 30 deg off the mirror normal (-y): hits the mirror at
        // (tan 30, 0) after 1/cos 30, climbs to y = 3 after 3/cos 30: path 4/cos 30.
        let dir = unit(-60.0);
        let t = trace_beam(&mirror_room(), [0.0, 1.0], dir, 20.0, &physics());
        assert_eq!(t.outcome, Outcome::Diffuse);
        assert_eq!(t.bounces, 1);
        let c = 30f64.to_radians().cos();
        assert!((t.path - 4.0 / c).abs() < 1e-4, "{}", t.path);
        // The true hit is (4 tan 30, 3); the phantom is it reflected across y = 0.
        let truth = t.last.unwrap().point;
        let tan = 30f64.to_radians().tan();
        assert!(
            (truth[0] - 4.0 * tan).abs() < 1e-4 && (truth[1] - 3.0).abs() < 1e-4,
            "{truth:?}"
        );
        let phantom = t.apparent_point();
        assert!(
            (phantom[0] - truth[0]).abs() < 1e-4 && (phantom[1] + truth[1]).abs() < 1e-4,
            "{phantom:?}"
        );
        assert!((t.attenuation - 0.9).abs() < 1e-12);
    }

    #[test]
    fn glass_transmits_at_thirty_and_returns_at_one_degree() {
        let tracer = tracer_of(vec![
            seg([-5.0, 0.0], [5.0, 0.0], Material::Glass),
            seg([-20.0, -4.0], [20.0, -4.0], Material::Wall),
        ]);
        let t = trace_beam(&tracer, [0.0, 1.0], unit(-60.0), 20.0, &physics());
        assert_eq!((t.outcome, t.transmissions), (Outcome::Diffuse, 1));
        let c = 30f64.to_radians().cos();
        assert!(
            (t.path - 5.0 / c).abs() < 1e-4,
            "through the pane to the wall: {}",
            t.path
        );
        assert!((t.attenuation - 0.85).abs() < 1e-12);
        let t = trace_beam(&tracer, [0.0, 1.0], unit(-89.0), 20.0, &physics());
        assert_eq!(t.outcome, Outcome::GlassNormal);
        assert!((t.path - 1.0 / 1f64.to_radians().cos()).abs() < 1e-5);
    }

    #[test]
    fn a_beam_meant_to_meet_the_window_edge_is_outside_whatever_the_f32_rounding() {
        // A pane on y = 0 and a mirror on y = 0 further along; a wall below both.
        let tracer = tracer_of(vec![
            seg([-5.0, 0.0], [5.0, 0.0], Material::Glass),
            seg([5.0, 0.0], [50.0, 0.0], Material::Mirror),
            seg([-20.0, -4.0], [60.0, -4.0], Material::Wall),
            seg([-20.0, 4.0], [60.0, 4.0], Material::Wall),
        ]);
        // A scan from -90 deg in steps of 0.5 deg, as a LaserScan stores them
        // (f32): beam 6 is meant at -87 deg, 3 deg off the pane's normal, the
        // glass window's edge; f32(-pi/2) lies 4.4e-8 rad beyond -pi/2, so
        // the beam is 2.9999975 deg off.
        let (min, inc) = (
            -std::f32::consts::FRAC_PI_2 as f64,
            0.5f32.to_radians() as f64,
        );
        let at = |beam: f64| [(min + beam * inc).cos(), (min + beam * inc).sin()];
        let glass = trace_beam(&tracer, [0.0, 1.0], at(6.0), 20.0, &physics());
        assert!(glass.first.unwrap().incidence < 3f64.to_radians());
        assert_eq!((glass.outcome, glass.transmissions), (Outcome::Diffuse, 1));
        // A hundredth of a degree inside the window: the pane returns it.
        let inside = trace_beam(&tracer, [0.0, 1.0], unit(-87.01), 20.0, &physics());
        assert_eq!(inside.outcome, Outcome::GlassNormal);
        // Beam 3, meant at 1.5 deg off the mirror's normal (its window's
        // edge), from x = 10: reflected to the wall at y = 4 (path 5/cos 1.5);
        // a hundredth of a degree inside, the mirror returns it.
        let mirror = trace_beam(&tracer, [10.0, 1.0], at(3.0), 20.0, &physics());
        assert_eq!((mirror.outcome, mirror.bounces), (Outcome::Diffuse, 1));
        assert!((mirror.path - 5.0 / 1.5f64.to_radians().cos()).abs() < 1e-4);
        let inside = trace_beam(&tracer, [10.0, 1.0], unit(-88.51), 20.0, &physics());
        assert_eq!(inside.outcome, Outcome::MirrorNormal);
    }

    #[test]
    fn facing_mirrors_bounce_until_max_bounces() {
        // Mirrors on x = 0 and x = 2; a beam from (1, 0) at 45 deg goes up 2 m per crossing.
        let tracer = tracer_of(vec![
            seg([0.0, -1.0], [0.0, 100.0], Material::Mirror),
            seg([2.0, -1.0], [2.0, 100.0], Material::Mirror),
            seg([-1.0, 5.0], [3.0, 5.0], Material::Wall),
        ]);
        // From (1, 0) at 45 deg: x = 2 at y = 1, x = 0 at y = 3, then y = 5 at x = 2: the wall
        // after two bounces, path 5 * sqrt 2.
        let t = trace_beam(&tracer, [1.0, 0.0], unit(45.0), 50.0, &physics());
        assert_eq!((t.outcome, t.bounces), (Outcome::Diffuse, 2));
        assert!((t.path - 5.0 * 2f64.sqrt()).abs() < 1e-4, "{}", t.path);
        assert!((t.attenuation - 0.81).abs() < 1e-12);
        let mut one = physics();
        one.max_bounces = 1;
        let t = trace_beam(&tracer, [1.0, 0.0], unit(45.0), 50.0, &one);
        assert_eq!((t.outcome, t.bounces), (Outcome::TooManyBounces, 2));
        // Above the wall the beam climbs between the mirrors: bounces at paths
        // 1.41, 4.24, 7.07, 9.90, 12.73 m (first 1 m across, then 2 m per crossing).
        let t = trace_beam(&tracer, [1.0, 6.0], unit(45.0), 12.0, &physics());
        assert_eq!(
            (t.outcome, t.bounces),
            (Outcome::NoSurface, 4),
            "out of range after 4 bounces"
        );
        let t = trace_beam(&tracer, [1.0, 6.0], unit(45.0), 13.0, &physics());
        assert_eq!(
            (t.outcome, t.bounces),
            (Outcome::TooManyBounces, 5),
            "the 5th bounce is one too many"
        );
    }

    #[test]
    fn without_the_effects_mirrors_and_glass_are_plain_surfaces() {
        let naive = Physics {
            mirrors_reflect: false,
            glass_transmits: false,
            ..physics()
        };
        let t = trace_beam(&mirror_room(), [0.0, 1.0], unit(-60.0), 20.0, &naive);
        assert_eq!((t.outcome, t.bounces), (Outcome::Diffuse, 0));
        assert!((t.path - 1.0 / 30f64.to_radians().cos()).abs() < 1e-5);
        assert!(t.reflectivity > 0.0);
    }
}
