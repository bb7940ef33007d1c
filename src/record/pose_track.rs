//! A time series of poses and interpolation into it.

use crate::geom::Pose2;

/// Stamped poses sorted by time, queried by interpolation.
#[derive(Debug, Clone, Default)]
pub struct PoseTrack {
    stamps: Vec<i64>,
    poses: Vec<Pose2>,
}

impl PoseTrack {
    /// Builds a track; samples are sorted by stamp, non-finite poses are dropped,
    /// and of several samples with the same stamp the first is kept.
    pub fn new(mut samples: Vec<(i64, Pose2)>) -> Self {
        samples.retain(|(_, p)| p.is_finite());
        samples.sort_by_key(|(t, _)| *t);
        samples.dedup_by_key(|(t, _)| *t);
        let (stamps, poses) = samples.into_iter().unzip();
        Self { stamps, poses }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.stamps.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.stamps.is_empty()
    }

    /// The pose at `t` (ns): linear in x, y, shortest arc in yaw between the two
    /// neighbouring samples; `None` outside `[first, last]`.
    pub fn at(&self, t: i64) -> Option<Pose2> {
        let first = *self.stamps.first()?;
        let last = *self.stamps.last()?;
        if t < first || t > last {
            return None;
        }
        let k = self.stamps.partition_point(|&s| s <= t);
        // stamps[k - 1] <= t, and k - 1 is valid because t >= first.
        let i = k - 1;
        if i + 1 >= self.stamps.len() || self.stamps[i] == t {
            return Some(self.poses[i]);
        }
        let (t0, t1) = (self.stamps[i], self.stamps[i + 1]);
        let u = (t - t0) as f64 / (t1 - t0) as f64;
        Some(self.poses[i].interpolate(&self.poses[i + 1], u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_samples_and_refuses_outside() {
        let track = PoseTrack::new(vec![
            (2_000, Pose2::new(2.0, 0.0, 0.0)),
            (0, Pose2::new(0.0, 0.0, 0.0)),
        ]);
        let mid = track.at(500).unwrap();
        assert!((mid.x - 0.5).abs() < 1e-12);
        assert_eq!(track.at(2_000).unwrap().x, 2.0);
        assert_eq!(track.at(0).unwrap().x, 0.0);
        assert!(track.at(-1).is_none());
        assert!(track.at(2_001).is_none());
    }

    #[test]
    fn drops_non_finite_and_duplicate_samples() {
        let track = PoseTrack::new(vec![
            (0, Pose2::new(0.0, 0.0, 0.0)),
            (0, Pose2::new(9.0, 0.0, 0.0)),
            (10, Pose2::new(f64::NAN, 0.0, 0.0)),
        ]);
        assert_eq!(track.len(), 1);
        assert_eq!(track.at(0).unwrap().x, 0.0);
    }
}
