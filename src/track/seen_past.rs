//! A head-on return seen past a confirmed mirror's extent shortens it.
//!
//! A strong head-on return is a surface the beam met square: a mirror or a
//! pane, where it is. Seen behind a confirmed mirror it could still be a
//! phantom, but only if the beam, reflected off that mirror, met a surface
//! square at the return's mirror image and came back the way it went. When the
//! laser sees straight through that image (the beams beside its bearing
//! return from well beyond it) and no known mirror stands there (a mirror
//! sends the laser's own beams on, meeting them at a slant), nothing is there
//! to send the beam back: the return is real, the beam reached it in a
//! straight line, and the confirmed mirror does not reach the point the
//! sightline crosses.
//!
//! This undoes the overshoot of Zhu's Sec. IV on polygonal mirrors (Fig. 15):
//! past a face's end, real points beside the column pair with other real
//! points (or with phantoms in the next face) about the face's line, within
//! Eq. 6's 2-degree tolerance; where the room is nearly symmetric about that
//! line no single scan can tell, and the face runs on for metres. It then
//! hides the next face, whose head-on returns lie behind it.

use super::ekf::{Anchor, MirrorTrack};
use super::ekf_map::EkfMirrorMap;
use crate::geom::{Point2, Pose2};
use crate::record::Scan;

/// How much farther than a point the beams beside its bearing must return
/// for the laser to have seen through it, metres (twice the likelihood
/// field's sigma: more than range noise and a mirror's frame).
pub const SEEN_THROUGH_MARGIN_M: f64 = 0.2;

/// How far short of a sightline's crossing a cut track ends, metres (so the
/// same sightline no longer crosses it).
pub const CUT_MARGIN_M: f64 = 0.02;

/// How far before a hit a sightline must cross a track's line for the track
/// to stand in front of it, metres: nearer, the crossing is the hit's own
/// surface, within its line's noise ([`EkfMirrorMap::behind_confirmed`]
/// asks 5 cm of an observation's middle, a point of a fitted segment).
pub const IN_FRONT_M: f64 = 0.02;

impl EkfMirrorMap {
    /// Where the sightline from `laser` to `anchor` (map frame) crosses the
    /// line of the track with id `id` within its extent, more than
    /// [`IN_FRONT_M`] before `anchor`.
    pub fn sightline_crossing(&self, id: usize, laser: Point2, anchor: Point2) -> Option<Point2> {
        let t = self.tracks.iter().find(|t| t.id == id)?;
        let (at, before) = t.sightline_meets(laser, anchor)?;
        (before > IN_FRONT_M).then_some(at)
    }

    /// Cuts the extent of the track with id `id` [`CUT_MARGIN_M`] short of
    /// `at` (on its line, within its extent), keeping the side that holds
    /// more of its [`anchors`](super::MirrorTrack::anchors) (where its
    /// surface was hit square), the longer side when they tie.
    pub fn cut_short_of(&mut self, id: usize, at: Point2) {
        let Some(t) = self.tracks.iter_mut().find(|t| t.id == id) else {
            return;
        };
        let l = t.state.line();
        let (lo, hi) = t.extent();
        let s = l.along(at);
        let below = t.anchors.iter().filter(|a| l.along(a.hit) < s).count();
        let above = t.anchors.iter().filter(|a| l.along(a.hit) > s).count();
        let keep_below = below > above || (below == above && s - lo >= hi - s);
        let (new_lo, new_hi) = if keep_below {
            (lo, (s - CUT_MARGIN_M).max(lo))
        } else {
            ((s + CUT_MARGIN_M).min(hi), hi)
        };
        t.ends = t.ends.map(|e| {
            let u = l.along(e);
            if u < new_lo {
                l.point_at(new_lo)
            } else if u > new_hi {
                l.point_at(new_hi)
            } else {
                e
            }
        });
        t.sightline_cuts += 1;
    }

