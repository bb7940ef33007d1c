//! The model-gap workflow on data in which an effect is hidden: the lab
//! world (every material) driven along its trajectory (about 480 sweeps of
//! 720 beams), simulated with the default model plus the hidden effect at
//! random parameters in a realistic range and a random seed, then handed to
//! the workflow with the default model and no hint. It must name the hidden
//! effect first, fit its parameters, and shrink the held-out gap by at least
//! 60%. The control (nothing hidden) must say `no missing effect`. A table
//! of every case is printed (`cargo test --test gap_workflow -- --nocapture`).

use std::path::Path;

use mirrorscope::gap::{FrameGap, GapError, GapOptions, GapOutcome, run_gap, run_gap_until};
use mirrorscope::io::{
    TopicChoice, assemble, read_trajectory_file, read_world_file, sim_run_to_store,
};
use mirrorscope::record::{Recording, World};
use mirrorscope::sim::effects::*;
use mirrorscope::sim::{Effect, SensorModel, simulate_run};
use rand::{Rng, SeedableRng};

fn asset(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets")
        .join(rel)
}

fn lab() -> World {
    read_world_file(&asset("worlds/lab.toml")).unwrap()
}

/// The lab run simulated with the default model plus `hidden`, under `seed`.
fn recording_with(hidden: &[Effect], seed: u64) -> Recording {
    let mut model = SensorModel::default();
    model.effects.extend(hidden.iter().cloned());
    model.validate().unwrap();
    let trajectory = read_trajectory_file(&asset("trajectories/lab.toml")).unwrap();
    let run = simulate_run(&lab(), &model, &trajectory, seed);
    let store = sim_run_to_store(&run);
    assemble(
        store,
        Path::new("lab-hidden.mcap"),
        &TopicChoice::default(),
        Vec::new(),
    )
    .unwrap()
}

/// A random instance of catalog effect `name`, in a range a real laser shows.
fn random_effect(name: &str, rng: &mut impl Rng) -> Effect {
    let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
    match name {
        "grazing_dropout" => {
            let onset = rng.random_range(50.0..68.0);
            Effect::GrazingDropout(GrazingDropout {
                onset_deg: onset,
                full_deg: onset + rng.random_range(10.0..20.0),
            })
        }
        "mount_yaw" => Effect::MountYaw(MountYaw {
            yaw_deg: sign * rng.random_range(0.7..3.0),
        }),
        "mount_offset" => {
            let other = if rng.random::<bool>() { 1.0 } else { -1.0 };
            Effect::MountOffset(MountOffset {
                x_m: sign * rng.random_range(0.03..0.15),
                y_m: other * rng.random_range(0.03..0.15),
            })
        }
        "latency" => Effect::Latency(Latency {
            latency_s: sign * rng.random_range(0.02..0.1),
        }),
        "range_bias" => Effect::RangeBias(RangeBias {
            bias_m: sign * rng.random_range(0.02..0.08),
        }),
        "range_scale" => Effect::RangeScale(RangeScale {
            scale: 1.0 + sign * rng.random_range(0.01..0.04),
        }),
        "motion_distortion" => Effect::MotionDistortion(MotionDistortion::default()),
        "mixed_pixels" => Effect::MixedPixels(MixedPixels {
            jump_m: rng.random_range(0.2..0.5),
            prob: rng.random_range(0.3..0.8),
        }),
        "random_dropout" => Effect::RandomDropout(RandomDropout {
            prob: rng.random_range(0.02..0.1),
        }),
        "low_reflectivity_dropout" => Effect::LowReflectivityDropout(LowReflectivityDropout {
            max_range_dark_m: rng.random_range(2.0..5.0),
        }),
        other => panic!("no such catalog effect: {other}"),
    }
}

fn workflow(rec: &Recording) -> GapOutcome {
    run_gap(
        rec,
        &lab(),
        &SensorModel::default(),
        &GapOptions::default(),
        &|_| {},
    )
    .unwrap()
}

