//! Zhu et al. 2024, Sec. IV-D: reflection points closer than `d_limit` along
//! the line form a cluster; the cluster that holds the detection point is the
//! mirror segment.
//!
//! Each reflection point is where a beam crosses the candidate line, so the
//! points lie one beam spacing apart at best. The paper's 3 cm assumes beams
//! denser than that at the mirror. A 0.5-degree laser spreads its crossings
//! wider than 3 cm beyond 3.4 m head on, a 1-degree laser (a TurtleBot's)
//! beyond 1.7 m, and then no cluster forms at all. [`ClusterReach`] also joins
//! points up to `d_limit_beams` beam spacings apart.

use super::ZhuParams;
use crate::detect::Line2;

/// How far along the candidate line a reflection point may lie from the
/// cluster's end and still join it: the paper's `d_limit`, or
/// `d_limit_beams` times the spacing of the beams' crossings there, whichever
/// is larger.
///
/// A beam at angle `phi` from the line's normal crosses it at
/// `s = rho tan(phi)` (`rho`: the line's distance from the laser, `s`: from
/// the foot of the perpendicular), so neighbouring beams `delta` apart cross
/// `ds = delta (rho^2 + s^2) / rho` apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClusterReach {
    d_limit: f64,
    beams: f64,
    rho: f64,
    increment: f64,
}

impl ClusterReach {
    /// The reach along `line` (laser frame) of a sweep whose beams are
    /// `angle_increment` apart.
    pub fn new(params: &ZhuParams, line: &Line2, angle_increment: f32) -> Self {
        Self {
            d_limit: params.d_limit,
            beams: params.d_limit_beams,
            // The line passes through a return, so it lies off the laser; the
            // floor only keeps a degenerate line from dividing by zero.
            rho: line.offset.abs().max(1e-9),
            increment: (angle_increment as f64).abs(),
        }
    }

    /// The spacing of neighbouring beams' crossings at position `s` along the line.
    pub fn beam_spacing(&self, s: f64) -> f64 {
        self.increment * (self.rho * self.rho + s * s) / self.rho
    }

    /// The reach to a reflection point at position `s` along the line.
    pub fn at(&self, s: f64) -> f64 {
        self.d_limit.max(self.beams * self.beam_spacing(s))
    }
}

