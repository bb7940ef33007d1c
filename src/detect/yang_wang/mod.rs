//! Yang & Wang 2008, "Dealing with Laser Scanner Failure: Mirrors and Windows",
//! Sec. III: gaps in a sweep give potential mirror lines (III-A); the returns in
//! a gap, reflected across the line, must land on surfaces the laser also sees
//! directly (III-B); then the line's covariance (III-C) and tracking (Sec. IV).

mod edge_fault;
mod gap_field;
mod gaps;
mod icp;
mod jump_out;
mod map_field;
mod observation;
mod params;
pub mod reference;
mod restore;

pub use edge_fault::{EdgeFault, edge_fault};
pub use gap_field::GapField;
pub use gaps::{Gap, find_gaps, find_gaps_both_ways, gaps_both_ways, jump_outs};
pub use icp::{LineRegistration, register_line};
pub use jump_out::{JumpOut, JumpOutFate, NoGap, gap_from, jump_out_fates};
pub use map_field::{MapContext, MapField, outside_sweep};
pub use observation::{edge_line_covariance, gap_observation};
pub use params::YangWangParams;
pub use restore::{FIELD_REACH_SIGMAS, gap_line, likelihood, likelihood_with_map, restore};

use crate::detect::{BeamIndex, Line2, LineObservation};
use crate::geom::{NearestPoint, Point2};
use crate::record::Scan;

/// A gap with its restoration and verdict (laser frame).
#[derive(Debug, Clone, PartialEq)]
pub struct YangWangCandidate {
    /// The gap.
    pub gap: Gap,
    /// The potential mirror line through its edges.
    pub line: Line2,
    /// The gap's returns reflected across the line, with their beams.
    pub restored: Vec<(usize, Point2)>,
    /// Their mean likelihood under the field of the real scan and, when the
    /// detector was given one, the map built so far: what decides `is_mirror`.
    pub likelihood: f64,
    /// Their mean likelihood under the field of the real scan alone.
    pub scan_likelihood: f64,
    /// Whether the gap is predicted to be a mirror (likelihood >= `min_likelihood`).
    pub is_mirror: bool,
    /// For a predicted mirror: the registered line with its covariance and seen extent (Sec. III-C).
    pub observation: Option<LineObservation>,
}

/// How many beams beyond each edge must continue the edge line.
const EDGE_BEAMS: usize = 3;

/// Whether the returns just outside the gap (up to `EDGE_BEAMS` (3) beams beyond
/// each edge, at least one on each side) lie within `tolerance` of the edge
/// line: the gap is then a hole in one surface, as a mirror in a wall is. A
/// gap between a mirror-clad pillar's edge and the background behind it is
/// not: its "edge line" runs through the room. (An addition to the paper.)
///
/// `points` are the sweep's end points by beam ([`Scan::points_by_beam`]);
/// in a full turn (`ring`) the beams beside the seam continue each other.
pub fn edges_on_line(
    points: &[Point2],
    ring: bool,
    gap: &Gap,
    line: &Line2,
    tolerance: f64,
) -> bool {
    edges_on_line_by(
        &|k| restore::returned(points, k),
        (points.len(), ring),
        gap,
        line,
        tolerance,
    )
}

/// [`edges_on_line`] with beam `k`'s end point (if it returned) from
/// `point`, of a sweep of `beams` beams (a ring or not).
fn edges_on_line_by(
    point: &dyn Fn(usize) -> Option<Point2>,
    (beams, ring): (usize, bool),
    gap: &Gap,
    line: &Line2,
    tolerance: f64,
) -> bool {
    if tolerance.is_infinite() {
        return true;
    }
    let side = |beams: &mut dyn Iterator<Item = usize>| {
        let mut seen = false;
        for k in beams {
            if let Some(p) = point(k) {
                if line.distance(p).abs() > tolerance {
                    return false;
                }
                seen = true;
            }
        }
        seen
    };
    let [before, after] = edge_sides(beams, ring, gap);
    side(&mut before.map(|k| k % beams)) && side(&mut after.map(|k| k % beams))
}

/// The beams beside `gap`'s edges whose returns must continue its edge
/// line: up to [`EDGE_BEAMS`] before `i` and after `j`, numbered on past
/// the sweep's end (beam `k` is `k % beams`); in a full turn (`ring`), round
/// the seam either way.
fn edge_sides(beams: usize, ring: bool, gap: &Gap) -> [std::ops::Range<usize>; 2] {
    if ring && beams >= EDGE_BEAMS {
        [
            gap.i + beams - EDGE_BEAMS..gap.i + beams,
            gap.j + 1..gap.j + 1 + EDGE_BEAMS,
        ]
    } else {
        [
            gap.i.saturating_sub(EDGE_BEAMS)..gap.i,
            gap.j + 1..(gap.j + 1 + EDGE_BEAMS).min(beams),
        ]
    }
}

