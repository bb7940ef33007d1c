//! Zhu et al. 2024, Sec. IV-D: reflection points closer than `d_limit` along
//! the line form a cluster; the cluster that holds the detection point is the
//! mirror segment.

/// The cluster grown from `seed` (the extent along the line of the head-on
/// run's hits, see [`super::DetectionPoint::run_extent`]) among positions `s`
/// (along the line): its extent `(s_lo, s_hi)` and which positions belong to
/// it. Every beam of the run is a detection point of Eq. 1 and lies on the
/// mirror, so the cluster holds them all; seeding it with the one beam alone
/// would leave a hole of the run's width around it, where the beams returned
/// the mirror itself instead of a reflection. `None` when no reflection point
/// joins the seed (no segment to speak of).
pub fn mirror_cluster(
    seed: (f64, f64),
    s: &[f64],
    d_limit: f64,
) -> Option<((f64, f64), Vec<bool>)> {
    let mut sorted = s.to_vec();
    sorted.sort_by(f64::total_cmp);
    let (mut lo, mut hi) = seed;
    // Walk outwards from the seed while consecutive gaps stay within d_limit.
    let below = sorted.partition_point(|&v| v < lo);
    for &v in sorted[..below].iter().rev() {
        if lo - v > d_limit {
            break;
        }
        lo = v;
    }
    let above = sorted.partition_point(|&v| v <= hi);
    for &v in &sorted[above..] {
        if v - hi > d_limit {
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
        let s = [0.10, 0.12, 0.14, 0.30, 0.31, -0.02];
        let ((lo, hi), member) = mirror_cluster((0.11, 0.11), &s, 0.03).unwrap();
        assert_eq!((lo, hi), (0.10, 0.14));
        assert_eq!(member, vec![true, true, true, false, false, false]);
        // The detection point alone is no segment.
        assert!(mirror_cluster((0.5, 0.5), &s, 0.03).is_none());
        // It may itself bridge two groups.
        let ((lo, hi), _) = mirror_cluster((0.2, 0.2), &[0.18, 0.22], 0.03).unwrap();
        assert_eq!((lo, hi), (0.18, 0.22));
        // A run 0.16..0.26 wide reaches the group at 0.30 that its middle (0.21)
        // alone would not, and the seed itself is within the extent.
        assert!(mirror_cluster((0.21, 0.21), &s, 0.03).is_none());
        let ((lo, hi), member) = mirror_cluster((0.16, 0.28), &s, 0.03).unwrap();
        assert_eq!((lo, hi), (0.10, 0.31));
        assert_eq!(member, vec![true, true, true, true, true, false]);
        // A seed no reflection point reaches is no segment either.
        assert!(mirror_cluster((0.5, 0.6), &s, 0.03).is_none());
    }
}
