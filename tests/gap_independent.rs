//! The model-gap workflow on the independent recordings (another simulator,
//! the same spec) with their answer keys: `hidden_mount_yaw` must name
//! `mount_yaw` within 0.3 degrees of the truth file's yaw; every recording
//! whose key hides no effect must give `no missing effect`; a world must fit
//! its own recording and not another's.

use std::path::{Path, PathBuf};

use mirrorscope::gap::{GapOptions, run_gap};
use mirrorscope::io::{TopicChoice, read_recording, read_world_file};
use mirrorscope::record::{Recording, World};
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
    gap_in(name, name, GapOptions::default())
}

/// Independent recording `name`.
fn recording(name: &str) -> Recording {
    read_recording(
        &shared(&format!("{name}.mcap")),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap()
}

/// The world of independent recording `name`.
fn world_of(name: &str) -> World {
    read_world_file(&shared(&format!("{name}.world.toml"))).unwrap()
}

/// The workflow on recording `name` in the world of `world`.
fn gap_in(name: &str, world: &str, opts: GapOptions) -> mirrorscope::gap::GapOutcome {
    let rec = recording(name);
    run_gap(
        &rec,
        &world_of(world),
        &SensorModel::default(),
        &opts,
        &|_| {},
    )
    .unwrap()
}

/// The detectors' calibration is not the workflow's business: on a
/// recording whose laser the parameters turn and whose ranges they correct
/// (the copy the GUI's pipeline holds), the workflow still compares the
/// file's scans from the file's mount, and finds what it finds without.
#[test]
fn the_workflow_ignores_the_detectors_laser_calibration() {
    use mirrorscope::record::LaserCalibration;
    let (rec, world) = (recording("hidden_mount_yaw"), world_of("hidden_mount_yaw"));
    let opts = GapOptions {
        max_frames: 120,
        ..GapOptions::default()
    };
    let gap = |rec: &Recording| {
        run_gap(rec, &world, &SensorModel::default(), &opts, &|_| {})
            .unwrap()
            .report
    };
    let calibrated = rec.calibrated(&LaserCalibration {
        mount_yaw_deg: 2.0,
        mount_x_m: 0.05,
        mount_y_m: -0.03,
        latency_s: 0.04,
        range_bias_m: 0.05,
        range_scale: 1.01,
        deskew: true,
        intensity_scale: 2.0,
    });
    let (plain, other) = (gap(&rec), gap(&calibrated));
    assert_eq!(plain.found, ["mount_yaw"]);
    assert_eq!(
        (plain.found, plain.gap_initial, plain.gap_final),
        (other.found, other.gap_initial, other.gap_final)
    );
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
    // With the yaw found, the world explains nearly every beam.
    assert!(!r.world_fit.world_mismatch);
    assert!(r.world_fit.disagreeing_share < 0.02, "{:?}", r.world_fit);
}

/// The recordings whose answer key hides no effect.
fn without_hidden_effect() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(shared(""))
        .unwrap()
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            Some(name.strip_suffix(".truth.json")?.to_string())
        })
        .filter(|n| truth(n)["hidden_effect"].is_null())
        .collect();
    names.sort();
    names
}

#[test]
fn every_recording_without_a_hidden_effect_gives_no_missing_effect() {
    let names = without_hidden_effect();
    assert!(names.len() >= 4, "{names:?}");
    for name in names {
        let r = gap_of(&name).report;
        println!(
            "{name}: {}, gap {:.4}, {:.2}% of beams disagree, best candidate {:?}",
            r.verdict,
            r.gap_initial,
            100.0 * r.world_fit.disagreeing_share,
            r.last_candidates.first().map(|c| (&c.effect, c.z))
        );
        // yw_corridor named mount_yaw (0.0004 deg) when the tracer let the
        // f32 rounding of the beam angles decide beams meant to meet the
        // glass and mirror windows' edges (WINDOW_EDGE_TOLERANCE_RAD).
        assert_eq!(r.verdict, "no missing effect", "{name}: {:?}", r.found);
        assert!(r.found.is_empty(), "{name}");
        assert!(!r.world_fit.world_mismatch, "{name}");
        assert!(
            r.world_fit.disagreeing_share < 0.02,
            "{name}: {:?}",
            r.world_fit
        );
    }
}

#[test]
fn a_world_the_recording_was_not_made_in_is_reported_as_not_fitting() {
    // hidden_none (a house with two mirrors) replayed in Yang & Wang's corridor.
    let opts = GapOptions {
        max_frames: 120,
        ..GapOptions::default()
    };
    let r = gap_in("hidden_none", "yw_corridor", opts).report;
    println!("{:?}", r.world_fit);
    assert!(r.world_fit.world_mismatch);
    assert!(r.world_fit.disagreeing_share > 0.5, "{:?}", r.world_fit);
    let w = &r.world_fit;
    assert_eq!(
        w.only_measured + w.only_model + w.range_off,
        (w.disagreeing_share * w.beams as f64).round() as usize
    );
    let warning = w
        .warning("yw_corridor.world.toml", "hidden_none.mcap")
        .unwrap();
    assert!(warning.starts_with("yw_corridor.world.toml does not explain hidden_none.mcap"));
}
