//! Undoing what the model-gap workflow names `motion_distortion`: a laser
//! that sweeps while the robot moves measures beam `i` at
//! `stamp + i * time_increment`, from wherever it was then
//! (../shared/spec/recording.md), but a scan is placed in the map by the
//! pose at its stamp. Each return is brought into the frame of the laser at
//! the stamp, then the sweep is sampled again on its own bearings, so every
//! stage downstream still reads a regular sweep.
//!
//! A bearing of the new sweep lies between two neighbouring beams (their
//! bearings, once moved, as fractions of a beam index). It gets:
//! - when both returned from one surface, the point where its ray meets the
//!   segment joining them (exact on a flat surface: walls, mirrors, and the
//!   phantom walls behind mirrors);
//! - else the nearer beam, counting the nearer surface (or the one that
//!   returned) as [`FOREGROUND_BIAS_BEAMS`] closer. Where the laser moved
//!   sideways it uncovered part of a surface between two beams that no beam
//!   measured; the near surface is taken to go on there. Else a phantom seen
//!   through a mirror spreads over the wall beside it, and the mirror looks
//!   longer than any sweep shows it (a tracker keeps the longest extent).
//! - where beams overlap (the laser's move turned a near surface over a far
//!   one), the nearest surface: it hides the others.
//!
//! A bearing no beam covers is no return: the beam's own value when it was
//! none, else `+inf`.

use crate::geom::{Point2, Pose2, fast_atan2};

use super::{PoseTrack, Scan};

/// Two neighbouring returns are taken as one surface when they lie closer
/// than this plus [`SAME_SURFACE_BEAMS`] beam spacings at their range:
/// 5 cm covers the range noise, and the spacings a wall seen at up to about
/// 70 deg incidence.
const SAME_SURFACE_M: f64 = 0.05;

/// See [`SAME_SURFACE_M`].
const SAME_SURFACE_BEAMS: f64 = 3.0;

/// Between two beams on different surfaces, how much nearer (in beams) the
/// nearer surface counts. Between beams a beam apart, the farther keeps only
/// a bearing it lies within a twentieth of a beam of. Not a whole beam, so
/// a laser that moved less than that leaves every beam where it was. Half a
/// beam left phantoms over the wall beside a mirror: on
/// `zhu_classroom` simulated with `motion_distortion`, mirrors of 107-109%
/// of their length against 102-104% with this.
const FOREGROUND_BIAS_BEAMS: f64 = 0.9;

/// `scan` as the laser would have measured it at once from where it was at
/// the scan's stamp. `moved(i)` is the laser at beam `i`'s moment in the
/// frame of the laser at the stamp (`None`: where it was at the stamp). When
/// no beam moved, the scan comes back as it is.
pub fn deskewed_scan(scan: &Scan, moved: impl Fn(usize) -> Option<Pose2>) -> Scan {
    let inc = scan.angle_increment as f64;
    if scan.is_empty() || !inc.is_finite() || inc == 0.0 {
        return scan.clone();
    }
    let dirs = scan.directions();
    let placed: Vec<Placed> = (0..scan.len())
        .map(|i| Placed::of_beam(scan, &dirs, i, moved(i)))
        .collect();
    if placed.iter().all(|p| !p.moved) {
        return scan.clone();
    }
    let mut slots = Slots::new(scan);
    let n = scan.len();
    let pairs = n - 1 + usize::from(slots.full_turn && n > 1);
    for i in 0..pairs {
        let j = (i + 1) % n;
        let mut b = placed[j];
        if j == 0 {
            b.slot += n as f64; // beam 0 continues the last beam of a full turn
        }
        // The beams beyond the pair, wrapped as the bearings are.
        let (before, after) = (slots.wrap(i as f64 - 1.0), slots.wrap(j as f64 + 1.0));
        let pair = Pair {
            before: before.map(|k| &placed[k]),
            a: &placed[i],
            b: &b,
            after: after.map(|k| &placed[k]),
        };
        slots.offer_between(&dirs, &pair);
    }
    // A sweep's first and last beams, which have a neighbour on one side
    // only, still reach the bearing they round to.
    for p in &placed {
        let k = p.slot.round();
        if let Some(c) = p.candidate(k) {
            slots.offer(k, c);
        }
    }
    slots.into_scan(scan)
}

