//! Zhu et al. 2024, Sec. IV-D: reflection points closer than `d_limit` along
//! the line form a cluster; the cluster that holds the detection point is the
//! mirror segment.

/// The cluster around `s_detection` among positions `s` (along the line):
/// its extent `(s_lo, s_hi)` and which positions belong to it. `None` when
/// nothing but the detection point is in it (no segment to speak of).
pub fn mirror_cluster(
    s_detection: f64,
    s: &[f64],
    d_limit: f64,
) -> Option<((f64, f64), Vec<bool>)> {
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by(|&a, &b| s[a].total_cmp(&s[b]));
    // Walk outwards from the detection point while consecutive gaps stay within d_limit.
    let mut sorted: Vec<f64> = order.iter().map(|&i| s[i]).collect();
    let at = sorted.partition_point(|&v| v < s_detection);
    sorted.insert(at, s_detection);
    let (mut lo, mut hi) = (at, at);
    while lo > 0 && sorted[lo] - sorted[lo - 1] <= d_limit {
        lo -= 1;
    }
    while hi + 1 < sorted.len() && sorted[hi + 1] - sorted[hi] <= d_limit {
        hi += 1;
    }
    if hi == lo {
        return None;
    }
    let (s_lo, s_hi) = (sorted[lo], sorted[hi]);
    let member = s.iter().map(|&v| v >= s_lo && v <= s_hi).collect();
    Some(((s_lo, s_hi), member))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clusters_split_at_gaps_wider_than_d_limit() {
        let s = [0.10, 0.12, 0.14, 0.30, 0.31, -0.02];
        let ((lo, hi), member) = mirror_cluster(0.11, &s, 0.03).unwrap();
        assert_eq!((lo, hi), (0.10, 0.14));
        assert_eq!(member, vec![true, true, true, false, false, false]);
        // The detection point alone is no segment.
        assert!(mirror_cluster(0.5, &s, 0.03).is_none());
        // It may itself bridge two groups.
        let ((lo, hi), _) = mirror_cluster(0.2, &[0.18, 0.22], 0.03).unwrap();
        assert_eq!((lo, hi), (0.18, 0.22));
    }
}
