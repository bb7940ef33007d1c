//! The real returns as one gap's restored points see them.
//!
//! The likelihood field (Sec. III-B), the extent and every step of the
//! registration (Sec. III-C) ask the same question of the same points: "the
//! nearest real return to the restored point of beam k". Between questions a
//! restored point moves only as far as the registration moves the mirror line.
//! So each answer is remembered with what proved it: the nearest return, and
//! how far the runner-up and every other return lay (the nearest's lead). A
//! point moved by `s` finds every other return at least `lead - s` away, so
//! the nearest stays nearest while its own distance is under that: answered by
//! one distance, as the registration's steps mostly are (cm, then mm, then
//! microns, along the wall as often as toward it). A point that moved farther
//! is surveyed again over the same beams
//! ([`NearestPoint::survey`]), which still holds it after the registration's
//! first steps, and only one that left them is looked for afresh.
//! The plain field asks afresh every time, as the reference does.

use std::cell::RefCell;
use std::ops::Range;

use crate::geom::{NearestPoint, Point2, Survey, Window, dist2};

/// A remembered answer.
#[derive(Debug, Clone, Copy)]
struct Answer {
    /// The beams the survey that answered looked at.
    window: Window,
    /// The last point asked about.
    last: Point2,
    /// What its answer proves near it.
    proof: Proof,
}

/// What an answer proves for points near the one asked about: most questions
/// of a registration come after a step that moved the point by far less than
/// its distance to any other return, and are answered by one distance.
#[derive(Debug, Clone, Copy)]
enum Proof {
    /// `m` is still the nearest return while it lies nearer than `lead` (every
    /// other return's least distance from the point) less the move. Within
    /// `keep` (squared: `keep2`: half of what the lead exceeds m's distance by) it always
    /// is: the same test for the short moves, with no square root.
    Nearest { m: Point2, keep2: f64, lead: f64 },
    /// No return lies within `clear` of the point.
    Empty { clear: f64 },
    /// Nothing proved (a tie).
    Nothing,
}

/// The scan's returns, leaving out the gap's own beams, for questions about
/// the restored points of those beams.
pub struct GapField<'a> {
    real: &'a dyn NearestPoint,
    gap: Range<usize>,
    /// The sweep's beams, where a gap through the seam goes on from beam 0.
    beams: usize,
    memo: Option<RefCell<Vec<Option<Answer>>>>,
}

impl<'a> GapField<'a> {
    /// Remembers answers per beam of `gap` (the beams inside a gap, whose
    /// returns are left out of the field), of a sweep of `beams` beams: a
    /// gap through the seam of a full turn runs past the last beam
    /// ([`super::Gap::inner`]) and on from beam 0.
    pub fn remembering(real: &'a dyn NearestPoint, gap: Range<usize>, beams: usize) -> Self {
        let memo = Some(RefCell::new(vec![None; gap.len()]));
        GapField {
            real,
            gap,
            beams,
            memo,
        }
    }

