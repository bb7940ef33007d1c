//! Replaying the independent recordings with the default model: `hidden_none`
//! (nothing beyond the default model) agrees closely; `hidden_mount_yaw`
//! (the laser turned 2 degrees from its stated mount) clearly does not.

use std::path::{Path, PathBuf};

use mirrorscope::io::{TopicChoice, read_recording, read_world_file};
use mirrorscope::sim::{Agreement, SensorModel, agreement, replay};

fn shared(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/independent")
        .join(rel)
}

fn replay_agreement(name: &str, model: &SensorModel) -> Agreement {
    let rec = read_recording(
        &shared(&format!("{name}.mcap")),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let world = read_world_file(&shared(&format!("{name}.world.toml"))).unwrap();
    let sims = replay(&rec, &world, model, 7);
    let pairs = sims
        .iter()
        .zip(&rec.frames)
        .filter_map(|(s, f)| s.as_ref().map(|s| (&s.scan, &f.scan)));
    let a = agreement(pairs);
    eprintln!("{name}: {a:?}, mismatch rate {:.4}", a.mismatch_rate());
    a
}

#[test]
fn hidden_none_agrees_with_the_default_model() {
    let a = replay_agreement("hidden_none", &SensorModel::default());
    assert_eq!(a.beams, 816 * 720);
    // Range noise is 1 cm on both sides: differences are N(0, 1.4 cm), median |d| ~ 1 cm.
    assert!(a.median_abs_range_m < 0.015, "{a:?}");
    assert!(a.within_5cm > 0.98, "{a:?}");
    assert!(a.mismatch_rate() < 0.01, "{a:?}");
    // Intensity noise is N(0, 2) on both sides: mean |d| = 2 * 2 / sqrt(pi) = 2.26.
    assert!(a.mean_abs_intensity < 3.0, "{a:?}");
}

#[test]
fn hidden_mount_yaw_agrees_once_the_model_has_its_effect() {
    use mirrorscope::sim::Effect;
    use mirrorscope::sim::effects::MountYaw;
    // The answer key says yaw_deg = 2: with it the gap closes to the noise floor.
    let mut model = SensorModel::default();
    model
        .effects
        .push(Effect::MountYaw(MountYaw { yaw_deg: 2.0 }));
    let a = replay_agreement("hidden_mount_yaw", &model);
    assert!(a.median_abs_range_m < 0.015 && a.within_5cm > 0.98, "{a:?}");
}

#[test]
fn hidden_mount_yaw_clearly_disagrees() {
    let none = replay_agreement("hidden_none", &SensorModel::default());
    let yaw = replay_agreement("hidden_mount_yaw", &SensorModel::default());
    assert!(
        yaw.within_5cm < none.within_5cm - 0.1,
        "none {none:?}\nyaw {yaw:?}"
    );
    assert!(
        yaw.median_abs_range_m > 2.0 * none.median_abs_range_m,
        "none {none:?}\nyaw {yaw:?}"
    );
}
