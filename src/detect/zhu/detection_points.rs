//! Zhu et al. 2024, Sec. IV-A (Eq. 1-5): a beam whose intensity exceeds the
//! threshold met a mirror head on; the mirror line is perpendicular to that
//! beam through its end point.

use crate::detect::Line2;
use crate::geom::Point2;
use crate::record::Scan;

/// Beams below the threshold by noise that may lie between a run and the
/// sweep's edge (see [`DetectionPoint::near_sweep_edge`]).
pub const EDGE_SLACK_BEAMS: usize = 2;

/// A head-on mirror hit: the middle of a run of consecutive beams above the threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct DetectionPoint {
    /// The middle beam of the run (the lower-numbered of the two middle ones
    /// for an even run).
    pub beam: usize,
    /// Its end point, laser frame; for an even run, halfway between the two
    /// middle beams' end points (both on the mirror).
    pub point: Point2,
    /// The unit direction it was measured along, laser frame: halfway
    /// between the bearings of the run's first and last beams (the middle
    /// beam's bearing, or for an even run the two middle ones' bisector),
    /// unless the sweep says otherwise (a deskewed sweep, [`Scan::headings`]).
    pub direction: Point2,
    /// Its intensity.
    pub intensity: f32,
    /// First and last beam of the run; the first after the last for a run
    /// through the seam of a full turn ([`DetectionPoint::run_beams`]).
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
/// of a flat mirror, so its middle beam is within half a beam step of it; an
/// even run has two middle beams, half a step either side of the normal, and
/// the detection point lies between them. Taking either one would tilt the
/// line by half a beam step, one way for a laser that sweeps anticlockwise
/// and the other for one that sweeps clockwise (mounted upside down).
///
/// A sweep of a full turn has no edge: its last beam lies beside its first,
/// so a run through the seam (a mirror where the sweep begins, behind a
/// laser whose `angle_min` is -pi) is one run, first beam after last
/// (`run.0 > run.1`), not two halves each met at its own middle.
pub fn detection_points(scan: &Scan, threshold: f32) -> Vec<DetectionPoint> {
    // The intensity first: it rules out nearly every beam.
    let strong = |i: usize| scan.intensity(i).is_some_and(|v| v > threshold) && scan.is_return(i);
    let n = scan.len();
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < n {
        if !strong(i) {
            i += 1;
            continue;
        }
        let start = i;
        while i + 1 < n && strong(i + 1) {
            i += 1;
        }
        runs.push((start, i));
        i += 1;
    }
    // Through the seam of a full turn (unless every beam is strong: no seam to cross).
    if runs.len() > 1
        && scan.covers_full_turn()
        && runs[0].0 == 0
        && runs[runs.len() - 1].1 == n - 1
        && let Some((tail, _)) = runs.pop()
    {
        runs[0].0 = tail;
    }
    runs.into_iter()
        .filter_map(|run| point_of_run(scan, run))
        .collect()
}

/// How many beams `run` (first and last beam, through the seam when the
/// first is after the last) holds, of a sweep of `n` beams.
fn run_len(run: (usize, usize), n: usize) -> usize {
    (run.1 + n - run.0) % n + 1
}

/// The detection point of the run `run` (first and last beam, through the
/// seam when the first is after the last): met at its middle.
fn point_of_run(scan: &Scan, run: (usize, usize)) -> Option<DetectionPoint> {
    let n = scan.len();
    let len = run_len(run, n);
    // The two middle beams: the same one for an odd run.
    let (best, upper) = (
        (run.0 + (len - 1) / 2) % n,
        (run.0 + (len - 1).div_ceil(2)) % n,
    );
    let (a, b) = (scan.point(best)?, scan.point(upper)?);
    let unit = |p: Point2| {
        let r = p[0].hypot(p[1]);
        [p[0] / r, p[1] / r]
    };
    let (point, bearing) = if best == upper {
        (a, unit(a))
    } else {
        let (u, v) = (unit(a), unit(b));
        (
            [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])],
            unit([u[0] + v[0], u[1] + v[1]]),
        )
    };
    Some(DetectionPoint {
        beam: best,
        point,
        direction: run_heading(scan, run).unwrap_or(bearing),
        intensity: scan.intensities[best],
        run,
    })
}

