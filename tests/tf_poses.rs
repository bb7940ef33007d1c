//! A robot that writes its poses only on `/tf`, as ROS 2's navigation stack
//! and SLAM nodes do: a localization's `map` -> `odom` over the drive's
//! `odom` -> `base_footprint`, and `/tf_static`'s `base_footprint` ->
//! `base_link` -> `laser`. Each recording is the lab rewritten so: the
//! odometry's frame drifts through the map along a line worked out here,
//! and `odom` -> `base_footprint` is the lab's true pose seen from it, so
//! composing them must give the truth back. Also: a mount published on
//! `/tf` (ROS 1's `static_transform_publisher`), a laser on a moving joint,
//! and a recording with two lasers and no `/scan`.

mod common;

use common::robot_files::{
    S, lab_on_tf, lab_store, report, truth, two_lasers, with_channel, without,
};

use std::path::{Path, PathBuf};

use mirrorscope::geom::Pose2;
use mirrorscope::io::ros::{RosType, decode_cdr, encode_cdr, tf_msg};
use mirrorscope::io::{TopicChoice, assemble, write_mcap};
use mirrorscope::pipeline::{DetectorKind, RunReport};
use mirrorscope::record::{RawStore, Recording};

fn recording(store: RawStore, name: &str, topics: &TopicChoice) -> Recording {
    assemble(store, Path::new(name), topics, Vec::new()).unwrap()
}

fn close(a: Pose2, b: Pose2, tol: f64) -> bool {
    (a.x - b.x).abs() < tol
        && (a.y - b.y).abs() < tol
        && mirrorscope::geom::normalize_angle(a.yaw - b.yaw).abs() < tol
}

/// The same confirmed mirrors, end for end, to `tol` metres.
fn same_mirrors(a: &RunReport, b: &RunReport, tol: f64, what: &str) {
    assert_eq!(a.mirrors.len(), b.mirrors.len(), "{what}");
    for (m, n) in a.mirrors.iter().zip(&b.mirrors) {
        let d = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
        assert!(
            d(m.start, n.start).max(d(m.end, n.end)) < tol,
            "{what}: {m:?} vs {n:?}"
        );
        assert_eq!(m.observations, n.observations, "{what}");
    }
}

#[test]
fn poses_composed_from_tf_are_the_truth() {
    let lab = recording(lab_store(), "lab.mcap", &TopicChoice::default());
    let rec = recording(
        lab_on_tf(-1.0, false),
        "lab-tf.mcap",
        &TopicChoice::default(),
    );
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
    assert_eq!(rec.pose_topic.as_deref(), Some("/tf"));
    assert_eq!(
        rec.pose_frames,
        Some(("map".to_string(), "base_link".to_string()))
    );
    assert_eq!(rec.pose_source_text(), "/tf (map -> base_link)");
    // The mount is still /tf_static's, through base_footprint -> base_link.
    assert_eq!(rec.laser_mount, lab.laser_mount);
    assert_eq!(rec.frames_with_pose(), lab.len());
    for (k, (f, g)) in rec.frames.iter().zip(&lab.frames).enumerate() {
        let (p, q) = (f.pose.unwrap(), g.pose.unwrap());
        assert!(close(p, q, 1e-9), "frame {k}: {p:?} vs {q:?}");
    }
    for detector in [
        DetectorKind::Zhu,
        DetectorKind::YangWang,
        DetectorKind::Fused,
    ] {
        let (a, b) = (report(&lab, detector), report(&rec, detector));
        assert_eq!(a.mirrors.len(), 2, "{}", detector.name());
        same_mirrors(&a, &b, 1e-6, detector.name());
    }
}

#[test]
fn scans_before_the_localization_starts_have_no_pose() {
    let rec = recording(
        lab_on_tf(10.0, false),
        "lab-late.mcap",
        &TopicChoice::default(),
    );
    let lab = recording(lab_store(), "lab.mcap", &TopicChoice::default());
    // tf2 refuses to extrapolate: a scan stamped before map -> odom's first
    // stamp has no pose; every later one has the truth.
    let start = truth()[0].0 + 10 * S;
    let before = lab.frames.iter().filter(|f| f.stamp_ns < start).count();
    assert!(before > 50 && before < lab.len(), "{before}");
    assert_eq!(rec.frames_with_pose(), lab.len() - before);
    for (f, g) in rec.frames.iter().zip(&lab.frames) {
        match f.pose {
            Some(p) => assert!(close(p, g.pose.unwrap(), 1e-9)),
            None => assert!(f.stamp_ns < start),
        }
    }
    let said = format!(
        "lab-late.mcap: {before} of {} scans lie outside the pose stream and have no pose",
        lab.len()
    );
    assert!(rec.warnings.contains(&said), "{:?}", rec.warnings);
}