    /// Whether the head-on hit `anchor` shows the confirmed (at least
    /// `min_observations`) track with id `id` shorter: its sightline crosses
    /// the track's extent, no other confirmed track stands before the hit's
    /// image in it or at it, and `seen_through(frame, image)`
    /// says the laser at the hit's frame saw straight through that image
    /// ([`seen_through`] on that frame's sweep). Then the track is cut short
    /// of the crossing, and `true` comes back.
    pub fn cut_by_anchor(
        &mut self,
        id: usize,
        anchor: &Anchor,
        min_observations: usize,
        seen_through: &dyn Fn(usize, Point2) -> bool,
    ) -> bool {
        let Some(at) = self.sightline_crossing(id, anchor.laser, anchor.hit) else {
            return false;
        };
        let Some(t) = self
            .tracks
            .iter()
            .find(|t| t.id == id && t.observations() >= min_observations)
        else {
            return false;
        };
        let image = t.state.line().reflect(anchor.hit);
        let laser = Pose2::new(anchor.laser[0], anchor.laser[1], 0.0);
        // Another mirror before the image may have turned the beams toward it,
        // and a mirror at the image sends the beams toward it on (they meet
        // it at a slant) yet may have sent back the one that met it square:
        // one other than the hit's own (near a corner the image lies by it).
        if self
            .behind_confirmed(&laser, [image, image], min_observations)
            .is_some()
            || self
                .confirmed(min_observations)
                .any(|o| o.id != id && lies_on(o, image) && !lies_on(o, anchor.hit))
            || !seen_through(anchor.frame, image)
        {
            return false;
        }
        self.cut_short_of(id, at);
        true
    }

    /// The confirmed track (at least `min_observations`) that hides one of
    /// `hits` (head-on hits, map frame, seen from `laser` at `frame`), after
    /// each track that stood in front of a hit the laser saw past
    /// ([`EkfMirrorMap::cut_by_anchor`]) has been cut short of it, once per
    /// track in front; `None` when none hides any.
    pub fn hiding_a_hit(
        &mut self,
        laser: &Pose2,
        hits: &[Point2],
        frame: usize,
        min_observations: usize,
        seen_through: &dyn Fn(usize, Point2) -> bool,
    ) -> Option<usize> {
        for &hit in hits {
            let anchor = Anchor {
                frame,
                laser: [laser.x, laser.y],
                hit,
            };
            for _ in 0..=self.tracks.len() {
                let hider = self.behind_confirmed(laser, [hit, hit], min_observations);
                match hider {
                    Some(id) if self.cut_by_anchor(id, &anchor, min_observations, seen_through) => {
                    }
                    Some(id) => return Some(id),
                    None => break,
                }
            }
        }
        None
    }

    /// [`EkfMirrorMap::cut_by_anchor`] for every confirmed track's anchors
    /// against every other confirmed track, at the end of a run: a mirror
    /// confirmed after the hits behind it were seen is cut by them too.
    /// Returns each (track cut, track whose head-on hits cut it), once.
    pub fn cut_by_sightlines(
        &mut self,
        min_observations: usize,
        seen_through: &dyn Fn(usize, Point2) -> bool,
    ) -> Vec<(usize, usize)> {
        let confirmed: Vec<usize> = self.confirmed(min_observations).map(|t| t.id).collect();
        let anchors: Vec<(usize, Anchor)> = self
            .confirmed(min_observations)
            .flat_map(|t| t.anchors.iter().map(|a| (t.id, *a)))
            .collect();
        let mut cuts = Vec::new();
        for (owner, anchor) in &anchors {
            for &id in confirmed.iter().filter(|&&id| id != *owner) {
                if self.cut_by_anchor(id, anchor, min_observations, seen_through)
                    && !cuts.contains(&(id, *owner))
                {
                    cuts.push((id, *owner));
                }
            }
        }
        cuts
    }
}

/// Whether `p` lies within [`ON_MIRROR_M`] of `track`'s segment.
fn lies_on(track: &MirrorTrack, p: Point2) -> bool {
    let l = track.state.line();
    let (lo, hi) = track.extent();
    let s = l.along(p);
    l.distance(p).abs() < ON_MIRROR_M && s > lo - ON_MIRROR_M && s < hi + ON_MIRROR_M
}

/// How near a mirror's segment a hit's image must lie for that mirror to
/// have sent the beam back, metres.
const ON_MIRROR_M: f64 = 0.05;

