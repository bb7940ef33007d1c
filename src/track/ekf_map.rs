//! Yang & Wang 2008, Sec. IV: the map of tracked mirrors. Each observation is
//! placed in the map frame (Eq. 10-11), associated with the track it gates
//! best with (Mahalanobis distance under the chi-square bound, 2 dof, and an
//! extent that overlaps or nearly meets the track's) and used to update it,
//! or starts a new track. Tracks that stay unconfirmed, or whose innovations
//! stop being consistent with their covariance (they diverge, Fig. 7), are
//! dropped.

use nalgebra::{Matrix3, Vector3};

use super::corner::MIN_CORNER_DEG;
use super::ekf::{EndBeams, MirrorTrack, align, innovation_about, mahalanobis2, update_about};
use super::map_frame::{MapLine, to_map};
use super::params::TrackParams;
use crate::detect::{Evidence, LineObservation};
use crate::geom::{Point2, Pose2};

/// What became of an observation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackOutcome {
    /// It updated this track.
    Updated(usize),
    /// It started this track.
    New(usize),
}

/// Why a track was dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DropReason {
    /// Unseen for `max_unseen_frames` before it was confirmed.
    Unconfirmed,
    /// Its mean NIS rose above `max_mean_nis`.
    Diverged,
    /// It was merged into another track.
    Merged(usize),
    /// Most of its observations were made through this confirmed mirror.
    BehindMirror(usize),
}

/// The tracked mirrors.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EkfMirrorMap {
    /// Live tracks in creation order.
    pub tracks: Vec<MirrorTrack>,
    /// Dropped tracks with the frame and reason.
    pub dropped: Vec<(MirrorTrack, usize, DropReason)>,
    next_id: usize,
}

/// The pose covariance (x, y, theta) the parameters give.
pub fn pose_covariance(params: &TrackParams) -> Matrix3<f64> {
    let sxy = params.pose_sigma_xy_m.powi(2);
    let st = params.pose_sigma_theta_deg.to_radians().powi(2);
    Matrix3::from_diagonal(&Vector3::new(sxy, sxy, st))
}

/// How far apart two extents along one line are (0 when they overlap).
fn extent_gap(a: (f64, f64), b: (f64, f64)) -> f64 {
    (b.0 - a.1).max(a.0 - b.1).max(0.0)
}

fn extent_on(track: &MirrorTrack, ends: [Point2; 2]) -> (f64, f64) {
    let l = track.state.line();
    let (a, b) = (l.along(ends[0]), l.along(ends[1]));
    (a.min(b), a.max(b))
}

/// How far beyond a track's line a point must lie for the track to hide it
/// ([`EkfMirrorMap::clip_behind_confirmed`]), metres: more than its line's
/// noise, so a mirror's own end at the corner is not cut.
pub const HIDDEN_MARGIN_M: f64 = 0.02;

/// The part of `ends` from `u0` to `u1` along it (`ends[0] + u (ends[1] - ends[0])`),
/// each end kept as it is where its `u` is 0 or 1.
fn between(ends: [Point2; 2], u0: f64, u1: f64) -> [Point2; 2] {
    let at = |u: f64| {
        [
            ends[0][0] + u * (ends[1][0] - ends[0][0]),
            ends[0][1] + u * (ends[1][1] - ends[0][1]),
        ]
    };
    [
        if u0 > 0.0 { at(u0) } else { ends[0] },
        if u1 < 1.0 { at(u1) } else { ends[1] },
    ]
}

/// Where `other`'s segment (within [`MEET_MARGIN_M`] of its extent) meets
/// `track`'s extent more than [`HIDDEN_MARGIN_M`] inside its ends, as a
/// position along `track`'s line; `None` for lines within
/// [`MIN_CORNER_DEG`] of parallel.
fn meets_inside(track: &MirrorTrack, other: &MirrorTrack) -> Option<f64> {
    let (l, m) = (track.state.line(), other.state.line());
    let t = l.tangent();
    let rate = m.normal[0] * t[0] + m.normal[1] * t[1];
    if rate.abs() < MIN_CORNER_DEG.to_radians().sin() {
        return None;
    }
    let s = -m.distance(l.point_at(0.0)) / rate;
    let (lo, hi) = track.extent();
    let (olo, ohi) = other.extent();
    let on_other = m.along(l.point_at(s));
    (s > lo + HIDDEN_MARGIN_M
        && s < hi - HIDDEN_MARGIN_M
        && on_other >= olo - MEET_MARGIN_M
        && on_other <= ohi + MEET_MARGIN_M)
        .then_some(s)
}