/// Sec. III-A to III-C on one sweep, against the scan alone.
pub fn predict(scan: &Scan, params: &YangWangParams) -> Vec<YangWangCandidate> {
    predict_in_map(scan, params, None)
}

/// Sec. III-A to III-C on one sweep, the restored points checked against the
/// scan and, with `map` (and `params.map_likelihood`), the map built so far.
pub fn predict_in_map(
    scan: &Scan,
    params: &YangWangParams,
    map: Option<&MapContext>,
) -> Vec<YangWangCandidate> {
    predict_with(
        scan,
        params,
        &Steps {
            gaps: find_gaps,
            points: Scan::points_by_beam,
            field_of: &|by_beam| Box::new(BeamIndex::new(scan, by_beam)),
            remember: true,
        },
        map,
    )
}

/// The sweep's returns indexed by beam, answering nearest-point queries.
pub(crate) type FieldOf<'a> = dyn Fn(&[Point2]) -> Box<dyn NearestPoint + '_> + 'a;

/// How [`predict_with`] takes the steps that [`predict`] speeds up and
/// [`reference`] takes as the paper writes them.
pub(crate) struct Steps<'a> {
    /// The gaps of a sweep (Eq. 3-5), given `gap_jump_m` and `min_gap_beams`.
    pub gaps: fn(&Scan, f64, usize) -> Vec<Gap>,
    /// The sweep's end points by beam, NaN without a return.
    pub points: fn(&Scan) -> Vec<Point2>,
    /// The nearest-point queries over those points.
    pub field_of: &'a FieldOf<'a>,
    /// Whether each gap's answers are remembered (see [`GapField`]).
    pub remember: bool,
}

