//! `/tf` beside `/tf_static`, as tf2's buffer holds them: a frame's moving
//! transform is a series of stamped poses in its parent, looked up at a
//! time by interpolating between the two stamps around it (linear in the
//! translation, spherical in the rotation) and refused outside the series
//! (tf2's extrapolation error); static transforms hold at every time. This
//! is where a robot that writes no pose topic keeps its poses (a SLAM or
//! localization node's `map` -> `odom` over the drive's `odom` ->
//! `base_link`), and where ROS 1's `static_transform_publisher` kept mounts.

use std::collections::HashMap;

use nalgebra::Isometry3;

use super::TransformStampedMsg;
use super::tf_tree::{TfTree, frame_name, transform_of};

/// Frames further from their root than this are taken as a loop (as in
/// [`TfTree`]).
const MAX_DEPTH: usize = 100;

/// A transform that moves less than this over a whole recording is a
/// mount published on `/tf` (metres, and radians of rotation).
const FIXED_TOLERANCE: f64 = 1e-6;

/// Poses by stamp (ns), in stamp order.
pub type StampedPoses = Vec<(i64, Isometry3<f64>)>;

/// One frame's moving transform: its parent and its poses there, by stamp.
#[derive(Debug, Clone)]
struct MovingEdge {
    parent: String,
    /// In stamp order once [`TfBuffer::settle`] ran.
    samples: StampedPoses,
}

/// Why a lookup failed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum TfLookupError {
    /// `child`'s transform in `parent` is given from `first` to `last` (ns)
    /// only, and the time asked for lies outside.
    Extrapolation {
        /// The moving frame's parent.
        parent: String,
        /// The moving frame.
        child: String,
        /// First stamp given.
        first: i64,
        /// Last stamp given.
        last: i64,
    },
    /// The frames loop above the frame asked for.
    Loop,
    /// The two frames are in different trees.
    Unconnected,
}

/// The static transforms and the moving ones of a recording.
#[derive(Debug, Clone, Default)]
pub struct TfBuffer {
    /// The static transforms (`/tf_static`).
    pub statics: TfTree,
    /// Child frame -> its moving transforms (`/tf`).
    moving: HashMap<String, MovingEdge>,
}

impl TfBuffer {
    /// Adds a moving transform (`/tf`), or says why it is refused: what tf2
    /// would refuse ([`transform_of`]), or a frame moved under a second
    /// parent (tf2 would follow it; mirrorscope keeps a frame's first).
    /// Call [`TfBuffer::settle`] after the last.
    pub fn insert_moving(&mut self, t: &TransformStampedMsg) -> Result<(), String> {
        let (parent, child, pose) = transform_of(t)?;
        let stamp = t.header.stamp.to_ns();
        let edge = self.moving.entry(child.clone()).or_insert(MovingEdge {
            parent: parent.clone(),
            samples: Vec::new(),
        });
        if edge.parent != parent {
            return Err(format!(
                "`{child}` is moved under `{parent}` after `{}`: mirrorscope keeps a frame's first parent",
                edge.parent
            ));
        }
        edge.samples.push((stamp, pose));
        Ok(())
    }

    /// Puts each moving transform's poses in stamp order; of two with the
    /// same stamp the later in the file stands (as tf2 replaces it).
    pub fn settle(&mut self) {
        for edge in self.moving.values_mut() {
            // Stable: equal stamps keep file order, and the last of each run is kept.
            edge.samples.sort_by_key(|s| s.0);
            let mut kept: StampedPoses = Vec::with_capacity(edge.samples.len());
            for s in edge.samples.drain(..) {
                match kept.last_mut() {
                    Some(last) if last.0 == s.0 => *last = s,
                    _ => kept.push(s),
                }
            }
            edge.samples = kept;
        }
    }

    /// Whether no moving transform was given.
    pub fn has_no_moving(&self) -> bool {
        self.moving.is_empty()
    }

    /// Whether any transform, static or moving, names `frame`.
    pub fn contains(&self, frame: &str) -> bool {
        let frame = frame_name(frame);
        self.statics.contains(frame)
            || self.moving.contains_key(frame)
            || self.moving.values().any(|e| e.parent == frame)
    }

    /// The moving transforms that never move (within a micrometre and a
    /// microradian over the recording), as (parent, child, pose): mounts
    /// published on `/tf`.
    pub fn fixed_moving(&self) -> Vec<(String, String, Isometry3<f64>)> {
        let mut out: Vec<_> = self
            .moving
            .iter()
            .filter(|(_, e)| e.is_fixed())
            .filter_map(|(child, e)| Some((e.parent.clone(), child.clone(), e.samples.first()?.1)))
            .collect();
        out.sort_by(|a, b| a.1.cmp(&b.1));
        out
    }

