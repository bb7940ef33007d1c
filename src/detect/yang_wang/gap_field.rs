//! The real returns as one gap's restored points see them.
//!
//! The likelihood field (Sec. III-B), the extent and every step of the
//! registration (Sec. III-C) ask the same question of the same points: "the
//! nearest real return to the restored point of beam k". Between questions a
//! restored point moves only as far as the registration moves the mirror line,
//! so the first answer is remembered with the distance of the second nearest
//! return: while the point has moved by `delta` and the remembered nearest is
//! still nearer than `second - delta`, no other return can have overtaken it,
//! and the answer is the remembered return (its distance recomputed exactly).
//! The plain field asks afresh every time, as the reference does.

use std::cell::RefCell;
use std::ops::Range;

use crate::geom::{NearestPoint, Point2};

/// How much farther than asked the first question looks, metres: room for
/// the registration to move a point before the answer must be asked again.
const REACH_MARGIN_M: f64 = 0.05;

/// A remembered answer.
#[derive(Debug, Clone, Copy)]
struct Answer {
    /// Where the question was asked.
    at: Point2,
    /// The nearest return within `searched`, with its squared distance.
    nearest: Option<(Point2, f64)>,
    /// Every other return lies at least this far (squared) from `at`: the
    /// second nearest's distance, or the radius searched when there is none.
    second2: f64,
}

/// The scan's returns, leaving out the gap's own beams, for questions about
/// the restored points of those beams.
pub struct GapField<'a> {
    real: &'a dyn NearestPoint,
    gap: Range<usize>,
    memo: Option<RefCell<Vec<Option<Answer>>>>,
}

impl<'a> GapField<'a> {
    /// Remembers answers per beam of `gap` (the beams inside a gap, whose
    /// returns are left out of the field).
    pub fn remembering(real: &'a dyn NearestPoint, gap: Range<usize>) -> Self {
        let memo = Some(RefCell::new(vec![None; gap.len()]));
        GapField { real, gap, memo }
    }

    /// Asks `real` afresh every time.
    pub fn plain(real: &'a dyn NearestPoint, gap: Range<usize>) -> Self {
        GapField {
            real,
            gap,
            memo: None,
        }
    }

    /// The beams left out.
    pub fn gap(&self) -> Range<usize> {
        self.gap.clone()
    }

    /// The nearest real return to `q` (the restored point of `beam`) within
    /// `radius`, with its squared distance: what
    /// `real.nearest_within_excluding(q, radius, gap)` answers.
    pub fn nearest(&self, beam: usize, q: Point2, radius: f64) -> Option<(Point2, f64)> {
        let slot = beam
            .checked_sub(self.gap.start)
            .filter(|&s| s < self.gap.len());
        let (Some(memo), Some(slot)) = (&self.memo, slot) else {
            return self.real.nearest_within_excluding(q, radius, self.gap());
        };
        let mut memo = memo.borrow_mut();
        if let Some(known) = memo[slot]
            && let Some(answer) = reuse(&known, q, radius)
        {
            return answer;
        }
        let searched = radius + REACH_MARGIN_M;
        let (nearest, second2) = self
            .real
            .nearest_two_within_excluding(q, searched, self.gap());
        memo[slot] = Some(Answer {
            at: q,
            nearest,
            second2,
        });
        nearest.filter(|(_, d2)| *d2 <= radius * radius)
    }
}

/// The answer for `q` within `radius` that `known` proves, if it proves one.
/// (The margins of 1e-12 m keep rounding from deciding a near tie.)
fn reuse(known: &Answer, q: Point2, radius: f64) -> Option<Option<(Point2, f64)>> {
    let delta = ((q[0] - known.at[0]).powi(2) + (q[1] - known.at[1]).powi(2)).sqrt();
    // Every other return is at least this far from q.
    let others = known.second2.sqrt() - delta - 1e-12;
    match known.nearest {
        Some((m, _)) => {
            let d2 = (m[0] - q[0]).powi(2) + (m[1] - q[1]).powi(2);
            // m is still the nearest when the others cannot be nearer.
            (d2.sqrt() < others).then(|| (d2 <= radius * radius).then_some((m, d2)))
        }
        // Nothing within the radius searched from `at`: nothing within `radius` of q either.
        None => (others > radius).then_some(None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::EveryPoint;

    #[test]
    fn remembered_answers_are_the_fresh_ones() {
        // A wall x = 1 every 2 cm and a lone point; gap beams 100..110 stand for
        // restored points that wander as a registration would move them.
        let mut pts: Vec<Point2> = (-50..=50).map(|i| [1.0, i as f64 * 0.02]).collect();
        pts.push([3.0, 3.0]);
        let real = EveryPoint(&pts);
        let (memo, plain) = (
            GapField::remembering(&real, 200..210),
            GapField::plain(&real, 200..210),
        );
        for step in 0..200 {
            let t = step as f64 * 0.0007;
            for beam in 200..210 {
                let q = [
                    1.03 + 0.3 * (t * 3.0).sin(),
                    (beam as f64 - 205.0) * 0.05 + t,
                ];
                for radius in [0.05, 0.2, 0.4] {
                    assert_eq!(
                        memo.nearest(beam, q, radius),
                        plain.nearest(beam, q, radius),
                        "step {step} beam {beam} radius {radius}"
                    );
                }
            }
        }
        // Beams outside the gap are asked afresh, and agree too.
        let lone = memo.nearest(3, [2.9, 3.0], 0.2);
        assert_eq!(lone, plain.nearest(3, [2.9, 3.0], 0.2));
        assert_eq!(lone.map(|x| x.0), Some([3.0, 3.0]));
    }

    #[test]
    fn a_moved_point_asks_again_when_the_runner_up_may_have_overtaken() {
        // Two returns 0.1 apart; the point starts next to the first and moves
        // past the middle: the answer must switch.
        let pts = [[0.0, 0.0], [0.1, 0.0]];
        let real = EveryPoint(&pts);
        let field = GapField::remembering(&real, 10..11);
        assert_eq!(
            field.nearest(10, [0.01, 0.0], 0.3).map(|x| x.0),
            Some([0.0, 0.0])
        );
        assert_eq!(
            field.nearest(10, [0.02, 0.0], 0.3).map(|x| x.0),
            Some([0.0, 0.0])
        );
        assert_eq!(
            field.nearest(10, [0.06, 0.0], 0.3).map(|x| x.0),
            Some([0.1, 0.0])
        );
        // Out of reach of both, then back.
        assert_eq!(field.nearest(10, [0.5, 0.3], 0.1), None);
        assert_eq!(field.nearest(10, [0.5, 0.31], 0.1), None);
        assert_eq!(
            field.nearest(10, [0.09, 0.0], 0.1).map(|x| x.0),
            Some([0.1, 0.0])
        );
    }
}
