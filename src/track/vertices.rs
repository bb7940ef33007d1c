//! Mirrors that meet end to end: the faces of a mirror-clad column, the
//! mirrored walls of a lift. Each face's seen extent stops a little short of
//! the shared vertex or runs a little past it (Zhu's reflection points thin
//! out toward a corner, or run on past it: `super::seen_past`), so the map
//! showed a gap at the vertex, through which the scan correction let
//! phantoms pass, or an overlap. Two confirmed mirrors whose seen ends both
//! lie near the point where their lines meet are joined there.

use super::corner::lines_meet;
use super::ekf_map::EkfMirrorMap;
use crate::detect::Line2;
use crate::geom::Point2;

/// How far past the point where two mirrors' lines meet a seen end may run
/// and still be brought back to it, metres: more than a face runs on past a
/// column's corner (10 cm at most on the columns tried), in front of the next
/// face, where no solid column's face can be.
pub const VERTEX_OVERRUN_M: f64 = 0.15;

/// How far short of that point a seen end may stop and still be brought to
/// it, metres: a column's face seen to within a centimetre or two of its
/// corner; a mirror panel set in a frame (box4's pillar: its faces stop 5 cm
/// short of the corners, on wall) keeps its end.
pub const VERTEX_GAP_M: f64 = 0.03;