    /// Asks `real` afresh every time.
    pub fn plain(real: &'a dyn NearestPoint, gap: Range<usize>) -> Self {
        GapField {
            real,
            gap,
            beams: 0,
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
        // Beams before the gap's start are those it runs on to past the seam.
        let slot = beam
            .checked_sub(self.gap.start)
            .or_else(|| (beam + self.beams).checked_sub(self.gap.start))
            .filter(|&s| s < self.gap.len());
        let (Some(memo), Some(slot)) = (&self.memo, slot) else {
            return self.real.nearest_within_excluding(q, radius, self.gap());
        };
        let mut memo = memo.borrow_mut();
        let known = &mut memo[slot];
        if let Some(known) = known {
            let moved2 = dist2(q, known.last);
            match known.proof {
                // The distance as every answer computes it ([`dist2`]), so it is the fresh one to the bit.
                Proof::Nearest { m, keep2, lead } => {
                    let d2 = dist2(m, q);
                    // Every other return lies at least `lead - moved` from q
                    // (the triangle inequality), so m, nearer than that, is
                    // the nearest; within `keep` it always is.
                    if moved2 < keep2 || {
                        let rest = lead - moved2.sqrt() - 1e-12;
                        rest > 0.0 && d2 < rest * rest
                    } {
                        return (d2 <= radius * radius).then_some((m, d2));
                    }
                }
                Proof::Empty { clear } if clear > radius && moved2 < (clear - radius).powi(2) => {
                    return None;
                }
                _ => {}
            }
        }
        let (survey, window) = self
            .real
            .survey(q, radius, self.gap(), known.map(|k| k.window));
        let (answer, proof) = decide(&survey, radius);
        *known = Some(Answer {
            window,
            last: q,
            proof,
        });
        answer
    }
}

/// The answer within `radius` that `survey` proves, and what it proves for
/// points near the one surveyed. (The margins of 1e-12 m keep rounding from
/// deciding a near tie.)
fn decide(survey: &Survey, radius: f64) -> (Option<(Point2, f64)>, Proof) {
    let Survey {
        best,
        next2,
        others,
    } = *survey;
    match best {
        // The nearest of all; it stays nearest for a point that moves while
        // it lies nearer than its lead (over the runner-up and every other
        // return) less the move, and always within half the lead less its distance.
        Some((m, d2)) if d2 < others * others => {
            let lead = others.min(next2.sqrt());
            let keep = 0.5 * (lead - d2.sqrt()) - 1e-12;
            let proof = if keep > 0.0 {
                Proof::Nearest {
                    m,
                    keep2: keep * keep,
                    lead,
                }
            } else {
                Proof::Nothing
            };
            ((d2 <= radius * radius).then_some((m, d2)), proof)
        }
        // Otherwise the survey proved nothing within the radius, nor within
        // `others` or the nearest it saw.
        _ => {
            let clear = best.map_or(others, |(_, d2)| others.min(d2.sqrt() - 1e-12));
            (None, Proof::Empty { clear })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::EveryPoint;
    use proptest::prelude::*;

    /// A wall x = 1 every 2 cm (101 returns from y = -1) and a lone point (3, 3).
    fn wall_and_lone_point() -> Vec<Point2> {
        let mut pts: Vec<Point2> = (-50..=50).map(|i| [1.0, i as f64 * 0.02]).collect();
        pts.push([3.0, 3.0]);
        pts
    }

    #[test]
    fn remembered_answers_are_the_fresh_ones() {
        // Gap beams 300..310 stand for restored points that wander as a
        // registration would move them.
        let pts = wall_and_lone_point();
        let real = EveryPoint(&pts);
        let (memo, plain) = (
            GapField::remembering(&real, 300..310, 400),
            GapField::plain(&real, 300..310),
        );
        for step in 0..200 {
            let t = step as f64 * 0.0007;
            for beam in 300..310 {
                let q = [
                    1.03 + 0.3 * (t * 3.0).sin(),
                    (beam as f64 - 305.0) * 0.05 + t,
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
    fn a_gap_through_the_seam_remembers_the_beams_it_runs_on_to() {
        // The 102 returns as a sweep: a gap 99..104 runs past the last beam
        // (101, the lone point) on to beams 0 and 1 (the wall's first two).
        let pts = wall_and_lone_point();
        let real = EveryPoint(&pts);
        let (memo, plain) = (
            GapField::remembering(&real, 99..104, pts.len()),
            GapField::plain(&real, 99..104),
        );
        // None of them is ever an answer: beam 0's restored point right on
        // the lone return finds nothing within 0.2, and one on the wall's
        // first return finds beam 2's, 4 cm along.
        for beam in [0, 1, 99, 100, 101] {
            assert_eq!(memo.nearest(beam, [3.0, 3.0], 0.2), None, "beam {beam}");
            let (m, d2) = memo.nearest(beam, [1.0, -1.0], 0.2).unwrap();
            assert_eq!(m, [1.0, -0.96]);
            assert!((d2 - 0.0016).abs() < 1e-12);
        }
        // And what each remembers, moved as a registration would move it, is fresh.
        for step in 0..100 {
            let t = step as f64 * 0.001;
            for beam in [0, 1, 99, 100, 101] {
                let q = [1.02 + t, -1.0 + 0.01 * beam as f64 % 0.05 + t];
                assert_eq!(memo.nearest(beam, q, 0.3), plain.nearest(beam, q, 0.3));
            }
        }
    }

    proptest! {
        // Cheap cases, and an overtaking needs a move of just the wrong size
        // toward just the wrong return: a bound twice too loose shows up in
        // about one case in ten thousand.
        #![proptest_config(ProptestConfig::with_cases(30_000))]
        /// Whatever the surfaces and however far each step moves the points
        /// (from rounding to several beams' spacing), the remembered answers
        /// are the fresh ones to the bit.
        #[test]
        fn remembered_answers_are_fresh_at_every_scale(
            walls in prop::collection::vec((-2.0f64..2.0, -2.0f64..2.0, -3.0f64..3.0), 1..4),
            start in prop::collection::vec((-2.0f64..2.0, -2.0f64..2.0), 1..6),
            steps in prop::collection::vec((-9i32..0, -1.0f64..1.0, -1.0f64..1.0, 0usize..3), 1..40),
        ) {
            // Walls of returns 2 cm apart, each through (x, y) at angle a.
            let pts: Vec<Point2> = walls
                .iter()
                .flat_map(|&(x, y, a)| {
                    (-40..=40).map(move |i| {
                        let t = i as f64 * 0.02;
                        [x + t * a.cos(), y + t * a.sin()]
                    })
                })
                .collect();
            let real = EveryPoint(&pts);
            let memo = GapField::remembering(&real, 1000..1000 + start.len(), 2000);
            let plain = GapField::plain(&real, 1000..1000 + start.len());
            let mut qs: Vec<Point2> = start.iter().map(|&(x, y)| [x, y]).collect();
            for (scale, dx, dy, r) in steps {
                let radius = [0.05, 0.3, 0.45][r];
                for (k, q) in qs.iter_mut().enumerate() {
                    let size = 10f64.powi(scale);
                    *q = [q[0] + dx * size, q[1] + dy * size];
                    prop_assert_eq!(memo.nearest(1000 + k, *q, radius), plain.nearest(1000 + k, *q, radius));
                }
            }
        }
    }

    /// Counts the surveys asked of `EveryPoint`.
    struct Counting<'a>(EveryPoint<'a>, std::cell::Cell<usize>);

    impl NearestPoint for Counting<'_> {
        fn nearest_within_excluding(
            &self,
            q: Point2,
            radius: f64,
            exclude: Range<usize>,
        ) -> Option<(Point2, f64)> {
            self.0.nearest_within_excluding(q, radius, exclude)
        }

        fn survey(
            &self,
            q: Point2,
            radius: f64,
            exclude: Range<usize>,
            window: Option<Window>,
        ) -> (Survey, Window) {
            self.1.set(self.1.get() + 1);
            self.0.survey(q, radius, exclude, window)
        }
    }

    #[test]
    fn a_point_moved_past_half_the_lead_keeps_its_nearest_while_it_stays_nearer_by_hand() {
        // Returns at x = 0 and x = 0.1. From (0.04, 0) the nearest is 0.04
        // away, the runner-up 0.06: the lead is 0.06, half of it over the
        // nearest's distance 0.01.
        let pts = [[0.0, 0.0], [0.1, 0.0]];
        let real = Counting(EveryPoint(&pts), Default::default());
        let field = GapField::remembering(&real, 10..11, 20);
        assert_eq!(field.nearest(10, [0.04, 0.0], 0.3).unwrap().0, [0.0, 0.0]);
        assert_eq!(real.1.get(), 1);
        // Moved 0.02 toward it: the other lies at least 0.06 - 0.02 = 0.04
        // away, the nearest 0.02: answered without a survey.
        let (m, d2) = field.nearest(10, [0.02, 0.0], 0.3).unwrap();
        assert_eq!((m, real.1.get()), ([0.0, 0.0], 1));
        assert!((d2 - 0.0004).abs() < 1e-15);
        // Moved 0.02 along the wall: 0.0447 from it, over 0.04: surveyed again.
        assert_eq!(field.nearest(10, [0.04, 0.02], 0.3).unwrap().0, [0.0, 0.0]);
        assert_eq!(real.1.get(), 2);
    }

    #[test]
    fn a_moved_point_asks_again_when_the_runner_up_may_have_overtaken() {
        // Two returns 0.1 apart; the point starts next to the first and moves
        // past the middle: the answer must switch.
        let pts = [[0.0, 0.0], [0.1, 0.0]];
        let real = EveryPoint(&pts);
        let field = GapField::remembering(&real, 10..11, 20);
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
