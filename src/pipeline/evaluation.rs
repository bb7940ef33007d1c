//! Detected mirrors against the true ones of the world, as in the papers'
//! tables: length accuracy (detected length / true length), end point error,
//! line angle and offset error; plus false mirrors and glass taken for mirrors.

use serde::Serialize;

use crate::detect::Line2;
use crate::geom::Point2;
use crate::record::{Material, Segment, World};

/// A detected mirror is on a true segment when both its ends are this close to its line (m).
const ON_LINE_M: f64 = 0.05;
/// ... and the lines differ by less than this (degrees).
const SAME_DIRECTION_DEG: f64 = 5.0;

/// A detected mirror to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct Detected {
    /// Id in the report.
    pub id: usize,
    /// End points, map frame.
    pub ends: [Point2; 2],
}

/// How one true mirror was found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrueMirrorResult {
    /// True start.
    pub from: Point2,
    /// True end.
    pub to: Point2,
    /// The matching detected mirror, if any.
    pub detected_id: Option<usize>,
    /// Detected length / true length (the papers' metric; 0 when not found).
    pub length_accuracy: f64,
    /// Part of the true mirror covered by the detection (0..1).
    pub coverage: f64,
    /// Mean distance of the detected ends to the true ends, metres.
    pub endpoint_error_m: Option<f64>,
    /// Angle between the detected and the true line, degrees.
    pub angle_error_deg: Option<f64>,
    /// Distance of the detected line from the true mirror's midpoint, metres.
    pub offset_error_m: Option<f64>,
}

/// The evaluation of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// One row per true mirror.
    pub true_mirrors: Vec<TrueMirrorResult>,
    /// Detected mirrors with no true mirror under them (glass included).
    pub false_mirrors: usize,
    /// Detected mirrors lying on glass.
    pub glass_as_mirror: usize,
    /// The detected windows against the panes (the fused detector).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub windows: Option<WindowEvaluation>,
}

fn line_of(from: Point2, to: Point2) -> Line2 {
    let d = [to[0] - from[0], to[1] - from[1]];
    let l = d[0].hypot(d[1]);
    Line2::through(from, [-d[1] / l, d[0] / l])
}

fn direction(a: Point2, b: Point2) -> f64 {
    (b[1] - a[1]).atan2(b[0] - a[0])
}

/// Angle between two undirected lines, degrees in [0, 90].
fn line_angle_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d).to_degrees()
}

/// The covered fraction of `truth` by `ends` when they lie on it, else `None`.
fn coverage(truth: &Segment, ends: [Point2; 2]) -> Option<f64> {
    segment_coverage([truth.from, truth.to], ends)
}

/// The fraction of segment `of` that segment `by` covers when `by` lies on
/// `of`'s line (both ends within 5 cm of it, directions within 5 deg) and the
/// two overlap along it; else `None`. What "a detection lies on a true
/// mirror" means in the evaluation, and "the same mirror" in a comparison.
pub fn segment_coverage(of: [Point2; 2], by: [Point2; 2]) -> Option<f64> {
    let length = (of[1][0] - of[0][0]).hypot(of[1][1] - of[0][1]);
    if length <= 0.0 || !length.is_finite() {
        return None;
    }
    let line = line_of(of[0], of[1]);
    let on_line = by.iter().all(|p| line.distance(*p).abs() < ON_LINE_M)
        && line_angle_deg(direction(by[0], by[1]), direction(of[0], of[1])) < SAME_DIRECTION_DEG;
    if !on_line {
        return None;
    }
    let (a, b) = (line.along(by[0]), line.along(by[1]));
    let (ta, tb) = (line.along(of[0]), line.along(of[1]));
    let overlap = a.max(b).min(ta.max(tb)) - a.min(b).max(ta.min(tb));
    (overlap > 0.0).then(|| overlap / length)
}

/// Detected windows against the glass panes of a world.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowEvaluation {
    /// One row per true pane (length accuracy, end point, angle and offset errors).
    pub true_windows: Vec<TrueMirrorResult>,
    /// Detected windows with no pane under them (mirrors included).
    pub false_windows: usize,
}

/// Evaluates `windows` against the panes of `world`: the mirror evaluation
/// with glass as the truth and mirrors as ordinary surfaces.
pub fn evaluate_windows(world: &World, windows: &[Detected]) -> WindowEvaluation {
    let mut panes = world.clone();
    for s in &mut panes.segments {
        s.material = match s.material {
            Material::Glass => Material::Mirror,
            Material::Mirror => Material::Wall,
            m => m,
        };
    }
    let e = evaluate(&panes, windows);
    WindowEvaluation {
        true_windows: e.true_mirrors,
        false_windows: e.false_mirrors,
    }
}