    /// The moving frames on the way from `frame` up to its root, nearest first.
    pub fn moving_above(&self, frame: &str) -> Vec<(String, String)> {
        self.chain(frame)
            .into_iter()
            .filter(|(_, moving)| *moving)
            .filter_map(|(child, _)| {
                let e = self.moving.get(&child)?;
                Some((e.parent.clone(), child))
            })
            .collect()
    }

    /// The frames from `frame` up to (not including) its root, each with
    /// whether its transform moves; a loop ends the walk.
    fn chain(&self, frame: &str) -> Vec<(String, bool)> {
        let mut out = Vec::new();
        let mut at = frame_name(frame).to_string();
        for _ in 0..MAX_DEPTH {
            let parent = match self.moving.get(&at) {
                Some(e) => {
                    out.push((at.clone(), true));
                    e.parent.clone()
                }
                None => match self.statics.parent_of(&at) {
                    Some((p, _)) => {
                        out.push((at.clone(), false));
                        p.to_string()
                    }
                    None => return out,
                },
            };
            at = parent;
        }
        out
    }

    /// The root of `frame`'s tree and `frame`'s pose in it at `t` (ns).
    pub fn in_root_at(
        &self,
        frame: &str,
        t: i64,
    ) -> Result<(String, Isometry3<f64>), TfLookupError> {
        let mut at = frame_name(frame).to_string();
        let mut pose = Isometry3::identity();
        for _ in 0..MAX_DEPTH {
            let (parent, in_parent) = match self.moving.get(&at) {
                Some(e) => (e.parent.clone(), e.at(&at, t)?),
                None => match self.statics.parent_of(&at) {
                    Some((p, in_parent)) => (p.to_string(), *in_parent),
                    None => return Ok((at, pose)),
                },
            };
            pose = in_parent * pose;
            at = parent;
        }
        Err(TfLookupError::Loop)
    }

    /// The pose of `to` in `from` at `t` (ns), tf2's `lookupTransform(from, to, t)`.
    pub fn between_at(
        &self,
        from: &str,
        to: &str,
        t: i64,
    ) -> Result<Isometry3<f64>, TfLookupError> {
        let (root_a, a) = self.in_root_at(from, t)?;
        let (root_b, b) = self.in_root_at(to, t)?;
        if root_a != root_b {
            return Err(TfLookupError::Unconnected);
        }
        Ok(a.inverse() * b)
    }

    /// The root of `frame`'s tree, the moving transforms above `frame`, and
    /// the span (ns) all of them cover (`from > to` when they share no
    /// stamp): what [`TfBuffer::track`] composes, without composing it.
    /// `None` when no transform above `frame` moves (a mount published on
    /// `/tf` does not), or the frames loop.
    pub fn moving_span(&self, frame: &str) -> Option<(String, i64, i64)> {
        let (root, edges) = self.moving_edges_above(frame)?;
        let (from, to) = common_span(&edges)?;
        Some((root, from, to))
    }

    /// The root of `frame`'s tree and the moving transforms above `frame`,
    /// when one of them moves and the frames do not loop.
    fn moving_edges_above(&self, frame: &str) -> Option<(String, Vec<&MovingEdge>)> {
        let chain = self.chain(frame);
        if chain.len() >= MAX_DEPTH {
            return None;
        }
        let root = self.parent_frame(&chain.last()?.0)?;
        let edges: Vec<&MovingEdge> = chain
            .iter()
            .filter(|(_, moving)| *moving)
            .filter_map(|(child, _)| self.moving.get(child))
            .collect();
        if edges.iter().all(|e| e.is_fixed()) {
            return None;
        }
        Some((root, edges))
    }

    /// `frame`'s poses in the root of its tree over time: one at each stamp
    /// of a moving transform above it, within the span every one of those
    /// covers (outside it tf2 would refuse to extrapolate). `None` as for
    /// [`TfBuffer::moving_span`].
    pub fn track(&self, frame: &str) -> Option<(String, StampedPoses)> {
        let (root, edges) = self.moving_edges_above(frame)?;
        let (from, to) = common_span(&edges)?;
        let mut times: Vec<i64> = edges
            .iter()
            .flat_map(|e| e.samples.iter().map(|s| s.0))
            .filter(|t| (from..=to).contains(t))
            .collect();
        times.sort_unstable();
        times.dedup();
        let poses = times
            .into_iter()
            .filter_map(|t| Some((t, self.in_root_at(frame, t).ok()?.1)))
            .collect();
        Some((root, poses))
    }

    /// `child`'s parent, moving or static.
    fn parent_frame(&self, child: &str) -> Option<String> {
        match self.moving.get(child) {
            Some(e) => Some(e.parent.clone()),
            None => self.statics.parent_of(child).map(|(p, _)| p.to_string()),
        }
    }
}

