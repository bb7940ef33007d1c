//! Zhu et al. 2024, Sec. IV-A (Eq. 1-5): a beam whose intensity exceeds the
//! threshold met a mirror head on; the mirror line is perpendicular to that
//! beam through its end point.

use crate::detect::Line2;
use crate::geom::Point2;
use crate::record::Scan;

/// A head-on mirror hit: the strongest beam of a run of consecutive beams above the threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectionPoint {
    /// The strongest beam of the run.
    pub beam: usize,
    /// Its end point, laser frame.
    pub point: Point2,
    /// Its intensity.
    pub intensity: f32,
    /// First and last beam of the run.
    pub run: (usize, usize),
}

/// Runs of consecutive returned beams with intensity above `threshold` (Eq. 1),
/// each reduced to its strongest beam.
pub fn detection_points(scan: &Scan, threshold: f32) -> Vec<DetectionPoint> {
    // The intensity first: it rules out nearly every beam.
    let strong = |i: usize| scan.intensity(i).is_some_and(|v| v > threshold) && scan.is_return(i);
    let mut out = Vec::new();
    let mut i = 0;
    while i < scan.len() {
        if !strong(i) {
            i += 1;
            continue;
        }
        let start = i;
        while i + 1 < scan.len() && strong(i + 1) {
            i += 1;
        }
        let best = (start..=i)
            .max_by(|&a, &b| scan.intensities[a].total_cmp(&scan.intensities[b]))
            .unwrap_or(start);
        if let Some(point) = scan.point(best) {
            out.push(DetectionPoint {
                beam: best,
                point,
                intensity: scan.intensities[best],
                run: (start, i),
            });
        }
        i += 1;
    }
    out
}

/// The candidate mirror line (Eq. 2-5): perpendicular to the beam through its
/// end point. The normal points away from the laser, so the laser is on the
/// negative side and reflections appear on the positive side.
pub fn candidate_line(p: &DetectionPoint) -> Line2 {
    let r = p.point[0].hypot(p.point[1]);
    Line2::through(p.point, [p.point[0] / r, p.point[1] / r])
}
