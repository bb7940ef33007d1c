//! The fused detector's surface votes on the current frame: each beam that
//! said something of a tracked line, drawn from the laser to where it met
//! the line (and on to its return beyond it), coloured by what it said, and
//! the tallied extent in the colour of the frame's vote (thin when the frame
//! cast none). The picture of why a track became a mirror (reflected beams)
//! or a window (beams passed or lost through it), or neither (opaque).

use super::{Color, Layer, LayerKind, Shape};
use crate::pipeline::SurfaceBeams;
use crate::track::SurfaceVote;

/// The colour of a vote (the legend's).
pub fn vote_color(vote: SurfaceVote) -> Color {
    match vote {
        SurfaceVote::Reflected => Color::VOTE_REFLECTED,
        SurfaceVote::Passed => Color::VOTE_PASSED,
        SurfaceVote::Opaque => Color::VOTE_OPAQUE,
        SurfaceVote::Lost => Color::VOTE_LOST,
    }
}

/// The layer for a frame's tallies (`surface_beams_at`).
pub fn build(tallies: &[SurfaceBeams]) -> Layer {
    let (mut rays, mut ray_colors) = (Vec::new(), Vec::new());
    let (mut beyond, mut beyond_colors) = (Vec::new(), Vec::new());
    let (mut meets, mut meet_colors) = (Vec::new(), Vec::new());
    let (mut cast, mut cast_colors) = (Vec::new(), Vec::new());
    let (mut quiet, mut quiet_colors) = (Vec::new(), Vec::new());
    for t in tallies {
        for (b, ret) in &t.beams {
            let c = vote_color(b.vote);
            rays.push([t.laser, b.at]);
            ray_colors.push(c.with_alpha(70));
            if let (Some(ret), SurfaceVote::Reflected | SurfaceVote::Passed) = (ret, b.vote) {
                beyond.push([b.at, *ret]);
                beyond_colors.push(c.with_alpha(150));
            }
            meets.push(b.at);
            meet_colors.push(c);
        }
        match t.tally.vote {
            Some(v) => {
                cast.push(t.tally.ends);
                cast_colors.push(vote_color(v));
            }
            None => {
                quiet.push(t.tally.ends);
                quiet_colors.push(Color::VOTE_NONE);
            }
        }
    }
    Layer {
        kind: LayerKind::SurfaceVotes,
        shapes: vec![
            Shape::Segments {
                segments: rays,
                colors: ray_colors,
                width_px: 1.0,
            },
            Shape::Segments {
                segments: beyond,
                colors: beyond_colors,
                width_px: 1.0,
            },
            Shape::Segments {
                segments: quiet,
                colors: quiet_colors,
                width_px: 1.5,
            },
            Shape::Segments {
                segments: cast,
                colors: cast_colors,
                width_px: 4.0,
            },
            Shape::Points {
                positions: meets,
                colors: meet_colors,
                radius_px: 2.0,
            },
        ],
    }
}