#[test]
fn wheel_odometry_is_read_as_the_spec_orders_and_tf_is_offered() {
    let store = lab_on_tf(-1.0, true);
    let odom = recording(store.clone(), "lab-odom.mcap", &TopicChoice::default());
    assert_eq!(odom.pose_topic.as_deref(), Some("/odom"));
    assert!(
        odom.warnings.iter().any(|w| w.contains("wheel odometry")
            && w.contains("/tf places `base_link` in `map`")
            && w.contains("--pose-topic /tf")),
        "{:?}",
        odom.warnings
    );
    let chosen = TopicChoice {
        pose: Some("/tf".into()),
        ..TopicChoice::default()
    };
    let tf = recording(store, "lab-odom.mcap", &chosen);
    assert!(tf.warnings.is_empty(), "{:?}", tf.warnings);
    let lab = recording(lab_store(), "lab.mcap", &TopicChoice::default());
    for (f, g) in tf.frames.iter().zip(&lab.frames) {
        assert!(close(f.pose.unwrap(), g.pose.unwrap(), 1e-9));
    }
}

/// The lab with its `/tf_static` replaced by the laser's transform on `/tf`
/// at every scan from the `from`-th, `yaw_at(k)` degrees about z at the k-th.
fn lab_with_mount_on_tf(from: usize, yaw_at: impl Fn(usize) -> f64) -> RawStore {
    let store = lab_store();
    let c = store.channel_by_topic("/scan").unwrap();
    let stamps: Vec<i64> = store
        .messages_of(c)
        .map(|m| {
            let s: mirrorscope::io::ros::LaserScanMsg = decode_cdr(&m.data).unwrap();
            s.header.stamp.to_ns()
        })
        .collect();
    let messages = stamps
        .iter()
        .enumerate()
        .skip(from)
        .map(|(k, &t)| {
            let mount = Pose2::new(0.1, 0.0, yaw_at(k).to_radians());
            let m = tf_msg(t, "base_link", &[("laser".into(), mount)], 0.3);
            (t, encode_cdr(&m).unwrap())
        })
        .collect();
    with_channel(
        without(&store, &["/tf_static"]),
        RosType::TfMessage,
        "/tf",
        messages,
    )
}

#[test]
fn a_mount_published_on_tf_is_the_mount() {
    let lab = recording(lab_store(), "lab.mcap", &TopicChoice::default());
    assert!((lab.laser_mount.x - 0.1).abs() < 1e-12 && lab.laser_mount.yaw == 0.0);
    let rec = recording(
        lab_with_mount_on_tf(0, |_| 0.0),
        "lab-mount-on-tf.mcap",
        &TopicChoice::default(),
    );
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
    assert_eq!(rec.laser_mount, lab.laser_mount);
    // A mount is no pose: the poses are still the ground truth's.
    assert_eq!(rec.pose_topic.as_deref(), Some("/ground_truth/odom"));
    same_mirrors(
        &report(&lab, DetectorKind::Fused),
        &report(&rec, DetectorKind::Fused),
        1e-9,
        "fused",
    );
    // Without the pose topics /tf is the pose source, and a mount moves no
    // robot: no poses, and said so.
    let store = without(
        &lab_with_mount_on_tf(0, |_| 0.0),
        &["/ground_truth/odom", "/odom"],
    );
    let rec = recording(store, "lab-mount-only.mcap", &TopicChoice::default());
    assert_eq!(
        (rec.pose_topic.as_deref(), rec.frames_with_pose()),
        (None, 0)
    );
    assert_eq!(rec.laser_mount, lab.laser_mount);
    assert_eq!(
        rec.warnings,
        [
            "lab-mount-only.mcap: no poses: /tf moves no frame of the robot (`base_link`, `base_footprint`, the scans' frame), so scans are shown in the laser's frame"
        ]
    );
}

#[test]
fn a_laser_on_a_moving_joint_is_taken_at_the_first_scan_and_said_so() {
    // Nodding half a degree either way about 1.5 deg.
    let nod = |k: usize| 1.5 + 0.5 * (k as f64 * 0.3).sin();
    let rec = recording(
        lab_with_mount_on_tf(0, nod),
        "lab-nodding.mcap",
        &TopicChoice::default(),
    );
    assert!((rec.laser_mount.yaw - 1.5f64.to_radians()).abs() < 1e-9);
    assert!((rec.laser_mount.x - 0.1).abs() < 1e-12);
    assert_eq!(rec.warnings.len(), 1, "{:?}", rec.warnings);
    let w = &rec.warnings[0];
    assert!(
        w.contains("lab-nodding.mcap")
            && w.contains("`laser` is mounted on `base_link` through transforms that move on /tf")
            && w.contains("`base_link` -> `laser`")
            && w.contains("at the first scan"),
        "{w}"
    );
    // The joint's states begin at the 5th scan: the mount is where they begin.
    let rec = recording(
        lab_with_mount_on_tf(5, nod),
        "lab-nodding-late.mcap",
        &TopicChoice::default(),
    );
    assert!((rec.laser_mount.yaw - nod(5).to_radians()).abs() < 1e-9);
    assert_eq!(rec.warnings.len(), 1, "{:?}", rec.warnings);
    assert!(
        rec.warnings[0].contains("where they first give it (after the first scan)"),
        "{:?}",
        rec.warnings
    );
}