/// From the latest first stamp of `edges` to the earliest last one.
fn common_span(edges: &[&MovingEdge]) -> Option<(i64, i64)> {
    let from = edges
        .iter()
        .filter_map(|e| e.samples.first())
        .map(|s| s.0)
        .max()?;
    let to = edges
        .iter()
        .filter_map(|e| e.samples.last())
        .map(|s| s.0)
        .min()?;
    Some((from, to))
}

impl MovingEdge {
    /// Whether it never moves (a mount published on `/tf`).
    fn is_fixed(&self) -> bool {
        let Some(&(_, first)) = self.samples.first() else {
            return true;
        };
        self.samples.iter().all(|(_, p)| {
            (p.translation.vector - first.translation.vector).norm() <= FIXED_TOLERANCE
                && p.rotation.angle_to(&first.rotation) <= FIXED_TOLERANCE
        })
    }

    /// The pose at `t`: a given stamp's exactly, between two interpolated
    /// (tf2: linear translation, spherical rotation), outside refused.
    fn at(&self, child: &str, t: i64) -> Result<Isometry3<f64>, TfLookupError> {
        let s = &self.samples;
        let outside = || TfLookupError::Extrapolation {
            parent: self.parent.clone(),
            child: child.to_string(),
            first: s.first().map_or(0, |f| f.0),
            last: s.last().map_or(0, |l| l.0),
        };
        let k = s.partition_point(|(stamp, _)| *stamp < t);
        match (k.checked_sub(1).and_then(|j| s.get(j)), s.get(k)) {
            (_, Some(&(stamp, pose))) if stamp == t => Ok(pose),
            (Some(&(t0, a)), Some(&(t1, b))) => {
                let f = (t - t0) as f64 / (t1 - t0) as f64;
                // Rotations half a turn apart have no one shortest way round:
                // normalised linear interpolation (tf2's slerp picks one too).
                Ok(a.try_lerp_slerp(&b, f, 1e-12).unwrap_or_else(|| {
                    let r = a.rotation.nlerp(&b.rotation, f);
                    let v = a.translation.vector.lerp(&b.translation.vector, f);
                    Isometry3::from_parts(v.into(), r)
                }))
            }
            _ => Err(outside()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::ros::{Quaternion, planar, transform_msg};
    use std::f64::consts::FRAC_PI_2;

    /// A transform at `t` seconds, turned `yaw` about z.
    fn tf(parent: &str, child: &str, t: f64, xyz: [f64; 3], yaw: f64) -> TransformStampedMsg {
        let stamp = (t * 1e9).round() as i64;
        transform_msg(stamp, parent, child, xyz, Quaternion::from_yaw(yaw))
    }

    const S: i64 = 1_000_000_000;

    fn buffer(moving: &[TransformStampedMsg], statics: &[TransformStampedMsg]) -> TfBuffer {
        let mut b = TfBuffer::default();
        for t in statics {
            b.statics.insert(t).unwrap();
        }
        for t in moving {
            b.insert_moving(t).unwrap();
        }
        b.settle();
        b
    }

    #[test]
    fn a_moving_frame_is_interpolated_between_its_stamps_by_hand() {
        // odom -> base_link at 1 s: (0, 0), facing ahead; at 3 s: (2, 4),
        // a quarter turn left. At 1.5 s, a quarter of the way: (0.5, 1)
        // turned 22.5 deg (one rotation about z: the slerp is linear in yaw).
        let b = buffer(
            &[
                tf("odom", "base_link", 3.0, [2.0, 4.0, 0.0], FRAC_PI_2),
                tf("odom", "base_link", 1.0, [0.0, 0.0, 0.0], 0.0),
            ],
            &[],
        );
        let (root, p) = b.in_root_at("base_link", 3 * S / 2).unwrap();
        let p = planar(&p).pose;
        assert_eq!(root, "odom");
        assert!((p.x - 0.5).abs() < 1e-12 && (p.y - 1.0).abs() < 1e-12);
        assert!((p.yaw - 22.5f64.to_radians()).abs() < 1e-12, "{p:?}");
        // At a stamp, that stamp's pose; before the first or after the last, refused.
        let p = planar(&b.in_root_at("base_link", 3 * S).unwrap().1).pose;
        assert!((p.x - 2.0).abs() < 1e-12 && (p.yaw - FRAC_PI_2).abs() < 1e-12);
        let early = b.in_root_at("base_link", S - 1).unwrap_err();
        assert_eq!(
            early,
            TfLookupError::Extrapolation {
                parent: "odom".into(),
                child: "base_link".into(),
                first: S,
                last: 3 * S
            }
        );
        assert!(b.in_root_at("base_link", 3 * S + 1).is_err());
    }

    #[test]
    fn a_pose_track_composes_the_localization_over_the_odometry() {
        // map -> odom: the odometry's frame (1, 0) in the map, turned a
        // quarter left, given at 0 s and 10 s (it holds still). odom ->
        // base_footprint at 2, 4, 6 s: (1, 0), (2, 0), (3, 0). base_footprint
        // -> base_link static, 0.1 m up. By hand base_link is at (1, 1),
        // (1, 2), (1, 3) in the map, facing +y (the odometry's x turned).
        let b = buffer(
            &[
                tf("map", "odom", 0.0, [1.0, 0.0, 0.0], FRAC_PI_2),
                tf("map", "odom", 10.0, [1.0, 0.0, 0.0], FRAC_PI_2),
                tf("odom", "base_footprint", 2.0, [1.0, 0.0, 0.0], 0.0),
                tf("odom", "base_footprint", 4.0, [2.0, 0.0, 0.0], 0.0),
                tf("odom", "base_footprint", 6.0, [3.0, 0.0, 0.0], 0.0),
            ],
            &[tf("base_footprint", "base_link", 0.0, [0.0, 0.0, 0.1], 0.0)],
        );
        let (root, track) = b.track("base_link").unwrap();
        assert_eq!(root, "map");
        // The map's 0 s and 10 s lie outside the odometry's 2..6 s span.
        let times: Vec<i64> = track.iter().map(|s| s.0).collect();
        assert_eq!(times, [2 * S, 4 * S, 6 * S]);
        for (k, (_, pose)) in track.iter().enumerate() {
            let p = planar(pose).pose;
            let want = (k + 1) as f64;
            assert!(
                (p.x - 1.0).abs() < 1e-12 && (p.y - want).abs() < 1e-12,
                "{p:?}"
            );
            assert!((p.yaw - FRAC_PI_2).abs() < 1e-12);
        }
        assert_eq!(
            b.moving_above("base_link"),
            [
                ("odom".to_string(), "base_footprint".to_string()),
                ("map".to_string(), "odom".to_string())
            ]
        );
        // The root has nothing above it.
        assert!(b.track("map").is_none());
    }

    #[test]
    fn a_mount_published_on_tf_is_fixed_and_a_moving_one_is_not() {
        let b = buffer(
            &[
                tf("base_link", "laser", 0.0, [0.2, 0.0, 0.3], 0.0),
                tf("base_link", "laser", 0.1, [0.2, 0.0, 0.3], 0.0),
                tf("base_link", "/laser", 0.2, [0.2, 0.0, 0.3], 0.0),
                tf("odom", "base_link", 0.0, [0.0, 0.0, 0.0], 0.0),
                tf("odom", "base_link", 0.1, [0.01, 0.0, 0.0], 0.0),
            ],
            &[],
        );
        let fixed = b.fixed_moving();
        assert_eq!(fixed.len(), 1);
        assert_eq!(
            (fixed[0].0.as_str(), fixed[0].1.as_str()),
            ("base_link", "laser")
        );
        assert!((fixed[0].2.translation.x - 0.2).abs() < 1e-12);
        // Through both: the laser 0.2 m ahead of base_link at 0.05 s.
        let m = b.between_at("base_link", "laser", S / 20).unwrap();
        assert!((m.translation.x - 0.2).abs() < 1e-12);
        assert_eq!(
            b.between_at("base_link", "sonar", 0),
            Err(TfLookupError::Unconnected)
        );
        // A mount that never moves places no robot: the laser's track is
        // none, base_link's is odom's.
        assert_eq!(b.track("laser").map(|t| t.0), Some("odom".to_string()));
        let only_mount = buffer(&[tf("base_link", "laser", 0.0, [0.2, 0.0, 0.3], 0.0)], &[]);
        assert!(only_mount.track("laser").is_none());
    }

    #[test]
    fn a_second_parent_and_a_repeated_stamp() {
        let mut b = TfBuffer::default();
        b.insert_moving(&tf("odom", "base_link", 1.0, [1.0, 0.0, 0.0], 0.0))
            .unwrap();
        let why = b
            .insert_moving(&tf("map", "base_link", 2.0, [0.0; 3], 0.0))
            .unwrap_err();
        assert!(
            why.contains("`base_link` is moved under `map` after `odom`"),
            "{why}"
        );
        // The same stamp again: the later one stands.
        b.insert_moving(&tf("odom", "base_link", 1.0, [5.0, 0.0, 0.0], 0.0))
            .unwrap();
        b.settle();
        let p = b.in_root_at("base_link", S).unwrap().1;
        assert!((p.translation.x - 5.0).abs() < 1e-12);
        // A loop ends.
        b.insert_moving(&tf("base_link", "odom", 1.0, [0.0; 3], 0.0))
            .unwrap();
        b.settle();
        assert_eq!(b.in_root_at("odom", S), Err(TfLookupError::Loop));
        assert!(b.track("odom").is_none());
    }
}