/// How far past its seen extent another mirror's segment may meet a mirror
/// and still cut it ([`EkfMirrorMap::cut_where_mirrors_cross`]), metres.
pub const MEET_MARGIN_M: f64 = 0.05;

/// The part `(u0, u1)` of the segment `ends[0] + u (ends[1] - ends[0])`,
/// `u` in `[0, 1]`, that `track` hides from `o`: inside the wedge its
/// extent spans seen from `o`, and more than [`HIDDEN_MARGIN_M`] beyond its
/// line. Each condition is linear in `u`, so the part is one interval.
fn hidden_interval(o: Point2, ends: [Point2; 2], track: &MirrorTrack) -> Option<(f64, f64)> {
    let l = track.state.line();
    // A line near the segment's own direction is its own mirror's, or one
    // that hides all of it or none (facing mirrors): not a corner's.
    let d = [ends[1][0] - ends[0][0], ends[1][1] - ends[0][1]];
    let len = d[0].hypot(d[1]);
    let t = l.tangent();
    let across = (d[0] * t[1] - d[1] * t[0]).abs();
    if len.is_nan() || len == 0.0 || across < MIN_CORNER_DEG.to_radians().sin() * len {
        return None;
    }
    let side = l.distance(o).signum();
    let rel = |p: Point2| [p[0] - o[0], p[1] - o[1]];
    let cross = |a: Point2, b: Point2| a[0] * b[1] - a[1] * b[0];
    let (mut a, mut b) = (rel(track.ends[0]), rel(track.ends[1]));
    if cross(a, b) < 0.0 {
        std::mem::swap(&mut a, &mut b);
    }
    let (e0, e1) = (rel(ends[0]), rel(ends[1]));
    // f(u) = f0 + u (f1 - f0) >= 0 for each condition, written at u = 0 and u = 1.
    let conditions = [
        (cross(a, e0), cross(a, e1)),
        (cross(e0, b), cross(e1, b)),
        (
            -side * l.distance(ends[0]) - HIDDEN_MARGIN_M,
            -side * l.distance(ends[1]) - HIDDEN_MARGIN_M,
        ),
    ];
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for (f0, f1) in conditions {
        let slope = f1 - f0;
        if slope == 0.0 {
            if f0 < 0.0 {
                return None;
            }
        } else if slope > 0.0 {
            lo = lo.max(-f0 / slope);
        } else {
            hi = hi.min(-f0 / slope);
        }
    }
    (lo < hi && !side.is_nan() && side != 0.0).then_some((lo, hi))
}

impl EkfMirrorMap {
    /// The track with id `id`, live or dropped.
    pub fn find(&self, id: usize) -> Option<&MirrorTrack> {
        self.tracks
            .iter()
            .chain(self.dropped.iter().map(|(t, _, _)| t))
            .find(|t| t.id == id)
    }