/// Sec. III-A to III-C with the gaps, points and nearest-point queries of
/// `steps`: block-wise gaps, a direction table, the sweep walked and answers
/// remembered here; beam by beam, a sine and cosine per point and every point
/// looked at every time in [`reference`].
pub(crate) fn predict_with(
    scan: &Scan,
    params: &YangWangParams,
    steps: &Steps,
    map: Option<&MapContext>,
) -> Vec<YangWangCandidate> {
    let map = map.filter(|_| params.map_likelihood);
    // The potential mirrors whose edges continue one surface. Their few
    // returns beside the edges come from the sweep itself: a sweep none of
    // whose gaps passes needs none of its points.
    let dirs = scan.directions();
    let point = |k: usize| scan.point_along(&dirs, k);
    let sweep = (scan.len(), gaps::ring(scan));
    let candidates: Vec<(Gap, Line2)> =
        gaps_both_ways(steps.gaps, scan, params.gap_jump_m, params.min_gap_beams)
            .into_iter()
            .filter_map(|gap| {
                let line = gap_line(&gap)?;
                edges_on_line_by(&point, sweep, &gap, &line, params.edge_collinearity_m)
                    .then_some((gap, line))
            })
            .collect();
    if candidates.is_empty() {
        return Vec::new();
    }
    // One field for the sweep, indexed by beam, so each gap can leave its own returns out.
    let by_beam = (steps.points)(scan);
    let field = (steps.field_of)(&by_beam);
    let remember = steps.remember;
    let real = field.as_ref();
    candidates
        .into_iter()
        .map(|(gap, line)| {
            let restored = restore(&by_beam, &gap, &line);
            let field = if remember {
                GapField::remembering(real, gap.inner(), by_beam.len())
            } else {
                GapField::plain(real, gap.inner())
            };
            let (scan_likelihood, l) = likelihood_with_map(
                &restored,
                &field,
                map.map(|m| (m, &line, scan)),
                params.likelihood_sigma_m,
            );
            let is_mirror = !restored.is_empty() && l >= params.min_likelihood;
            let observation = if is_mirror {
                gap_observation(scan, &by_beam, &gap, &line, &field, map, params)
            } else {
                None
            };
            YangWangCandidate {
                is_mirror,
                gap,
                line,
                restored,
                likelihood: l,
                scan_likelihood,
                observation,
            }
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::geom::Pose2;

    /// A 180-degree laser at the map origin, 1-degree beams. Frame 0 faces -x
    /// and sees the wall x = -3; frame 1 faces +x and sees the wall x = 2 with
    /// a mirror over |y| <= 0.5 in it, which shows the wall x = -3 behind the
    /// laser: a beam at angle a meets the mirror at (2, 2 tan a) and the wall
    /// after 7 / cos a, so its phantom lies at (7, 7 tan a) and restores to
    /// (-3, 7 tan a), which frame 1 cannot see (it lies behind the laser).
    pub(crate) fn mirror_facing_what_only_the_last_sweep_saw() -> [(Scan, Pose2); 2] {
        let sweep = |range: &dyn Fn(f64) -> f64| Scan {
            angle_min: -90f32.to_radians(),
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 30.0,
            ranges: (-90..=90)
                .map(|d| range((d as f64).to_radians()) as f32)
                .collect(),
            ..Default::default()
        };
        let behind = sweep(&|a| 3.0 / a.cos());
        let ahead = sweep(&|a| {
            let x = if (2.0 * a.tan()).abs() <= 0.5 {
                7.0
            } else {
                2.0
            };
            x / a.cos()
        });
        [
            (behind, Pose2::new(0.0, 0.0, std::f64::consts::PI)),
            (ahead, Pose2::new(0.0, 0.0, 0.0)),
        ]
    }

    #[test]
    fn a_mirror_showing_only_what_earlier_sweeps_saw_is_verified_by_the_map() {
        let params = YangWangParams::default();
        let [(behind, at0), (ahead, at1)] = mirror_facing_what_only_the_last_sweep_saw();
        // The scan alone: the restored points (-3, 7 tan a) have no return within reach.
        let alone = predict(&ahead, &params);
        assert_eq!(alone.len(), 1);
        let gap = &alone[0];
        // Beams -14..14 deg (indices 76..104) see the mirror: 2 tan 14 deg = 0.499.
        assert_eq!((gap.gap.i, gap.gap.j), (75, 105));
        assert_eq!(gap.restored.len(), 29);
        assert_eq!(gap.likelihood, 0.0);
        assert!(!gap.is_mirror);
        // The map of frame 0: the wall x = -3 on 5 cm cells, so each restored
        // point lies within half a cell's diagonal (0.035 m) of a cell centre
        // and scores at least exp(-0.035^2 / (2 * 0.1^2)) = 0.94.
        let mut field = MapField::new(params.map_cell_m, 1);
        field.add_sweep(&behind, &at0, 0, params.gap_jump_m, params.min_gap_beams);
        let ctx = MapContext {
            field: &field,
            laser: at1,
            before: 1,
        };
        let with_map = predict_in_map(&ahead, &params, Some(&ctx));
        let gap = &with_map[0];
        assert_eq!(gap.scan_likelihood, 0.0);
        assert!(gap.likelihood >= 0.94, "{}", gap.likelihood);
        assert!(gap.is_mirror);
        // The registered line is the mirror's, x = 2.
        let o = gap
            .observation
            .as_ref()
            .expect("a mirror prediction is registered");
        assert!((o.line().offset - 2.0).abs() < 0.02, "{:?}", o.line());
        // Asked before frame 0 (the map as frame 0 saw it), the wall is not there yet.
        let early = MapContext { before: 0, ..ctx };
        assert!(!predict_in_map(&ahead, &params, Some(&early))[0].is_mirror);
        // And the paper's switch turns the map off.
        let off = YangWangParams {
            map_likelihood: false,
            ..params
        };
        assert!(!predict_in_map(&ahead, &off, Some(&ctx))[0].is_mirror);
    }

    /// Beams from -45 to 45 deg, one per degree; a mirror at x = 2 over |y| <= 0.5
    /// (phantoms 4 m behind it); beside it `wall(y)` gives the x of the surface.
    pub(crate) fn scan(wall: impl Fn(f64) -> f64) -> Scan {
        let angles: Vec<f64> = (-45..=45).map(|d| (d as f64).to_radians()).collect();
        Scan {
            angle_min: angles[0] as f32,
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 12.0,
            ranges: angles
                .iter()
                .map(|a| {
                    let y = 2.0 * a.tan();
                    (if y.abs() <= 0.5 { 6.0 } else { wall(y) } / a.cos()) as f32
                })
                .collect(),
            ..Default::default()
        }
    }

    /// A full turn of 1-degree beams, the first at `first_deg`, in the room
    /// |x|, |y| <= 3 around the laser with a mirror over |y| <= 0.5 in the
    /// wall x = -3. A beam at angle a meets the mirror at (-3, -3 tan a) and
    /// the room's image behind it at x = -9 (the wall x = 3 reflected), 9 /
    /// |cos a| away; its phantom restores onto the wall x = 3, which the
    /// laser sees directly. Beams within 9 deg of 180 meet the mirror (3 tan
    /// 9 deg = 0.475, 3 tan 10 deg = 0.529).
    pub(crate) fn room_with_a_mirror_at_180_deg(first_deg: f32) -> Scan {
        let range = |a: f64| {
            let (s, c) = a.sin_cos();
            let to_x = 3.0 / c.abs();
            let to_y = 3.0 / s.abs();
            if c < 0.0 && to_x <= to_y && (3.0 * a.tan()).abs() <= 0.5 {
                9.0 / c.abs()
            } else {
                to_x.min(to_y)
            }
        };
        let angle_min = first_deg.to_radians();
        let angle_increment = 1f32.to_radians();
        Scan {
            angle_min,
            angle_increment,
            range_min: 0.05,
            range_max: 30.0,
            ranges: (0..360)
                .map(|k| range(angle_min as f64 + k as f64 * angle_increment as f64) as f32)
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn a_mirror_across_the_seam_of_a_full_turn_is_predicted_as_anywhere_else() {
        let params = YangWangParams::default();
        // The seam (beam 0 at -180 deg, beside beam 359 at 179 deg) in the
        // mirror's middle: the gap runs from beam 350 (170 deg) round to
        // beam 10 (-170 deg), counted on as 370, over 19 beams.
        let seam = room_with_a_mirror_at_180_deg(-180.0);
        let found = predict(&seam, &params);
        assert_eq!(found.len(), 1, "{found:?}");
        let c = &found[0];
        assert_eq!((c.gap.i, c.gap.j, c.gap.end_beam(360)), (350, 370, 10));
        let beams: Vec<usize> = c.restored.iter().map(|r| r.0).collect();
        assert_eq!(beams, (351..360).chain(0..10).collect::<Vec<_>>());
        // The mirror's line x = -3, facing away from the laser; every phantom
        // restores onto the wall x = 3, within 9 tan 9 deg = 1.425 of y = 0,
        // and the gap is a mirror.
        assert!((c.line.normal[0] + 1.0).abs() < 1e-6 && (c.line.offset - 3.0).abs() < 1e-5);
        for (k, p) in &c.restored {
            assert!(
                (p[0] - 3.0).abs() < 1e-5 && p[1].abs() < 1.426,
                "beam {k}: {p:?}"
            );
        }
        // Each lies within half the wall's beam spacing (under 3 cm at 3.3 m)
        // of a return: it scores at least exp(-0.03^2 / (2 * 0.1^2)) = 0.956.
        assert!(c.is_mirror && c.likelihood > 0.956, "{}", c.likelihood);
        let o = c.observation.as_ref().expect("registered");
        assert!((o.line().offset - 3.0).abs() < 0.01, "{:?}", o.line());
        // The seam behind the laser instead: the same gap at beams 170..190,
        // the same line and restored points.
        let upright = predict(&room_with_a_mirror_at_180_deg(0.0), &params);
        assert_eq!(upright.len(), 1);
        let u = &upright[0];
        assert_eq!((u.gap.i, u.gap.j), (170, 190));
        assert!((u.line.offset - c.line.offset).abs() < 1e-6);
        assert_eq!(u.restored.len(), c.restored.len());
        for ((_, p), (_, q)) in u.restored.iter().zip(&c.restored) {
            assert!((p[0] - q[0]).abs() < 1e-5 && (p[1] - q[1]).abs() < 1e-5);
        }
        assert_eq!(u.observation.is_some(), c.observation.is_some());
        // And the reference, beam by beam, agrees through the seam.
        assert_eq!(reference::predict_reference(&seam, &params), found);
    }

    #[test]
    fn a_gap_in_a_wall_is_bounded_by_it_and_a_gap_beside_a_step_is_not() {
        let flush = scan(|_| 2.0);
        let g = &find_gaps(&flush, 1.5, 3)[0];
        assert!(edges_on_line(
            &flush.points_by_beam(),
            false,
            g,
            &gap_line(g).unwrap(),
            0.05
        ));
        // Right of the mirror the wall steps back to x = 2.6 (as the background
        // behind a pillar does): the returns past the edge leave the edge line.
        let step = scan(|y| if y > 0.0 { 2.6 } else { 2.0 });
        let g = &find_gaps(&step, 1.5, 3)[0];
        let line = gap_line(g).unwrap();
        assert!(!edges_on_line(
            &step.points_by_beam(),
            false,
            g,
            &line,
            0.05
        ));
        // The paper's test (no check) accepts both.
        assert!(edges_on_line(
            &step.points_by_beam(),
            false,
            g,
            &line,
            f64::INFINITY
        ));
        // And so does the step: the flush gap is its one candidate, the
        // stepped one none (unless the check is off).
        let params = YangWangParams::default();
        assert_eq!(predict(&flush, &params).len(), 1);
        assert!(predict(&step, &params).is_empty());
        let unchecked = YangWangParams {
            edge_collinearity_m: f64::INFINITY,
            ..params
        };
        assert_eq!(predict(&step, &unchecked).len(), 1);
    }
}
