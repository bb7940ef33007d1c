//! Yang & Wang 2008, "Dealing with Laser Scanner Failure: Mirrors and Windows",
//! Sec. III: gaps in a sweep give potential mirror lines (III-A); the returns in
//! a gap, reflected across the line, must land on surfaces the laser also sees
//! directly (III-B); then the line's covariance (III-C) and tracking (Sec. IV).

mod gap_field;
mod gaps;
mod icp;
mod observation;
mod params;
pub mod reference;
mod restore;

pub use gap_field::GapField;
pub use gaps::{Gap, find_gaps};
pub use icp::{LineRegistration, register_line};
pub use observation::{edge_line_covariance, gap_observation};
pub use params::YangWangParams;
pub use restore::{FIELD_REACH_SIGMAS, gap_line, likelihood, restore};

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
    /// Their mean likelihood under the field of the real scan.
    pub likelihood: f64,
    /// Whether the gap is predicted to be a mirror (likelihood >= `min_likelihood`).
    pub is_mirror: bool,
    /// For a predicted mirror: the registered line with its covariance and seen extent (Sec. III-C).
    pub observation: Option<LineObservation>,
}

/// How many beams beyond each edge must continue the edge line.
const EDGE_BEAMS: usize = 3;

/// Whether the returns just outside the gap (up to [`EDGE_BEAMS`] beams beyond
/// each edge, at least one on each side) lie within `tolerance` of the edge
/// line: the gap is then a hole in one surface, as a mirror in a wall is. A
/// gap between a mirror-clad pillar's edge and the background behind it is
/// not: its "edge line" runs through the room. (An addition to the paper.)
///
/// `points` are the sweep's end points by beam ([`Scan::points_by_beam`]).
pub fn edges_on_line(points: &[Point2], gap: &Gap, line: &Line2, tolerance: f64) -> bool {
    if tolerance.is_infinite() {
        return true;
    }
    let side = |beams: &mut dyn Iterator<Item = usize>| {
        let mut seen = false;
        for k in beams {
            if let Some(p) = restore::returned(points, k) {
                if line.distance(p).abs() > tolerance {
                    return false;
                }
                seen = true;
            }
        }
        seen
    };
    side(&mut (gap.i.saturating_sub(EDGE_BEAMS)..gap.i))
        && side(&mut (gap.j + 1..(gap.j + 1 + EDGE_BEAMS).min(points.len())))
}

/// Sec. III-A to III-C on one sweep.
pub fn predict(scan: &Scan, params: &YangWangParams) -> Vec<YangWangCandidate> {
    predict_with(
        scan,
        params,
        &|by_beam| Box::new(BeamIndex::new(scan, by_beam)),
        true,
    )
}

/// The sweep's returns indexed by beam, answering nearest-point queries.
pub(crate) type FieldOf<'a> = dyn Fn(&[Point2]) -> Box<dyn NearestPoint + '_> + 'a;

/// Sec. III-A to III-C with the nearest-point queries of `field_of`, each
/// gap's answers remembered or not (see [`GapField`]): the sweep walked and
/// answers remembered here, every point looked at every time in [`reference`].
pub(crate) fn predict_with(
    scan: &Scan,
    params: &YangWangParams,
    field_of: &FieldOf,
    remember: bool,
) -> Vec<YangWangCandidate> {
    let gaps = find_gaps(scan, params.gap_jump_m, params.min_gap_beams);
    if gaps.is_empty() {
        return Vec::new();
    }
    // One field for the sweep, indexed by beam, so each gap can leave its own returns out.
    let by_beam = scan.points_by_beam();
    let field = field_of(&by_beam);
    let real = field.as_ref();
    gaps.into_iter()
        .filter_map(|gap| {
            let line = gap_line(&gap)?;
            if !edges_on_line(&by_beam, &gap, &line, params.edge_collinearity_m) {
                return None;
            }
            let restored = restore(&by_beam, &gap, &line);
            let field = if remember {
                GapField::remembering(real, gap.inner())
            } else {
                GapField::plain(real, gap.inner())
            };
            let l = likelihood(&restored, &field, params.likelihood_sigma_m);
            let is_mirror = !restored.is_empty() && l >= params.min_likelihood;
            let observation = if is_mirror {
                gap_observation(scan, &by_beam, &gap, &line, &field, params)
            } else {
                None
            };
            Some(YangWangCandidate {
                is_mirror,
                gap,
                line,
                restored,
                likelihood: l,
                observation,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Beams from -45 to 45 deg, one per degree; a mirror at x = 2 over |y| <= 0.5
    /// (phantoms 4 m behind it); beside it `wall(y)` gives the x of the surface.
    fn scan(wall: impl Fn(f64) -> f64) -> Scan {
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

    #[test]
    fn a_gap_in_a_wall_is_bounded_by_it_and_a_gap_beside_a_step_is_not() {
        let flush = scan(|_| 2.0);
        let g = &find_gaps(&flush, 1.5, 3)[0];
        assert!(edges_on_line(
            &flush.points_by_beam(),
            g,
            &gap_line(g).unwrap(),
            0.05
        ));
        // Right of the mirror the wall steps back to x = 2.6 (as the background
        // behind a pillar does): the returns past the edge leave the edge line.
        let step = scan(|y| if y > 0.0 { 2.6 } else { 2.0 });
        let g = &find_gaps(&step, 1.5, 3)[0];
        let line = gap_line(g).unwrap();
        assert!(!edges_on_line(&step.points_by_beam(), g, &line, 0.05));
        // The paper's test (no check) accepts both.
        assert!(edges_on_line(
            &step.points_by_beam(),
            g,
            &line,
            f64::INFINITY
        ));
    }
}
