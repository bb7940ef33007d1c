//! What the run did after its last frame to the lines it tracked
//! (`pipeline::EndOfRunEdit`): the pieces it cut off a line (by head-on hits
//! seen through it, or where another mirror crosses it), the lines it dropped
//! as phantoms' lines, and the ends it moved to a vertex shared with another
//! mirror. The mirror map shows what is left; this layer shows what went, so
//! a mirror shorter than its observations is explained.

use super::{Color, Layer, LayerKind, Shape};
use crate::geom::{Point2, distance as dist};
use crate::pipeline::{EndOfRunEdit, EndOfRunStep};

/// The colour of what `step` did (the legend's).
pub fn edit_color(step: EndOfRunStep) -> Color {
    match step {
        EndOfRunStep::SightlineCut => Color::EOR_SIGHTLINE_CUT,
        EndOfRunStep::HiddenDropped => Color::EOR_DROPPED,
        EndOfRunStep::CutWhereMirrorsCross => Color::EOR_CROSS_CUT,
        EndOfRunStep::JoinedAtVertex => Color::CORNER,
    }
}

/// Pieces shorter than this are not drawn, metres: a cut by rounding.
const MIN_PIECE_M: f64 = 1e-3;

/// The layer for the edits of the tracks known by the frame shown.
pub fn build(edits: &[EndOfRunEdit]) -> Layer {
    let (mut pieces, mut colors) = (Vec::new(), Vec::new());
    let (mut marks, mut mark_colors) = (Vec::new(), Vec::new());
    for e in edits {
        let c = edit_color(e.step);
        match (e.step, e.after) {
            (_, None) => {
                pieces.push(e.before);
                colors.push(c);
            }
            (EndOfRunStep::JoinedAtVertex, Some(_)) => {
                // Only the ends the join moved: the vertex they meet at.
                for (old, new) in e.moved_ends().into_iter().flatten() {
                    if dist(old, new) >= MIN_PIECE_M {
                        pieces.push([old, new]);
                        colors.push(c);
                        marks.push(new);
                        mark_colors.push(c);
                    }
                }
            }
            (_, Some(after)) => {
                for piece in cut_off(e.before, after) {
                    pieces.push(piece);
                    colors.push(c);
                    // Where the line now ends, on the cut's side.
                    marks.push(piece[0]);
                    mark_colors.push(c);
                }
            }
        }
    }
    Layer {
        kind: LayerKind::EndOfRun,
        shapes: vec![
            Shape::Segments {
                segments: pieces,
                colors,
                width_px: 2.0,
            },
            Shape::Points {
                positions: marks,
                colors: mark_colors,
                radius_px: 3.5,
            },
        ],
    }
}

/// The pieces of `before` outside `after` (both on one line), each from where
/// the line now ends to the old end.
fn cut_off(before: [Point2; 2], after: [Point2; 2]) -> Vec<[Point2; 2]> {
    let length = dist(before[0], before[1]);
    if length < MIN_PIECE_M {
        return Vec::new();
    }
    let u = [
        (before[1][0] - before[0][0]) / length,
        (before[1][1] - before[0][1]) / length,
    ];
    let along = |p: Point2| (p[0] - before[0][0]) * u[0] + (p[1] - before[0][1]) * u[1];
    let at = |s: f64| [before[0][0] + s * u[0], before[0][1] + s * u[1]];
    let (a, b) = (along(after[0]), along(after[1]));
    let (lo, hi) = (a.min(b).clamp(0.0, length), a.max(b).clamp(0.0, length));
    let mut pieces = Vec::new();
    if lo >= MIN_PIECE_M {
        pieces.push([at(lo), before[0]]);
    }
    if length - hi >= MIN_PIECE_M {
        pieces.push([at(hi), before[1]]);
    }
    pieces
}

#[cfg(test)]
mod tests {
    use super::*;

    fn edit(step: EndOfRunStep, before: [Point2; 2], after: Option<[Point2; 2]>) -> EndOfRunEdit {
        EndOfRunEdit {
            step,
            track: 0,
            first_frame: 0,
            before,
            after,
            others: Vec::new(),
        }
    }

    fn near(a: Point2, b: Point2) -> bool {
        dist(a, b) < 1e-9
    }

    #[test]
    fn cuts_draw_what_went_drops_the_whole_line_and_joins_the_moved_ends() {
        // By hand: a lift's back mirror on y = 6.5 seen from x = 2.5 to 5.6,
        // cut to 3.2 .. 4.8 where the side mirrors cross it (its ends given
        // the other way round, as a cut may leave them): the pieces
        // 3.2 -> 2.5 and 4.8 -> 5.6 went. A phantom's line dropped whole.
        // A column's face from (0, 0) to (1.07, 0) joined at the vertex
        // (1, 0): its far end moved 7 cm back, its near end stayed.
        let edits = [
            edit(
                EndOfRunStep::CutWhereMirrorsCross,
                [[2.5, 6.5], [5.6, 6.5]],
                Some([[4.8, 6.5], [3.2, 6.5]]),
            ),
            edit(EndOfRunStep::HiddenDropped, [[0.0, 9.0], [1.0, 9.0]], None),
            edit(
                EndOfRunStep::JoinedAtVertex,
                [[0.0, 0.0], [1.07, 0.0]],
                Some([[0.0, 0.0], [1.0, 0.0]]),
            ),
        ];
        let layer = build(&edits);
        assert_eq!(layer.kind, LayerKind::EndOfRun);
        let Shape::Segments {
            segments, colors, ..
        } = &layer.shapes[0]
        else {
            panic!("segments first")
        };
        assert_eq!(segments.len(), 4, "{segments:?}");
        let [cut_lo, cut_hi, dropped, joined] = [0, 1, 2, 3].map(|k| segments[k]);
        assert!(near(cut_lo[0], [3.2, 6.5]) && near(cut_lo[1], [2.5, 6.5]));
        assert!(near(cut_hi[0], [4.8, 6.5]) && near(cut_hi[1], [5.6, 6.5]));
        assert_eq!(dropped, [[0.0, 9.0], [1.0, 9.0]]);
        assert!(near(joined[0], [1.07, 0.0]) && near(joined[1], [1.0, 0.0]));
        assert_eq!(
            colors[..],
            [
                Color::EOR_CROSS_CUT,
                Color::EOR_CROSS_CUT,
                Color::EOR_DROPPED,
                Color::CORNER
            ]
        );
        let Shape::Points { positions, .. } = &layer.shapes[1] else {
            panic!("marks second")
        };
        // The cut's two new ends, and the vertex the face's far end moved to
        // (its near end did not move).
        assert_eq!(positions.len(), 3, "{positions:?}");
        assert!(near(positions[0], [3.2, 6.5]) && near(positions[1], [4.8, 6.5]));
        assert!(near(positions[2], [1.0, 0.0]));
    }

    #[test]
    fn a_cut_that_took_nothing_off_draws_nothing() {
        let l = [[0.0, 0.0], [2.0, 0.0]];
        assert!(cut_off(l, l).is_empty());
        assert!(cut_off(l, [l[1], l[0]]).is_empty());
        assert!(cut_off([[1.0, 1.0], [1.0, 1.0]], l).is_empty());
    }
}
