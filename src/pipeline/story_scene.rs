//! A scene worked out by hand for the stories' tests: a laser at the origin
//! of a room `[-1, 2] x [-3, 3]` m whose wall `x = 2` holds a 1 m mirror
//! (`|y| <= 0.5`). A beam at angle `t` that meets the mirror returns from
//! the wall `x = -1` after the bounce, at range `5 / cos t`, so it is seen at
//! `(5, 5 tan t)`, the image of the real wall point `(-1, 5 tan t)`; but the
//! beams within 1.5 deg of the mirror's normal come straight back from it
//! and saturate (255, as the simulator's mirror met head on does). Every
//! other beam returns 100.

use super::{FrameData, Params};
use crate::geom::Pose2;
use crate::record::{Frame, Recording, Scan};

/// Beams in the full turn (0.5 deg apart: 1.75 cm on the mirror, inside
/// Zhu's d_limit of 3 cm).
const BEAMS: usize = 720;

/// The distance along (c, s) from (x, y) to the room's wall, and whether that
/// wall is the mirror.
fn to_wall(x: f64, y: f64, c: f64, s: f64) -> (f64, bool) {
    let mut best = (f64::INFINITY, false);
    let mut try_wall = |t: f64, mirror: bool| {
        if t > 1e-9 && t < best.0 {
            best = (t, mirror);
        }
    };
    if c > 0.0 {
        let t = (2.0 - x) / c;
        try_wall(t, (y + t * s).abs() <= 0.5);
    }
    if c < 0.0 {
        try_wall((-1.0 - x) / c, false);
    }
    if s > 0.0 {
        try_wall((3.0 - y) / s, false);
    }
    if s < 0.0 {
        try_wall((-3.0 - y) / s, false);
    }
    best
}

/// The sweep from the origin.
pub fn mirror_room_scan() -> Scan {
    let inc = std::f64::consts::TAU / BEAMS as f64;
    let angle_min = -std::f64::consts::PI;
    let mut ranges = Vec::with_capacity(BEAMS);
    let mut intensities = Vec::with_capacity(BEAMS);
    for i in 0..BEAMS {
        let a = angle_min + i as f64 * inc;
        let (c, s) = (a.cos(), a.sin());
        let (t, mirror) = to_wall(0.0, 0.0, c, s);
        // Met square, a mirror sends the beam straight back: it is seen where it is.
        let head_on = a.abs() <= 1.5f64.to_radians() + 1e-9;
        let range = if mirror && !head_on {
            // The bounce: the same path on, with x reversed.
            let (x, y) = (t * c, t * s);
            t + to_wall(x, y, -c, s).0
        } else {
            t
        };
        ranges.push(range as f32);
        intensities.push(if head_on { 255.0 } else { 100.0 });
    }
    Scan {
        angle_min: angle_min as f32,
        angle_increment: inc as f32,
        range_min: 0.05,
        range_max: 30.0,
        ranges,
        intensities,
        ..Default::default()
    }
}

/// `poses.len()` frames of the sweep, 0.1 s apart, at those poses (the room
/// moves with the robot, so every frame sees the same).
pub fn mirror_room(poses: &[Option<Pose2>]) -> Recording {
    let frames = poses
        .iter()
        .enumerate()
        .map(|(i, &pose)| Frame {
            stamp_ns: i as i64 * 100_000_000,
            scan: mirror_room_scan(),
            pose,
            sonar: Vec::new(),
        })
        .collect();
    Recording {
        source: "mirror_room".into(),
        frames,
        ..Default::default()
    }
}

/// The room's mirror taken away from `frames`: a round room of 2 m, all
/// beams at 100.
pub fn without_mirror(
    rec: &mut Recording,
    frames: impl std::slice::SliceIndex<[Frame], Output = [Frame]>,
) {
    for f in &mut rec.frames[frames] {
        f.scan.ranges.iter_mut().for_each(|r| *r = 2.0);
        f.scan.intensities.iter_mut().for_each(|i| *i = 100.0);
    }
}

/// Frame 0 of a recording of one sweep, beams `degrees` apart from 0 deg
/// (0.05..12 m), as the viewer computes it with the default parameters:
/// for the stories' tests of one scan's gaps and jumps out.
pub fn one_sweep(ranges: Vec<f32>, degrees: f32) -> FrameData {
    let scan = Scan {
        angle_increment: degrees.to_radians(),
        range_min: 0.05,
        range_max: 12.0,
        ranges,
        ..Scan::default()
    };
    let recording = Recording {
        frames: vec![Frame {
            stamp_ns: 0,
            scan,
            pose: None,
            sonar: Vec::new(),
        }],
        ..Default::default()
    };
    FrameData::compute(&recording, 0, &Params::default(), None)
}
