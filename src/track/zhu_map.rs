//! Zhu et al. 2024, Sec. V: each new segment is compared with the mirror map.
//! Same line (Eq. 13-16) and overlapping: the line is refitted by least squares
//! over both (Eq. 17) and the farthest projected end points are kept (Fig. 18).
//! Same line but apart, or different lines that do not meet: a new mirror.
//! Different lines that cross: the case is ambiguous and the segment waits
//! (it is not processed).

use super::line_fit::{LineFit, fit_line, fit_segments};
use crate::detect::Line2;
use crate::detect::zhu::ZhuParams;
use crate::geom::{Point2, normalize_angle};

/// A mirror of the map (map frame).
#[derive(Debug, Clone, PartialEq)]
pub struct MapMirror {
    /// Stable id.
    pub id: usize,
    /// The fitted line with its (alpha, rho) covariance.
    pub fit: LineFit,
    /// End points on the line.
    pub ends: [Point2; 2],
    /// The end points of every segment merged into it (the least-squares support).
    pub support: Vec<Point2>,
    /// Segments merged into it.
    pub observations: usize,
    /// First and last frame that observed it.
    pub frames: (usize, usize),
    /// The frame of every merged segment, in order.
    pub seen_at: Vec<usize>,
}

impl MapMirror {
    /// The frame of its `k`-th segment (the frame it was confirmed at, for
    /// `k` = the confirmation count), if it has that many.
    pub fn frame_of_observation(&self, k: usize) -> Option<usize> {
        k.checked_sub(1).and_then(|i| self.seen_at.get(i).copied())
    }
}

impl MapMirror {
    /// Length, metres.
    pub fn length(&self) -> f64 {
        let [a, b] = self.ends;
        (b[0] - a[0]).hypot(b[1] - a[1])
    }
}

/// What became of a new segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MergeOutcome {
    /// Merged into this mirror.
    Merged(usize),
    /// Started this new mirror.
    New(usize),
    /// It crosses a mirror on another line: not processed.
    Waiting,
}

/// A mirror of the map folded into another that grew over it
/// ([`ZhuMirrorMap::add`]): gone from the map, its segments the other's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Absorbed {
    /// The mirror folded in.
    pub id: usize,
    /// The mirror it was folded into.
    pub into: usize,
    /// The frame whose segment grew `into` over it.
    pub frame: usize,
}

/// The mirror map of Sec. V.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ZhuMirrorMap {
    /// Mirrors in creation order.
    pub mirrors: Vec<MapMirror>,
    /// The mirrors folded into others, in the order they were.
    pub absorbed: Vec<Absorbed>,
    /// The id the next new mirror gets.
    next_id: usize,
}

/// The line through a mirror's support (its merged segments' end points, in
/// pairs): by the segments' directions (see [`fit_segments`]) or, with
/// `fit_segment_directions` off, Eq. 17's fit to the end points.
fn refit(support: &[Point2], prefer: [f64; 2], params: &ZhuParams) -> Option<LineFit> {
    if params.fit_segment_directions {
        let segments: Vec<[Point2; 2]> = support.chunks_exact(2).map(|s| [s[0], s[1]]).collect();
        fit_segments(&segments, prefer)
    } else {
        fit_line(support, prefer)
    }
}

