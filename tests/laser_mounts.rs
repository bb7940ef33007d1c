//! A laser mounted as real robots mount it: upside down, or through a chain
//! of frames in `/tf_static` (a URDF's `base_link` -> `laser_mount` ->
//! `laser`), with poses of `base_footprint`. Each recording here is the lab
//! rewritten so that the same beams hit the same walls: what the detectors
//! find must not change, and `run --out`'s corrected scans must be in the
//! laser's own frame.

mod common;

use std::path::Path;

use common::robot_files::{lab_store, report};
use mirrorscope::io::ros::{
    LaserScanMsg, OdometryMsg, Quaternion, TfMessageMsg, TransformStampedMsg, decode_cdr,
    encode_cdr,
};
use mirrorscope::io::{TopicChoice, assemble, read_raw, write_mcap};
use mirrorscope::pipeline::{DetectorKind, RunReport};
use mirrorscope::record::{RawStore, Recording};

/// Every message of `topic` in `store` decoded as `T`, changed by `change`, encoded again.
fn rewrite<T>(store: &mut RawStore, topic: &str, mut change: impl FnMut(&mut T))
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let c = store.channel_by_topic(topic).unwrap();
    for m in store.messages.iter_mut().filter(|m| m.channel == c) {
        let mut msg: T = decode_cdr(&m.data).unwrap();
        change(&mut msg);
        m.data = encode_cdr(&msg).unwrap();
    }
}

/// `q` then half a turn about its own x axis: `q * (i)`, worked out by hand
/// as `(w1 + x1 i + y1 j + z1 k) i = -x1 + w1 i + z1 j - y1 k`.
fn rolled_over(q: Quaternion) -> Quaternion {
    Quaternion {
        x: q.w,
        y: q.z,
        z: -q.y,
        w: -q.x,
    }
}

/// The lab as a laser mounted upside down at the same place sees it: the
/// mount rolled half a turn, so it sweeps clockwise. Beam `i` of a sweep of
/// `n` then points where the upright laser's beam `n - 1 - i` did, with
/// `angle_min` the upright's `-angle_max` (and the increment unchanged, as
/// the laser's driver gives it): the same beams, the same ranges, reversed.
fn upside_down_lab() -> RawStore {
    let mut store = lab_store();
    rewrite(&mut store, "/tf_static", |tf: &mut TfMessageMsg| {
        for t in &mut tf.transforms {
            if t.child_frame_id == "laser" {
                t.transform.rotation = rolled_over(t.transform.rotation);
            }
        }
    });
    rewrite(&mut store, "/scan", |s: &mut LaserScanMsg| {
        let n = s.ranges.len() as f32;
        let last = s.angle_min + (n - 1.0) * s.angle_increment;
        (s.angle_min, s.angle_max) = (-last, -s.angle_min);
        s.ranges.reverse();
        s.intensities.reverse();
    });
    store
}

/// The lab's laser mounted through a chain, with the odometry of
/// `base_footprint`: `base_footprint` -> `base_link` (0.1 m up) ->
/// `turret` (the lab's 0.1 m ahead, 0.3 m up, turned a quarter left) ->
/// `laser` (turned a quarter right). By hand the laser is where the lab's
/// is: 0.1 m ahead of the poses' frame, facing ahead.
fn chained_lab() -> RawStore {
    let mut store = lab_store();
    let quarter = |sign: f64| Quaternion::from_yaw(sign * std::f64::consts::FRAC_PI_2);
    rewrite(&mut store, "/tf_static", |tf: &mut TfMessageMsg| {
        let laser = tf
            .transforms
            .iter()
            .position(|t| t.child_frame_id == "laser")
            .unwrap();
        let hop = |parent: &str, child: &str, xyz: [f64; 3], rotation: Quaternion| {
            let mut t: TransformStampedMsg = tf.transforms[laser].clone();
            t.header.frame_id = parent.into();
            t.child_frame_id = child.into();
            (t.transform.translation.x, t.transform.translation.y) = (xyz[0], xyz[1]);
            t.transform.translation.z = xyz[2];
            t.transform.rotation = rotation;
            t
        };
        let chain = [
            hop("base_footprint", "base_link", [0.0, 0.0, 0.1], quarter(0.0)),
            hop("base_link", "turret", [0.1, 0.0, 0.3], quarter(1.0)),
            hop("turret", "laser", [0.0, 0.0, 0.0], quarter(-1.0)),
        ];
        tf.transforms.remove(laser);
        tf.transforms.extend(chain);
    });
    for topic in ["/odom", "/ground_truth/odom"] {
        rewrite(&mut store, topic, |o: &mut OdometryMsg| {
            o.child_frame_id = "base_footprint".into()
        });
    }
    store
}