/// The fitted value of each parameter of `truth`, from the report's first iteration.
fn fitted_vs_true(truth: &Effect, out: &GapOutcome) -> Vec<(String, f64, f64)> {
    let want = mirrorscope::gap::effect_params(truth);
    let got = &out.report.iterations[0].params;
    want.as_object()
        .into_iter()
        .flatten()
        .map(|(k, v)| {
            (
                k.clone(),
                got[k].as_f64().unwrap_or(f64::NAN),
                v.as_f64().unwrap_or(f64::NAN),
            )
        })
        .collect()
}

/// Prints each effect `report` named, with its gaps, and each refit.
fn print_found(label: &str, report: &mirrorscope::gap::GapReport) {
    for it in &report.iterations {
        println!(
            "{label}: {} {} gap {:.4} -> {:.4}",
            it.effect, it.params, it.gap_before, it.gap_after
        );
    }
    for c in &report.calibrated {
        println!(
            "{label}: calibrated {}: {} -> {}",
            c.effect, c.params_before, c.params
        );
    }
}

/// Hides `name` (random parameters and seed from `case_seed`), runs the
/// workflow, and checks it names `name` first and shrinks the gap by 60%.
fn hidden_effect_is_named(name: &str, case_seed: u64) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(case_seed);
    let truth = random_effect(name, &mut rng);
    let sim_seed = rng.random::<u32>() as u64;
    let rec = recording_with(std::slice::from_ref(&truth), sim_seed);
    let started = std::time::Instant::now();
    let out = workflow(&rec);
    let r = &out.report;
    let first = r.iterations.first().map(|i| i.effect.as_str());
    let shrink = r
        .iterations
        .first()
        .map_or(0.0, |i| 1.0 - i.gap_after / i.gap_before);
    let params: Vec<String> = if first == Some(name) {
        fitted_vs_true(&truth, &out)
            .iter()
            .map(|(k, got, want)| format!("{k} {got:.4} (true {want:.4})"))
            .collect()
    } else {
        Vec::new()
    };
    println!(
        "| {name} | {} | {} | {:.4} -> {:.4} ({:.0}% smaller) | {:.1} s | seed {sim_seed}, found {:?} |",
        if first == Some(name) { "yes" } else { "NO" },
        params.join(", "),
        r.iterations.first().map_or(r.gap_initial, |i| i.gap_before),
        r.iterations.first().map_or(r.gap_final, |i| i.gap_after),
        100.0 * shrink,
        started.elapsed().as_secs_f64(),
        r.found,
    );
    assert_eq!(
        first,
        Some(name),
        "{name} hidden, report: {:#?}",
        r.iterations.first().map(|i| &i.candidates)
    );
    assert!(
        shrink >= 0.6,
        "{name}: the held-out gap shrank by {:.0}% only",
        100.0 * shrink
    );
    assert_eq!(r.verdict, "effects found");
    frames_add_up_to_the_gap(&out);
}

/// The gap of each held-out frame (`per_frame`), weighted by its beams, is
/// the report's held-out gap, before and after; and the effect named shrank
/// the gap on most of the frames, not on a few.
fn frames_add_up_to_the_gap(out: &GapOutcome) {
    let r = &out.report;
    let frames = &out.per_frame;
    assert_eq!(frames.len(), r.heldout_frames);
    assert!(frames.windows(2).all(|w| w[0].frame < w[1].frame));
    let beams: usize = frames.iter().map(|g| g.beams).sum();
    let weighted = |side: fn(&FrameGap) -> f64| {
        frames.iter().map(|g| side(g) * g.beams as f64).sum::<f64>() / beams as f64
    };
    let (before, after) = (weighted(|g| g.before), weighted(|g| g.after));
    assert!(
        (before - r.gap_initial).abs() <= 1e-9 * r.gap_initial.abs().max(1.0),
        "{before} {}",
        r.gap_initial
    );
    assert!(
        (after - r.gap_final).abs() <= 1e-9 * r.gap_final.abs().max(1.0),
        "{after} {}",
        r.gap_final
    );
    let shrank = frames.iter().filter(|g| g.after < g.before).count();
    assert!(
        2 * shrank > frames.len(),
        "the gap shrank on {shrank} of {} frames",
        frames.len()
    );
}

#[test]
fn hidden_grazing_dropout_is_named() {
    hidden_effect_is_named("grazing_dropout", 101);
}