/// The laser at each of a sweep's `beams` moments, `stamp_ns + i * dt`
/// (seconds), in the frame of the laser at the stamp: the robot moving along
/// `track` from `robot` (its pose at the stamp), the laser at `mount` on it.
/// `None` where the track has no pose.
pub(super) fn laser_motion(
    track: &PoseTrack,
    stamp_ns: i64,
    dt: f64,
    beams: usize,
    robot: Pose2,
    mount: Pose2,
) -> Vec<Option<Pose2>> {
    // The simulator's stamps for `motion_distortion`, to the nanosecond.
    let times: Vec<i64> = (0..beams)
        .map(|k| stamp_ns + (k as f64 * dt * 1e9).round() as i64)
        .collect();
    let at_stamp = robot.compose(&mount);
    let (s0, c0) = at_stamp.yaw.sin_cos();
    track
        .along(&times, robot.yaw)
        .into_iter()
        .map(|p| {
            let [x, y, yaw] = p?;
            // The laser's place at the moment, then seen from the stamp's.
            let (s, c) = yaw.sin_cos();
            let at = [
                x + c * mount.x - s * mount.y - at_stamp.x,
                y + s * mount.x + c * mount.y - at_stamp.y,
            ];
            Some(Pose2 {
                x: c0 * at[0] + s0 * at[1],
                y: -s0 * at[0] + c0 * at[1],
                // The robot's turn since the stamp, small: within (-pi, pi].
                yaw: yaw - robot.yaw,
            })
        })
        .collect()
}

/// A beam brought into the frame of the laser at the stamp.
#[derive(Debug, Clone, Copy)]
struct Placed {
    /// The beam it came from.
    beam: usize,
    /// Where its return lies, and its range from the laser at the stamp in
    /// metres (as the file has it when the beam did not move); `None`: it
    /// returned nothing.
    hit: Option<(Point2, f64)>,
    /// The direction it was measured along, radians in the frame of the
    /// laser at the stamp: its bearing turned by the laser's turn.
    heading: f64,
    /// Its bearing as a fractional beam index: `i` when it did not move. A
    /// beam that returned nothing turns with the laser (a point at infinity
    /// does not see the laser's shift).
    slot: f64,
    /// Whether the laser had moved when it was measured.
    moved: bool,
}

impl Placed {
    fn of_beam(scan: &Scan, dirs: &[[f64; 2]], i: usize, moved: Option<Pose2>) -> Placed {
        let moved = moved.filter(|m| *m != Pose2::IDENTITY && m.is_finite());
        let inc = scan.angle_increment as f64;
        let d = dirs[i];
        let returned = scan.is_return(i).then(|| scan.ranges[i] as f64);
        let heading = scan.beam_angle(i) + moved.map_or(0.0, |m| m.yaw);
        let (hit, slot) = match (moved, returned) {
            (None, Some(r)) => (Some(([r * d[0], r * d[1]], r)), i as f64),
            (None, None) => (None, i as f64),
            (Some(m), None) => (None, i as f64 + m.yaw / inc),
            (Some(m), Some(r)) => {
                let p = m.transform_point([r * d[0], r * d[1]]);
                // The angle from the beam's own direction to the point.
                // (Within 1.2e-5 rad, a thousandth of a beam's spacing: it
                // decides which bearings the return reaches, not its range.)
                let off = fast_atan2(d[0] * p[1] - d[1] * p[0], d[0] * p[0] + d[1] * p[1]);
                (
                    Some((p, (p[0] * p[0] + p[1] * p[1]).sqrt())),
                    i as f64 + off / inc,
                )
            }
        };
        Placed {
            beam: i,
            hit,
            heading,
            slot,
            moved: moved.is_some(),
        }
    }

    /// What it offers bearing `k`, when it returned.
    fn candidate(&self, k: f64) -> Option<Candidate> {
        let (_, range) = self.hit?;
        Some(Candidate {
            range,
            error: (self.slot - k).abs(),
            beam: self.beam,
            heading: self.heading,
        })
    }
}

/// Two neighbouring beams, `a` then `b` along the sweep, with the beam
/// before `a` and the one after `b` when the sweep has them.
struct Pair<'a> {
    before: Option<&'a Placed>,
    a: &'a Placed,
    b: &'a Placed,
    after: Option<&'a Placed>,
}

