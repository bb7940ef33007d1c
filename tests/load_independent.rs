//! Loading recordings written by an independent writer (Python `mcap-ros2-support`).
//! Expected values were read with that package, or worked out from the world by hand.

use std::path::{Path, PathBuf};

use mirrorscope::io::{TopicChoice, read_recording, read_world_file};
use mirrorscope::record::Material;

fn shared(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(rel)
}

#[test]
fn corridor60_frames_poses_world() {
    let rec = read_recording(
        &shared("independent/corridor60.mcap"),
        &TopicChoice::default(),
        &|_| {},
    )
    .expect("corridor60 loads");
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
    assert_eq!(rec.len(), 399);
    assert!(
        rec.frames
            .iter()
            .all(|f| f.scan.len() == 720 && f.scan.intensities.len() == 720)
    );
    assert_eq!(rec.pose_topic.as_deref(), Some("/ground_truth/odom"));
    assert_eq!(rec.frames_with_pose(), 399);
    assert!((rec.laser_mount.x - 0.1).abs() < 1e-12 && rec.laser_mount.yaw == 0.0);

    let f = &rec.frames[200];
    assert_eq!(f.stamp_ns, 1_700_000_020_000_000_000);
    assert_eq!(f.scan.frame_id, "laser");
    assert_eq!(f.scan.ranges[0], 7.093_731_4_f32);
    assert_eq!(f.scan.intensities[0], 74.752_05_f32);
    assert_eq!(f.scan.range_max, 12.0);
    let pose = f.pose.unwrap();
    assert!((pose.x - 7.0).abs() < 1e-9 && (pose.y - 1.0).abs() < 1e-9 && pose.yaw.abs() < 1e-9);

    // By hand: laser at (7.1, 1.0) facing +x; beam 0 points along -x to the wall x = 0,
    // beam 360 along +x to the wall x = 14 (range noise is 1 cm).
    let laser = rec.laser_pose(200).unwrap();
    let back = laser.transform_point(f.scan.point(0).unwrap());
    let front = laser.transform_point(f.scan.point(360).unwrap());
    assert!(
        back[0].abs() < 0.05 && (back[1] - 1.0).abs() < 0.01,
        "{back:?}"
    );
    assert!((front[0] - 14.0).abs() < 0.05, "{front:?}");

    let world = rec.world.as_ref().expect("world channel");
    let mirrors: Vec<_> = world
        .segments
        .iter()
        .filter(|s| s.material == Material::Mirror)
        .collect();
    assert_eq!(mirrors.len(), 1);
    assert_eq!(mirrors[0].from, [6.0, 0.0]);
    assert_eq!(mirrors[0].to, [6.6, 0.0]);
    // The JSON channel and the TOML world file describe the same world.
    let toml = read_world_file(&shared("independent/corridor60.world.toml")).unwrap();
    assert_eq!(toml.segments, world.segments);
}

#[test]
fn yw_corridor_has_sonar_readings_per_frame() {
    let rec = read_recording(
        &shared("independent/yw_corridor.mcap"),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    assert_eq!(rec.len(), 465);
    // 16 sonars, each published once per scan.
    assert_eq!(rec.frames[100].sonar.len(), 16);
    assert!(
        rec.frames[100]
            .sonar
            .iter()
            .all(|s| s.field_of_view > 0.0 && s.max_range > 0.0)
    );
    assert_eq!(rec.sonar_mounts.len(), 16);
    let world = rec.world.as_ref().unwrap();
    assert!(world.segments.iter().any(|s| s.material == Material::Glass));
}

#[test]
fn every_independent_recording_loads() {
    for name in [
        "box4",
        "corridor60",
        "hidden_mount_yaw",
        "hidden_none",
        "yw_corridor",
    ] {
        let path = shared(&format!("independent/{name}.mcap"));
        let rec = read_recording(&path, &TopicChoice::default(), &|_| {}).unwrap();
        let truth: serde_json::Value = serde_json::from_slice(
            &std::fs::read(shared(&format!("independent/{name}.truth.json"))).unwrap(),
        )
        .unwrap();
        assert_eq!(
            rec.len() as u64,
            truth["frames"].as_u64().unwrap(),
            "{name}"
        );
        assert_eq!(rec.frames_with_pose(), rec.len(), "{name}");
    }
}
