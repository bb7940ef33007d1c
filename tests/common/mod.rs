//! Helpers shared by test binaries.

#![allow(dead_code)]

pub mod corpus;
pub mod robot_files;
pub mod truth;

/// Runs the binary with `args` in the package root (cargo's directory for tests).
pub fn mirrorscope(args: &[&str]) -> std::process::Output {
    mirrorscope_with_env(args, &[])
}

/// [`mirrorscope`] with environment variables set.
pub fn mirrorscope_with_env(args: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(args)
        .envs(env.iter().copied())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run mirrorscope")
}

/// The one beginning an opener handed over before the rest of a recording of
/// `whole` frames: handed over once, not empty, shorter than the whole.
pub fn the_one_beginning(
    handed: &[mirrorscope::record::Recording],
    whole: usize,
) -> &mirrorscope::record::Recording {
    assert_eq!(handed.len(), 1, "the beginning is handed over once");
    let first = &handed[0];
    assert!(
        !first.is_empty() && first.len() < whole,
        "{} of {whole} frames",
        first.len()
    );
    first
}

/// The bundled scene `name` (`assets/worlds/NAME.toml` driven along
/// `assets/trajectories/NAME.toml`) simulated with `model` and `seed`, read
/// back as a recording (as `mirrorscope sim` would write it).
pub fn simulated(
    name: &str,
    model: &mirrorscope::sim::SensorModel,
    seed: u64,
) -> mirrorscope::record::Recording {
    mirrorscope::io::assemble(
        simulated_store(name, model, seed),
        std::path::Path::new(&format!("{name}-simulated.mcap")),
        &mirrorscope::io::TopicChoice::default(),
        Vec::new(),
    )
    .unwrap()
}

/// The messages of [`simulated`], as `mirrorscope sim` writes them.
pub fn simulated_store(
    name: &str,
    model: &mirrorscope::sim::SensorModel,
    seed: u64,
) -> mirrorscope::record::RawStore {
    use mirrorscope::io::{read_trajectory_file, read_world_file, sim_run_to_store};
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let world = read_world_file(&root.join(format!("assets/worlds/{name}.toml"))).unwrap();
    let trajectory =
        read_trajectory_file(&root.join(format!("assets/trajectories/{name}.toml"))).unwrap();
    sim_run_to_store(&mirrorscope::sim::simulate_run(
        &world,
        model,
        &trajectory,
        seed,
    ))
}

/// `tests/data/NAME` (a `world.toml` driven along its `trajectory.toml`:
/// `mirror_corner`, mirrors meeting at a right angle and at 135 degrees;
/// `mirror_corner_door`, the same with a doorway beside the right angle;
/// `mirror_lift`, a lift cabin with mirrored walls; `mirror_octagon`, a
/// mirror-clad octagonal column; `window_open`, an office with a glass front
/// onto open space; `mirror_plaza`, a mirror panel in a building's front on
/// an open plaza) simulated with the
/// default model, seed 1, as `mirrorscope sim` writes it.
pub fn test_scene_store(name: &str) -> mirrorscope::record::RawStore {
    test_scene_store_along(name, "trajectory.toml")
}

/// [`test_scene_store`] along the scene's trajectory file `trajectory`.
pub fn test_scene_store_along(name: &str, trajectory: &str) -> mirrorscope::record::RawStore {
    use mirrorscope::io::{read_trajectory_file, read_world_file, sim_run_to_store};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let world = read_world_file(&dir.join("world.toml")).unwrap();
    let trajectory = read_trajectory_file(&dir.join(trajectory)).unwrap();
    let model = mirrorscope::sim::SensorModel::default();
    sim_run_to_store(&mirrorscope::sim::simulate_run(
        &world,
        &model,
        &trajectory,
        1,
    ))
}

/// [`test_scene_store_along`] assembled into its recording, named `NAME.mcap`.
pub fn test_scene_along(name: &str, trajectory: &str) -> mirrorscope::record::Recording {
    use mirrorscope::io::{TopicChoice, assemble};
    let file = std::path::Path::new(name).with_extension("mcap");
    let store = test_scene_store_along(name, trajectory);
    assemble(store, &file, &TopicChoice::default(), vec![]).unwrap()
}

/// [`test_scene_along`] its `trajectory.toml`.
pub fn test_scene(name: &str) -> mirrorscope::record::Recording {
    test_scene_along(name, "trajectory.toml")
}

/// The report of `params.detector`'s run over `rec` (named `name`), with
/// each true mirror and pane as found printed after `label` (what
/// `--nocapture` shows).
pub fn printed_report(
    label: &str,
    name: &str,
    rec: &mirrorscope::record::Recording,
    params: &mirrorscope::pipeline::Params,
) -> mirrorscope::pipeline::RunReport {
    use mirrorscope::pipeline::{run_mirrors, run_report};
    let report = run_report(name, rec, &run_mirrors(rec, params), params);
    let eval = report.evaluation.as_ref().expect("a world");
    let panes = eval.windows.iter().flat_map(|w| &w.true_windows);
    for (what, r) in eval
        .true_mirrors
        .iter()
        .map(|r| ("mirror", r))
        .chain(panes.map(|r| ("pane", r)))
    {
        eprintln!(
            "{label}: {what} {:?}-{:?} found as {:?}, length {:.1}%, coverage {:.1}%, \
             end error {:?}, angle error {:?}",
            r.from,
            r.to,
            r.detected_id,
            100.0 * r.length_accuracy,
            100.0 * r.coverage,
            r.endpoint_error_m,
            r.angle_error_deg,
        );
    }
    report
}

/// The occupancy maps of `rec` before and after correction by the mirrors
/// and windows of `report` (its run), measured against the recording's world.
pub fn maps_against_world(
    rec: &mirrorscope::record::Recording,
    report: &mirrorscope::pipeline::RunReport,
    params: &mirrorscope::pipeline::Params,
) -> mirrorscope::pipeline::MapsAgainstWorld {
    use mirrorscope::pipeline::{MapInputs, maps_report, recording_geometry, recording_maps};
    let inputs = MapInputs::new(rec, &report.mirrors, &report.windows, params);
    let geometry = recording_geometry(rec, &params.grid).unwrap();
    let kappa = (params.correction.kappa_l, params.correction.kappa_s);
    let maps = recording_maps(geometry, rec.len(), &inputs, kappa);
    maps_report(&inputs, &maps, params)
        .against_world
        .expect("a world")
}

/// The simulator's default model with `effect` added last.
pub fn default_model_with(effect: mirrorscope::sim::Effect) -> mirrorscope::sim::SensorModel {
    let mut model = mirrorscope::sim::SensorModel::default();
    model.effects.push(effect);
    model
}