/// Whether the laser saw straight through `p` (laser frame): the two beams
/// either side of its bearing both return more than
/// [`SEEN_THROUGH_MARGIN_M`] beyond it. A bearing outside the sweep, or a
/// beam with no return (too far, or absorbed), says nothing.
pub fn seen_through(scan: &Scan, p: Point2) -> bool {
    let n = scan.len();
    let inc = scan.angle_increment as f64;
    let r = p[0].hypot(p[1]);
    if n == 0 || !(inc.is_finite() && inc != 0.0) || !r.is_finite() {
        return false;
    }
    let turn = std::f64::consts::TAU / inc.abs();
    let index = ((p[1].atan2(p[0]) - scan.angle_min as f64) / inc).rem_euclid(turn);
    let first = index.floor() as usize;
    // Round the seam of a full turn, the beam after the last is the first.
    let second = if first + 1 >= n && scan.covers_full_turn() {
        0
    } else {
        first + 1
    };
    [first, second]
        .iter()
        .all(|&k| k < n && scan.is_return(k) && scan.ranges[k] as f64 > r + SEEN_THROUGH_MARGIN_M)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::{Evidence, LineObservation};
    use crate::track::TrackParams;
    use crate::track::ekf_map::tests::observed;

    /// The mirror from `a` to `b` (map frame) as `laser` (turned 0) observes
    /// it, hit head on at `hit` (map frame) when given.
    fn seen(laser: &Pose2, a: Point2, b: Point2, hit: Option<Point2>) -> LineObservation {
        let o = observed(laser, a, b, Evidence::Intensity);
        let rel = |p: Point2| [p[0] - laser.x, p[1] - laser.y];
        match hit {
            Some(h) => o.hit_at([rel(h), rel(h)]),
            None => o,
        }
    }

    /// Mirror A on y = 1 from x = 0 to 2, seen three times from (1, 0) and
    /// hit head on at (1, 1) (so its anchors lie at x = 1), or never hit head
    /// on (a gap's view) with `anchored` false.
    fn mirror_a(anchored: bool) -> EkfMirrorMap {
        let p = TrackParams::default();
        let mut map = EkfMirrorMap::default();
        let below = Pose2::new(1.0, 0.0, 0.0);
        let hit = anchored.then_some([1.0, 1.0]);
        for f in 0..3 {
            map.add(&seen(&below, [0.0, 1.0], [2.0, 1.0], hit), &below, f, &p);
        }
        map
    }

    fn span_x(map: &EkfMirrorMap, k: usize) -> (f64, f64) {
        let e = map.tracks[k].ends;
        (e[0][0].min(e[1][0]), e[0][0].max(e[1][0]))
    }

    fn near(a: Point2, b: Point2) -> bool {
        (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-9
    }

    #[test]
    fn a_sightline_crosses_a_track_only_inside_its_extent_and_well_before_the_hit() {
        let map = mirror_a(true);
        let id = map.tracks[0].id;
        // From (1.5, 0) to (1.5, 1.5): the line y = 1 at (1.5, 1), 0.5 m before the hit.
        let at = map.sightline_crossing(id, [1.5, 0.0], [1.5, 1.5]).unwrap();
        assert!(near(at, [1.5, 1.0]), "{at:?}");
        // 1 cm before the hit is the hit's own surface, not a mirror before it.
        assert_eq!(map.sightline_crossing(id, [1.5, 0.0], [1.5, 1.01]), None);
        // Past the extent's end, or short of the line: no crossing.
        assert_eq!(map.sightline_crossing(id, [2.5, 0.0], [2.5, 1.5]), None);
        assert_eq!(map.sightline_crossing(id, [1.5, 0.0], [1.5, 0.5]), None);
    }

    #[test]
    fn a_cut_keeps_the_side_the_track_was_hit_on_or_else_the_longer() {
        // Hit at x = 1: cut at x = 1.5 keeps 0 .. 1.48; at x = 0.5, 0.52 .. 2.
        let mut map = mirror_a(true);
        let id = map.tracks[0].id;
        map.cut_short_of(id, [1.5, 1.0]);
        let (lo, hi) = span_x(&map, 0);
        assert!(lo.abs() < 1e-6 && (hi - 1.48).abs() < 1e-6, "{lo} {hi}");
        assert_eq!(map.tracks[0].sightline_cuts, 1);
        let mut map = mirror_a(true);
        map.cut_short_of(id, [0.5, 1.0]);
        let (lo, hi) = span_x(&map, 0);
        assert!(
            (lo - 0.52).abs() < 1e-6 && (hi - 2.0).abs() < 1e-6,
            "{lo} {hi}"
        );
        // Never hit head on: the longer side, 0 .. 1.48 and 0.52 .. 2 again.
        let mut map = mirror_a(false);
        map.cut_short_of(id, [1.5, 1.0]);
        let (lo, hi) = span_x(&map, 0);
        assert!(lo.abs() < 1e-6 && (hi - 1.48).abs() < 1e-6, "{lo} {hi}");
        let mut map = mirror_a(false);
        map.cut_short_of(id, [0.5, 1.0]);
        let (lo, hi) = span_x(&map, 0);
        assert!(
            (lo - 0.52).abs() < 1e-6 && (hi - 2.0).abs() < 1e-6,
            "{lo} {hi}"
        );
    }

    #[test]
    fn a_hit_cuts_a_track_only_where_the_laser_saw_through_its_image() {
        // A hit at (1.5, 1.5) from (1.5, 0), behind A: its image in y = 1 is (1.5, 0.5).
        let hit = Anchor {
            frame: 7,
            laser: [1.5, 0.0],
            hit: [1.5, 1.5],
        };
        let asked = std::cell::Cell::new(None);
        let through = |f: usize, image: Point2| {
            asked.set(Some((f, image)));
            true
        };
        let mut map = mirror_a(true);
        let id = map.tracks[0].id;
        assert!(map.cut_by_anchor(id, &hit, 3, &through));
        let (f, image) = asked.get().unwrap();
        assert!(f == 7 && near(image, [1.5, 0.5]), "{f} {image:?}");
        assert!((span_x(&map, 0).1 - 1.48).abs() < 1e-6);
        // Something may stand at the image to send the beam back: no cut.
        let mut map = mirror_a(true);
        assert!(!map.cut_by_anchor(id, &hit, 3, &|_, _| false));
        assert_eq!(span_x(&map, 0), (0.0, 2.0));
        // Unconfirmed (3 observations, 4 asked), or crossed elsewhere: no cut.
        assert!(!map.cut_by_anchor(id, &hit, 4, &through));
        let beside = Anchor {
            laser: [2.5, 0.0],
            hit: [2.5, 1.5],
            ..hit
        };
        assert!(!map.cut_by_anchor(id, &beside, 3, &through));
        // With a second mirror seen from `laser` over `ends`, hit at `at`,
        // confirmed beside A, the hit cuts nothing.
        let no_cut_beside = |mut map: EkfMirrorMap, laser: Pose2, ends: [Point2; 2], at: Point2| {
            for f in 3..6 {
                let m = seen(&laser, ends[0], ends[1], Some(at));
                map.add(&m, &laser, f, &TrackParams::default());
            }
            assert_eq!(map.confirmed(3).count(), 2);
            assert!(!map.cut_by_anchor(id, &hit, 3, &through));
            assert_eq!(span_x(&map, 0), (0.0, 2.0));
        };
        // A confirmed mirror B on y = 0.25 (x 1.2 .. 1.8) stands before the
        // image: the beams toward it may have been B's reflections.
        let below = Pose2::new(1.5, -1.0, 0.0);
        no_cut_beside(map, below, [[1.2, 0.25], [1.8, 0.25]], [1.5, 0.25]);
        // A confirmed mirror at the image, on x = 1.5 + (y - 0.5) (seen from
        // the right), met square by the beam A reflected.
        let right = Pose2::new(3.0, 0.0, 0.0);
        no_cut_beside(mirror_a(true), right, [[1.3, 0.3], [1.7, 0.7]], [1.5, 0.5]);
    }

    #[test]
    fn a_hit_behind_a_mirror_is_hidden_unless_the_laser_saw_past_the_mirror() {
        // From (1.5, 0), hits at (0.5, 0.5) (in front of A) and (1.5, 1.5) (behind it).
        let laser = Pose2::new(1.5, 0.0, 0.0);
        let hits = [[0.5, 0.5], [1.5, 1.5]];
        let mut map = mirror_a(true);
        let id = map.tracks[0].id;
        assert_eq!(
            map.hiding_a_hit(&laser, &hits, 7, 3, &|_, _| false),
            Some(id)
        );
        assert_eq!(span_x(&map, 0), (0.0, 2.0));
        // Seen past A: no track hides it, and A ends at x = 1.48.
        assert_eq!(map.hiding_a_hit(&laser, &hits, 7, 3, &|_, _| true), None);
        assert!((span_x(&map, 0).1 - 1.48).abs() < 1e-6);
        // The hit in front alone is hidden by nothing.
        let mut map = mirror_a(true);
        assert_eq!(
            map.hiding_a_hit(&laser, &hits[..1], 7, 3, &|_, _| false),
            None
        );
    }

    #[test]
    fn at_the_end_every_confirmed_mirrors_hits_cut_the_others() {
        // C on y = 1.5 (x 1.2 .. 1.8), confirmed after A, hit at (1.5, 1.5)
        // from (1.5, 0), through A's extent: A is cut to 0 .. 1.48. A's own
        // hits (at (1, 1) from (1, 0)) cross nothing.
        let mut map = mirror_a(true);
        let p = TrackParams::default();
        let from = Pose2::new(1.5, 0.0, 0.0);
        for f in 3..6 {
            let c = seen(&from, [1.2, 1.5], [1.8, 1.5], Some([1.5, 1.5]));
            map.add(&c, &from, f, &p);
        }
        assert_eq!(map.confirmed(3).count(), 2);
        let cuts = map.cut_by_sightlines(3, &|_, _| true);
        assert_eq!(
            cuts,
            [(map.tracks[0].id, map.tracks[1].id)],
            "C's hit cut A"
        );
        let (lo, hi) = span_x(&map, 0);
        assert!(lo.abs() < 1e-6 && (hi - 1.48).abs() < 1e-6, "{lo} {hi}");
        assert_eq!(span_x(&map, 1), (1.2, 1.8));
        // Nothing seen through: nothing cut.
        let mut map = mirror_a(true);
        for f in 3..6 {
            let c = seen(&from, [1.2, 1.5], [1.8, 1.5], Some([1.5, 1.5]));
            map.add(&c, &from, f, &p);
        }
        assert!(map.cut_by_sightlines(3, &|_, _| false).is_empty());
        assert_eq!(span_x(&map, 0), (0.0, 2.0));
    }

    /// A sweep of 1-degree beams from `first_deg`, every range `r` but those of `other`.
    fn sweep(n: usize, first_deg: f64, r: f32, other: &[(usize, f32)]) -> Scan {
        let mut ranges = vec![r; n];
        for &(k, v) in other {
            ranges[k] = v;
        }
        Scan {
            angle_min: first_deg.to_radians() as f32,
            angle_increment: 1f32.to_radians(),
            range_min: 0.1,
            range_max: 20.0,
            ranges,
            ..Default::default()
        }
    }

    #[test]
    fn seen_through_asks_both_beams_beside_the_bearing_by_hand() {
        // A full turn from -180 deg: (2, 0.01) lies between beams 180 (0 deg)
        // and 181 (1 deg). Both return at 5 m, more than 0.2 m past 2 m.
        let p = [2.0, 0.01];
        assert!(seen_through(&sweep(360, -180.0, 5.0, &[]), p));
        // One of them returns 2.1 m (the image's surface) or nothing: not seen through.
        assert!(!seen_through(&sweep(360, -180.0, 5.0, &[(180, 2.1)]), p));
        assert!(!seen_through(
            &sweep(360, -180.0, 5.0, &[(181, f32::NAN)]),
            p
        ));
        assert!(!seen_through(&sweep(360, -180.0, 5.0, &[]), [4.9, 0.01]));
        // Just below 180 deg, round the seam of the turn: beams 359 and 0.
        let behind = [-2.0, -0.01];
        assert!(seen_through(&sweep(360, -180.0, 5.0, &[]), behind));
        assert!(!seen_through(&sweep(360, -180.0, 5.0, &[(0, 1.0)]), behind));
        // A half sweep (-90 .. 90 deg) did not look behind the laser.
        assert!(!seen_through(&sweep(181, -90.0, 5.0, &[]), [-2.0, 0.01]));
    }
}
