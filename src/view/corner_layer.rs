//! The fused detector's corner pass on the current frame: each beam that
//! bounced off both mirrors of a concave corner, drawn from the laser to the
//! first mirror, on to the second, and on to its return restored through
//! both (`track::corner`), coloured by whether a real return lies there; the
//! corner itself, and where each mirror grew toward it.

use super::{Color, Layer, LayerKind, Shape};
use crate::pipeline::CornerBeams;

/// The colour of a bounce, verified or not (the legend's).
pub fn bounce_color(verified: bool) -> Color {
    if verified {
        Color::VOTE_REFLECTED
    } else {
        Color::YW_REJECTED
    }
}

/// The layer for a frame's corner passes (`corner_beams_at`).
pub fn build(passes: &[CornerBeams]) -> Layer {
    let (mut paths, mut path_colors) = (Vec::new(), Vec::new());
    let (mut restored, mut restored_colors) = (Vec::new(), Vec::new());
    let (mut marks, mut mark_colors) = (Vec::new(), Vec::new());
    for pass in passes {
        for b in &pass.bounces {
            let c = bounce_color(b.verified);
            let [x, y] = b.hits;
            for leg in [[pass.laser, x], [x, y], [y, b.restored]] {
                paths.push(leg);
                path_colors.push(c.with_alpha(90));
            }
            restored.push(b.restored);
            restored_colors.push(c);
        }
        marks.push(pass.tally.corner);
        mark_colors.push(Color::CORNER);
        for p in pass.tally.grown.iter().flatten() {
            marks.push(*p);
            mark_colors.push(Color::MIRROR_MAP);
        }
    }
    Layer {
        kind: LayerKind::CornerBounces,
        shapes: vec![
            Shape::Segments {
                segments: paths,
                colors: path_colors,
                width_px: 1.0,
            },
            Shape::Points {
                positions: restored,
                colors: restored_colors,
                radius_px: 2.0,
            },
            Shape::Points {
                positions: marks,
                colors: mark_colors,
                radius_px: 4.5,
            },
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::CornerTally;
    use crate::track::CornerBounce;

    #[test]
    fn a_bounce_is_drawn_as_its_three_legs_and_the_corner_and_growth_as_marks() {
        // The laser at (1, 1); a beam meets the mirror y = 0 at (2, 0), goes
        // on to x = 3 at (3, 1), and its return restored through both lies at
        // (1, 2). A second bounce is not verified.
        let bounce = |verified| CornerBounce {
            beam: 7,
            first: 0,
            hits: [[2.0, 0.0], [3.0, 1.0]],
            restored: [1.0, 2.0],
            verified,
        };
        let pass = CornerBeams {
            tally: CornerTally {
                frame: 0,
                mirrors: [0, 1],
                ends: [[[0.0, 0.0], [2.5, 0.0]], [[3.0, 0.5], [3.0, 2.0]]],
                corner: [3.0, 0.0],
                bounces: 2,
                verified: 1,
                grown: [Some([2.9, 0.0]), None],
            },
            bounces: vec![bounce(true), bounce(false)],
            laser: [1.0, 1.0],
        };
        let layer = build(&[pass]);
        let Shape::Segments {
            segments, colors, ..
        } = &layer.shapes[0]
        else {
            panic!()
        };
        let legs = [
            [[1.0, 1.0], [2.0, 0.0]],
            [[2.0, 0.0], [3.0, 1.0]],
            [[3.0, 1.0], [1.0, 2.0]],
        ];
        assert_eq!(segments[..3], legs);
        assert_eq!(segments[3..], legs);
        assert_eq!(colors[0], bounce_color(true).with_alpha(90));
        assert_eq!(colors[3], bounce_color(false).with_alpha(90));
        let Shape::Points { positions, .. } = &layer.shapes[2] else {
            panic!()
        };
        assert_eq!(positions, &[[3.0, 0.0], [2.9, 0.0]]);
    }
}