/// Evaluates `detected` against the mirrors (and panes) of `world`.
pub fn evaluate(world: &World, detected: &[Detected]) -> Evaluation {
    let mirrors: Vec<&Segment> = world
        .segments
        .iter()
        .filter(|s| s.material == Material::Mirror)
        .collect();
    let panes: Vec<&Segment> = world
        .segments
        .iter()
        .filter(|s| s.material == Material::Glass)
        .collect();
    let true_mirrors = mirrors
        .iter()
        .map(|t| {
            let best = detected
                .iter()
                .filter_map(|d| coverage(t, d.ends).map(|c| (c, d)))
                .max_by(|a, b| a.0.total_cmp(&b.0));
            match best {
                Some((cov, d)) => {
                    let len = (d.ends[1][0] - d.ends[0][0]).hypot(d.ends[1][1] - d.ends[0][1]);
                    let dist = |p: Point2, q: Point2| (p[0] - q[0]).hypot(p[1] - q[1]);
                    let straight = dist(d.ends[0], t.from) + dist(d.ends[1], t.to);
                    let crossed = dist(d.ends[0], t.to) + dist(d.ends[1], t.from);
                    let mid = [(t.from[0] + t.to[0]) / 2.0, (t.from[1] + t.to[1]) / 2.0];
                    let dline = Line2::through(d.ends[0], {
                        let a = direction(d.ends[0], d.ends[1]);
                        [-a.sin(), a.cos()]
                    });
                    TrueMirrorResult {
                        from: t.from,
                        to: t.to,
                        detected_id: Some(d.id),
                        length_accuracy: len / t.length(),
                        coverage: cov,
                        endpoint_error_m: Some(straight.min(crossed) / 2.0),
                        angle_error_deg: Some(line_angle_deg(
                            direction(d.ends[0], d.ends[1]),
                            direction(t.from, t.to),
                        )),
                        offset_error_m: Some(dline.distance(mid).abs()),
                    }
                }
                None => TrueMirrorResult {
                    from: t.from,
                    to: t.to,
                    detected_id: None,
                    length_accuracy: 0.0,
                    coverage: 0.0,
                    endpoint_error_m: None,
                    angle_error_deg: None,
                    offset_error_m: None,
                },
            }
        })
        .collect();
    let on_any = |set: &[&Segment], d: &Detected| set.iter().any(|t| coverage(t, d.ends).is_some());
    Evaluation {
        true_mirrors,
        false_mirrors: detected.iter().filter(|d| !on_any(&mirrors, d)).count(),
        glass_as_mirror: detected.iter().filter(|d| on_any(&panes, d)).count(),
        windows: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_row_by_hand() {
        let world = World {
            name: String::new(),
            sonar: None,
            segments: vec![
                Segment {
                    from: [6.0, 0.0],
                    to: [6.6, 0.0],
                    material: Material::Mirror,
                    reflectivity: None,
                },
                Segment {
                    from: [9.0, 0.0],
                    to: [12.0, 0.0],
                    material: Material::Glass,
                    reflectivity: None,
                },
            ],
        };
        let detected = [
            Detected {
                id: 4,
                ends: [[6.01, 0.01], [6.58, 0.01]],
            },
            Detected {
                id: 5,
                ends: [[10.0, 0.0], [10.5, 0.0]],
            },
            Detected {
                id: 6,
                ends: [[2.0, 3.0], [2.5, 3.0]],
            },
        ];
        let e = evaluate(&world, &detected);
        let r = &e.true_mirrors[0];
        assert_eq!(r.detected_id, Some(4));
        assert!((r.length_accuracy - 0.57 / 0.6).abs() < 1e-9);
        assert!((r.coverage - 0.57 / 0.6).abs() < 1e-9);
        // Ends 0.01 and 0.02 off in x, 0.01 in y: (sqrt(2e-4) + sqrt(5e-4)) / 2.
        let expected = ((2e-4f64).sqrt() + (5e-4f64).sqrt()) / 2.0;
        assert!((r.endpoint_error_m.unwrap() - expected).abs() < 1e-9);
        assert!(
            r.angle_error_deg.unwrap() < 1e-9 && (r.offset_error_m.unwrap() - 0.01).abs() < 1e-9
        );
        assert_eq!((e.false_mirrors, e.glass_as_mirror), (2, 1));
    }
}