/// Where the ray from the laser along `dir` meets the line from `a`'s return
/// through `b`'s: `(u, range)` with the point `a + u (b - a)`, when the ray
/// meets it in front of the laser.
fn crossing(dir: [f64; 2], a: &Placed, b: &Placed) -> Option<(f64, f64)> {
    let ((pa, _), (pb, _)) = (a.hit?, b.hit?);
    let [cos, sin] = dir;
    let [dx, dy] = [pb[0] - pa[0], pb[1] - pa[1]];
    // pa + u (pb - pa) on the ray: their cross product is 0.
    let across = cos * dy - sin * dx;
    if across == 0.0 {
        return None;
    }
    let u = (sin * pa[0] - cos * pa[1]) / across;
    let range = cos * (pa[0] + u * dx) + sin * (pa[1] + u * dy);
    (range > 0.0).then_some((u, range))
}

/// What a bearing of the new sweep is offered.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    /// Metres from the laser at the stamp.
    range: f64,
    /// How far, in beams, the return it stands for lies off the bearing
    /// (0 on a segment between two returns).
    error: f64,
    /// The beam whose intensity it takes.
    beam: usize,
    /// The direction that beam was measured along (see [`Placed::heading`]).
    heading: f64,
}

/// The new sweep's bearings and the best each was offered.
struct Slots {
    best: Vec<Option<Candidate>>,
    full_turn: bool,
    spacing: f64,
}

impl Slots {
    fn new(scan: &Scan) -> Self {
        Self {
            best: vec![None; scan.len()],
            full_turn: scan.covers_full_turn(),
            spacing: (scan.angle_increment as f64).abs(),
        }
    }

    /// Beam `k` of the sweep for a whole number `k` of beams from beam 0
    /// (a full turn wraps), if the sweep has it.
    fn wrap(&self, k: f64) -> Option<usize> {
        let n = self.best.len() as f64;
        // Once round at most: no sweep turns a full turn more while it lasts.
        let k = match self.full_turn {
            true if k < 0.0 => k + n,
            true if k >= n => k - n,
            _ => k,
        };
        (0.0..n).contains(&k).then_some(k as usize)
    }

    /// Bearing `k` (see [`Slots::wrap`]) is offered `c`; off the sweep's
    /// edge, nothing is.
    fn offer(&mut self, k: f64, c: Candidate) {
        let Some(k) = self.wrap(k) else { return };
        let keep = matches!(&self.best[k], Some(old) if !self.better(&c, old));
        if !keep {
            self.best[k] = Some(c);
        }
    }

    /// Whether `c` should replace `old`: a nearer surface hides a farther
    /// one; on one surface the more exact wins.
    fn better(&self, c: &Candidate, old: &Candidate) -> bool {
        let tolerance = self.same_surface(c.range.min(old.range));
        if c.range < old.range - tolerance {
            true
        } else if old.range < c.range - tolerance {
            false
        } else {
            (c.error, c.range) < (old.error, old.range)
        }
    }

    /// How far apart two returns at about range `r` may lie on one surface.
    fn same_surface(&self, r: f64) -> f64 {
        SAME_SURFACE_M + SAME_SURFACE_BEAMS * r * self.spacing
    }

    /// The bearings from neighbouring beam `a` to `b`, ends included (see
    /// the module's documentation).
    fn offer_between(&mut self, dirs: &[[f64; 2]], pair: &Pair) {
        let (a, b) = (pair.a, pair.b);
        let (lo, hi) = (a.slot.min(b.slot), a.slot.max(b.slot));
        let mut k = lo.ceil();
        while k <= hi {
            if let Some(c) = self
                .wrap(k)
                .and_then(|beam| self.between(dirs[beam], pair, k))
            {
                self.offer(k, c);
            }
            k += 1.0;
        }
    }

    /// Whether `a` and `b` returned from one surface.
    fn one_surface(&self, a: &Placed, b: &Placed) -> bool {
        let (Some((pa, ra)), Some((pb, rb))) = (a.hit, b.hit) else {
            return false;
        };
        let [dx, dy] = [pb[0] - pa[0], pb[1] - pa[1]];
        let limit = self.same_surface(ra.max(rb));
        dx * dx + dy * dy <= limit * limit
    }

