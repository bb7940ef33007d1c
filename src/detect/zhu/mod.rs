//! Zhu et al. 2024, "Real-Time Intensity-Based Mirror Detection", Sec. IV:
//! a beam above the intensity threshold gives a candidate mirror line
//! (perpendicular to the beam), symmetric point pairs about it give reflection
//! points, and the cluster of reflection points around the detection point is
//! the mirror segment; then it is placed in the map (Eq. 9-12).

mod cluster;
mod cluster_walk;
mod detection_points;
mod intersections;
mod params;
pub mod reference;
mod symmetric_pairs;

pub use cluster::{ClusterReach, mirror_cluster};
pub use detection_points::{DetectionPoint, candidate_line, detection_points};
pub use intersections::{Intersection, intersections};
pub use params::ZhuParams;
pub use symmetric_pairs::{LinePoint, is_pair, line_points, symmetric_pairs};

use crate::detect::Line2;
use crate::geom::{Point2, Pose2};
use crate::record::Scan;

/// Everything the detector found for one detection point (laser frame).
#[derive(Debug, Clone, PartialEq)]
pub struct ZhuDetection {
    /// The head-on hit.
    pub detection: DetectionPoint,
    /// The candidate mirror line.
    pub line: Line2,
    /// Symmetric pairs as beam indices `(laser side, far side)`.
    pub pairs: Vec<(usize, usize)>,
    /// Reflection points, with whether each belongs to the mirror cluster.
    pub intersections: Vec<(Intersection, bool)>,
    /// The mirror segment's end points, when the cluster has any extent.
    pub segment: Option<[Point2; 2]>,
}

impl ZhuDetection {
    /// The segment in the map frame for a laser at `laser` (Eq. 9-12: rotate by
    /// the laser's heading, translate by its position).
    pub fn segment_in_map(&self, laser: &Pose2) -> Option<[Point2; 2]> {
        self.segment
            .map(|[a, b]| [laser.transform_point(a), laser.transform_point(b)])
    }
}

/// Sec. IV on one scan for the tracker: the same detection points, lines and
/// segments as [`detect`], found by walking the cluster outward from the
/// head-on beam (see `cluster_walk.rs`) instead of listing every pair. Its
/// `pairs` and `intersections` are only the cluster's, one pair per
/// reflection point, as beam indices; [`detect`] lists them all for the views.
pub fn detect_segments(scan: &Scan, params: &ZhuParams) -> Vec<ZhuDetection> {
    let found = detection_points(scan, params.intensity_threshold);
    if found.is_empty() {
        return Vec::new();
    }
    let dirs = scan.directions();
    found
        .into_iter()
        .map(|detection| {
            let line = candidate_line(&detection);
            let (segment, found) =
                cluster_walk::walk_cluster(scan, &dirs, &detection, &line, params);
            ZhuDetection {
                pairs: found.iter().map(|i| i.pair).collect(),
                intersections: found.into_iter().map(|i| (i, true)).collect(),
                detection,
                line,
                segment,
            }
        })
        .collect()
}

/// Runs Sec. IV on one scan (laser frame).
pub fn detect(scan: &Scan, params: &ZhuParams) -> Vec<ZhuDetection> {
    detect_with(scan, params, symmetric_pairs)
}

/// Sec. IV with a given pair search.
pub(crate) fn detect_with(
    scan: &Scan,
    params: &ZhuParams,
    pairs_of: PairSearch,
) -> Vec<ZhuDetection> {
    let found = detection_points(scan, params.intensity_threshold);
    if found.is_empty() {
        // Most frames see no mirror head on: skip placing the points.
        return Vec::new();
    }
    let returns: Vec<(usize, Point2)> = (0..scan.len())
        .filter_map(|i| scan.point(i).map(|p| (i, p)))
        .collect();
    found
        .into_iter()
        .map(|detection| detect_at(detection, scan, &returns, params, pairs_of))
        .collect()
}

/// A symmetric-pair search: indices `(laser side, far side)` into the line points.
pub(crate) type PairSearch = fn(&[LinePoint], &ZhuParams) -> Vec<(usize, usize)>;

