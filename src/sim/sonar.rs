//! Sonar: a cone of the transducer's field of view (../shared/spec/sensor-model.md):
//! mirrors and glass are solid to sound; no echo from a surface met beyond 35
//! degrees incidence; the nearest echo wins; at most 5 m; N(0, 0.02 m) noise.

use rand::Rng;
use rand_distr::StandardNormal;

use super::tracer::Tracer;
use crate::geom::Pose2;

/// Largest incidence that still echoes, degrees.
pub const MAX_ECHO_INCIDENCE_DEG: f64 = 35.0;
/// Longest echo, metres.
pub const SONAR_MAX_RANGE_M: f64 = 5.0;
/// Shortest echo, metres.
pub const SONAR_MIN_RANGE_M: f64 = 0.1;
/// Range noise, metres.
pub const SONAR_SIGMA_M: f64 = 0.02;
/// Rays sampled across the cone.
const CONE_RAYS: usize = 21;

/// The noiseless echo range of a transducer at `pose` (map frame) with opening
/// `fov` (rad), or `None` when nothing echoes.
pub fn sonar_echo(tracer: &Tracer, pose: Pose2, fov: f64) -> Option<f64> {
    let max_incidence = MAX_ECHO_INCIDENCE_DEG.to_radians();
    (0..CONE_RAYS)
        .filter_map(|k| {
            let a = pose.yaw - fov / 2.0 + fov * k as f64 / (CONE_RAYS - 1) as f64;
            // Sound does not pass glass nor bounce off mirrors: the first surface answers or nothing does.
            let hit = tracer.first_hit([pose.x, pose.y], [a.cos(), a.sin()], SONAR_MAX_RANGE_M)?;
            (hit.incidence <= max_incidence).then_some(hit.distance)
        })
        .min_by(f64::total_cmp)
}

/// A noisy reading: the echo plus noise, `+inf` when there is none.
pub fn sonar_reading(tracer: &Tracer, pose: Pose2, fov: f64, rng: &mut impl Rng) -> f32 {
    let noise: f64 = rng.sample(StandardNormal);
    match sonar_echo(tracer, pose, fov) {
        Some(r) => (r + SONAR_SIGMA_M * noise).clamp(SONAR_MIN_RANGE_M, SONAR_MAX_RANGE_M) as f32,
        None => f32::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{Material, Segment, World};

    #[test]
    fn glass_and_mirrors_echo_but_grazing_walls_do_not() {
        let world = World {
            sonar: None,
            name: String::new(),
            segments: vec![
                Segment {
                    from: [2.0, -1.0],
                    to: [2.0, 1.0],
                    material: Material::Glass,
                    reflectivity: None,
                },
                Segment {
                    from: [-10.0, 1.0],
                    to: [10.0, 1.0],
                    material: Material::Wall,
                    reflectivity: None,
                },
            ],
        };
        let t = Tracer::new(&world);
        let fov = 25f64.to_radians();
        // Head on at the pane 2 m away (the laser would see through it).
        let r = sonar_echo(&t, Pose2::new(0.0, 0.0, 0.0), fov).unwrap();
        assert!((r - 2.0).abs() < 1e-6, "{r}");
        // Looking along the wall y = 1 from y = 0.5, pointing away from the pane: every
        // ray meets the wall at more than 35 deg from its normal, or not at all.
        assert!(sonar_echo(&t, Pose2::new(0.0, 0.5, std::f64::consts::PI), fov).is_none());
        // Facing the wall: the nearest ray (the normal one) wins at 0.5 m.
        let r = sonar_echo(&t, Pose2::new(0.0, 0.5, std::f64::consts::FRAC_PI_2), fov).unwrap();
        assert!((r - 0.5).abs() < 1e-6, "{r}");
    }
}