#[test]
fn hidden_mount_yaw_is_named() {
    hidden_effect_is_named("mount_yaw", 102);
}

#[test]
fn hidden_mount_offset_is_named() {
    hidden_effect_is_named("mount_offset", 109);
}

#[test]
fn hidden_latency_is_named() {
    hidden_effect_is_named("latency", 110);
}

#[test]
fn hidden_range_bias_is_named() {
    hidden_effect_is_named("range_bias", 103);
}

#[test]
fn hidden_range_scale_is_named() {
    hidden_effect_is_named("range_scale", 104);
}

#[test]
fn hidden_motion_distortion_is_named() {
    hidden_effect_is_named("motion_distortion", 105);
}

#[test]
fn hidden_mixed_pixels_is_named() {
    hidden_effect_is_named("mixed_pixels", 106);
}

#[test]
fn hidden_random_dropout_is_named() {
    hidden_effect_is_named("random_dropout", 107);
}

#[test]
fn hidden_low_reflectivity_dropout_is_named() {
    hidden_effect_is_named("low_reflectivity_dropout", 108);
}

#[test]
fn two_hidden_effects_are_both_named_and_each_shrinks_the_gap() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(201);
    let hidden = [
        random_effect("grazing_dropout", &mut rng),
        random_effect("range_bias", &mut rng),
    ];
    let rec = recording_with(&hidden, 9_001);
    let out = workflow(&rec);
    let r = &out.report;
    print_found("two hidden", r);
    let mut found = r.found.clone();
    found.sort();
    assert_eq!(found, ["grazing_dropout", "range_bias"], "{:?}", r.found);
    for it in &r.iterations {
        assert!(
            it.gap_after < 0.7 * it.gap_before,
            "{} shrank the gap too little",
            it.effect
        );
    }
    assert!(r.gap_final < 0.1 * r.gap_initial);
    // The final model carries both, with the true parameters.
    let bias = match out.model.get("range_bias") {
        Some(Effect::RangeBias(b)) => b.bias_m,
        other => panic!("{other:?}"),
    };
    let Effect::RangeBias(truth) = &hidden[1] else {
        unreachable!()
    };
    assert!(
        (bias - truth.bias_m).abs() < 0.002,
        "{bias} vs {}",
        truth.bias_m
    );
}

/// A laser stamped late and mounted off its place, hidden together. While
/// the robot drives straight the two look alike (a late sweep is one taken
/// from behind), so the offset found first takes in part of the latency;
/// the latency, when it is fitted, refits the offset beside it, and the
/// final model carries both as they are.
#[test]
fn a_late_laser_off_its_mount_is_named_with_both_and_the_offset_refitted() {
    let hidden = [
        Effect::Latency(Latency { latency_s: 0.045 }),
        Effect::MountOffset(MountOffset {
            x_m: -0.07,
            y_m: 0.04,
        }),
    ];
    let rec = recording_with(&hidden, 5);
    let out = workflow(&rec);
    let r = &out.report;
    print_found("late and off its mount", r);
    let mut found = r.found.clone();
    found.sort();
    assert_eq!(found, ["latency", "mount_offset"], "{:?}", r.found);
    assert!(
        r.gap_final < 0.02 * r.gap_initial,
        "{} -> {}",
        r.gap_initial,
        r.gap_final
    );
    // The offset was refitted beside the latency (a calibration is on record).
    assert!(r.calibrated.iter().any(|c| c.effect == "mount_offset"));
    let (Some(Effect::Latency(late)), Some(Effect::MountOffset(off))) =
        (out.model.get("latency"), out.model.get("mount_offset"))
    else {
        panic!("{:?}", out.model)
    };
    assert!((late.latency_s - 0.045).abs() < 0.002, "{late:?}");
    assert!(
        (off.x_m + 0.07).abs() < 0.005 && (off.y_m - 0.04).abs() < 0.005,
        "{off:?}"
    );
}