/// The lab as its laser turned `shift` beams of its 720 to the left on the
/// robot sees it: each sweep read from the upright's beam `shift` round to
/// the beam before it, so the same beams hit the same walls and the seam of
/// the full turn (the first beam, at -180 deg) points elsewhere in the room.
fn turned_lab(shift: usize) -> RawStore {
    let mut store = lab_store();
    let yaw = shift as f64 * std::f64::consts::TAU / 720.0;
    rewrite(&mut store, "/tf_static", |tf: &mut TfMessageMsg| {
        for t in tf
            .transforms
            .iter_mut()
            .filter(|t| t.child_frame_id == "laser")
        {
            t.transform.rotation = Quaternion::from_yaw(yaw);
        }
    });
    rewrite(&mut store, "/scan", |s: &mut LaserScanMsg| {
        assert_eq!(s.ranges.len(), 720);
        s.ranges.rotate_left(shift);
        s.intensities.rotate_left(shift);
    });
    store
}

fn recording(store: RawStore, name: &str) -> Recording {
    assemble(store, Path::new(name), &TopicChoice::default(), Vec::new()).unwrap()
}

/// The same mirrors (and windows) to `tol` metres, end for end.
fn same_mirrors(a: &RunReport, b: &RunReport, tol: f64, what: &str) {
    for (x, y) in [(&a.mirrors, &b.mirrors), (&a.windows, &b.windows)] {
        assert_eq!(x.len(), y.len(), "{what}: {x:?}\nvs {y:?}");
        for (m, n) in x.iter().zip(y) {
            let d = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
            let ends = d(m.start, n.start).max(d(m.end, n.end));
            let swapped = d(m.start, n.end).max(d(m.end, n.start));
            assert!(ends.min(swapped) < tol, "{what}: {m:?} vs {n:?}");
        }
    }
}

#[test]
fn an_upside_down_laser_sees_where_the_upright_one_saw() {
    let upright = recording(lab_store(), "lab.mcap");
    let flipped = recording(upside_down_lab(), "lab-upside-down.mcap");
    assert!(flipped.laser_upside_down && !upright.laser_upside_down);
    assert_eq!(flipped.laser_mount, upright.laser_mount);
    assert!(flipped.warnings.is_empty(), "{:?}", flipped.warnings);
    // Every return lands where the upright laser's beam n - 1 - i put it.
    for k in [0, 100, 300] {
        let (a, b) = (upright.scan(k), flipped.scan(k));
        let (pa, pb) = (
            upright.laser_pose(k).unwrap(),
            flipped.laser_pose(k).unwrap(),
        );
        let n = a.len();
        for i in (0..n).filter(|&i| b.is_return(i)) {
            let j = n - 1 - i;
            let at = |p: mirrorscope::geom::Pose2, angle: f64, r: f32| {
                let t = p.yaw + angle;
                [p.x + r as f64 * t.cos(), p.y + r as f64 * t.sin()]
            };
            let (u, v) = (
                at(pa, a.beam_angle(j), a.ranges[j]),
                at(pb, b.beam_angle(i), b.ranges[i]),
            );
            assert!(
                (u[0] - v[0]).hypot(u[1] - v[1]) < 1e-5,
                "frame {k} beam {i}: {u:?} vs {v:?}"
            );
            assert_eq!(a.intensities[j], b.intensities[i]);
        }
    }
    // The same mirrors to a micrometre, seen as often: Zhu's detection point
    // is the run's middle and Yang & Wang's gaps are read both ways round,
    // whichever way the beams are numbered.
    for detector in [
        DetectorKind::Zhu,
        DetectorKind::YangWang,
        DetectorKind::Fused,
    ] {
        let (a, b) = (report(&upright, detector), report(&flipped, detector));
        assert_eq!(a.mirrors.len(), 2, "{}", detector.name());
        same_mirrors(&a, &b, 1e-5, detector.name());
        let seen = |r: &RunReport| r.mirrors.iter().map(|m| m.observations).collect::<Vec<_>>();
        assert_eq!(seen(&a), seen(&b), "{}", detector.name());
    }
}