fn segments_cross(a: [Point2; 2], b: [Point2; 2]) -> bool {
    let side = |p: Point2, q: Point2, r: Point2| {
        (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    };
    let (d1, d2) = (side(b[0], b[1], a[0]), side(b[0], b[1], a[1]));
    let (d3, d4) = (side(a[0], a[1], b[0]), side(a[0], a[1], b[1]));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// The two segments lie on the same line (Eq. 13-16): their directions differ by
/// less than `eps_angle` and each end of the new one is within `eps_length` of the map line.
pub fn same_line(map: &Line2, segment: [Point2; 2], params: &ZhuParams) -> bool {
    let d = [segment[1][0] - segment[0][0], segment[1][1] - segment[0][1]];
    let t = map.tangent();
    let angle = normalize_angle(d[1].atan2(d[0]) - t[1].atan2(t[0]));
    // Lines have no direction: fold to [0, 90] degrees.
    let folded = angle.abs().min(std::f64::consts::PI - angle.abs());
    folded < params.eps_angle_deg.to_radians()
        && segment
            .iter()
            .all(|p| map.distance(*p).abs() < params.eps_length)
}

/// Whether the projections of two segments onto `line` overlap.
fn overlap(line: &Line2, a: [Point2; 2], b: [Point2; 2]) -> bool {
    let span = |s: [Point2; 2]| {
        let (x, y) = (line.along(s[0]), line.along(s[1]));
        (x.min(y), x.max(y))
    };
    let ((a0, a1), (b0, b1)) = (span(a), span(b));
    a0 <= b1 && b0 <= a1
}

/// The farthest pair of projections of `points` onto `line` (Fig. 18).
fn farthest_ends(line: &Line2, points: &[Point2]) -> [Point2; 2] {
    let s: Vec<f64> = points.iter().map(|p| line.along(*p)).collect();
    let lo = s.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    [line.point_at(lo), line.point_at(hi)]
}

impl ZhuMirrorMap {
    /// After mirror `k` grew, mirrors on its line that it now overlaps are parts
    /// of the same mirror seen apart before: fold them into it (an extension of
    /// Sec. V, which compares only new segments with the map). Two map mirrors
    /// each within eps_angle of the true line may differ by twice that, so the
    /// angle test here allows `2 eps_angle`.
    fn absorb_overlapping(&mut self, mut k: usize, frame: usize, params: &ZhuParams) {
        let between_mirrors = ZhuParams {
            eps_angle_deg: 2.0 * params.eps_angle_deg,
            ..params.clone()
        };
        while let Some(j) = (0..self.mirrors.len()).find(|&j| {
            let grown = &self.mirrors[k];
            j != k
                && same_line(&grown.fit.line, self.mirrors[j].ends, &between_mirrors)
                && overlap(&grown.fit.line, grown.ends, self.mirrors[j].ends)
        }) {
            let absorbed = self.mirrors.remove(j);
            if j < k {
                k -= 1;
            }
            let m = &mut self.mirrors[k];
            self.absorbed.push(Absorbed {
                id: absorbed.id,
                into: m.id,
                frame,
            });
            m.support.extend(&absorbed.support);
            if let Some(fit) = refit(&m.support, m.fit.line.normal, params) {
                m.fit = fit;
            }
            let mut ends = m.ends.to_vec();
            ends.extend(absorbed.ends);
            m.ends = farthest_ends(&m.fit.line, &ends);
            m.observations += absorbed.observations;
            m.seen_at.extend(&absorbed.seen_at);
            m.seen_at.sort_unstable();
            m.frames = (
                m.frames.0.min(absorbed.frames.0),
                m.frames.1.max(absorbed.frames.1),
            );
        }
    }

    /// Compares a new segment (map frame, seen at `frame`) with the map and updates it.
    pub fn add(&mut self, segment: [Point2; 2], frame: usize, params: &ZhuParams) -> MergeOutcome {
        let target = self.mirrors.iter().position(|m| {
            same_line(&m.fit.line, segment, params) && overlap(&m.fit.line, m.ends, segment)
        });
        if let Some(k) = target {
            let m = &mut self.mirrors[k];
            m.support.extend(segment);
            if let Some(fit) = refit(&m.support, m.fit.line.normal, params) {
                m.fit = fit;
            }
            let mut ends = m.ends.to_vec();
            ends.extend(segment);
            m.ends = farthest_ends(&m.fit.line, &ends);
            m.observations += 1;
            m.frames.1 = frame;
            m.seen_at.push(frame);
            let id = m.id;
            self.absorb_overlapping(k, frame, params);
            return MergeOutcome::Merged(id);
        }
        let crosses = self
            .mirrors
            .iter()
            .any(|m| !same_line(&m.fit.line, segment, params) && segments_cross(m.ends, segment));
        if crosses {
            return MergeOutcome::Waiting;
        }
        let Some(fit) = refit(&segment, [0.0, 1.0], params) else {
            return MergeOutcome::Waiting;
        };
        let id = self.next_id;
        self.next_id += 1;
        self.mirrors.push(MapMirror {
            id,
            ends: farthest_ends(&fit.line, &segment),
            fit,
            support: segment.to_vec(),
            observations: 1,
            frames: (frame, frame),
            seen_at: vec![frame],
        });
        MergeOutcome::New(id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> ZhuParams {
        ZhuParams::default()
    }

    /// The paper's Eq. 17: least squares over the end points.
    fn paper() -> ZhuParams {
        ZhuParams {
            fit_segment_directions: false,
            ..ZhuParams::default()
        }
    }

    #[test]
    fn overlapping_segments_on_one_line_merge_to_the_farthest_ends() {
        let mut map = ZhuMirrorMap::default();
        assert_eq!(
            map.add([[6.0, 0.0], [6.4, 0.0]], 1, &paper()),
            MergeOutcome::New(0)
        );
        // 1 cm off the line and overlapping: merged; the mirror grows to 5.9 .. 6.5.
        assert_eq!(
            map.add([[5.9, 0.01], [6.5, 0.01]], 2, &paper()),
            MergeOutcome::Merged(0)
        );
        let m = &map.mirrors[0];
        assert_eq!(m.observations, 2);
        assert!((m.length() - 0.6).abs() < 1e-9, "{}", m.length());
        // The four end points balance about x = 6.2 (sum dx dy = 0): the least-squares
        // line is y = 0.005 exactly.
        assert!(
            (m.fit.rho() - 0.005).abs() < 1e-12 && m.fit.alpha() > 0.0,
            "{}",
            m.fit.rho()
        );
        // By the segments' directions (the default): both horizontal; the offset
        // weighted by length, (0.4 * 0 + 0.6 * 0.01) / 1.0 = 0.006.
        let mut by_segments = ZhuMirrorMap::default();
        by_segments.add([[6.0, 0.0], [6.4, 0.0]], 1, &p());
        by_segments.add([[5.9, 0.01], [6.5, 0.01]], 2, &p());
        let f = by_segments.mirrors[0].fit;
        assert!((f.rho() - 0.006).abs() < 1e-12, "{}", f.rho());
        assert!((f.alpha() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        let (x0, x1) = (
            m.ends[0][0].min(m.ends[1][0]),
            m.ends[0][0].max(m.ends[1][0]),
        );
        assert!(
            (x0 - 5.9).abs() < 1e-9 && (x1 - 6.5).abs() < 1e-9,
            "{:?}",
            m.ends
        );
        assert_eq!(m.frames, (1, 2));
    }

    #[test]
    fn apart_or_other_lines_make_new_mirrors_and_crossings_wait() {
        let mut map = ZhuMirrorMap::default();
        map.add([[0.0, 0.0], [1.0, 0.0]], 0, &p());
        // Same line, not overlapping: a new mirror.
        assert_eq!(
            map.add([[2.0, 0.0], [3.0, 0.0]], 1, &p()),
            MergeOutcome::New(1)
        );
        // 20 cm away (more than eps_length 0.15): another line, no crossing: new.
        assert_eq!(
            map.add([[0.2, 0.2], [0.8, 0.2]], 2, &p()),
            MergeOutcome::New(2)
        );
        // 5 degrees off (more than eps_angle 2) and crossing mirror 0: waits.
        let a = 5f64.to_radians();
        let crossing = [
            [0.5 - 0.3 * a.cos(), -0.3 * a.sin()],
            [0.5 + 0.3 * a.cos(), 0.3 * a.sin()],
        ];
        assert_eq!(map.add(crossing, 3, &p()), MergeOutcome::Waiting);
        assert_eq!(map.mirrors.len(), 3);
        // A perpendicular mirror meeting mirror 1 only at its end does not cross it: new.
        assert_eq!(
            map.add([[3.0, 0.0], [3.0, 1.0]], 4, &p()),
            MergeOutcome::New(3)
        );
    }

    #[test]
    fn a_segment_bridging_two_parts_joins_them() {
        let mut map = ZhuMirrorMap::default();
        map.add([[0.0, 0.0], [0.3, 0.0]], 0, &p());
        map.add([[0.5, 0.0], [0.8, 0.0]], 1, &p());
        assert_eq!(map.mirrors.len(), 2);
        assert_eq!(
            map.add([[0.2, 0.0], [0.6, 0.0]], 2, &p()),
            MergeOutcome::Merged(0)
        );
        assert_eq!(map.mirrors.len(), 1);
        // Mirror 1, whose part the bridge reached, went into mirror 0 at frame 2.
        assert_eq!(
            map.absorbed,
            [Absorbed {
                id: 1,
                into: 0,
                frame: 2
            }]
        );
        assert!((map.mirrors[0].length() - 0.8).abs() < 1e-9);
        assert_eq!(
            (map.mirrors[0].observations, map.mirrors[0].frames),
            (3, (0, 2))
        );
        // Ids are not reused.
        assert_eq!(
            map.add([[5.0, 5.0], [5.0, 6.0]], 3, &p()),
            MergeOutcome::New(2)
        );
    }

    #[test]
    fn one_and_a_half_degrees_is_the_same_line_two_and_a_half_is_not() {
        let map_line = Line2 {
            normal: [0.0, 1.0],
            offset: 0.0,
        };
        let tilted = |deg: f64| {
            let a = deg.to_radians();
            [[0.0, 0.0], [0.5 * a.cos(), 0.5 * a.sin()]]
        };
        assert!(same_line(&map_line, tilted(1.5), &p()));
        assert!(
            same_line(&map_line, tilted(181.5), &p()),
            "direction does not matter"
        );
        assert!(!same_line(&map_line, tilted(2.5), &p()));
    }
}