/// A directory of its own for this test, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("mirrorscope-tf-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn mirrors_of(report: &Path) -> usize {
    let text = std::fs::read_to_string(report).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["mirrors"].as_array().unwrap().len()
}

#[test]
fn every_command_reads_the_topics_it_is_told() {
    let dir = TempDir::new("topics");
    let file = dir.0.join("two-lasers.mcap");
    write_mcap(&two_lasers(), &file).unwrap();
    let path = file.to_str().unwrap();
    let report = dir.0.join("r.json");
    let r = report.to_str().unwrap();

    // Without a choice: the first laser, and a warning naming both.
    let o = common::mirrorscope(&["run", path, "--report", r, "--detector", "zhu"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("2 laser topics (/rear/scan, /front/scan): /rear/scan is read")
            && err.contains("--scan-topic"),
        "{err}"
    );
    assert_eq!(mirrors_of(&report), 0);

    let o = common::mirrorscope(&[
        "run",
        path,
        "--report",
        r,
        "--detector",
        "zhu",
        "--scan-topic",
        "/front/scan",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("laser topics"), "{err}");
    assert_eq!(mirrors_of(&report), 2);
    // The report says which topics it read.
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(v["topics"]["scan"], "/front/scan");
    assert_eq!(v["topics"]["pose"], "/ground_truth/odom");

    // snapshot and info read the same laser when told: the mirrors tracked
    // by the last frame are in the snapshot's sidecar.
    let png = dir.0.join("f.png");
    let mirrors_in_snapshot = |topic: &[&str]| {
        let mut args = vec!["snapshot", path, "--frame", "513", "--size", "320x240"];
        args.extend(["--out", png.to_str().unwrap()]);
        args.extend(topic);
        let o = common::mirrorscope(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(png.with_extension("json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["mirrors"].as_array().unwrap().len()
    };
    assert_eq!(mirrors_in_snapshot(&[]), 0);
    assert_eq!(mirrors_in_snapshot(&["--scan-topic", "/front/scan"]), 2);
    let o = common::mirrorscope(&["info", path, "--json", "--scan-topic", "/front/scan"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["scan_topic"], "/front/scan");
    assert_eq!(
        v["scan_topics"],
        serde_json::json!(["/rear/scan", "/front/scan"])
    );
    assert_eq!(
        v["pose_sources"],
        serde_json::json!(["/odom", "/ground_truth/odom"])
    );
    // And in words, the others a flag may pick.
    let o = common::mirrorscope(&["info", path]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("scan topic  /rear/scan (also: /front/scan)\n")
            && text.contains("pose topic  /ground_truth/odom (map -> base_link) (also: /odom)\n"),
        "{text}"
    );

    // A pose topic of another type is refused, naming the types it may be.
    let o = common::mirrorscope(&["run", path, "--report", r, "--pose-topic", "/front/scan"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("/front/scan") && err.contains("tf2_msgs/msg/TFMessage"),
        "{err}"
    );
    let o = common::mirrorscope(&["info", path, "--pose-topic", "/tf_static"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("/tf_static") && err.contains("--pose-topic /tf reads the moving ones"),
        "{err}"
    );
}

#[test]
fn run_and_sim_replay_read_poses_from_tf_when_told() {
    let dir = TempDir::new("replay");
    let file = dir.0.join("lab-odom-tf.mcap");
    write_mcap(&lab_on_tf(-1.0, true), &file).unwrap();
    let path = file.to_str().unwrap();
    let report = dir.0.join("r.json");
    let r = report.to_str().unwrap();
    let o = common::mirrorscope(&["run", path, "--report", r, "--pose-topic", "/tf"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(!err.contains("wheel odometry"), "{err}");
    let tf_report = std::fs::read_to_string(&report).unwrap();
    let v: serde_json::Value = serde_json::from_str(&tf_report).unwrap();
    assert_eq!(v["topics"]["pose"], "/tf");
    assert_eq!(
        v["topics"]["pose_frames"],
        serde_json::json!(["map", "base_link"])
    );
    let o = common::mirrorscope(&["run", "recordings/lab.mcap", "--report", r]);
    assert!(o.status.success());
    let lab_report = std::fs::read_to_string(&report).unwrap();
    let ends = |text: &str| -> Vec<f64> {
        let v: serde_json::Value = serde_json::from_str(text).unwrap();
        v["mirrors"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|m| [&m["start"][0], &m["start"][1], &m["end"][0], &m["end"][1]])
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let (a, b) = (ends(&tf_report), ends(&lab_report));
    assert_eq!(a.len(), 8, "{tf_report}");
    assert!(
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-6),
        "{a:?} vs {b:?}"
    );

    // The replay simulates at the poses /tf gives: the lab's world seen from
    // the truth agrees with the measured scans.
    let world = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/worlds/lab.toml");
    let out = dir.0.join("replay.mcap");
    let o = common::mirrorscope(&[
        "sim",
        world.to_str().unwrap(),
        "--replay",
        path,
        "--pose-topic",
        "/tf",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("0 without a pose dropped"), "{err}");
    assert!(!err.contains("is off on"), "{err}");
}
