//! One beam pointed at on the intensity plot, drawn over every layer: its ray
//! from the laser and a halo round its return, so that the bright dot at beam
//! 340 of the plot is found on a map of thousands of points. The layers draw
//! what the frame holds; this draws what the user points at.

use super::{Color, Shape};

/// Width of the ray, pixels.
const RAY_PX: f32 = 1.5;
/// Radius of the halo round the return, pixels.
const HALO_PX: f32 = 9.0;
/// Radius of the return's dot, pixels.
const DOT_PX: f32 = 3.5;

/// The shapes that mark the beam from `origin` (the laser, map frame; none
/// without a pose) to its return `hit`, bottom first.
pub fn beam_marker(origin: Option<[f64; 2]>, hit: [f64; 2]) -> Vec<Shape> {
    let ray = origin.map(|o| Shape::Segments {
        segments: vec![[o, hit]],
        colors: vec![Color::SELECTED.with_alpha(160)],
        width_px: RAY_PX,
    });
    ray.into_iter()
        .chain([
            Shape::Points {
                positions: vec![hit],
                colors: vec![Color::SELECTED.with_alpha(90)],
                radius_px: HALO_PX,
            },
            Shape::Points {
                positions: vec![hit],
                colors: vec![Color::SELECTED],
                radius_px: DOT_PX,
            },
        ])
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ray_runs_from_the_laser_to_the_return_and_a_frame_without_a_pose_marks_the_return_only()
    {
        let shapes = beam_marker(Some([1.0, 2.0]), [4.0, 6.0]);
        assert_eq!(shapes.len(), 3);
        match &shapes[0] {
            Shape::Segments { segments, .. } => {
                assert_eq!(segments, &vec![[[1.0, 2.0], [4.0, 6.0]]])
            }
            s => panic!("the ray first, got {s:?}"),
        }
        // The dot on top of its halo, both on the return.
        for s in &shapes[1..] {
            match s {
                Shape::Points { positions, .. } => assert_eq!(positions, &vec![[4.0, 6.0]]),
                s => panic!("the return's dots, got {s:?}"),
            }
        }
        let alone = beam_marker(None, [4.0, 6.0]);
        assert_eq!(alone.len(), 2);
        assert!(alone.iter().all(|s| matches!(s, Shape::Points { .. })));
    }
}
