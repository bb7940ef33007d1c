//! Replaying the independent recordings with the default model: `hidden_none`
//! (nothing beyond the default model) agrees closely; `hidden_mount_yaw`
//! (the laser turned 2 degrees from its stated mount) clearly does not.

use std::path::{Path, PathBuf};

use mirrorscope::io::{TopicChoice, read_recording, read_world_file};
use mirrorscope::record::Recording;
use mirrorscope::sim::{Agreement, SensorModel, SimulatedScan, agreement, replay};

fn shared(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/independent")
        .join(rel)
}

fn replay_agreement(name: &str, model: &SensorModel) -> Agreement {
    replay_agreement_in(name, name, model)
}

/// Recording `name` and its scans replayed in the world of `world` (seed 7).
fn replayed(
    name: &str,
    world: &str,
    model: &SensorModel,
) -> (Recording, Vec<Option<SimulatedScan>>) {
    let rec = read_recording(
        &shared(&format!("{name}.mcap")),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let world = read_world_file(&shared(&format!("{world}.world.toml"))).unwrap();
    let sims = replay(&rec, &world, model, 7);
    (rec, sims)
}

/// The agreement of recording `name` replayed in the world of `world`.
fn replay_agreement_in(name: &str, world: &str, model: &SensorModel) -> Agreement {
    let (rec, sims) = replayed(name, world, model);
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

/// The detectors' laser calibration is not the sensor model's: a recording
/// whose laser the parameters move and turn, whose ranges they correct and whose
/// beams they deskew (the pipeline's copy) replays as the file does, so no
/// error is counted twice.
#[test]
fn a_replay_ignores_the_detectors_laser_calibration() {
    use mirrorscope::record::LaserCalibration;
    let (rec, sims) = replayed(
        "hidden_mount_yaw",
        "hidden_mount_yaw",
        &SensorModel::default(),
    );
    let world = read_world_file(&shared("hidden_mount_yaw.world.toml")).unwrap();
    let turned = rec.calibrated(&LaserCalibration {
        mount_yaw_deg: 2.0,
        mount_x_m: 0.05,
        mount_y_m: -0.03,
        latency_s: 0.04,
        range_bias_m: 0.05,
        range_scale: 1.01,
        deskew: true,
        intensity_scale: 2.0,
    });
    assert!(turned.laser_pose(300) != rec.laser_pose(300));
    assert!(turned.scan(300).ranges != rec.scan(300).ranges);
    assert!(turned.scan(300).intensities != rec.scan(300).intensities);
    assert_eq!(turned.laser_mount, rec.laser_mount);
    let again = replay(&turned, &world, &SensorModel::default(), 7);
    let scans = |s: &[Option<SimulatedScan>]| -> Vec<Option<mirrorscope::record::Scan>> {
        s.iter()
            .map(|s| s.as_ref().map(|s| s.scan.clone()))
            .collect()
    };
    assert!(
        scans(&sims) == scans(&again),
        "the replay moved with the detectors' calibration"
    );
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

/// Scoring: the measured beams of `hidden_mount_yaw` are more likely under the
/// model with the hidden effect than under the default model.
#[test]
fn the_right_effect_scores_the_measurements_higher() {
    use mirrorscope::sim::effects::MountYaw;
    use mirrorscope::sim::{Effect, Measurement};
    let rec = read_recording(
        &shared("hidden_mount_yaw.mcap"),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let world = read_world_file(&shared("hidden_mount_yaw.world.toml")).unwrap();
    let mean_ll = |model: &SensorModel| {
        let sims = replay(&rec, &world, model, 3);
        let (mut sum, mut n) = (0.0, 0usize);
        for (sim, frame) in sims.iter().zip(&rec.frames).step_by(8) {
            let Some(sim) = sim else { continue };
            for (i, p) in sim.predictions.iter().enumerate() {
                let s = &frame.scan;
                let m = Measurement {
                    range: s.is_return(i).then(|| s.ranges[i] as f64),
                    intensity: s.intensity(i).unwrap_or(0.0) as f64,
                };
                sum += p.log_likelihood(&m, [s.range_min as f64, s.range_max as f64]);
                n += 1;
            }
        }
        sum / n as f64
    };
    let default = mean_ll(&SensorModel::default());
    let mut with_yaw = SensorModel::default();
    with_yaw
        .effects
        .push(Effect::MountYaw(MountYaw { yaw_deg: 2.0 }));
    let yaw = mean_ll(&with_yaw);
    eprintln!("mean log-likelihood per beam: default {default:.3}, with mount_yaw 2 deg {yaw:.3}");
    assert!(yaw > default + 1.0, "default {default}, yaw {yaw}");
}

/// The sonar cone model against the independent recording's 16-sonar ring.
#[test]
fn sonar_echoes_agree_with_the_independent_recording() {
    use mirrorscope::sim::Tracer;
    use mirrorscope::sim::sonar::sonar_echo;
    let rec = read_recording(
        &shared("yw_corridor.mcap"),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let world = read_world_file(&shared("yw_corridor.world.toml")).unwrap();
    let tracer = Tracer::new(&world);
    let (mut both, mut neither, mut one_side) = (0, 0, 0);
    let mut diffs = Vec::new();
    for f in &rec.frames {
        let pose = f.pose.unwrap();
        for r in &f.sonar {
            let mount = rec
                .sonar_mounts
                .iter()
                .find(|m| m.frame_id == r.frame_id)
                .unwrap();
            let echo = sonar_echo(&tracer, pose.compose(&mount.pose), r.field_of_view as f64);
            match (echo, r.range.is_finite()) {
                (Some(e), true) => {
                    both += 1;
                    diffs.push((e - r.range as f64).abs());
                }
                (None, false) => neither += 1,
                _ => one_side += 1,
            }
        }
    }
    diffs.sort_by(f64::total_cmp);
    let total = both + neither + one_side;
    let median = diffs[diffs.len() / 2];
    eprintln!(
        "sonar: {both} both echo, {neither} neither, {one_side} one side only of {total}; median |d| {median:.4} m"
    );
    assert_eq!(total, 465 * 16);
    // Noise is N(0, 2 cm) on their side only: median |d| ~ 1.35 cm.
    assert!(median < 0.02, "{median}");
    assert!(
        (one_side as f64) < 0.03 * total as f64,
        "{one_side} of {total}"
    );
}

#[test]
fn a_replay_in_another_world_or_without_a_large_effect_warns_and_a_fitting_one_does_not() {
    let fits = replay_agreement("hidden_none", &SensorModel::default());
    let other = replay_agreement_in("hidden_none", "yw_corridor", &SensorModel::default());
    let yaw = replay_agreement("hidden_mount_yaw", &SensorModel::default());
    eprintln!(
        "off: fits {:.4}, another world {:.4}, 2 deg yaw {:.4}",
        fits.off_share(),
        other.off_share(),
        yaw.off_share()
    );
    assert!(fits.off_share() < 0.01, "{fits:?}");
    assert_eq!(fits.warning("w", "r"), None);
    assert!(other.off_share() > 0.5, "{other:?}");
    assert!(other.warning("w", "r").is_some());
    assert!(yaw.warning("w", "r").is_some(), "{yaw:?}");
}

/// Every independent recording whose key hides no effect, replayed in its
/// world: no beam far off. The beams meant to meet a glass or mirror
/// window's edge (yw_corridor: 134 of 168k, 1.5 m off) were put inside the
/// window by the f32 rounding of the beam angles until the tracer counted
/// the edge as outside (`WINDOW_EDGE_TOLERANCE_RAD`).
#[test]
fn replays_without_a_hidden_effect_have_no_beam_far_off() {
    for name in ["box4", "corridor60", "hidden_none", "yw_corridor"] {
        let (rec, sims) = replayed(name, name, &SensorModel::default());
        let (mut beams, mut far_off) = (0usize, 0usize);
        for (sim, frame) in sims.iter().zip(&rec.frames) {
            let Some(sim) = sim else { continue };
            for k in 0..frame.scan.len() {
                beams += 1;
                // Range noise is 1 cm on each side: 0.5 m is 35 sigma of their difference.
                let off = match (sim.scan.is_return(k), frame.scan.is_return(k)) {
                    (true, true) => (sim.scan.ranges[k] - frame.scan.ranges[k]).abs() > 0.5,
                    (a, b) => a != b,
                };
                far_off += off as usize;
            }
        }
        eprintln!("{name}: {far_off} of {beams} beams far off");
        assert!(beams > 100_000, "{name}: {beams}");
        assert!(far_off * 10_000 <= beams, "{name}: {far_off} of {beams}");
    }
}