impl EkfMirrorMap {
    /// Joins confirmed mirrors (at least `min_observations`, seen reflecting)
    /// end to end: where the lines of two meet ([`lines_meet`]: at least
    /// `MIN_CORNER_DEG` apart) near one seen end of each
    /// (along the line: at most [`VERTEX_OVERRUN_M`] short of the end, or
    /// [`VERTEX_GAP_M`] beyond it), those two ends move to the meeting point.
    /// An end near two such points goes to the nearer. Returns each (mirror
    /// whose end moved, mirror it was joined to), by id.
    pub fn join_at_vertices(&mut self, min_observations: usize) -> Vec<(usize, usize)> {
        let mirrors = self.confirmed_mirrors(min_observations);
        // Per track and end: the nearest vertex found, how far it moves the
        // end, and the mirror met there.
        let mut moves: Vec<Option<(f64, Point2, usize)>> = vec![None; 2 * self.tracks.len()];
        for (i, &a) in mirrors.iter().enumerate() {
            for &b in &mirrors[i + 1..] {
                let (la, lb) = (self.tracks[a].state.line(), self.tracks[b].state.line());
                let Some(v) = lines_meet(&la, &lb) else {
                    continue;
                };
                // Each track's end nearest the meeting point, how far from it
                // along the line, and whether that is near enough.
                let nearest = |k: usize, l: &Line2| {
                    let s = l.along(v);
                    let u = self.tracks[k].ends.map(|e| l.along(e));
                    let e = usize::from((u[1] - s).abs() < (u[0] - s).abs());
                    let d = (u[e] - s).abs();
                    // Past it: the meeting point lies between the other end and this one.
                    let past = (u[e] - s).signum() == (s - u[1 - e]).signum();
                    let reach = if past { VERTEX_OVERRUN_M } else { VERTEX_GAP_M };
                    (e, d, d <= reach)
                };
                let ((ea, da, a_near), (eb, db, b_near)) = (nearest(a, &la), nearest(b, &lb));
                if !(a_near && b_near) {
                    continue;
                }
                let (id_a, id_b) = (self.tracks[a].id, self.tracks[b].id);
                for (slot, d, other) in [(2 * a + ea, da, id_b), (2 * b + eb, db, id_a)] {
                    if moves[slot].is_none_or(|(best, _, _)| d < best) {
                        moves[slot] = Some((d, v, other));
                    }
                }
            }
        }
        let mut joined = Vec::new();
        for (slot, m) in moves.into_iter().enumerate() {
            if let Some((_, v, other)) = m {
                let t = &mut self.tracks[slot / 2];
                let l = t.state.line();
                // The meeting point lies on both lines; projected, it stays on this one.
                t.ends[slot % 2] = l.point_at(l.along(v));
                if !joined.contains(&(t.id, other)) {
                    joined.push((t.id, other));
                }
            }
        }
        joined
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::Evidence;
    use crate::geom::Pose2;
    use crate::track::TrackParams;
    use crate::track::ekf_map::tests::observed;

    /// The mirror from `a` to `b` (map frame), seen three times from `from`.
    fn add_mirror(map: &mut EkfMirrorMap, from: Point2, a: Point2, b: Point2, frame: usize) {
        let p = TrackParams::default();
        let laser = Pose2::new(from[0], from[1], 0.0);
        let o = observed(&laser, a, b, Evidence::Intensity);
        for f in frame..frame + 3 {
            map.add(&o, &laser, f, &p);
        }
    }

    /// Whether joining at `min_observations` leaves every end of `map` where it was.
    fn joins_nothing(map: &mut EkfMirrorMap, min_observations: usize) -> bool {
        let before: Vec<_> = map.tracks.iter().map(|t| t.ends).collect();
        map.join_at_vertices(min_observations);
        before == map.tracks.iter().map(|t| t.ends).collect::<Vec<_>>()
    }

    fn near(a: Point2, b: Point2) -> bool {
        (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-6
    }

    /// Whether `ends` are `p` and `q`, either way round.
    fn ends_are(ends: [Point2; 2], p: Point2, q: Point2) -> bool {
        (near(ends[0], p) && near(ends[1], q)) || (near(ends[0], q) && near(ends[1], p))
    }

    #[test]
    fn two_faces_of_a_column_meet_at_their_vertex_by_hand() {
        // Face A on y = 0 from x = 0 to 1.07 (7 cm past the vertex (1, 0)),
        // face B on x + y = 1 from (0.98, 0.02) (2.8 cm short of it) to
        // (0.5, 0.5): both ends move to (1, 0).
        let mut map = EkfMirrorMap::default();
        add_mirror(&mut map, [0.5, -2.0], [0.0, 0.0], [1.07, 0.0], 0);
        add_mirror(&mut map, [2.0, 2.0], [0.98, 0.02], [0.5, 0.5], 3);
        let joined = map.join_at_vertices(3);
        let (ia, ib) = (map.tracks[0].id, map.tracks[1].id);
        assert_eq!(joined, [(ia, ib), (ib, ia)]);
        let (a, b) = (map.tracks[0].ends, map.tracks[1].ends);
        assert!(ends_are(a, [0.0, 0.0], [1.0, 0.0]), "{a:?}");
        assert!(ends_are(b, [1.0, 0.0], [0.5, 0.5]), "{b:?}");
    }

    #[test]
    fn mirrors_apart_parallel_or_unconfirmed_are_not_joined() {
        // A pillar's mirror panels set in a frame (box4): A stops 5 cm short of
        // the corner (1.05, 0), B reaches it. Left alone, and so is B's end
        // 15 cm from A's line, an opening.
        let mut map = EkfMirrorMap::default();
        add_mirror(&mut map, [0.5, -2.0], [0.0, 0.0], [1.0, 0.0], 0);
        add_mirror(&mut map, [3.0, 0.5], [1.05, 0.0], [1.05, 1.0], 3);
        assert!(joins_nothing(&mut map, 3));
        let mut map = EkfMirrorMap::default();
        add_mirror(&mut map, [0.5, -2.0], [0.0, 0.0], [1.0, 0.0], 0);
        add_mirror(&mut map, [3.0, 0.5], [1.0, 0.15], [1.0, 1.0], 3);
        assert!(joins_nothing(&mut map, 3));
        // Unconfirmed (4 observations asked), nothing moves either, even at 2 cm.
        let mut map = EkfMirrorMap::default();
        add_mirror(&mut map, [0.5, -2.0], [0.0, 0.0], [1.0, 0.0], 0);
        add_mirror(&mut map, [3.0, 0.5], [1.0, 0.02], [1.0, 1.0], 3);
        assert!(joins_nothing(&mut map, 4));
        // Confirmed, the same pair meets at (1, 0).
        map.join_at_vertices(3);
        let b = map.tracks[1].ends;
        assert!(ends_are(b, [1.0, 0.0], [1.0, 1.0]), "{b:?}");
        // Lines 10 degrees apart, ends touching: no corner to join at.
        let t = 10f64.to_radians();
        let mut map = EkfMirrorMap::default();
        add_mirror(&mut map, [0.5, -2.0], [0.0, 0.0], [1.0, 0.0], 0);
        add_mirror(
            &mut map,
            [1.5, -2.0],
            [1.0, 0.0],
            [1.0 + t.cos(), t.sin()],
            3,
        );
        assert!(joins_nothing(&mut map, 3));
    }
}
