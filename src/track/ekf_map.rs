//! Yang & Wang 2008, Sec. IV: the map of tracked mirrors. Each observation is
//! placed in the map frame (Eq. 10-11), associated with the track it gates
//! best with (Mahalanobis distance under the chi-square bound, 2 dof, and an
//! extent that overlaps or nearly meets the track's) and used to update it,
//! or starts a new track. Tracks that stay unconfirmed, or whose innovations
//! stop being consistent with their covariance (they diverge, Fig. 7), are
//! dropped.

use nalgebra::{Matrix3, Vector3};

use super::ekf::{
    Anchor, EndBeams, MirrorTrack, align, innovation_about, mahalanobis2, update_about,
};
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

impl EkfMirrorMap {
    /// The track with id `id`, live or dropped.
    pub fn find(&self, id: usize) -> Option<&MirrorTrack> {
        self.tracks
            .iter()
            .chain(self.dropped.iter().map(|(t, _, _)| t))
            .find(|t| t.id == id)
    }

    /// `id` and every track merged into it, directly or through another
    /// merged one: the tracks whose observations and votes are now `id`'s.
    pub fn merged_into(&self, id: usize) -> Vec<usize> {
        let mut ids = vec![id];
        let mut k = 0;
        while k < ids.len() {
            let into = ids[k];
            ids.extend(
                self.dropped
                    .iter()
                    .filter_map(|(t, _, r)| (*r == DropReason::Merged(into)).then_some(t.id)),
            );
            k += 1;
        }
        ids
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
        let anchors: Vec<Anchor> = obs
            .hits()
            .into_iter()
            .map(|p| Anchor {
                frame,
                laser: [laser.x, laser.y],
                hit: laser.transform_point(p),
            })
            .collect();
        match self.associate(&z, ends, ([laser.x, laser.y], obs.evidence), params) {
            Some(k) => {
                let rays = obs.end_beams.map(|b| EndBeams {
                    laser: *laser,
                    bearings: b.bearings,
                    edges: b.edges.map(|p| laser.transform_point(p)),
                });
                self.tracks[k].observe(frame, &z, ends, rays, obs.evidence);
                self.tracks[k].sightings.push(([laser.x, laser.y], ends));
                self.tracks[k].anchors.extend(anchors);
                self.tracks[k].saturated_head_on += usize::from(obs.saturated);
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
                    t.anchors.extend(anchors);
                    t.saturated_head_on = usize::from(obs.saturated);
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
            target.lost_votes.extend(other.lost_votes.iter().copied());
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
                t.sightline_meets(o, mid)
                    .is_some_and(|(_, before)| before > 0.05)
            })
            .map(|t| t.id)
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

    /// The indices of the confirmed tracks (at least `min_observations`) that
    /// a reflection saw ([`MirrorTrack::reflects`]): the mirrors, not panes.
    pub fn confirmed_mirrors(&self, min_observations: usize) -> Vec<usize> {
        (0..self.tracks.len())
            .filter(|&k| {
                let t = &self.tracks[k];
                t.observations() >= min_observations && t.reflects()
            })
            .collect()
    }

    /// Tracks with at least `min_observations` observations.
    pub fn confirmed(&self, min_observations: usize) -> impl Iterator<Item = &MirrorTrack> {
        self.tracks
            .iter()
            .filter(move |t| t.observations() >= min_observations)
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::detect::{Evidence, Line2};

    /// The mirror from `a` to `b` (map frame) as `laser` (turned 0) observes
    /// it with `evidence`, the covariance of 1.7 deg and 5 cm.
    pub fn observed(laser: &Pose2, a: Point2, b: Point2, evidence: Evidence) -> LineObservation {
        let rel = |p: Point2| [p[0] - laser.x, p[1] - laser.y];
        let line = Line2::through_points(rel(a), rel(b))
            .unwrap()
            .facing_away_from_origin();
        LineObservation::new(
            &line,
            [rel(a), rel(b)],
            [[0.0009, 0.0], [0.0, 0.0025]],
            evidence,
        )
    }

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

    /// A map holding one track confirmed after 3 observations from the
    /// origin: the mirror x = 3, y from -0.5 to 0.5.
    pub(in crate::track) fn confirmed_at_x3() -> (EkfMirrorMap, Pose2) {
        let p = TrackParams::default();
        let mut map = EkfMirrorMap::default();
        let laser = Pose2::new(0.0, 0.0, 0.0);
        for f in 0..3 {
            map.add(&seen(3.0, -0.5, 0.5), &laser, f, &p);
        }
        (map, laser)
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
        // A third part, merged later: all three parts are the live track's.
        map.add(&seen(3.0, 1.5, 2.0), &laser, 2, &p);
        map.add(&seen(3.0, 0.9, 1.6), &laser, 3, &p);
        assert_eq!(map.tracks.len(), 1);
        let mut ids = map.merged_into(map.tracks[0].id);
        ids.sort();
        assert_eq!(ids, [0, 1, 2]);
        let part = map.dropped[0].0.id;
        assert_eq!(map.merged_into(part), [part], "merged away, it holds none");
    }
}
