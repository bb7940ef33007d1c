//! What a confirmed mirror hides from the laser: the part of an observation
//! behind it is cut off before it joins a track, and at the end of a run each
//! mirror is cut where another meets it, as far as its sightings saw it
//! directly. Where mirrors meet, Zhu's reflection points run on past the
//! corner (phantoms in one mirror pair, within Eq. 6's 2-degree tolerance,
//! with real points about the other's line, or a phantom with the same point
//! seen in both mirrors), behind the mirror they meet.

use super::corner::MIN_CORNER_DEG;
use super::ekf::MirrorTrack;
use super::ekf_map::EkfMirrorMap;
use crate::geom::{Point2, Pose2};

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
    if side.is_nan() || side == 0.0 {
        return None;
    }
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
    (lo < hi).then_some((lo, hi))
}

impl EkfMirrorMap {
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
    /// Returns each (mirror cut, mirror that cut it), by id.
    pub fn cut_where_mirrors_cross(&mut self, min_observations: usize) -> Vec<(usize, usize)> {
        let mirrors = self.confirmed_mirrors(min_observations);
        let mut cuts: Vec<(usize, (f64, f64))> = Vec::new();
        let mut by = Vec::new();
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
                if s - reach[0] > lo || s + reach[1] < hi {
                    by.push((track.id, other.id));
                }
                lo = lo.max(s - reach[0]);
                hi = hi.min(s + reach[1]);
            }
            if (lo, hi) != track.extent() && lo < hi {
                cuts.push((a, (lo, hi)));
            }
        }
        for &(a, (lo, hi)) in &cuts {
            let t = &mut self.tracks[a];
            let l = t.state.line();
            t.ends = [l.point_at(lo), l.point_at(hi)];
        }
        // A mirror is cut only where its extent changed (a cut to nothing, lo >= hi, is not made).
        let cut: Vec<usize> = cuts.iter().map(|&(a, _)| self.tracks[a].id).collect();
        by.retain(|(id, _)| cut.contains(id));
        by
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::{Evidence, LineObservation};
    use crate::track::TrackParams;
    use crate::track::ekf_map::tests::{confirmed_at_x3, observed};

    /// The mirror from `a` to `b` (map frame) as `laser` (turned 0) observes it.
    fn seen_from(laser: &Pose2, a: Point2, b: Point2) -> LineObservation {
        observed(laser, a, b, Evidence::Gap)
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
        let by = map.cut_where_mirrors_cross(3);
        let back = &map.tracks[0];
        assert_eq!(
            by,
            [(back.id, map.tracks[1].id)],
            "the side mirror cut the back one"
        );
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
        assert!(map.cut_where_mirrors_cross(4).is_empty());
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
        assert!(map.cut_where_mirrors_cross(3).is_empty());
        let after: Vec<_> = map.tracks.iter().map(|t| t.ends).collect();
        assert_eq!(before, after);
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
}