    /// The live track `obs` gates with best: (index, NIS).
    ///
    /// A mirror reflects only on its face, so a reflection seen from `laser`
    /// (`evidence` Intensity or Gap) never joins a track whose reflections were
    /// seen from the other side of its line: the two are different mirrors,
    /// such as the front and back of a 40 cm mirror box, whose lines gate with
    /// each other under sigma_rho 0.2 m. Head-on returns (glass is seen from
    /// both sides) join either way.
    fn associate(
        &self,
        z: &MapLine,
        ends: [Point2; 2],
        seen: (Point2, Evidence),
        params: &TrackParams,
    ) -> Option<usize> {
        let (laser, evidence) = seen;
        self.tracks
            .iter()
            .enumerate()
            .filter(|(_, t)| {
                evidence == Evidence::HeadOn || !t.reflects() || t.side_of(laser) == t.seen_from
            })
            .filter_map(|(k, t)| {
                let (nu, s) = innovation_about(&t.state, z, t.centre());
                let d2 = mahalanobis2(&nu, &s);
                let near = extent_gap(t.extent(), extent_on(t, ends)) <= params.max_end_gap_m;
                (d2 <= params.gate_chi2 && near).then_some((k, d2))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(k, _)| k)
    }

    /// Adds `obs` (laser frame) seen from `laser` at `frame`.
    pub fn add(
        &mut self,
        obs: &LineObservation,
        laser: &Pose2,
        frame: usize,
        params: &TrackParams,
    ) -> TrackOutcome {
        let z = to_map(obs, laser, &pose_covariance(params));
        let ends = obs.ends.map(|p| laser.transform_point(p));
        match self.associate(&z, ends, ([laser.x, laser.y], obs.evidence), params) {
            Some(k) => {
                let rays = obs.end_beams.map(|b| EndBeams {
                    laser: *laser,
                    bearings: b.bearings,
                    edges: b.edges.map(|p| laser.transform_point(p)),
                });
                self.tracks[k].observe(frame, &z, ends, rays, obs.evidence);
                self.tracks[k].sightings.push(([laser.x, laser.y], ends));
                let id = self.tracks[k].id;
                self.absorb_into(k, frame, params);
                TrackOutcome::Updated(id)
            }
            None => {
                let id = self.next_id;
                self.next_id += 1;
                self.tracks
                    .push(MirrorTrack::new(id, frame, z, ends, obs.evidence));
                if let Some(t) = self.tracks.last_mut() {
                    t.seen_from = t.state.line().distance([laser.x, laser.y]).signum();
                    t.sightings.push(([laser.x, laser.y], ends));
                }
                TrackOutcome::New(id)
            }
        }
    }

    /// Tracks that now gate with track `k` and overlap it are one mirror seen in
    /// parts: fused into `k` (state updated by theirs, extents joined, histories merged).
    fn absorb_into(&mut self, k: usize, frame: usize, params: &TrackParams) {
        let mut j = 0;
        while j < self.tracks.len() {
            if j == k || self.tracks.len() <= k {
                j += 1;
                continue;
            }
            let (a, b) = (&self.tracks[k], &self.tracks[j]);
            let (nu, s) = innovation_about(&a.state, &b.state, a.centre());
            let overlaps = extent_gap(a.extent(), extent_on(a, b.ends)) <= 0.0;
            let other_face = a.reflects() && b.reflects() && !a.same_face(b);
            if mahalanobis2(&nu, &s) > params.gate_chi2 || !overlaps || other_face {
                j += 1;
                continue;
            }
            let other = self.tracks.remove(j);
            let k = if j < k { k - 1 } else { k };
            let target = &mut self.tracks[k];
            let centre = target.centre();
            let (state, _) =
                update_about(&target.state, &align(&target.state, &other.state), centre);
            target.ends = super::ekf::grow_ends(&state, target.ends, other.ends);
            target.state = state;
            target.absorb_history(&other);
            target
                .crossing_votes
                .extend(other.crossing_votes.iter().copied());
            target.opaque_frames += other.opaque_frames;
            target.sonar = (
                target.sonar.0 + other.sonar.0,
                target.sonar.1 + other.sonar.1,
            );
            let into = target.id;
            self.dropped.push((other, frame, DropReason::Merged(into)));
            return self.absorb_into(k, frame, params);
        }
    }

    /// End of `frame`: drops tentative tracks unseen for too long and diverged tracks.
    pub fn end_frame(&mut self, frame: usize, min_observations: usize, params: &TrackParams) {
        let mut k = 0;
        while k < self.tracks.len() {
            let t = &self.tracks[k];
            let reason = if t.observations() < min_observations
                && frame.saturating_sub(t.frames().1) >= params.max_unseen_frames
            {
                Some(DropReason::Unconfirmed)
            } else if t.mean_nis(params.nis_window) > params.max_mean_nis {
                Some(DropReason::Diverged)
            } else {
                None
            };
            match reason {
                Some(r) => {
                    let t = self.tracks.remove(k);
                    self.dropped.push((t, frame, r));
                }
                None => k += 1,
            }
        }
    }

    /// The confirmed track (at least `min_observations`) that hides the middle of
    /// `ends` (map frame) from `laser`: the ray to it crosses that track's
    /// segment more than 5 cm before. Whatever is seen behind a mirror is a
    /// reflection, so a line observed there is a phantom's, not a mirror's.
    pub fn behind_confirmed(
        &self,
        laser: &Pose2,
        ends: [Point2; 2],
        min_observations: usize,
    ) -> Option<usize> {
        self.hidden_by(laser, ends, min_observations, None)
    }

    /// [`EkfMirrorMap::behind_confirmed`] leaving out the track `except` (a
    /// track does not hide itself).
    fn hidden_by(
        &self,
        laser: &Pose2,
        ends: [Point2; 2],
        min_observations: usize,
        except: Option<usize>,
    ) -> Option<usize> {
        let o = [laser.x, laser.y];
        let mid = [
            (ends[0][0] + ends[1][0]) / 2.0,
            (ends[0][1] + ends[1][1]) / 2.0,
        ];
        self.confirmed(min_observations)
            .filter(|t| Some(t.id) != except)
            .find(|t| {
                let l = t.state.line();
                let Some(f) = l.crossing(o, mid) else {
                    return false;
                };
                let at = [o[0] + f * (mid[0] - o[0]), o[1] + f * (mid[1] - o[1])];
                let (lo, hi) = t.extent();
                let s = l.along(at);
                let before = (1.0 - f) * (mid[0] - o[0]).hypot(mid[1] - o[1]);
                s >= lo && s <= hi && before > 0.05
            })
            .map(|t| t.id)
    }

    /// `ends` (map frame) with the part at either end that a confirmed track
    /// (at least `min_observations`) hides from `laser` cut off: where the ray
    /// from the laser crosses that track's segment and goes on more than
    /// [`HIDDEN_MARGIN_M`] beyond its line. What lies there is seen only in
    /// that mirror, so no mirror is seen there directly: where two mirrors
    /// meet at an obtuse corner, Zhu's reflection points run on past it
    /// (phantoms in one mirror that pair, within Eq. 6's 2-degree tolerance,
    /// with real points about the other's line). A hidden middle is
    /// [`EkfMirrorMap::behind_confirmed`]'s; `ends` are then returned as they are.
    pub fn clip_behind_confirmed(
        &self,
        laser: &Pose2,
        ends: [Point2; 2],
        min_observations: usize,
    ) -> [Point2; 2] {
        let o = [laser.x, laser.y];
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for t in self.confirmed(min_observations) {
            let Some((a, b)) = hidden_interval(o, ends, t) else {
                continue;
            };
            // Only a hidden end is cut: from there on the segment is behind the track.
            if a <= lo && b > lo {
                lo = b;
            } else if b >= hi && a < hi {
                hi = a;
            }
        }
        if lo >= hi {
            return ends;
        }
        between(ends, lo, hi)
    }

    /// Cuts each confirmed mirror where the segment of another confirmed
    /// mirror meets its extent, on each side of that point as far as its
    /// sightings ([`MirrorTrack::sightings`]), each cut where the other
    /// hides it from the laser ([`EkfMirrorMap::clip_behind_confirmed`]'s
    /// rule), reach. A lift's back mirror is seen on past its corners in its
    /// side mirrors' images of it (pairs of a phantom and a phantom seen
    /// twice, symmetric about its line), long before the side mirrors are
    /// known; once they are, what was seen of it only through them goes.
    /// Only cuts: a mirror seen past the other's end directly keeps that part.
    pub fn cut_where_mirrors_cross(&mut self, min_observations: usize) {
        let mirrors: Vec<usize> = (0..self.tracks.len())
            .filter(|&k| {
                let t = &self.tracks[k];
                t.observations() >= min_observations && t.reflects()
            })
            .collect();
        let mut cuts: Vec<(usize, (f64, f64))> = Vec::new();
        for &a in &mirrors {
            let track = &self.tracks[a];
            let l = track.state.line();
            let (mut lo, mut hi) = track.extent();
            for &b in mirrors.iter().filter(|&&b| b != a) {
                let other = &self.tracks[b];
                let Some(s) = meets_inside(track, other) else {
                    continue;
                };
                // How far each way past the meeting point a sighting saw it, not hidden by `other`.
                let mut reach = [0.0f64, 0.0f64];
                for (o, ends) in &track.sightings {
                    let seen = match hidden_interval(*o, *ends, other) {
                        Some((u0, u1)) if u0 <= 0.0 && u1 >= 1.0 => continue,
                        Some((u0, u1)) if u0 <= 0.0 => between(*ends, u1, 1.0),
                        Some((u0, u1)) if u1 >= 1.0 => between(*ends, 0.0, u0),
                        // Seen whole, or on both sides of what `other` hides.
                        _ => *ends,
                    };
                    for e in seen {
                        let d = l.along(e) - s;
                        reach[0] = reach[0].max(-d);
                        reach[1] = reach[1].max(d);
                    }
                }
                lo = lo.max(s - reach[0]);
                hi = hi.min(s + reach[1]);
            }
            if (lo, hi) != track.extent() && lo < hi {
                cuts.push((a, (lo, hi)));
            }
        }
        for (a, (lo, hi)) in cuts {
            let t = &mut self.tracks[a];
            let l = t.state.line();
            t.ends = [l.point_at(lo), l.point_at(hi)];
        }
    }

    /// Drops the tracks most of whose observations, from the laser poses
    /// `laser_at(frame)`, were made through another confirmed mirror (as the
    /// mirrors are known at the end): lines seen there are phantoms' lines.
    pub fn drop_hidden(
        &mut self,
        laser_at: &dyn Fn(usize) -> Option<Pose2>,
        frame: usize,
        min_observations: usize,
    ) {
        let mut hidden = Vec::new();
        for t in &self.tracks {
            let mut by: Option<usize> = None;
            let through = t
                .history
                .iter()
                .filter(|s| {
                    let hit = laser_at(s.frame)
                        .and_then(|l| self.hidden_by(&l, t.ends, min_observations, Some(t.id)));
                    by = by.or(hit);
                    hit.is_some()
                })
                .count();
            if let Some(id) = by
                && 2 * through > t.history.len()
            {
                hidden.push((t.id, id));
            }
        }
        for (id, by) in hidden {
            if let Some(k) = self.tracks.iter().position(|t| t.id == id) {
                let t = self.tracks.remove(k);
                self.dropped.push((t, frame, DropReason::BehindMirror(by)));
            }
        }
    }

    /// Tracks with at least `min_observations` observations.
    pub fn confirmed(&self, min_observations: usize) -> impl Iterator<Item = &MirrorTrack> {
        self.tracks
            .iter()
            .filter(move |t| t.observations() >= min_observations)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::{Evidence, Line2};

    /// A mirror on the wall x = 3 (laser frame, laser at the origin facing +x)
    /// from y0 to y1.
    fn seen(rho: f64, y0: f64, y1: f64) -> LineObservation {
        let line = Line2 {
            normal: [1.0, 0.0],
            offset: rho,
        };
        LineObservation::new(
            &line,
            [[rho, y0], [rho, y1]],
            [[0.0009, 0.0], [0.0, 0.0025]],
            Evidence::Gap,
        )
    }

    #[test]
    fn repeated_views_update_one_track_and_a_far_line_starts_another() {
        let p = TrackParams::default();
        let mut map = EkfMirrorMap::default();
        let laser = Pose2::new(1.0, 0.0, 0.0);
        assert_eq!(
            map.add(&seen(3.0, -0.2, 0.2), &laser, 0, &p),
            TrackOutcome::New(0)
        );
        assert_eq!(
            map.add(&seen(3.02, -0.4, 0.1), &laser, 1, &p),
            TrackOutcome::Updated(0)
        );
        // Seen from 0.5 m further on, the same mirror is 2.5 m ahead.
        let nearer = Pose2::new(1.5, 0.0, 0.0);
        assert_eq!(
            map.add(&seen(2.49, 0.0, 0.5), &nearer, 2, &p),
            TrackOutcome::Updated(0)
        );
        let t = &map.tracks[0];
        assert!((t.state.rho - 4.0).abs() < 0.03, "{:?}", t.state);
        // Eq. 12: the extent grew to -0.4 .. 0.5.
        let (lo, hi) = t.extent();
        assert!(
            (lo + 0.4).abs() < 0.01 && (hi - 0.5).abs() < 0.01,
            "{lo} {hi}"
        );
        // 1 m behind is another mirror (NIS 1 / (2 * 0.0025) = 200 > 9.21).
        assert_eq!(
            map.add(&seen(4.0, -0.2, 0.2), &laser, 3, &p),
            TrackOutcome::New(1)
        );
        // On the same line but 2 m along: another mirror on the same wall.
        assert_eq!(
            map.add(&seen(3.0, 2.0, 2.5), &laser, 3, &p),
            TrackOutcome::New(2)
        );
        assert_eq!(map.confirmed(3).count(), 1);
    }

    /// The mirror from `a` to `b` (map frame) as `laser` (turned 0) observes it.
    fn seen_from(laser: &Pose2, a: Point2, b: Point2) -> LineObservation {
        let rel = |p: Point2| [p[0] - laser.x, p[1] - laser.y];
        let (a, b) = (rel(a), rel(b));
        let line = Line2::through_points(a, b)
            .unwrap()
            .facing_away_from_origin();
        LineObservation::new(&line, [a, b], [[0.0009, 0.0], [0.0, 0.0025]], Evidence::Gap)
    }

    /// A lift: its back mirror on y = 2, seen on past the corner (1, 2) to
    /// x = 1.6 from the origin, where the side mirror x = 1 (y from 0.5 to 2,
    /// its face toward the origin) hides it: from the origin the side mirror's
    /// extent spans the back line from x = 1 (the ray through (1, 2)) to x = 4
    /// (through (1, 0.5)), and a point 2 cm beyond the side mirror's line is
    /// hidden, so the back mirror keeps up to x = 1.02.
    fn lift(also_seen_directly: bool) -> EkfMirrorMap {
        let p = TrackParams::default();
        let mut map = EkfMirrorMap::default();
        let origin = Pose2::new(0.0, 0.0, 0.0);
        for f in 0..3 {
            map.add(&seen_from(&origin, [-1.0, 2.0], [1.6, 2.0]), &origin, f, &p);
        }
        if also_seen_directly {
            // From (3, 0) the back line's x = 1.2 .. 1.6 is in plain view.
            let right = Pose2::new(3.0, 0.0, 0.0);
            map.add(&seen_from(&right, [1.2, 2.0], [1.6, 2.0]), &right, 3, &p);
        }
        let side = Pose2::new(0.0, 1.0, 0.0);
        for f in 4..7 {
            map.add(&seen_from(&side, [1.0, 0.5], [1.0, 2.0]), &side, f, &p);
        }
        assert_eq!(map.confirmed(3).count(), 2);
        map
    }

    #[test]
    fn a_mirror_seen_on_only_through_another_is_cut_where_they_meet() {
        let mut map = lift(false);
        map.cut_where_mirrors_cross(3);
        let back = &map.tracks[0];
        let (lo, hi) = (
            back.ends[0][0].min(back.ends[1][0]),
            back.ends[0][0].max(back.ends[1][0]),
        );
        assert!(
            (lo + 1.0).abs() < 1e-6 && (hi - 1.02).abs() < 1e-6,
            "{:?}",
            back.ends
        );
        // The side mirror meets the back line at its end: not cut.
        let side = &map.tracks[1];
        assert!((side.length() - 1.5).abs() < 1e-6, "{:?}", side.ends);
        // Seen there directly too (from (3, 0)), the back mirror keeps it.
        let mut map = lift(true);
        map.cut_where_mirrors_cross(3);
        let back = &map.tracks[0];
        let hi = back.ends[0][0].max(back.ends[1][0]);
        assert!((hi - 1.6).abs() < 1e-6, "{:?}", back.ends);
        // Unconfirmed, the side mirror cuts nothing.
        let mut map = lift(false);
        map.cut_where_mirrors_cross(4);
        let hi = map.tracks[0].ends[0][0].max(map.tracks[0].ends[1][0]);
        assert!((hi - 1.6).abs() < 1e-6, "{:?}", map.tracks[0].ends);
    }

    #[test]
    fn a_pillars_face_run_past_its_corner_is_not_hidden_by_the_next_face() {
        // Faces y = 0 (seen from below, 3 cm past the corner (1, 0)) and x = 1
        // (seen from the right). From (0.5, -2) the first face's part past x = 1
        // lies outside the wedge the second face spans: nothing is hidden.
        let p = TrackParams::default();
        let mut map = EkfMirrorMap::default();
        let below = Pose2::new(0.5, -2.0, 0.0);
        let right = Pose2::new(3.0, 0.5, 0.0);
        for f in 0..3 {
            map.add(&seen_from(&below, [0.0, 0.0], [1.03, 0.0]), &below, f, &p);
            map.add(&seen_from(&right, [1.0, 0.0], [1.0, 1.0]), &right, f, &p);
        }
        let before: Vec<_> = map.tracks.iter().map(|t| t.ends).collect();
        map.cut_where_mirrors_cross(3);
        let after: Vec<_> = map.tracks.iter().map(|t| t.ends).collect();
        assert_eq!(before, after);
    }

    /// A map holding one track confirmed after 3 observations from the
    /// origin: the mirror x = 3, y from -0.5 to 0.5.
    fn confirmed_at_x3() -> (EkfMirrorMap, Pose2) {
        let p = TrackParams::default();
        let mut map = EkfMirrorMap::default();
        let laser = Pose2::new(0.0, 0.0, 0.0);
        for f in 0..3 {
            map.add(&seen(3.0, -0.5, 0.5), &laser, f, &p);
        }
        (map, laser)
    }

    #[test]
    fn the_end_of_a_line_seen_through_a_confirmed_mirror_is_cut_off() {
        let (map, laser) = confirmed_at_x3();
        // A mirror meeting x = 3 at (3, 0.5), at 135 degrees (on x + y = 3.5),
        // seen on past the corner to (3.2, 0.3): S(u) = (2, 1.5) + u (1.2, -1.2)
        // is inside the wedge of x = 3's extent (y <= x / 6) from u = 5 / 6, and
        // 2 cm beyond its line (x > 3.02) from u = 0.85: cut there, at (3.02, 0.48).
        let past = [[2.0, 1.5], [3.2, 0.3]];
        let cut = map.clip_behind_confirmed(&laser, past, 3);
        assert_eq!(cut[0], [2.0, 1.5]);
        let d = (cut[1][0] - 3.02).hypot(cut[1][1] - 0.48);
        assert!(d < 1e-12, "{cut:?}");
        // Either way round.
        let cut = map.clip_behind_confirmed(&laser, [past[1], past[0]], 3);
        assert!(
            (cut[0][0] - 3.02).hypot(cut[0][1] - 0.48) < 1e-12,
            "{cut:?}"
        );
        // Not by an unconfirmed track; not when it stops at the corner.
        assert_eq!(map.clip_behind_confirmed(&laser, past, 4), past);
        let at_corner = [[2.0, 1.5], [3.0, 0.5]];
        assert_eq!(map.clip_behind_confirmed(&laser, at_corner, 3), at_corner);
        // The track's own line seen 3 cm further (a noisy view of the same
        // mirror) is not hidden by it, nor is a segment whose middle alone is.
        let own = [[3.03, -0.4], [3.03, 0.4]];
        assert_eq!(map.clip_behind_confirmed(&laser, own, 3), own);
        let middle = [[4.0, -2.0], [4.5, 2.0]];
        assert_eq!(map.clip_behind_confirmed(&laser, middle, 3), middle);
    }

    #[test]
    fn a_line_seen_through_a_confirmed_mirror_is_behind_it() {
        let (map, laser) = confirmed_at_x3();
        // 1 m behind the mirror, straight ahead: hidden by it.
        assert_eq!(
            map.behind_confirmed(&laser, [[4.0, -0.2], [4.0, 0.2]], 3),
            Some(0)
        );
        // Beside it, or in front of it: not hidden; nor by an unconfirmed track.
        assert_eq!(
            map.behind_confirmed(&laser, [[4.0, 2.0], [4.0, 2.5]], 3),
            None
        );
        assert_eq!(
            map.behind_confirmed(&laser, [[2.0, -0.2], [2.0, 0.2]], 3),
            None
        );
        assert_eq!(
            map.behind_confirmed(&laser, [[4.0, -0.2], [4.0, 0.2]], 4),
            None
        );
    }

    #[test]
    fn unconfirmed_tracks_are_dropped_after_max_unseen_frames() {
        let p = TrackParams::default();
        let mut map = EkfMirrorMap::default();
        let laser = Pose2::new(0.0, 0.0, 0.0);
        map.add(&seen(3.0, -0.2, 0.2), &laser, 10, &p);
        map.end_frame(10 + p.max_unseen_frames - 1, 3, &p);
        assert_eq!(map.tracks.len(), 1);
        map.end_frame(10 + p.max_unseen_frames, 3, &p);
        assert!(map.tracks.is_empty());
        assert_eq!(map.dropped[0].2, DropReason::Unconfirmed);
    }

    #[test]
    fn a_track_whose_observations_scatter_beyond_their_covariance_diverges() {
        let p = TrackParams {
            gate_chi2: 1e6,
            ..Default::default()
        };
        let mut map = EkfMirrorMap::default();
        let laser = Pose2::new(0.0, 0.0, 0.0);
        // Offsets jumping by 0.3 m with a stated sigma of 0.05 m.
        for (f, rho) in [3.0, 3.3, 2.9, 3.3, 2.8, 3.3].into_iter().enumerate() {
            map.add(&seen(rho, -0.2, 0.2), &laser, f, &p);
            map.end_frame(f, 3, &p);
        }
        assert!(map.tracks.is_empty());
        assert_eq!(map.dropped[0].2, DropReason::Diverged);
        // Consistent observations do not.
        let mut ok = EkfMirrorMap::default();
        for (f, rho) in [3.0, 3.03, 2.98, 3.01, 2.99, 3.02].into_iter().enumerate() {
            ok.add(&seen(rho, -0.2, 0.2), &laser, f, &p);
            ok.end_frame(f, 3, &p);
        }
        assert_eq!(ok.tracks.len(), 1);
    }

    #[test]
    fn two_parts_of_one_mirror_merge_once_an_observation_bridges_them() {
        let p = TrackParams::default();
        let mut map = EkfMirrorMap::default();
        let laser = Pose2::new(0.0, 0.0, 0.0);
        map.add(&seen(3.0, -1.0, -0.5), &laser, 0, &p);
        map.add(&seen(3.0, 0.5, 1.0), &laser, 0, &p);
        assert_eq!(map.tracks.len(), 2);
        map.add(&seen(3.0, -0.6, 0.6), &laser, 1, &p);
        assert_eq!(map.tracks.len(), 1);
        assert_eq!(map.tracks[0].observations(), 3);
        let (lo, hi) = map.tracks[0].extent();
        assert!((lo + 1.0).abs() < 1e-6 && (hi - 1.0).abs() < 1e-6);
        assert!(matches!(map.dropped[0].2, DropReason::Merged(_)));
    }
}