/// The steps after the detection point; `pairs_of` finds the symmetric pairs
/// (the fast search here, the plain loops in [`reference`]).
pub(crate) fn detect_at(
    detection: DetectionPoint,
    scan: &Scan,
    returns: &[(usize, Point2)],
    params: &ZhuParams,
    pairs_of: PairSearch,
) -> ZhuDetection {
    let line = candidate_line(&detection);
    let points = line_points(returns, &line);
    let pair_idx = pairs_of(&points, params);
    let crossings = intersections(&points, &pair_idx, &line);
    let s: Vec<f64> = crossings.iter().map(|c| c.s).collect();
    let seed = detection.run_extent(scan, &line);
    let (segment, member) = match mirror_cluster(
        seed,
        &s,
        &ClusterReach::new(params, &line, scan.angle_increment),
    ) {
        Some(((lo, hi), member)) => (Some([line.point_at(lo), line.point_at(hi)]), member),
        None => (None, vec![false; s.len()]),
    };
    ZhuDetection {
        pairs: pair_idx
            .iter()
            .map(|&(a, b)| (points[a].beam, points[b].beam))
            .collect(),
        intersections: crossings.into_iter().zip(member).collect(),
        detection,
        line,
        segment,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A mirror line at `angle` (normal direction) 2 m from the laser; a real point
    /// 1 m in front of it and 0.3 m along, and its reflection 1 m behind it.
    fn mirror_scene(angle_deg: f64) -> (Line2, Vec<(usize, Point2)>) {
        let a = angle_deg.to_radians();
        let n = [a.cos(), a.sin()];
        let t = [-n[1], n[0]];
        let at = |d: f64, s: f64| [n[0] * d + t[0] * s, n[1] * d + t[1] * s];
        let line = Line2 {
            normal: n,
            offset: 2.0,
        };
        let points = vec![
            (0, at(2.0, 0.0)),  // the detection point on the mirror
            (1, at(1.0, 0.3)),  // a real point ...
            (2, at(3.0, 0.3)),  // ... and its reflection
            (3, at(0.5, -0.2)), // another real point ...
            (4, at(3.5, -0.2)), // ... and its reflection
            (5, at(1.5, 2.0)),  // an unrelated point
            (6, at(2.05, 0.1)), // within d_min of the line: never paired
        ];
        (line, points)
    }

    #[test]
    fn pairs_and_reflection_points_by_hand_for_three_orientations() {
        // A vertical mirror (normal 0 deg), a horizontal one (90 deg) and one at 30 deg.
        for angle in [0.0, 90.0, 30.0] {
            let (line, pts) = mirror_scene(angle);
            let lp = line_points(&pts, &line);
            let pairs = symmetric_pairs(&lp, &ZhuParams::default());
            assert_eq!(pairs, vec![(1, 2), (3, 4)], "{angle} deg");
            let xs = intersections(&lp, &pairs, &line);
            // The ray to (d 3, s 0.3) crosses the line at 2/3 of the way: s = 0.2;
            // the ray to (d 3.5, s -0.2) at 4/7: s = -0.8/7.
            assert!((xs[0].s - 0.2).abs() < 1e-12, "{angle}: {}", xs[0].s);
            assert!((xs[1].s + 0.8 / 7.0).abs() < 1e-12, "{angle}: {}", xs[1].s);
            assert!(line.distance(xs[0].point).abs() < 1e-12);
        }
    }

    #[test]
    fn the_pair_angle_tolerance_is_the_papers() {
        let (line, _) = mirror_scene(30.0);
        let p = ZhuParams::default();
        let n = line.normal;
        let t = line.tangent();
        let pt = |d: f64, s: f64| {
            let q = [n[0] * d + t[0] * s, n[1] * d + t[1] * s];
            LinePoint {
                beam: 0,
                point: q,
                s: line.along(q),
                d: line.distance(q),
            }
        };
        // 2 m apart across the line, turned by 1.9 deg: a pair; by 2.2 deg: not.
        let near = pt(1.0, 0.0);
        for (eps, expected) in [(1.9f64, true), (2.2, false), (-1.9, true), (-2.0, false)] {
            let far = pt(3.0, 2.0 * eps.to_radians().tan());
            assert_eq!(
                is_pair(&near, &far, p.pair_tan_bounds(), &p),
                expected,
                "{eps} deg"
            );
        }
    }
}
