//! `/tf_static` as tf2 reads it: a tree of frames, each transform a child's
//! pose in its parent (a later one replacing an earlier), composed along the
//! tree, so that a laser mounted through intermediate frames (`base_link` ->
//! `laser_mount` -> `laser`, as a URDF writes it) is placed where tf2 places
//! it; then laid on the plane the 2D detectors work in ([`planar`]).

use std::collections::HashMap;

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::TransformStampedMsg;
use crate::geom::Pose2;

/// Frames further from their root than this are taken as a loop in the tree
/// (a URDF is a few frames deep; tf2 itself gives up at 1,000,000).
const MAX_DEPTH: usize = 100;

/// A frame's name as tf2 compares it: without ROS 1's leading slash.
pub fn frame_name(id: &str) -> &str {
    id.trim_start_matches('/')
}

/// The static transforms of a recording, by child frame.
#[derive(Debug, Clone, Default)]
pub struct TfTree {
    /// Child frame -> (its parent, the child's pose in the parent).
    parent_of: HashMap<String, (String, Isometry3<f64>)>,
    /// The child frames in the order first given.
    order: Vec<String>,
}

impl TfTree {
    /// Adds `t` (replacing an earlier transform to the same child), or says
    /// why tf2 would refuse it ([`transform_of`]).
    pub fn insert(&mut self, t: &TransformStampedMsg) -> Result<(), String> {
        let (parent, child, pose) = transform_of(t)?;
        self.insert_pose(parent, child, pose);
        Ok(())
    }

    /// Adds `child`'s pose in `parent`, replacing an earlier one to `child`.
    pub fn insert_pose(&mut self, parent: String, child: String, pose: Isometry3<f64>) {
        if !self.parent_of.contains_key(&child) {
            self.order.push(child.clone());
        }
        self.parent_of.insert(child, (parent, pose));
    }

    /// `child`'s parent and `child`'s pose in it, if a transform gives them.
    pub fn parent_of(&self, child: &str) -> Option<(&str, &Isometry3<f64>)> {
        self.parent_of
            .get(frame_name(child))
            .map(|(p, pose)| (p.as_str(), pose))
    }

    /// Whether any transform names `frame` (as child or parent).
    pub fn contains(&self, frame: &str) -> bool {
        let frame = frame_name(frame);
        self.parent_of.contains_key(frame) || self.parent_of.values().any(|(p, _)| p == frame)
    }

    /// The child frames, in the order first given.
    pub fn children(&self) -> impl Iterator<Item = &str> {
        self.order.iter().map(String::as_str)
    }

    /// The root of `frame`'s tree and `frame`'s pose in it; `None` when the
    /// tree loops above `frame`.
    pub fn in_root(&self, frame: &str) -> Option<(String, Isometry3<f64>)> {
        let mut at = frame_name(frame);
        let mut pose = Isometry3::identity();
        for _ in 0..MAX_DEPTH {
            match self.parent_of.get(at) {
                Some((parent, in_parent)) => {
                    pose = in_parent * pose;
                    at = parent;
                }
                None => return Some((at.to_string(), pose)),
            }
        }
        None
    }

    /// The pose of `to` in `from`, when both are in one tree (tf2's lookup of
    /// static transforms: up from each to their root, then across).
    pub fn between(&self, from: &str, to: &str) -> Option<Isometry3<f64>> {
        if frame_name(from) == frame_name(to) {
            return Some(Isometry3::identity());
        }
        let (root_a, a) = self.in_root(from)?;
        let (root_b, b) = self.in_root(to)?;
        (root_a == root_b).then(|| a.inverse() * b)
    }
}

/// `t` as (parent, child, the child's pose in the parent), or why tf2 would
/// refuse it: a non-finite number, a rotation that is not a unit quaternion
/// (all zeros, as an unset message holds), or a frame that is its own parent.
pub fn transform_of(t: &TransformStampedMsg) -> Result<(String, String, Isometry3<f64>), String> {
    let (parent, child) = (
        frame_name(&t.header.frame_id),
        frame_name(&t.child_frame_id),
    );
    if child.is_empty() || parent == child {
        return Err(format!("a transform from `{parent}` to `{child}`"));
    }
    let (p, q) = (t.transform.translation, t.transform.rotation);
    let q = Quaternion::new(q.w, q.x, q.y, q.z);
    if ![p.x, p.y, p.z].iter().all(|v| v.is_finite()) || !q.coords.iter().all(|v| v.is_finite()) {
        return Err(format!("non-finite transform to `{child}`"));
    }
    // tf2 refuses a quaternion this far from unit length (TF_DENORMALIZED_QUATERNION).
    if (q.norm() - 1.0).abs() > 0.01 {
        return Err(format!(
            "the rotation to `{child}` is not a unit quaternion (length {})",
            q.norm()
        ));
    }
    let pose = Isometry3::from_parts(
        Translation3::new(p.x, p.y, p.z),
        UnitQuaternion::from_quaternion(q),
    );
    Ok((parent.to_string(), child.to_string(), pose))
}