#[test]
fn a_laser_mounted_through_a_chain_of_frames_is_where_the_chain_puts_it() {
    let direct = recording(lab_store(), "lab.mcap");
    let chained = recording(chained_lab(), "lab-chained.mcap");
    let (a, b) = (direct.laser_mount, chained.laser_mount);
    assert!(
        (a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12 && (a.yaw - b.yaw).abs() < 1e-12,
        "{a:?} vs {b:?}"
    );
    assert!((b.x - 0.1).abs() < 1e-12 && b.yaw.abs() < 1e-12);
    assert!(chained.warnings.is_empty(), "{:?}", chained.warnings);
    same_mirrors(
        &report(&direct, DetectorKind::Fused),
        &report(&chained, DetectorKind::Fused),
        1e-9,
        "fused",
    );
}

#[test]
fn a_laser_the_tree_does_not_reach_is_named() {
    let mut store = lab_store();
    rewrite(&mut store, "/tf_static", |tf: &mut TfMessageMsg| {
        for t in &mut tf.transforms {
            if t.child_frame_id == "laser" {
                t.header.frame_id = "chassis".into();
            }
        }
    });
    let rec = recording(store, "lab-chassis.mcap");
    // Placed relative to the root of its own frames, and said so.
    assert!((rec.laser_mount.x - 0.1).abs() < 1e-12);
    assert!(
        rec.warnings.iter().any(|w| w.contains("lab-chassis.mcap")
            && w.contains("does not connect `laser` to `base_link`")
            && w.contains("`chassis`")),
        "{:?}",
        rec.warnings
    );
}

/// The `/scan_corrected` messages of `run FILE --out` on `store` (written
/// as `NAME.mcap` in a directory of its own, removed after).
fn corrected_scans(store: &RawStore, name: &str) -> Vec<LaserScanMsg> {
    let dir =
        std::env::temp_dir().join(format!("mirrorscope-mounts-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (input, out, report) = (
        dir.join("in.mcap"),
        dir.join("out.mcap"),
        dir.join("r.json"),
    );
    write_mcap(store, &input).unwrap();
    let run = common::mirrorscope(&[
        "run",
        input.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--detector",
        "zhu",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let written = read_raw(&out, &|_| {}).unwrap().store;
    let c = written.channel_by_topic("/scan_corrected").unwrap();
    let scans = written
        .messages_of(c)
        .map(|m| decode_cdr(&m.data).unwrap())
        .collect();
    std::fs::remove_dir_all(&dir).unwrap();
    scans
}

#[test]
fn run_out_writes_an_upside_down_lasers_corrected_scans_in_its_own_frame() {
    let flipped_store = upside_down_lab();
    let scans: Vec<LaserScanMsg> = {
        let c = flipped_store.channel_by_topic("/scan").unwrap();
        flipped_store
            .messages_of(c)
            .map(|m| decode_cdr(&m.data).unwrap())
            .collect()
    };
    let upright = corrected_scans(&lab_store(), "upright");
    let flipped = corrected_scans(&flipped_store, "flipped");
    assert_eq!(flipped.len(), scans.len());
    let mut changed = 0;
    for ((f, u), s) in flipped.iter().zip(&upright).zip(&scans) {
        // The laser's own angles, as its /scan gives them.
        assert_eq!(
            (f.angle_min, f.angle_increment),
            (s.angle_min, s.angle_increment)
        );
        // The upright laser's correction, beam for beam, reversed.
        let reversed: Vec<f32> = u.ranges.iter().rev().copied().collect();
        for (i, (a, b)) in f.ranges.iter().zip(&reversed).enumerate() {
            assert!(
                a == b || (a - b).abs() < 1e-4 || (a.is_nan() && b.is_nan()),
                "beam {i}: {a} vs {b}"
            );
        }
        changed += usize::from(f.ranges != s.ranges);
    }
    // The correction did something to check.
    assert!(changed > 10, "{changed} scans corrected");
}

#[test]
fn info_says_the_laser_is_upside_down() {
    let dir = std::env::temp_dir().join(format!("mirrorscope-mounts-{}-info", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("upside-down.mcap");
    write_mcap(&upside_down_lab(), &file).unwrap();
    let o = common::mirrorscope(&["info", file.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["laser_mount"]["upside_down"], true);
    assert_eq!(v["laser_mount"]["x"], 0.1);
    let o = common::mirrorscope(&["info", file.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("laser mount 0.100, 0.000 m, 0.0 deg, upside down"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The lab with the laser's transform changed by `change`, read back.
fn lab_with_laser_transform(name: &str, change: impl Fn(&mut TransformStampedMsg)) -> Recording {
    let mut store = lab_store();
    rewrite(&mut store, "/tf_static", |tf: &mut TfMessageMsg| {
        tf.transforms
            .iter_mut()
            .filter(|t| t.child_frame_id == "laser")
            .for_each(&change)
    });
    recording(store, name)
}

#[test]
fn a_tilted_laser_a_missing_one_and_a_refused_transform_are_warned_about() {
    // Pitched 10 deg about y: (0, sin 5 deg, 0, cos 5 deg).
    let h = 5f64.to_radians();
    let tilted = lab_with_laser_transform("tilted.mcap", |t| {
        t.transform.rotation = Quaternion {
            x: 0.0,
            y: h.sin(),
            z: 0.0,
            w: h.cos(),
        }
    });
    assert!(!tilted.laser_upside_down);
    assert!(
        tilted.warnings.iter().any(
            |w| w.starts_with("tilted.mcap:") && w.contains("tilts the laser (laser) 10.0 deg")
        ),
        "{:?}",
        tilted.warnings
    );
    let missing = lab_with_laser_transform("missing.mcap", |t| t.child_frame_id = "lidar".into());
    assert_eq!(missing.laser_mount, mirrorscope::geom::Pose2::IDENTITY);
    assert!(
        missing
            .warnings
            .iter()
            .any(|w| w.contains("no transform to the scans' frame `laser`")),
        "{:?}",
        missing.warnings
    );
    // All zeros, as an unset message holds: tf2 refuses it, and so does the reader.
    let zero = lab_with_laser_transform("zero.mcap", |t| {
        t.transform.rotation = Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 0.0,
        }
    });
    let said = |what: &str| zero.warnings.iter().filter(|w| w.contains(what)).count();
    assert_eq!(said("not a unit quaternion"), 1, "{:?}", zero.warnings);
    assert_eq!(
        said("no transform to the scans' frame"),
        1,
        "{:?}",
        zero.warnings
    );
}

#[test]
fn a_replay_of_an_upside_down_laser_is_written_in_its_own_frame() {
    // No noise: each beam's range is the world's, so the two replays can be
    // compared beam for beam.
    let model =
        mirrorscope::sim::SensorModel::from_toml_str("[[effects]]\nname = \"mirror_reflection\"\n")
            .unwrap();
    let upright = recording(lab_store(), "lab.mcap");
    let flipped_store = upside_down_lab();
    let flipped = recording(flipped_store.clone(), "lab-upside-down.mcap");
    let world = upright.world.clone().unwrap();
    let up = mirrorscope::sim::replay(&upright, &world, &model, 7);
    let fl = mirrorscope::sim::replay(&flipped, &world, &model, 7);
    let (store, _) = mirrorscope::io::replay_to_store(&flipped, &fl, &world);
    // The replay's scans are in the laser's own frame, as the recording's are.
    let angles = |s: &RawStore| -> Vec<(f32, f32)> {
        let c = s.channel_by_topic("/scan").unwrap();
        s.messages_of(c)
            .map(|m| decode_cdr::<LaserScanMsg>(&m.data).unwrap())
            .map(|s| (s.angle_min, s.angle_increment))
            .collect()
    };
    assert_eq!(angles(&store), angles(&flipped_store));
    // Read back, its beam k is the upright replay's beam n - 1 - k.
    let replayed = recording(store, "lab-upside-down-replayed.mcap");
    assert!(replayed.laser_upside_down);
    for k in [0, 200, 400] {
        let (a, b) = (&up[k].as_ref().unwrap().scan, replayed.scan(k));
        let n = a.len();
        for i in 0..n {
            let (x, y) = (a.ranges[n - 1 - i], b.ranges[i]);
            assert!(
                x == y || (x - y).abs() < 1e-4,
                "frame {k} beam {i}: {x} vs {y}"
            );
        }
    }
}

#[test]
fn zhu_sees_the_same_mirrors_wherever_the_seam_of_a_full_turn_points() {
    use mirrorscope::detect::zhu::detection_points;
    let upright = recording(lab_store(), "lab.mcap");
    let a = report(&upright, DetectorKind::Zhu);
    assert_eq!(a.mirrors.len(), 2);
    for shift in [90, 180, 360] {
        let rec = recording(turned_lab(shift), "lab-turned.mcap");
        // Some sweep meets a mirror head on across its seam (its last beam
        // beside its first): a run through it is one run, met at its middle.
        let through_seam = (0..rec.len())
            .flat_map(|k| detection_points(&rec.scan(k), 250.0))
            .filter(|d| d.run.0 > d.run.1)
            .count();
        if shift == 180 {
            assert!(through_seam > 10, "{through_seam} runs through the seam");
        }
        let b = report(&rec, DetectorKind::Zhu);
        same_mirrors(&a, &b, 1e-6, &format!("zhu, turned {shift} beams"));
        let seen = |r: &RunReport| r.mirrors.iter().map(|m| m.observations).collect::<Vec<_>>();
        assert_eq!(seen(&a), seen(&b), "turned {shift} beams");
    }
}

#[test]
fn yang_wang_and_fused_see_the_same_mirrors_wherever_the_seam_of_a_full_turn_points() {
    let upright = recording(lab_store(), "lab.mcap");
    let seen = |r: &RunReport| r.mirrors.iter().map(|m| m.observations).collect::<Vec<_>>();
    for detector in [DetectorKind::YangWang, DetectorKind::Fused] {
        let a = report(&upright, detector);
        assert_eq!(a.mirrors.len(), 2, "{detector:?}");
        for shift in [90, 180, 270, 360] {
            let rec = recording(turned_lab(shift), "lab-turned.mcap");
            let b = report(&rec, detector);
            same_mirrors(&a, &b, 1e-6, &format!("{detector:?}, turned {shift} beams"));
            assert_eq!(seen(&a), seen(&b), "{detector:?}, turned {shift} beams");
        }
    }
}