    /// What bearing `k` (direction `dir`), which lies from `pair.a` to
    /// `pair.b`, gets from them.
    fn between(&self, dir: [f64; 2], pair: &Pair, k: f64) -> Option<Candidate> {
        let (a, b) = (pair.a, pair.b);
        // A beam on the bearing is what the bearing saw (as the file has it
        // when the beam did not move).
        for end in [a, b] {
            if end.slot == k {
                return end.candidate(k);
            }
        }
        if self.one_surface(a, b) {
            let nearer = if (k - a.slot).abs() <= (b.slot - k).abs() {
                a
            } else {
                b
            };
            let on = crossing(dir, a, b).filter(|&(u, _)| (0.0..=1.0).contains(&u));
            return match on {
                Some((_, range)) => Some(Candidate {
                    range,
                    error: 0.0,
                    beam: nearer.beam,
                    heading: nearer.heading,
                }),
                // Rounding at an end of the segment: the nearer end itself.
                None => nearer.candidate(k),
            };
        }
        let near_first = match (a.hit, b.hit) {
            (Some((_, ra)), Some((_, rb))) => ra <= rb,
            (a_hit, _) => a_hit.is_some(),
        };
        let (near, far, beyond) = if near_first {
            (a, b, pair.before)
        } else {
            (b, a, pair.after)
        };
        if (near.slot - k).abs() >= (far.slot - k).abs() + FOREGROUND_BIAS_BEAMS {
            return far.candidate(k);
        }
        // The near surface goes on: along the line from its other
        // neighbour on it (past the near return, and still about as far);
        // else at its range.
        let on = beyond
            .filter(|o| self.one_surface(o, near))
            .and_then(|o| crossing(dir, o, near))
            .filter(|&(u, range)| {
                let r = near.hit.map_or(0.0, |(_, r)| r);
                u >= 1.0 && (range - r).abs() <= self.same_surface(r)
            });
        match on {
            Some((_, range)) => Some(Candidate {
                range,
                error: 0.0,
                beam: near.beam,
                heading: near.heading,
            }),
            None => near.candidate(k),
        }
    }