/// The direction a deskewed sweep's run of strong returns
/// ([`Scan::headings`]) was measured from: the unit direction halfway
/// between the directions its first and last returns were measured along.
/// The headings, not the bearings, are symmetric about the mirror's normal,
/// and not the middle return's either: where the laser moved away from part
/// of the mirror, the deskew continues the mirror over the bearings it
/// uncovered (the nearer surface), so the run grows on that side. Measured
/// with `zhu` on sweeps simulated with `motion_distortion` and deskewed,
/// each frame's line against the world's mirror (mean error):
///
/// | the line perpendicular to | lab, mirror 1 m beside the path | `zhu_classroom`'s three mirrors |
/// |---|---|---|
/// | the middle return's bearing | 0.07 deg | 0.74, 1.11, 1.28 deg |
/// | the middle return's heading | 0.50 | 0.46, 0.49, 0.39 |
/// | halfway between the ends' headings | 0.06 | 0.35, 0.18, 0.19 |
///
/// (Measured at once, the same recordings give 0.05 and 0.24, 0.37, 0.29.)
fn run_heading(scan: &Scan, (first, last): (usize, usize)) -> Option<Point2> {
    if scan.headings.len() != scan.len() {
        return None;
    }
    let (a, b) = (scan.headings[first] as f64, scan.headings[last] as f64);
    // Half the turn from the first to the last, the short way round.
    let half = 0.5 * (b - a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
        - 0.5 * std::f64::consts::PI;
    let (s, c) = (a + half).sin_cos();
    Some([c, s])
}

impl DetectionPoint {
    /// The run's beams in sweep order, of a sweep of `n` beams (through the
    /// seam when the run crosses it).
    pub fn run_beams(&self, n: usize) -> impl Iterator<Item = usize> {
        let (a, b) = self.run;
        let (head, tail) = if a <= b {
            (a..b + 1, 0..0)
        } else {
            (a..n, 0..b + 1)
        };
        head.chain(tail)
    }

    /// How many beams the run holds, of a sweep of `n` beams.
    pub fn run_len(&self, n: usize) -> usize {
        run_len(self.run, n)
    }

    /// Whether the two runs share a beam, of a sweep of `n` beams.
    pub fn run_overlaps(&self, other: &DetectionPoint, n: usize) -> bool {
        let inside = |k: usize| {
            let (a, b) = other.run;
            if a <= b {
                (a..=b).contains(&k)
            } else {
                k >= a || k <= b
            }
        };
        self.run_beams(n).any(inside)
    }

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

    /// Whether the surface runs on past the run without returning strongly:
    /// the beam just outside either end of the run returned from within
    /// `tolerance` of `line` (the run's candidate line). Past the near-normal
    /// window, glass lets that beam through and a mirror sends it away; what
    /// returns from the line there is a wall in the surface's own plane (the
    /// wall a pane is set in), which cut the run short, as the sweep's edge
    /// does ([`DetectionPoint::near_sweep_edge`]): the middle beam is then not
    /// the normal.
    pub fn cut_by_surface(&self, scan: &Scan, line: &Line2, tolerance: f64) -> bool {
        let n = scan.len();
        let full_turn = scan.covers_full_turn();
        let (a, b) = self.run;
        let before = match a {
            0 if full_turn => n.checked_sub(1),
            0 => None,
            a => Some(a - 1),
        };
        let after = match b + 1 {
            k if k < n => Some(k),
            _ if full_turn => Some(0),
            _ => None,
        };
        [before, after]
            .into_iter()
            .flatten()
            .filter_map(|k| scan.point(k))
            .any(|p| line.distance(p).abs() <= tolerance)
    }

    /// The extent along `line` (its `s` coordinate) of the end points of the
    /// run's beams: every one of them met the mirror head on. `(s, s)` of the
    /// beam itself when the others did not return.
    pub fn run_extent(&self, scan: &Scan, line: &Line2) -> (f64, f64) {
        let s0 = line.along(self.point);
        self.run_beams(scan.len())
            .filter_map(|k| scan.point(k))
            .map(|p| line.along(p))
            .fold((s0, s0), |(lo, hi), s| (lo.min(s), hi.max(s)))
    }
}

/// The candidate mirror line (Eq. 2-5): perpendicular to the beam through its
/// end point. The normal points away from the laser, so the laser is on the
/// negative side and reflections appear on the positive side.
///
/// The beam is the direction the return was measured along
/// ([`DetectionPoint::direction`]). In a sweep measured at once that is
/// the bearing. In a deskewed one it is not: the return of a laser that
/// moved 4 cm along a mirror 1 m away lies 2.3 deg off the head-on
/// direction, seen from where the laser was at the stamp.
pub fn candidate_line(p: &DetectionPoint) -> Line2 {
    Line2::through(p.point, p.direction)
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
    fn a_deskewed_run_is_perpendicular_to_the_beams_that_met_the_mirror_head_on() {
        use crate::geom::Pose2;
        use crate::record::deskewed_scan;
        // A mirror along y = -1 (laser frame at the stamp); beams from -100 to
        // -80 deg, 0.5 deg apart, beam i measured with the laser 2 mm * i
        // along x (driving past it). The beams within 1.5 deg of its normal
        // (-90 deg: beams 17..=23) meet it 1 / sin of their bearing away and
        // return saturated; the others see the room behind it at y = -5.
        // Seen from the stamp, the mirror covers bearings no beam measured
        // between it and the room on one side (the deskew gives them to the
        // mirror, the nearer surface), and the room hides it on the other.
        let moved = |i: usize| Pose2 {
            x: 0.002 * i as f64,
            y: 0.0,
            yaw: 0.0,
        };
        let bearing = |i: usize| (-100.0 + 0.5 * i as f64).to_radians();
        let scan = Scan {
            angle_min: bearing(0) as f32,
            angle_increment: 0.5f32.to_radians(),
            range_min: 0.05,
            range_max: 10.0,
            ranges: (0..41)
                .map(|i| {
                    let depth = if (17..=23).contains(&i) { 1.0 } else { 5.0 };
                    (-depth / bearing(i).sin()) as f32
                })
                .collect(),
            intensities: (0..41)
                .map(|i| if (17..=23).contains(&i) { 255.0 } else { 100.0 })
                .collect(),
            ..Default::default()
        };
        let deskewed = deskewed_scan(&scan, |i| Some(moved(i)));
        let found = detection_points(&deskewed, 250.0);
        assert_eq!(found.len(), 1, "{found:?}");
        let d = &found[0];
        // Seen from the stamp the run covers bearings -90.5..=-86 deg, the
        // first three taken by the nearer surface, all measured along -91.5
        // deg. Its middle bearing, -88.5, is 1.5 deg off the normal, and its
        // middle return was measured along -90.5.
        assert_eq!(d.run, (19, 28));
        let middle = deskewed.beam_angle(d.beam).to_degrees();
        assert!((middle + 88.5).abs() < 1e-4, "{middle} deg");
        assert!(((deskewed.headings[d.beam] as f64).to_degrees() + 90.5).abs() < 1e-4);
        // The beams that met it head on were measured along -91.5..=-88.5
        // deg: halfway, the normal; the line is the mirror's.
        let line = candidate_line(d);
        assert!(
            line.normal[0].abs() < 1e-6 && (line.normal[1] + 1.0).abs() < 1e-9,
            "{line:?}"
        );
        assert!((line.offset - 1.0).abs() < 1e-6, "{line:?}");
        // The sweep as the file has it, placed by the stamp: the middle beam
        // (20, at -90 deg) points at the normal too.
        let raw = &detection_points(&scan, 250.0)[0];
        assert_eq!((raw.run, raw.beam), ((17, 23), 20));
        assert_eq!(
            raw.direction,
            [
                raw.point[0] / 1.0f64.hypot(raw.point[0]),
                -1.0 / 1.0f64.hypot(raw.point[0])
            ]
        );
    }

    #[test]
    fn an_even_run_is_met_between_its_two_middle_beams_whichever_way_it_is_numbered() {
        // A wall at x = 2, strong on beams 88..=91 of a sweep from -90 deg
        // (-2, -1, 0 and 1 deg). The two middle beams are -1 and 0 deg; by
        // hand the point is halfway between their end points on the wall,
        // (2, y) with y = 2 (tan(-1 deg) + tan 0) / 2, and the direction is
        // halfway between them, -0.5 deg (either beam alone: half a step off).
        let wall = |scan: &mut Scan| {
            for k in 0..scan.len() {
                scan.ranges[k] = (2.0 / scan.beam_angle(k).cos()) as f32;
            }
        };
        let mut up = sweep(&[88, 89, 90, 91], false);
        wall(&mut up);
        let d = &detection_points(&up, 250.0)[0];
        assert_eq!((d.run, d.beam), ((88, 91), 89));
        let y = (2.0 * (-1f64).to_radians().tan()) / 2.0;
        assert!(
            (d.point[0] - 2.0).abs() < 1e-6 && (d.point[1] - y).abs() < 1e-6,
            "{d:?}"
        );
        let heading = d.direction[1].atan2(d.direction[0]).to_degrees();
        assert!((heading + 0.5).abs() < 1e-5, "{heading}");
        // The same beams numbered the other way (a laser upside down, turned
        // over): the run is 89..=92, the same point and direction.
        let mut down = up.clone();
        down.angle_min = 90f32.to_radians();
        down.angle_increment = -1f32.to_radians();
        down.intensities.reverse();
        wall(&mut down);
        let e = &detection_points(&down, 250.0)[0];
        assert_eq!(e.run, (89, 92));
        assert!((e.point[0] - d.point[0]).abs() < 1e-6 && (e.point[1] - d.point[1]).abs() < 1e-6);
        assert!((e.direction[0] - d.direction[0]).abs() < 1e-6);
        assert!((e.direction[1] - d.direction[1]).abs() < 1e-6);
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

    #[test]
    fn a_run_through_the_seam_of_a_full_turn_is_one_run_by_hand() {
        // 360 beams of 1 deg from -180 deg, a wall along x = -2 behind the
        // laser; the beams within 2.5 deg of -180 deg (358, 359, 0, 1, 2)
        // meet it head on and return saturated. By hand: one run, 358..2,
        // met at beam 0, the point (-2, 0), facing -x.
        let n = 360;
        let angle = |k: usize| (-180.0 + k as f64).to_radians();
        let scan = Scan {
            angle_min: -std::f32::consts::PI,
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 10.0,
            ranges: (0..n)
                .map(|k| {
                    let c = angle(k).cos();
                    if c < -0.5 { (-2.0 / c) as f32 } else { 5.0 }
                })
                .collect(),
            intensities: (0..n)
                .map(|k| {
                    if [358, 359, 0, 1, 2].contains(&k) {
                        255.0
                    } else {
                        100.0
                    }
                })
                .collect(),
            ..Default::default()
        };
        let d = detection_points(&scan, 250.0);
        assert_eq!(d.len(), 1, "{d:?}");
        assert_eq!((d[0].run, d[0].beam, d[0].run_len(n)), ((358, 2), 0, 5));
        assert_eq!(d[0].run_beams(n).collect::<Vec<_>>(), [358, 359, 0, 1, 2]);
        let p = d[0].point;
        assert!((p[0] + 2.0).abs() < 1e-6 && p[1].abs() < 1e-6, "{p:?}");
        assert!(
            (d[0].direction[0] + 1.0).abs() < 1e-9,
            "{:?}",
            d[0].direction
        );
        // Even: 358..1, met between beams 359 (179 deg) and 0 (180 deg): on
        // the wall at y = 2 tan(1 deg) / 2, facing 179.5 deg.
        let mut even = scan.clone();
        even.intensities[2] = 100.0;
        let d = detection_points(&even, 250.0);
        assert_eq!((d.len(), d[0].run), (1, (358, 1)));
        let p = d[0].point;
        let want = 1f64.to_radians().tan();
        assert!(
            (p[0] + 2.0).abs() < 1e-5 && (p[1] - want).abs() < 1e-5,
            "{p:?}"
        );
        let heading = d[0].direction[1].atan2(d[0].direction[0]).to_degrees();
        assert!((heading - 179.5).abs() < 1e-4, "{heading}");
        // The same beams in a sweep of less than a turn are two runs, each
        // cut by an edge; and the window seeds' overlap reads through the seam.
        let mut half = scan.clone();
        half.angle_increment = 0.5f32.to_radians();
        assert_eq!(runs(&half), [((0, 2), true), ((358, 359), true)]);
        let other = DetectionPoint {
            run: (1, 4),
            ..detection_points(&scan, 250.0)[0].clone()
        };
        assert!(detection_points(&scan, 250.0)[0].run_overlaps(&other, n));
        let apart = DetectionPoint {
            run: (3, 357),
            ..other.clone()
        };
        assert!(!detection_points(&scan, 250.0)[0].run_overlaps(&apart, n));
    }

    /// Beams from `angle_min_deg`, one per degree, `n` of them, on the wall
    /// x = 2 where `on_wall(k)` (else at `elsewhere` metres), intensity 255
    /// on `strong` and 100 elsewhere.
    fn wall_sweep(
        angle_min_deg: f32,
        n: usize,
        strong: std::ops::RangeInclusive<usize>,
        on_wall: impl Fn(usize) -> bool,
        elsewhere: f32,
    ) -> Scan {
        let angle = |k: usize| (angle_min_deg + k as f32).to_radians();
        Scan {
            angle_min: angle_min_deg.to_radians(),
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 10.0,
            ranges: (0..n)
                .map(|k| {
                    if on_wall(k) {
                        2.0 / angle(k).cos()
                    } else {
                        elsewhere
                    }
                })
                .collect(),
            intensities: (0..n)
                .map(|k| if strong.contains(&k) { 255.0 } else { 100.0 })
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn a_run_cut_by_a_wall_in_the_surfaces_plane_by_hand() {
        // A pane on x = 2 met head on over -3..3 deg (beams 87..=93 of -90..90),
        // the beams past it lost (open space) or returning from a room behind
        // at 5 m: not cut, its middle beam (90, at 0 deg) is the normal.
        let line_of = |scan: &Scan| {
            let d = detection_points(scan, 250.0).remove(0);
            (candidate_line(&d), d)
        };
        for elsewhere in [f32::INFINITY, 5.0] {
            let pane = wall_sweep(-90.0, 181, 87..=93, |k| (87..=93).contains(&k), elsewhere);
            let (line, d) = line_of(&pane);
            assert_eq!(d.beam, 90);
            assert!(!d.cut_by_surface(&pane, &line, 0.05));
        }
        // The wall it is set in runs on below 0 deg: the run is 90..=93 (0 to
        // 3 deg), its line perpendicular to 1.5 deg through (2, 0.0524), and
        // beam 89 (-1 deg) returns from (2, -0.0349), 2.3 mm from that line.
        let framed = wall_sweep(-90.0, 181, 90..=93, |k| k <= 93, f32::INFINITY);
        let (line, d) = line_of(&framed);
        assert_eq!(d.beam, 91);
        assert!((line.distance([2.0, -0.0349]).abs() - 0.0023).abs() < 2e-4);
        assert!(d.cut_by_surface(&framed, &line, 0.05));
        // A wall set 10 cm back from the pane's plane does not cut it.
        let mut set_back = framed.clone();
        for k in 0..90 {
            set_back.ranges[k] *= 2.1 / 2.0;
        }
        assert!(!d.cut_by_surface(&set_back, &line, 0.05));
        // Through the seam of a full turn: beam 359 (-1 deg) before a run at 0..=3.
        let seam = wall_sweep(0.0, 360, 0..=3, |k| k <= 3 || k >= 300, f32::INFINITY);
        let (line, d) = line_of(&seam);
        assert!(d.cut_by_surface(&seam, &line, 0.05));
        // The sweep's first beam has nothing before it in a half turn.
        let edge = wall_sweep(0.0, 181, 0..=3, |k| k <= 3, f32::INFINITY);
        let (line, d) = line_of(&edge);
        assert!(!d.cut_by_surface(&edge, &line, 0.05));
        assert!(d.near_sweep_edge(&edge));
    }
}
