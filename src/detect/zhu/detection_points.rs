//! Zhu et al. 2024, Sec. IV-A (Eq. 1-5): a beam whose intensity exceeds the
//! threshold met a mirror head on; the mirror line is perpendicular to that
//! beam through its end point.

use crate::detect::Line2;
use crate::geom::Point2;
use crate::record::Scan;

/// A head-on mirror hit: the middle beam of a run of consecutive beams above the threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectionPoint {
    /// The middle beam of the run (the lower of the two middle ones for an even run).
    pub beam: usize,
    /// Its end point, laser frame.
    pub point: Point2,
    /// Its intensity.
    pub intensity: f32,
    /// First and last beam of the run.
    pub run: (usize, usize),
}

/// Runs of consecutive returned beams with intensity above `threshold` (Eq. 1),
/// each reduced to its middle beam.
///
/// Why the middle and not the strongest: a mirror saturates the receiver over
/// the whole window of incidence angles around its normal (251-255 with noise
/// on every beam of the run), so the maximum falls anywhere in the run, and the
/// candidate line, perpendicular to the chosen beam, is tilted by that beam's
/// incidence: up to the window's half-width (1.5 deg in the default sensor
/// model), more than half of eps_angle. The run is symmetric about the normal
/// of a flat mirror, so its middle beam is within half a beam step of it.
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
        let best = start + (i - start) / 2;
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

impl DetectionPoint {
    /// The extent along `line` (its `s` coordinate) of the end points of the
    /// run's beams: every one of them met the mirror head on. `(s, s)` of the
    /// beam itself when the others did not return.
    pub fn run_extent(&self, scan: &Scan, line: &Line2) -> (f64, f64) {
        let s0 = line.along(self.point);
        (self.run.0..=self.run.1)
            .filter_map(|k| scan.point(k))
            .map(|p| line.along(p))
            .fold((s0, s0), |(lo, hi), s| (lo.min(s), hi.max(s)))
    }
}

/// The candidate mirror line (Eq. 2-5): perpendicular to the beam through its
/// end point. The normal points away from the laser, so the laser is on the
/// negative side and reflections appear on the positive side.
pub fn candidate_line(p: &DetectionPoint) -> Line2 {
    let r = p.point[0].hypot(p.point[1]);
    Line2::through(p.point, [p.point[0] / r, p.point[1] / r])
}
