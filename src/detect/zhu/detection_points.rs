//! Zhu et al. 2024, Sec. IV-A (Eq. 1-5): a beam whose intensity exceeds the
//! threshold met a mirror head on; the mirror line is perpendicular to that
//! beam through its end point.

use crate::detect::Line2;
use crate::geom::Point2;
use crate::record::Scan;

/// Beams below the threshold by noise that may lie between a run and the
/// sweep's edge (see [`DetectionPoint::near_sweep_edge`]).
pub const EDGE_SLACK_BEAMS: usize = 2;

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
    /// Whether the sweep's edge may have cut the run: it starts or ends
    /// closer to the first or last beam of `scan` (a sweep of less than a
    /// full turn) than its own length, with `EDGE_SLACK_BEAMS` (2) more for
    /// beams that noise pushed below the threshold. The beams that would have
    /// continued a cut run do not exist, so its middle beam is not the
    /// mirror's normal: a mirror beside a robot that drives along it, at the
    /// edge of a 180-degree sweep, gives such runs frame after frame, all
    /// tilted the same way by half the missing part, half a degree and more.
    pub fn near_sweep_edge(&self, scan: &Scan) -> bool {
        if scan.covers_full_turn() {
            return false;
        }
        let n = scan.len();
        let (a, b) = self.run;
        let reach = (b - a + 1) + EDGE_SLACK_BEAMS;
        a < reach || b + reach >= n
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    /// 181 beams of 1 degree (-90..90 deg), every one returning at 2 m,
    /// intensity 255 on `strong` and 100 elsewhere; `turn` makes it 360 beams.
    fn sweep(strong: &[usize], turn: bool) -> Scan {
        let n = if turn { 360 } else { 181 };
        Scan {
            angle_min: -90f32.to_radians(),
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 10.0,
            ranges: vec![2.0; n],
            intensities: (0..n)
                .map(|k| if strong.contains(&k) { 255.0 } else { 100.0 })
                .collect(),
            ..Default::default()
        }
    }

    fn runs(scan: &Scan) -> Vec<((usize, usize), bool)> {
        detection_points(scan, 250.0)
            .iter()
            .map(|d| (d.run, d.near_sweep_edge(scan)))
            .collect()
    }

    #[test]
    fn runs_the_sweeps_edge_may_have_cut_by_hand() {
        // Touching beam 0; two beams short of it (one strong beam: 2 < 1 + 2);
        // mid-sweep; 5 beams ending 4 short of the last (176 + 5 + 2 >= 181).
        let scan = sweep(&[0, 1, 2, 3, 90, 91, 92, 172, 173, 174, 175, 176], false);
        assert_eq!(
            runs(&scan),
            [((0, 3), true), ((90, 92), false), ((172, 176), true)]
        );
        let scan = sweep(&[2, 10, 11, 12, 13, 14, 170, 171, 172], false);
        // 2..2: one beam, 2 from the edge (< 1 + 2); 10..14: 10 from it, not
        // under 5 + 2; 170..172 ends 8 short of beam 180, not under 3 + 2.
        assert_eq!(
            runs(&scan),
            [((2, 2), true), ((10, 14), false), ((170, 172), false)]
        );
        // The middle beam of the cut run 0..3 is beam 1, though a run
        // symmetric about the normal reached past beam 0: what is left out.
        assert_eq!(
            detection_points(&sweep(&[0, 1, 2, 3], false), 250.0)[0].beam,
            1
        );
        // A full turn has no edge: beam 0 continues beam 359.
        assert_eq!(runs(&sweep(&[0, 1, 2, 3], true)), [((0, 3), false)]);
    }
}
