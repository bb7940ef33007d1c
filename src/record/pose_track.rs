//! A time series of poses and interpolation into it.

use crate::geom::{Pose2, shortest_arc};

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

    /// [`PoseTrack::at`] at each of `times` (ns; fastest ascending, as a
    /// sweep's beams are) as `[x, y, yaw]`, the yaw not wrapped but within
    /// pi of `yaw_near` (radians), so that a sweep's yaws can be subtracted;
    /// `None` outside the track.
    pub fn along(&self, times: &[i64], yaw_near: f64) -> Vec<Option<[f64; 3]>> {
        let (Some(&first), Some(&last)) = (self.stamps.first(), self.stamps.last()) else {
            return vec![None; times.len()];
        };
        // The segment from sample i the last time lay in, with sample i's
        // yaw unwrapped and the turn to sample i + 1.
        let mut segment: Option<(usize, f64, f64)> = None;
        times
            .iter()
            .map(|&t| {
                if t < first || t > last {
                    return None;
                }
                let inside = |&(i, _, _): &(usize, f64, f64)| {
                    self.stamps[i] <= t && self.stamps.get(i + 1).is_none_or(|&s| t < s)
                };
                let (i, yaw, turn) = match segment.filter(inside) {
                    Some(s) => s,
                    None => {
                        // stamps[i] <= t, and i is valid because t >= first.
                        let i = self.stamps.partition_point(|&s| s <= t) - 1;
                        let yaw = yaw_near + shortest_arc(yaw_near, self.poses[i].yaw);
                        let turn = self
                            .poses
                            .get(i + 1)
                            .map_or(0.0, |q| shortest_arc(self.poses[i].yaw, q.yaw));
                        *segment.insert((i, yaw, turn))
                    }
                };
                let p = self.poses[i];
                let Some(q) = self.poses.get(i + 1).filter(|_| self.stamps[i] != t) else {
                    return Some([p.x, p.y, yaw]);
                };
                let u = (t - self.stamps[i]) as f64 / (self.stamps[i + 1] - self.stamps[i]) as f64;
                Some([p.x + (q.x - p.x) * u, p.y + (q.y - p.y) * u, yaw + turn * u])
            })
            .collect()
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

    #[test]
    fn along_is_at_with_the_yaw_unwrapped() {
        // Turning from 3.0 rad to -3.0 rad the short way: through pi, 0.2832
        // rad in all, while x goes 0 -> 1.
        let track = PoseTrack::new(vec![
            (0, Pose2::new(0.0, 0.0, 3.0)),
            (1_000, Pose2::new(1.0, 0.0, -3.0)),
        ]);
        let turn = std::f64::consts::TAU - 6.0;
        let times = [0, 250, 500, 1_000, 1_001, -1, 400];
        let got = track.along(&times, 3.0);
        for (k, (&t, g)) in times.iter().zip(&got).enumerate() {
            match (track.at(t), g) {
                (None, None) => {}
                (Some(p), Some([x, y, yaw])) => {
                    assert!((p.x - x).abs() < 1e-12 && (p.y - y).abs() < 1e-12, "{k}");
                    assert!(
                        (crate::geom::normalize_angle(*yaw) - p.yaw).abs() < 1e-12,
                        "{k}"
                    );
                }
                other => panic!("time {t}: {other:?}"),
            }
        }
        // Unwrapped: 3.0 + a quarter, a half and all of the turn, past pi.
        for (k, quarter) in [(1, 0.25), (2, 0.5), (3, 1.0)] {
            assert!((got[k].unwrap()[2] - (3.0 + turn * quarter)).abs() < 1e-12);
        }
        assert_eq!(PoseTrack::default().along(&[0, 1], 0.0), vec![None, None]);
    }
}
