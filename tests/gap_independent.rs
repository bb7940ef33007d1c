//! The model-gap workflow on the independent recordings (another simulator,
//! the same spec) with their answer keys: `hidden_mount_yaw` must name
//! `mount_yaw` within 0.3 degrees of the truth file's yaw; `hidden_none`
//! must give `no missing effect`.

use std::path::{Path, PathBuf};

use mirrorscope::gap::{GapOptions, run_gap};
use mirrorscope::io::{TopicChoice, read_recording, read_world_file};
use mirrorscope::sim::SensorModel;

fn shared(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/independent")
        .join(rel)
}

fn truth(name: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(shared(&format!("{name}.truth.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn gap_of(name: &str) -> mirrorscope::gap::GapOutcome {
    let rec = read_recording(
        &shared(&format!("{name}.mcap")),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let world = read_world_file(&shared(&format!("{name}.world.toml"))).unwrap();
    run_gap(
        &rec,
        &world,
        &SensorModel::default(),
        &GapOptions::default(),
        &|_| {},
    )
    .unwrap()
}

#[test]
fn hidden_mount_yaw_names_mount_yaw_within_a_third_of_a_degree() {
    let key = truth("hidden_mount_yaw");
    assert_eq!(key["hidden_effect"], "mount_yaw");
    let want = key["hidden_params"]["yaw_deg"].as_f64().unwrap();
    let out = gap_of("hidden_mount_yaw");
    let r = &out.report;
    println!(
        "hidden_mount_yaw: found {:?}, gap {:.4} -> {:.4}",
        r.found, r.gap_initial, r.gap_final
    );
    assert_eq!(r.found.first().map(String::as_str), Some("mount_yaw"));
    let got = r.iterations[0].params["yaw_deg"].as_f64().unwrap();
    println!("yaw {got:.4} deg (truth {want})");
    assert!((got - want).abs() < 0.3, "{got} vs {want}");
    assert!(r.iterations[0].gap_after < 0.4 * r.iterations[0].gap_before);
}

#[test]
fn hidden_none_gives_no_missing_effect() {
    assert!(truth("hidden_none")["hidden_effect"].is_null());
    let out = gap_of("hidden_none");
    let r = &out.report;
    println!(
        "hidden_none: {}, gap {:.4}, best candidate {:?}",
        r.verdict,
        r.gap_initial,
        r.last_candidates.first()
    );
    assert_eq!(r.verdict, "no missing effect");
    assert!(r.found.is_empty());
}