/// The cluster grown from `seed` (the extent along the line of the head-on
/// run's hits, see [`super::DetectionPoint::run_extent`]) among positions `s`
/// (along the line): its extent `(s_lo, s_hi)` and which positions belong to
/// it. Every beam of the run is a detection point of Eq. 1 and lies on the
/// mirror, so the cluster holds them all; seeding it with the one beam alone
/// would leave a hole of the run's width around it, where the beams returned
/// the mirror itself instead of a reflection. A point joins when it lies
/// within `reach` of the cluster's end. `None` when no reflection point
/// joins the seed (no segment to speak of).
pub fn mirror_cluster(
    seed: (f64, f64),
    s: &[f64],
    reach: &ClusterReach,
) -> Option<((f64, f64), Vec<bool>)> {
    let mut sorted = s.to_vec();
    sorted.sort_by(f64::total_cmp);
    let (mut lo, mut hi) = seed;
    // Walk outwards from the seed while each next point stays within reach.
    let below = sorted.partition_point(|&v| v < lo);
    for &v in sorted[..below].iter().rev() {
        if lo - v > reach.at(v) {
            break;
        }
        lo = v;
    }
    let above = sorted.partition_point(|&v| v <= hi);
    for &v in &sorted[above..] {
        if v - hi > reach.at(v) {
            break;
        }
        hi = v;
    }
    let member: Vec<bool> = s.iter().map(|&v| v >= lo && v <= hi).collect();
    member.contains(&true).then_some(((lo, hi), member))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clusters_split_at_gaps_wider_than_d_limit() {
        // Beams far denser than d_limit: the paper's clustering.
        let reach = ClusterReach {
            d_limit: 0.03,
            beams: 1.5,
            rho: 1.0,
            increment: 1e-4,
        };
        let s = [0.10, 0.12, 0.14, 0.30, 0.31, -0.02];
        let ((lo, hi), member) = mirror_cluster((0.11, 0.11), &s, &reach).unwrap();
        assert_eq!((lo, hi), (0.10, 0.14));
        assert_eq!(member, vec![true, true, true, false, false, false]);
        // The detection point alone is no segment.
        assert!(mirror_cluster((0.5, 0.5), &s, &reach).is_none());
        // It may itself bridge two groups.
        let ((lo, hi), _) = mirror_cluster((0.2, 0.2), &[0.18, 0.22], &reach).unwrap();
        assert_eq!((lo, hi), (0.18, 0.22));
        // A run 0.16..0.26 wide reaches the group at 0.30 that its middle (0.21)
        // alone would not, and the seed itself is within the extent.
        assert!(mirror_cluster((0.21, 0.21), &s, &reach).is_none());
        let ((lo, hi), member) = mirror_cluster((0.16, 0.28), &s, &reach).unwrap();
        assert_eq!((lo, hi), (0.10, 0.31));
        assert_eq!(member, vec![true, true, true, true, true, false]);
        // A seed no reflection point reaches is no segment either.
        assert!(mirror_cluster((0.5, 0.6), &s, &reach).is_none());
    }

    /// A 1-degree laser 3.35 m in front of the line (the lab's second mirror
    /// seen head on): neighbouring crossings lie 3.35 * pi / 180 = 0.05847 m
    /// apart at the foot, wider than d_limit, and (3.35^2 + 0.3^2) / 3.35 *
    /// pi / 180 = 0.05894 m apart 0.3 m along.
    #[test]
    fn the_reach_is_a_beam_spacing_and_a_half_where_beams_are_sparser_than_d_limit() {
        let params = ZhuParams::default();
        let line = Line2::through([3.35, 0.0], [1.0, 0.0]);
        let one_degree = ClusterReach::new(&params, &line, 1f32.to_radians());
        assert!((one_degree.beam_spacing(0.0) - 0.058469).abs() < 1e-6);
        assert!((one_degree.beam_spacing(0.3) - 0.058938).abs() < 1e-6);
        assert!((one_degree.at(0.0) - 1.5 * 0.058469).abs() < 2e-6);
        // A 0.25-degree laser spaces them 1.46 cm apart: d_limit decides.
        let quarter = ClusterReach::new(&params, &line, -0.25f32.to_radians());
        assert!((quarter.beam_spacing(0.0) - 0.014617).abs() < 1e-6);
        assert_eq!(quarter.at(0.0), 0.03);

        // The crossings of beams k degrees off the normal, k = -5..=5, the
        // head-on beam the seed: all join.
        let crossing = |k: i32| 3.35 * (k as f64).to_radians().tan();
        let all: Vec<f64> = (-5..=5).filter(|&k| k != 0).map(crossing).collect();
        let ((lo, hi), member) = mirror_cluster((0.0, 0.0), &all, &one_degree).unwrap();
        assert_eq!((lo, hi), (crossing(-5), crossing(5)));
        assert!(member.iter().all(|&m| m));
        // Beam 3 without a pair leaves two spacings between beams 2 and 4.
        let holed: Vec<f64> = all.iter().copied().filter(|&v| v != crossing(3)).collect();
        let ((lo, hi), _) = mirror_cluster((0.0, 0.0), &holed, &one_degree).unwrap();
        assert_eq!((lo, hi), (crossing(-5), crossing(2)));
        // The paper's d_limit alone joins none of them.
        let paper = ClusterReach::new(
            &ZhuParams {
                d_limit_beams: 0.0,
                ..params
            },
            &line,
            1f32.to_radians(),
        );
        assert!(mirror_cluster((0.0, 0.0), &all, &paper).is_none());
    }
}