    /// The new sweep: limits, geometry and times as `scan`'s, with the
    /// direction each bearing's beam (the one whose intensity it takes) was
    /// measured along ([`Scan::headings`]; a bearing with no return keeps
    /// its own). Its own beam's, not one between two beams: the intensity
    /// is that beam's, and Zhu et al.'s head-on runs are runs of intensity.
    fn into_scan(self, scan: &Scan) -> Scan {
        let mut out = scan.clone();
        out.headings = (0..scan.len()).map(|k| scan.beam_angle(k) as f32).collect();
        for (k, best) in self.best.iter().enumerate() {
            match best {
                Some(c) => {
                    out.ranges[k] = c.range as f32;
                    out.headings[k] = c.heading as f32;
                    if let (Some(i), Some(slot)) =
                        (scan.intensity(c.beam), out.intensities.get_mut(k))
                    {
                        *slot = i;
                    }
                }
                None if scan.is_return(k) => {
                    out.ranges[k] = f32::INFINITY;
                    if let Some(slot) = out.intensities.get_mut(k) {
                        *slot = 0.0;
                    }
                }
                None => {} // it returned nothing, and nothing came to it
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEG: f64 = std::f64::consts::PI / 180.0;

    /// A sweep of `n` beams 1 deg apart from `first_deg`, ranges `range(i)`,
    /// intensities the beam's index.
    fn sweep(n: usize, first_deg: f64, range: impl Fn(usize) -> f64) -> Scan {
        Scan {
            angle_min: (first_deg * DEG) as f32,
            angle_increment: DEG as f32,
            range_min: 0.1,
            range_max: 20.0,
            ranges: (0..n).map(|i| range(i) as f32).collect(),
            intensities: (0..n).map(|i| i as f32).collect(),
            ..Default::default()
        }
    }

    fn turned(yaw: f64) -> Pose2 {
        Pose2 {
            x: 0.0,
            y: 0.0,
            yaw,
        }
    }

    /// Range of the wall y = 2 (laser frame at the stamp) along `bearing`.
    fn wall(bearing: f64) -> f64 {
        2.0 / bearing.sin()
    }

    #[test]
    fn a_laser_that_did_not_move_keeps_its_sweep() {
        let scan = sweep(40, 30.0, |i| if i == 7 { f64::INFINITY } else { 3.0 });
        assert_eq!(deskewed_scan(&scan, |_| None), scan);
        assert_eq!(deskewed_scan(&scan, |_| Some(Pose2::IDENTITY)), scan);
        assert_eq!(deskewed_scan(&scan, |_| Some(turned(f64::NAN))), scan);
        let empty = Scan::default();
        assert_eq!(deskewed_scan(&empty, |_| Some(turned(0.1))), empty);
    }

    #[test]
    fn a_laser_turning_over_a_wall_sees_it_from_the_stamp() {
        // Beam i is measured with the laser turned 0.3 deg * i, so along
        // 30 + 1.3 i deg from the stamp's frame: 2 / sin of that. Seen from
        // the stamp, every bearing of the sweep the turned beams reach is
        // the wall along it (the points lie on the wall, so between two of
        // them the wall is exact).
        let turn = |i: usize| 0.3 * DEG * i as f64;
        let scan = sweep(40, 30.0, |i| wall((30.0 + i as f64) * DEG + turn(i)));
        let out = deskewed_scan(&scan, |i| Some(turned(turn(i))));
        for k in 0..40 {
            let want = wall(scan.beam_angle(k));
            assert!(
                (out.ranges[k] as f64 - want).abs() < 1e-5,
                "beam {k}: {} against {want}",
                out.ranges[k]
            );
        }
    }

    #[test]
    fn each_bearing_keeps_the_direction_its_beam_was_measured_along() {
        // Beam i turned 0.3 deg * i: measured along 30 + 1.3 i deg. Each
        // bearing of the new sweep takes the intensity of one of them, and
        // its heading is that beam's: a multiple of 1.3 deg from 30, within
        // 0.65 deg (half the turned beams' spacing) of the bearing.
        let turn = |i: usize| 0.3 * DEG * i as f64;
        let scan = sweep(40, 30.0, |i| wall((30.0 + i as f64) * DEG + turn(i)));
        let out = deskewed_scan(&scan, |i| Some(turned(turn(i))));
        assert_eq!(out.headings.len(), 40);
        for k in (0..40).filter(|&k| out.is_return(k)) {
            let heading = out.headings[k] as f64 / DEG;
            let beam = out.intensities[k] as f64; // the beam's index (see `sweep`)
            assert!(
                (heading - (30.0 + 1.3 * beam)).abs() < 1e-4,
                "bearing {k}: heading {heading} deg from beam {beam}"
            );
            assert!((heading - scan.beam_angle(k) / DEG).abs() <= 0.65 + 1e-4);
        }
        // A laser that only drove keeps every beam's direction: the heading
        // of the beam each bearing took, whatever bearing it now lies at.
        let drove = deskewed_scan(&scan, |i| {
            Some(Pose2 {
                x: 0.01 * i as f64,
                y: 0.0,
                yaw: 0.0,
            })
        });
        for k in (0..40).filter(|&k| drove.is_return(k)) {
            let beam = drove.intensities[k] as usize;
            assert_eq!(drove.headings[k], scan.beam_angle(beam) as f32);
        }
        // A sweep that did not move has none: each return along its bearing.
        assert!(deskewed_scan(&scan, |_| None).headings.is_empty());
    }

    #[test]
    fn a_laser_driving_at_a_wall_sees_it_from_the_stamp() {
        // Beam i is measured 1 cm * i nearer the wall y = 2: (2 - 0.01 i) /
        // sin of its bearing. From the stamp each bearing sees 2 / sin; the
        // first bearings (30 deg and up) are reached, the last ones may lie
        // past the moved beams' reach.
        let scan = sweep(40, 30.0, |i| {
            (2.0 - 0.01 * i as f64) / ((30.0 + i as f64) * DEG).sin()
        });
        let moved = |i: usize| {
            Some(Pose2 {
                x: 0.0,
                y: 0.01 * i as f64,
                yaw: 0.0,
            })
        };
        let out = deskewed_scan(&scan, moved);
        let mut reached = 0;
        for k in 0..40 {
            if out.is_return(k) {
                let want = wall(scan.beam_angle(k));
                assert!((out.ranges[k] as f64 - want).abs() < 1e-5, "beam {k}");
                reached += 1;
            }
        }
        // By hand: beam 39's point, (2 - 0.39) cot 69 deg = 0.618 m along x
        // at y = 2 from the stamp, lies at 72.8 deg: every bearing is reached.
        assert_eq!(reached, 40);
    }

    #[test]
    fn the_nearer_surface_takes_what_no_beam_measured() {
        // Far returns at 5 m then near ones at 1 m; each beam turned so it
        // lies at the fractional index `slots[i]` (a turn of (slot - i) beams
        // keeps the range and moves the bearing).
        let deskew = |slots: [f64; 4], ranges: [f64; 4]| {
            let scan = sweep(4, 0.0, |i| ranges[i]);
            deskewed_scan(&scan, |i| Some(turned((slots[i] - i as f64) * DEG)))
        };
        // Bearing 2 lies 0.1 beam after the far beam 1 and 0.75 before the
        // near beam 2: nobody measured it, and the near surface takes it
        // (counted 0.9 beam nearer; at 0.5 the far beam would), going on
        // along the line through beams 3 and 2 (1 m along 3.75 and 2.75
        // deg): its normal at 3.25 deg, cos 0.5 deg from the laser, so along
        // 2 deg it lies cos 0.5 deg / cos 1.25 deg away.
        let near = (0.5 * DEG).cos() / (1.25 * DEG).cos();
        let out = deskew([0.0, 1.9, 2.75, 3.75], [5.0, 5.0, 1.0, 1.0]);
        assert!(
            (out.ranges[2] as f64 - near).abs() < 1e-6,
            "{:?}",
            out.ranges
        );
        assert_eq!(out.intensities[2], 2.0);
        // Within a twentieth of a beam (0.01 here), the far beam keeps it.
        let out = deskew([0.0, 1.99, 2.99, 3.99], [5.0, 5.0, 1.0, 1.0]);
        assert_eq!((out.ranges[2], out.intensities[2]), (5.0, 1.0));
        // A beam that returned nothing is the farthest of all.
        let out = deskew([0.0, 1.9, 2.75, 3.75], [5.0, f64::INFINITY, 1.0, 1.0]);
        assert!((out.ranges[2] as f64 - near).abs() < 1e-6);
        // Without a neighbour on its surface, the near return's own range.
        let out = deskew([0.0, 1.9, 2.75, 3.75], [5.0, 5.0, 1.0, 3.0]);
        assert_eq!((out.ranges[2], out.intensities[2]), (1.0, 2.0));
        // Bearing 0: beam 0 lies on it. Nothing reaches past beam 3.
        assert_eq!(out.ranges[0], 5.0);
    }

    #[test]
    fn the_near_surface_goes_on_along_its_own_line() {
        // The wall y = 2, then a far return at 8 m; beam 2 measured with the
        // laser turned 0.7 deg back, so it saw the wall along 61.3 deg
        // (index 1.3). Bearing 2 lies between it and beam 3, nearer the
        // wall, so the wall goes on there along the line through beams 1
        // and 2: the wall itself, 2 / sin 62 deg.
        let back = -0.7 * DEG;
        let scan = sweep(4, 60.0, |i| match i {
            3 => 8.0,
            2 => wall(62.0 * DEG + back),
            _ => wall((60.0 + i as f64) * DEG),
        });
        let out = deskewed_scan(&scan, |i| (i == 2).then(|| turned(back)));
        assert!(
            (out.ranges[2] as f64 - wall(62.0 * DEG)).abs() < 1e-5,
            "{:?}",
            out.ranges
        );
        assert_eq!(out.intensities[2], 2.0);
        // Bearing 1 lies between beam 1 and beam 2 on the wall.
        assert!((out.ranges[1] as f64 - wall(61.0 * DEG)).abs() < 1e-5);
        assert_eq!(out.ranges[3], 8.0);
    }

    #[test]
    fn a_full_turn_wraps_and_an_edge_loses_what_left_it() {
        // A round room of radius 3 about the laser, the laser turned 1.7
        // beams for every beam: each return keeps its range and every
        // bearing is reached again, 0 and 1 by the last beams of the turn.
        let round = sweep(360, -180.0, |_| 3.0);
        let out = deskewed_scan(&round, |_| Some(turned(1.7 * DEG)));
        for k in 0..360 {
            // Between two points of the circle: at most its sagitta off,
            // 3 (1 - cos 0.5 deg) = 0.11 mm.
            assert!(
                (out.ranges[k] - 3.0).abs() < 2e-4,
                "beam {k}: {}",
                out.ranges[k]
            );
        }
        // Bearing 0 (360) lies from beam 358 (at 359.7) to beam 359: the
        // nearer beam's intensity.
        assert_eq!((out.intensities[0], out.intensities[1]), (358.0, 359.0));
        // The same half turn is no turn round: its first bearings are left
        // with no return (nothing was measured there), with intensity 0.
        let half = sweep(180, 0.0, |_| 3.0);
        let out = deskewed_scan(&half, |_| Some(turned(1.7 * DEG)));
        assert!(out.ranges[0].is_infinite() && out.intensities[0] == 0.0);
        assert!(out.ranges[1].is_infinite());
        assert!((out.ranges[2] - 3.0).abs() < 2e-4);
        // An intensity follows its beam: bearing 10 lies from beam 8 (at
        // 9.7) to beam 9, nearer beam 8.
        assert_eq!(out.intensities[10], 8.0);
        // The limits and times are the scan's.
        assert_eq!(
            (out.range_min, out.range_max),
            (half.range_min, half.range_max)
        );
    }
}
