//! The bundled parameter and model files (`assets/params`, `assets/models`)
//! are the defaults a user copies: they must stay the defaults, and the model
//! the one of ../shared/spec/sensor-model.md.

mod common;

use common::mirrorscope;
use mirrorscope::pipeline::Params;
use mirrorscope::sim::SensorModel;

/// The file's text without its leading comment block.
fn body(path: &str) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip_while(|l| l.starts_with('#') || l.is_empty())
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn the_default_parameter_file_is_what_print_params_prints() {
    let file = body("assets/params/default.toml");
    let printed = mirrorscope(&["run", "--print-params"]);
    assert!(printed.status.success());
    // Byte for byte: a field added, renamed or given a new default shows here.
    assert_eq!(file, String::from_utf8_lossy(&printed.stdout));
    let whole = std::fs::read_to_string("assets/params/default.toml").unwrap();
    assert_eq!(Params::from_toml_str(&whole).unwrap(), Params::default());
    // The papers' values, read from the file itself.
    for line in [
        "intensity_threshold = 250.0",
        "k_min = -1.07",
        "k_max = -0.93",
        "d_min = 0.08",
        "d_limit = 0.03",
        "eps_length = 0.15",
        "eps_angle_deg = 2.0",
        "gap_jump_m = 1.5",
        "min_likelihood = 0.5",
        "sigma_alpha_deg = 3.0",
        "sigma_rho_m = 0.2",
    ] {
        assert!(file.lines().any(|l| l == line), "{line} missing");
    }
}

#[test]
fn the_default_model_file_is_the_default_and_the_specs() {
    let file = std::fs::read_to_string("assets/models/default.toml").unwrap();
    assert_eq!(
        SensorModel::from_toml_str(&file).unwrap(),
        SensorModel::default()
    );
    // The spec's block, read from the spec itself.
    let spec = std::fs::read_to_string("../shared/spec/sensor-model.md").unwrap();
    let block: String = spec
        .split("```toml")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("the spec's default model block")
        .to_string();
    assert_eq!(
        SensorModel::from_toml_str(&block).unwrap(),
        SensorModel::default()
    );
    // And `sim` takes the file as --model.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lab.mcap");
    let o = mirrorscope(&[
        "sim",
        "assets/worlds/lab.toml",
        "--model",
        "assets/models/default.toml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
