//! The bundled recordings: the intel CARMEN log converted by `mirrorscope import`,
//! and the paper scenes, regenerated from assets/ to the same frames.

use std::path::{Path, PathBuf};

use mirrorscope::cli::bundled_recording;
use mirrorscope::io::{
    TopicChoice, assemble, read_recording, read_trajectory_file, read_world_file, sim_run_to_store,
};
use mirrorscope::sim::{SensorModel, simulate_run};

fn root(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

#[test]
fn intel_recording_matches_its_source_log() {
    let path = root("recordings/intel.mcap");
    let rec = read_recording(&path, &TopicChoice::default(), &|_| {}).unwrap();
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
    assert_eq!(rec.len(), 910);
    assert_eq!(rec.frames_with_pose(), 910);
    let source = read_recording(
        &root("../shared/data/carmen/intel-corrected.log.gz"),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    assert!(
        rec.frames == source.frames,
        "recordings/intel.mcap is out of date: run assets/regenerate-recordings.sh"
    );
}

#[test]
fn the_default_recording_is_the_corridor() {
    assert!(bundled_recording().ends_with("recordings/zhu_corridor.mcap"));
}

#[test]
fn bundled_recordings_stay_small() {
    let total: u64 = std::fs::read_dir(root("recordings"))
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .sum();
    assert!(total < 20_000_000, "recordings/ holds {total} bytes");
}

/// Regenerating each scene (default model, seed 1) gives the frames of the bundled file.
#[test]
fn regenerating_a_scene_gives_the_same_frames() {
    for name in [
        "zhu_corridor",
        "zhu_classroom",
        "zhu_facing",
        "zhu_box",
        "yw_corridor",
        "lab",
    ] {
        let world = read_world_file(&root(&format!("assets/worlds/{name}.toml"))).unwrap();
        let trajectory =
            read_trajectory_file(&root(&format!("assets/trajectories/{name}.toml"))).unwrap();
        let run = simulate_run(&world, &SensorModel::default(), &trajectory, 1);
        let fresh = assemble(
            sim_run_to_store(&run),
            Path::new(name),
            &TopicChoice::default(),
            vec![],
        )
        .unwrap();
        let bundled = read_recording(
            &root(&format!("recordings/{name}.mcap")),
            &TopicChoice::default(),
            &|_| {},
        )
        .unwrap();
        assert_eq!(fresh.len(), bundled.len(), "{name}");
        assert!(
            fresh.frames == bundled.frames,
            "{name}: recordings/{name}.mcap is out of date: run assets/regenerate-recordings.sh"
        );
        assert!(fresh.world == bundled.world, "{name}");
    }
}