#[test]
fn nothing_hidden_gives_no_missing_effect_over_seeds() {
    let seeds = [11, 12, 13, 14];
    let mut false_alarms = 0;
    for seed in seeds {
        let out = workflow(&recording_with(&[], seed));
        let r = &out.report;
        let best = r.last_candidates.first();
        println!(
            "control seed {seed}: {} (best candidate {} z {:.1}, gain {:.5} nats/beam), gap {:.4}",
            r.verdict,
            best.map_or("-", |c| c.effect.as_str()),
            best.map_or(0.0, |c| c.z),
            best.map_or(0.0, |c| c.heldout_gain_per_beam),
            r.gap_initial
        );
        if r.verdict != "no missing effect" {
            false_alarms += 1;
        }
        // Nothing found leaves the model as it was.
        if r.found.is_empty() && r.calibrated.is_empty() {
            assert_eq!(out.model, SensorModel::default());
        }
    }
    println!("false alarm rate: {false_alarms} of {}", seeds.len());
    assert_eq!(false_alarms, 0);
}

#[test]
fn a_wrong_effect_already_in_the_model_is_calibrated_not_named() {
    // The data: grazing dropout from 60 to 75 deg. The model given already has
    // grazing dropout, from 40 to 50 deg: a refit, not a missing effect.
    let truth = GrazingDropout {
        onset_deg: 60.0,
        full_deg: 75.0,
    };
    let rec = recording_with(&[Effect::GrazingDropout(truth.clone())], 4_242);
    let mut given = SensorModel::default();
    given.effects.push(Effect::GrazingDropout(GrazingDropout {
        onset_deg: 40.0,
        full_deg: 50.0,
    }));
    let out = run_gap(&rec, &lab(), &given, &GapOptions::default(), &|_| {}).unwrap();
    let r = &out.report;
    println!("calibrated: {:?}", r.calibrated);
    assert!(r.found.is_empty(), "{:?}", r.found);
    assert_eq!(r.verdict, "no missing effect");
    assert_eq!(r.calibrated.len(), 1, "{:?}", r.calibrated);
    let c = &r.calibrated[0];
    assert_eq!(c.effect, "grazing_dropout");
    assert_eq!(c.params_before["onset_deg"], 40.0);
    let onset = c.params["onset_deg"].as_f64().unwrap();
    let full = c.params["full_deg"].as_f64().unwrap();
    assert!(
        (onset - 60.0).abs() < 1.5 && (full - 75.0).abs() < 1.5,
        "{onset} {full}"
    );
    assert!(
        c.gap_after < 0.2 * c.gap_before,
        "{} -> {}",
        c.gap_before,
        c.gap_after
    );
    let Some(Effect::GrazingDropout(g)) = out.model.get("grazing_dropout") else {
        panic!("the model keeps its grazing dropout")
    };
    assert!((g.onset_deg - onset).abs() < 1e-9);
}

/// Stopped by its caller (a viewer that opened another recording), the
/// workflow ends at its next candidate fit with `Stopped`, not after every
/// round: asked to stop before it starts, it fits nothing; after three fits,
/// it reports no more progress than three fits make.
#[test]
fn a_stopped_workflow_ends_at_its_next_fit() {
    use std::cell::{Cell, RefCell};
    let rec = recording_with(&[], 3);
    let opts = GapOptions::default();
    let model = SensorModel::default();
    let steps = RefCell::new(Vec::new());
    let record = |f: f32| steps.borrow_mut().push(f);
    let stopped = run_gap_until(&rec, &lab(), &model, &opts, &record, &|| false);
    assert!(matches!(stopped, Err(GapError::Stopped)), "{stopped:?}");
    assert!(steps.borrow().is_empty(), "{:?}", steps.borrow());
    // Three fits allowed: asked before the replay, before the first round,
    // then before each fit; the fourth is refused, and the round after it.
    let asked = Cell::new(0);
    let three = || {
        asked.set(asked.get() + 1);
        asked.get() <= 5
    };
    let stopped = run_gap_until(&rec, &lab(), &model, &opts, &record, &three);
    assert!(matches!(stopped, Err(GapError::Stopped)), "{stopped:?}");
    let reached = steps.borrow().iter().copied().fold(0.0, f32::max);
    assert!(reached < 0.5, "stopped after three fits, not at {reached}");
    assert_eq!(asked.get(), 7);
    // And the error says what happened.
    let message = GapError::Stopped.to_string();
    assert!(message.contains("stopped"), "{message}");
}