/// A sensor's 3D mount as the 2D detectors see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarMount {
    /// Position on the plane and the heading of the sensor's x axis.
    pub pose: Pose2,
    /// Whether the sensor's z axis points down: a laser mounted upside down
    /// sweeps the other way round, its beam at `theta` pointing at `yaw - theta`.
    pub upside_down: bool,
    /// How far the sensor's z axis is from vertical (up or down), degrees: a
    /// tilted laser's beams are laid on the plane as if it were level.
    pub tilt_deg: f64,
}

/// `mount` laid on the plane: the position's x and y, the heading of the
/// sensor's x axis, and which way its z axis points. A rotation `R` with
/// `R z = -z` (upside down) takes the beam `(cos t, sin t, 0)` to
/// `cos t * R x + sin t * R y`, and `R y = R z x R x = -(z x R x)`: the beam
/// at `t` points at `yaw - t`.
pub fn planar(mount: &Isometry3<f64>) -> PlanarMount {
    let x = mount.rotation * Vector3::x();
    let z = mount.rotation * Vector3::z();
    PlanarMount {
        pose: Pose2::new(mount.translation.x, mount.translation.y, x.y.atan2(x.x)),
        upside_down: z.z < 0.0,
        tilt_deg: z.z.abs().min(1.0).acos().to_degrees(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::ros::{Quaternion as QuaternionMsg, transform_msg};
    use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};

    fn tf(parent: &str, child: &str, xyz: [f64; 3], q: [f64; 4]) -> TransformStampedMsg {
        let [x, y, z, w] = q;
        transform_msg(0, parent, child, xyz, QuaternionMsg { x, y, z, w })
    }

    /// A quarter turn about z, as (x, y, z, w).
    const QUARTER: [f64; 4] = [0.0, 0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2];
    /// Half a turn about x (a laser upside down), as (x, y, z, w).
    const ROLL_HALF: [f64; 4] = [1.0, 0.0, 0.0, 0.0];
    const NONE: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

    fn close(a: Pose2, b: Pose2) -> bool {
        (a.x - b.x).abs() < 1e-12
            && (a.y - b.y).abs() < 1e-12
            && crate::geom::normalize_angle(a.yaw - b.yaw).abs() < 1e-12
    }

    #[test]
    fn a_chain_of_two_frames_composes_by_hand() {
        // base_link -> arm: 1 m ahead, turned left a quarter; arm -> laser:
        // 0.5 m along the arm's x (the base's y), turned a quarter more. By
        // hand: the laser at (1, 0.5), facing backwards.
        let mut tree = TfTree::default();
        tree.insert(&tf("base_link", "arm", [1.0, 0.0, 0.2], QUARTER))
            .unwrap();
        tree.insert(&tf("arm", "laser", [0.5, 0.0, 0.1], QUARTER))
            .unwrap();
        let m = planar(&tree.between("base_link", "laser").unwrap());
        assert!(close(m.pose, Pose2::new(1.0, 0.5, PI)), "{m:?}");
        assert!(!m.upside_down && m.tilt_deg < 1e-6);
        // Seen from the arm, only the last hop.
        let m = planar(&tree.between("arm", "laser").unwrap());
        assert!(close(m.pose, Pose2::new(0.5, 0.0, FRAC_PI_2)), "{m:?}");
    }

    #[test]
    fn a_body_below_the_root_is_reached_across_the_tree() {
        // base_footprint -> base_link (0.3 m ahead) and base_footprint ->
        // laser (1 m ahead): from base_link the laser is 0.7 m ahead.
        let mut tree = TfTree::default();
        tree.insert(&tf("base_footprint", "base_link", [0.3, 0.0, 0.1], NONE))
            .unwrap();
        tree.insert(&tf("/base_footprint", "/laser", [1.0, 0.0, 0.2], NONE))
            .unwrap();
        let m = planar(&tree.between("base_link", "laser").unwrap());
        assert!(close(m.pose, Pose2::new(0.7, 0.0, 0.0)), "{m:?}");
        assert!(tree.contains("base_footprint") && tree.contains("/laser"));
        assert_eq!(tree.between("base_link", "sonar_0"), None);
    }

    #[test]
    fn a_laser_upside_down_is_told_and_keeps_its_heading() {
        let mut tree = TfTree::default();
        // Rolled half a turn: facing ahead, upside down.
        tree.insert(&tf("base_link", "laser", [0.2, 0.0, 0.3], ROLL_HALF))
            .unwrap();
        let m = planar(&tree.between("base_link", "laser").unwrap());
        assert!(
            close(m.pose, Pose2::new(0.2, 0.0, 0.0)) && m.upside_down,
            "{m:?}"
        );
        assert!(m.tilt_deg < 1e-6);
        // Pitched half a turn (about y): facing backwards, upside down; the
        // beam at t then points at pi - t (x -> -x, y -> y).
        let pitch = [0.0, 1.0, 0.0, 0.0];
        tree.insert(&tf("base_link", "laser", [0.0; 3], pitch))
            .unwrap();
        let m = planar(&tree.between("base_link", "laser").unwrap());
        assert!(
            close(m.pose, Pose2::new(0.0, 0.0, PI)) && m.upside_down,
            "{m:?}"
        );
        // A quarter turn, then rolled: qz(90) * qx(180) = (x, y, z, w) =
        // (c, c, 0, 0) with c = 1/sqrt(2): facing left, upside down.
        let q = [FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0, 0.0];
        tree.insert(&tf("base_link", "laser", [0.0; 3], q)).unwrap();
        let m = planar(&tree.between("base_link", "laser").unwrap());
        assert!(
            close(m.pose, Pose2::new(0.0, 0.0, FRAC_PI_2)) && m.upside_down,
            "{m:?}"
        );
    }

    #[test]
    fn a_pitched_laser_gives_its_tilt() {
        // Pitched 10 deg down about y: (0, sin 5, 0, cos 5).
        let h = 5f64.to_radians();
        let mut tree = TfTree::default();
        tree.insert(&tf(
            "base_link",
            "laser",
            [0.0; 3],
            [0.0, h.sin(), 0.0, h.cos()],
        ))
        .unwrap();
        let m = planar(&tree.between("base_link", "laser").unwrap());
        assert!((m.tilt_deg - 10.0).abs() < 1e-9 && !m.upside_down, "{m:?}");
        assert!(m.pose.yaw.abs() < 1e-12);
    }

    #[test]
    fn what_tf2_refuses_is_refused_and_a_loop_ends() {
        let mut tree = TfTree::default();
        let zero = tf("base_link", "laser", [0.0; 3], [0.0; 4]);
        assert!(
            tree.insert(&zero)
                .unwrap_err()
                .contains("not a unit quaternion")
        );
        let nan = tf("base_link", "laser", [f64::NAN, 0.0, 0.0], NONE);
        assert!(tree.insert(&nan).unwrap_err().contains("non-finite"));
        assert!(tree.insert(&tf("laser", "/laser", [0.0; 3], NONE)).is_err());
        assert!(!tree.contains("laser"));
        // a -> b -> a: no root.
        tree.insert(&tf("a", "b", [1.0, 0.0, 0.0], NONE)).unwrap();
        tree.insert(&tf("b", "a", [1.0, 0.0, 0.0], NONE)).unwrap();
        assert!(tree.in_root("a").is_none());
        assert_eq!(tree.between("a", "b"), None);
    }

    #[test]
    fn a_later_transform_to_a_child_replaces_the_earlier() {
        let mut tree = TfTree::default();
        tree.insert(&tf("base_link", "laser", [1.0, 0.0, 0.0], NONE))
            .unwrap();
        tree.insert(&tf("base_link", "laser", [2.0, 0.0, 0.0], NONE))
            .unwrap();
        let m = planar(&tree.between("base_link", "laser").unwrap());
        assert!(close(m.pose, Pose2::new(2.0, 0.0, 0.0)));
    }
}
