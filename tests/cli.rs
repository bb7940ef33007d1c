//! The command line as scripts use it (../shared/spec/cli.md): exit codes,
//! messages naming the file, and the files the commands write.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::mirrorscope;

use mirrorscope::io::{TopicChoice, read_recording};

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn independent(name: &str) -> String {
    format!("../shared/data/independent/{name}")
}

#[test]
fn info_reports_topics_frames_and_intensities() {
    let o = mirrorscope(&["info", &independent("corridor60.mcap"), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["frames"], 399);
    assert_eq!(v["frames_with_pose"], 399);
    assert_eq!(v["intensities"], true);
    assert_eq!(v["beams_per_scan"]["720"], 399);
    let scan = v["topics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["topic"] == "/scan")
        .unwrap();
    assert_eq!(scan["type"], "sensor_msgs/msg/LaserScan");
    assert_eq!(scan["messages"], 399);
    // 720 beams over a tenth of a second: the last 719 / 7200 s after the first.
    let sweep = v["sweep_duration_s"].as_f64().unwrap();
    assert!((sweep - 719.0 / 7200.0).abs() < 1e-6, "{sweep}");
    let text = mirrorscope(&["info", "recordings/intel.mcap"]);
    let out = String::from_utf8_lossy(&text.stdout);
    assert!(
        out.contains("910 (910 with a pose)") && out.contains("intensities no"),
        "{out}"
    );
    // A CARMEN log gives no beam times: deskewing leaves it as it is.
    assert!(out.contains("sweep       no beam times"), "{out}");
}

#[test]
fn user_errors_exit_1_and_name_the_file() {
    let o = mirrorscope(&["info", "no/such/file.mcap"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no/such/file.mcap"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
    // A directory where a recording was expected (its memory map would fail
    // with "No such device").
    let o = mirrorscope(&["info", "recordings"]);
    assert_eq!(o.status.code(), Some(1));
    assert_eq!(
        stderr(&o).trim(),
        "mirrorscope: recordings: is a directory, not a file"
    );
    let o = mirrorscope(&["info", &independent("corridor60.world.toml")]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("not an MCAP file"), "{}", stderr(&o));
    let o = mirrorscope(&[
        "import",
        &independent("corridor60.mcap"),
        "--out",
        "/tmp/x.mcap",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("CARMEN"), "{}", stderr(&o));
    let dir = tempfile::tempdir().unwrap();
    let bad_model = dir.path().join("bad.toml");
    std::fs::write(&bad_model, "[[effects]]\nname = \"lens_flare\"\n").unwrap();
    let out = dir.path().join("never.mcap");
    let o = mirrorscope(&[
        "sim",
        "assets/worlds/lab.toml",
        "--model",
        bad_model.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("bad.toml") && stderr(&o).contains("lens_flare"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists(), "nothing written on an error");
}

#[test]
fn a_mistyped_command_line_exits_1_not_the_compare_failures_2() {
    // cli.md: 1 on a user error, 2 only on a failed `--compare`; clap's own
    // usage errors would exit 2 and read as a golden mismatch.
    let rec = independent("corridor60.mcap");
    for (args, says) in [
        (
            vec![
                "run",
                rec.as_str(),
                "--report",
                "/tmp/r.json",
                "--detector",
                "nope",
            ],
            "nope",
        ),
        (
            vec!["run", rec.as_str(), "--reprot", "/tmp/r.json"],
            "--reprot",
        ),
        (vec!["run", rec.as_str()], "--report"),
        (
            vec![
                "snapshot",
                rec.as_str(),
                "--frame",
                "ten",
                "--out",
                "/tmp/x.png",
            ],
            "ten",
        ),
        (vec!["frobnicate"], "frobnicate"),
    ] {
        let o = mirrorscope(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    // Help is not an error: printed to stdout, exit 0.
    let o = mirrorscope(&["run", "--help"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("--report"));
}

#[test]
fn import_writes_a_recording_that_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let out: PathBuf = dir.path().join("aces.mcap");
    let o = mirrorscope(&[
        "import",
        "../shared/data/carmen/aces-corrected.log.gz",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rec = read_recording(&out, &TopicChoice::default(), &|_| {}).unwrap();
    assert_eq!(rec.len(), 440);
    assert_eq!(rec.pose_topic.as_deref(), Some("/pose"));
}

#[test]
fn sim_and_replay_write_recordings() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("lab.mcap");
    let o = mirrorscope(&[
        "sim",
        "assets/worlds/lab.toml",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rec = read_recording(&out, &TopicChoice::default(), &|_| {}).unwrap();
    assert_eq!(rec.pose_topic.as_deref(), Some("/ground_truth/odom"));
    assert!(rec.len() > 400 && rec.frames_with_pose() == rec.len());
    assert!(rec.world.as_ref().is_some_and(|w| w.name == "lab"));
    assert_eq!(rec.frames[0].scan.len(), 720);

    let replayed = dir.path().join("replay.mcap");
    let o = mirrorscope(&[
        "sim",
        &independent("hidden_none.world.toml"),
        "--replay",
        &independent("hidden_none.mcap"),
        "--out",
        replayed.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("816 scans simulated"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let measured = read_recording(
        Path::new(&format!(
            "{}/{}",
            env!("CARGO_MANIFEST_DIR"),
            independent("hidden_none.mcap")
        )),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let sim = read_recording(&replayed, &TopicChoice::default(), &|_| {}).unwrap();
    // Same stamps, poses and beam geometry; other channels pass through byte for byte.
    assert_eq!(sim.len(), measured.len());
    for (a, b) in sim.frames.iter().zip(&measured.frames) {
        assert_eq!(
            (a.stamp_ns, a.pose, a.scan.len(), a.scan.angle_min),
            (b.stamp_ns, b.pose, b.scan.len(), b.scan.angle_min)
        );
    }
    let odom = |r: &mirrorscope::record::Recording| {
        let c = r.raw.channel_by_topic("/odom").unwrap();
        r.raw
            .messages_of(c)
            .map(|m| m.data.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(odom(&sim), odom(&measured));

    // A world with no surface: nothing returns on both sides, and the replay says so and warns.
    let empty = dir.path().join("empty.toml");
    std::fs::write(&empty, "name = \"empty\"\n").unwrap();
    let o = mirrorscope(&[
        "sim",
        empty.to_str().unwrap(),
        "--replay",
        &independent("hidden_none.mcap"),
        "--out",
        replayed.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("no beam returned on both sides"), "{err}");
    assert!(!err.contains("median"), "{err}");
    assert!(err.contains("warning: the replay in"), "{err}");
}

#[test]
fn run_writes_the_report_of_the_spec() {
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("r.json");
    let o = mirrorscope(&[
        "run",
        &independent("corridor60.mcap"),
        "--report",
        report.to_str().unwrap(),
        "--detector",
        "zhu",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    assert_eq!(v["recording"], "corridor60.mcap");
    assert_eq!(v["detector"], "zhu");
    assert_eq!(v["frames"], 399);
    let mirrors = v["mirrors"].as_array().unwrap();
    assert_eq!(mirrors.len(), 1);
    let m = &mirrors[0];
    for key in [
        "id",
        "start",
        "end",
        "alpha",
        "rho",
        "covariance",
        "observations",
        "first_frame",
        "last_frame",
        "confidence",
    ] {
        assert!(!m[key].is_null(), "mirror key {key} missing");
    }
    // The mirror lies on y = 0: alpha = +-90 deg, rho = 0 (x cos a + y sin a = rho).
    let (alpha, rho) = (m["alpha"].as_f64().unwrap(), m["rho"].as_f64().unwrap());
    assert!(
        (alpha.abs() - std::f64::consts::FRAC_PI_2).abs() < 0.02 && rho.abs() < 0.02,
        "{alpha} {rho}"
    );
    for key in ["detect_mean", "detect_p99", "detect_max", "frame_mean"] {
        assert!(
            v["timing_us"][key].as_f64().unwrap() >= 0.0,
            "timing key {key}"
        );
    }
    // The printed table names the detected mirror each true one was found as,
    // the one the report's evaluation names.
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("found as  length acc."), "{stdout}");
    let found = &v["evaluation"]["true_mirrors"][0]["detected_id"];
    let row = stdout
        .lines()
        .find(|l| l.contains("(  6.00,   0.00)-(  6.60,   0.00)"))
        .unwrap_or_else(|| panic!("no row for the true mirror: {stdout}"));
    assert!(
        row.contains(&format!(" #{found} ")),
        "{row} (found as {found})"
    );
    // Its scans carry intensities: no warning that Zhu's detector has none.
    assert!(!stderr(&o).contains("intensities"), "{}", stderr(&o));
    let o = mirrorscope(&[
        "run",
        "recordings/intel.mcap",
        "--report",
        dir.path().join("intel.json").to_str().unwrap(),
        "--detector",
        "zhu",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(
            "warning: recordings/intel.mcap: no scan carries intensities, and Zhu et al.'s detector starts from them"
        ),
        "{}",
        stderr(&o)
    );
    // With no beam above the threshold nothing is found, and the row says so.
    let blind = dir.path().join("blind.toml");
    std::fs::write(&blind, "[zhu]\nintensity_threshold = 255.0\n").unwrap();
    let o = mirrorscope(&[
        "run",
        &independent("corridor60.mcap"),
        "--report",
        dir.path().join("blind.json").to_str().unwrap(),
        "--detector",
        "zhu",
        "--params",
        blind.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("(  6.00,   0.00)-(  6.60,   0.00)  not found        0.0%"),
        "{stdout}"
    );
    // The defaults print as a parameter file that loads back.
    let p = mirrorscope(&["run", "--print-params"]);
    let text = String::from_utf8_lossy(&p.stdout);
    assert!(
        mirrorscope::pipeline::Params::from_toml_str(&text).is_ok(),
        "{text}"
    );
    // Each detector writes its name; fused (the default) finds the corridor's mirror too.
    let corridor = independent("corridor60.mcap");
    for (args, name) in [
        (vec!["--detector", "yang-wang"], "yang-wang"),
        (vec![], "fused"),
    ] {
        let mut a = vec!["run", &corridor, "--report", report.to_str().unwrap()];
        a.extend(args);
        let o = mirrorscope(&a);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        assert_eq!(v["detector"], name);
        assert_eq!(v["mirrors"].as_array().unwrap().len(), 1, "{name}");
    }
    // A bad parameter value is a user error naming the field.
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "[track]\ngate_chi2 = -1.0\n").unwrap();
    let o = mirrorscope(&[
        "run",
        &corridor,
        "--report",
        report.to_str().unwrap(),
        "--params",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("track.gate_chi2"), "{}", stderr(&o));
}

/// `mirrorscope run RECORDING --report REPORT --out OUT --map-interval SECONDS`.
fn run_out_every(recording: &str, report: &str, out: &str, seconds: &str) -> Output {
    mirrorscope(&[
        "run",
        recording,
        "--report",
        report,
        "--out",
        out,
        "--map-interval",
        seconds,
    ])
}

#[test]
fn run_outputs_refuse_bad_requests_and_leave_no_partial_files() {
    let dir = tempfile::tempdir().unwrap();
    let (report, out) = (dir.path().join("r.json"), dir.path().join("out.mcap"));
    let (r, o_path) = (report.to_str().unwrap(), out.to_str().unwrap());
    let corridor = independent("corridor60.mcap");
    // A run's output run again: its added topics are already there.
    let o = mirrorscope(&["run", &corridor, "--report", r, "--out", o_path]);
    assert!(o.status.success(), "{}", stderr(&o));
    let again = dir.path().join("again.mcap");
    let o = mirrorscope(&[
        "run",
        o_path,
        "--report",
        r,
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("again.mcap") && stderr(&o).contains("/scan_corrected"),
        "{}",
        stderr(&o)
    );
    assert!(!again.exists());
    // Only the two output files, no temporary left over.
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    // A map interval that is not a positive number of seconds, negative ones
    // included (read as the number they are, not as a flag).
    for interval in ["0", "-5"] {
        let o = run_out_every(&corridor, r, o_path, interval);
        assert_eq!(o.status.code(), Some(1));
        let err = stderr(&o);
        assert!(
            err.contains("--map-interval must be a positive number"),
            "{err}"
        );
    }
    // A map file in a directory that does not exist: the error names it.
    let o = mirrorscope(&[
        "run",
        &corridor,
        "--report",
        r,
        "--map-after",
        "/nonexistent/dir/a.pgm",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("/nonexistent/dir"), "{}", stderr(&o));
}

/// The `[laser]` section `gap` printed after the line starting `intro`.
fn laser_section(text: &str, intro: &str) -> String {
    text.lines()
        .skip_while(|l| !l.starts_with(intro))
        .skip(1)
        .take_while(|l| *l == "[laser]" || l.contains(" = "))
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn gap_writes_the_report_model_and_plots_of_the_spec() {
    let dir = tempfile::tempdir().unwrap();
    let out = |n: &str| dir.path().join(n).display().to_string();
    let o = mirrorscope(&[
        "gap",
        &independent("hidden_mount_yaw.mcap"),
        "--world",
        &independent("hidden_mount_yaw.world.toml"),
        "--out-model",
        &out("m2.toml"),
        "--report",
        &out("g.json"),
        "--plots",
        &out("plots"),
        "--max-frames",
        "240",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let stderr_of_first = stderr(&o);
    assert!(
        text.contains("verdict: effects found (mount_yaw)"),
        "{text}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out("g.json")).unwrap()).unwrap();
    // The keys of ../shared/spec/cli.md.
    assert_eq!(r["verdict"], "effects found");
    assert_eq!(r["found"], serde_json::json!(["mount_yaw"]));
    let it = &r["iterations"][0];
    assert_eq!(it["effect"], "mount_yaw");
    assert!((it["params"]["yaw_deg"].as_f64().unwrap() - 2.0).abs() < 0.3);
    assert!(it["where"].as_str().is_some_and(|w| !w.is_empty()));
    assert!(it["gap_after"].as_f64().unwrap() < it["gap_before"].as_f64().unwrap());
    assert!(it["split"].as_str().unwrap().starts_with("held-out frames"));
    assert!(r["calibrated"].is_array() && r["gap_metric"].is_string());
    assert_eq!(r["gap_final"], it["gap_after"]);
    assert!(r["gap_initial"].as_f64().unwrap() > 10.0 * r["gap_final"].as_f64().unwrap());
    // The new model reads back with the effect in it.
    let model = mirrorscope::io::read_model_file(Path::new(&out("m2.toml"))).unwrap();
    assert!(model.has("mount_yaw") && model.has("mirror_reflection"));
    for png in [
        "01_mount_yaw_0.png",
        "01_mount_yaw_1.png",
        "gap_per_iteration.png",
        "gap_per_frame.png",
    ] {
        let img = image::open(dir.path().join("plots").join(png)).unwrap();
        assert_eq!((img.width(), img.height()), (900, 560), "{png}");
    }
    // hidden_none in `world` with `more` flags, writing m3.toml and g3.json.
    let hidden_none_in = |world: &str, more: &[&str]| {
        let (model, report) = (out("m3.toml"), out("g3.json"));
        let mut args = vec![
            "gap",
            "--world",
            world,
            "--out-model",
            &model,
            "--report",
            &report,
        ];
        args.extend_from_slice(more);
        let rec = independent("hidden_none.mcap");
        args.push(&rec);
        mirrorscope(&args)
    };
    // A missing world is a user error naming it; nothing is written.
    let o = hidden_none_in("no/such/world.toml", &[]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("no/such/world.toml"), "{}", stderr(&o));
    assert!(!dir.path().join("m3.toml").exists() && !dir.path().join("g3.json").exists());
    // A negative --min-z is read as a number and refused by the options' check.
    let world = independent("hidden_none.world.toml");
    let o = hidden_none_in(&world, &["--min-z", "-1"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("min_z must be a number >= 0"),
        "{}",
        stderr(&o)
    );
    // Too few frames to fit and hold out: the file named once, with the count.
    let o = hidden_none_in(&world, &["--max-frames", "3"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("hidden_none.mcap: only 3 frames"), "{err}");
    assert_eq!(err.matches("hidden_none.mcap").count(), 1, "{err}");
    // The world fits once the yaw is found: the summary says how few beams disagree, no warning.
    assert!(
        text.contains("beams the final model disagrees with: 0."),
        "{text}"
    );
    assert!(!stderr_of_first.contains("warning"), "{stderr_of_first}");
    assert_eq!(r["world_fit"]["world_mismatch"], false);
    // The found turn is printed as the parameter section that gives it to
    // the detectors; `run` with that section finds the mirrors where they are.
    let section = laser_section(&text, "the laser is turned ");
    assert!(section.starts_with("[laser]\nmount_yaw_deg = "), "{text}");
    std::fs::write(out("turned.toml"), &section).unwrap();
    let o = mirrorscope(&[
        "run",
        &independent("hidden_mount_yaw.mcap"),
        "--params",
        &out("turned.toml"),
        "--report",
        &out("r.json"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(printed.contains("the laser taken as turned "), "{printed}");
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out("r.json")).unwrap()).unwrap();
    let yaw = run["laser"]["mount_yaw_deg"].as_f64().unwrap();
    assert_eq!(yaw, it["params"]["yaw_deg"].as_f64().unwrap());
    let mirrors = run["evaluation"]["true_mirrors"].as_array().unwrap();
    assert_eq!(mirrors.len(), 2);
    for m in mirrors {
        let angle = m["angle_error_deg"].as_f64().unwrap();
        assert!(angle < 0.3, "{m}");
    }
}

/// A laser that sweeps while the robot moves: `gap` names
/// `motion_distortion` and prints `deskew = true` as the parameter section
/// that gives it to the detectors; `run` with it finds the lab's mirrors at
/// their length (placed by the stamp: 115-120%).
#[test]
fn gap_on_a_sweeping_laser_prints_the_deskew_that_run_then_applies() {
    let dir = tempfile::tempdir().unwrap();
    let out = |n: &str| dir.path().join(n).display().to_string();
    let model = format!(
        "{}\n[[effects]]\nname = \"motion_distortion\"\n",
        std::fs::read_to_string("assets/models/default.toml").unwrap()
    );
    std::fs::write(out("sweeping.toml"), model).unwrap();
    let o = mirrorscope(&[
        "sim",
        "assets/worlds/lab.toml",
        "--trajectory",
        "assets/trajectories/lab.toml",
        "--model",
        &out("sweeping.toml"),
        "--seed",
        "5",
        "--out",
        &out("lab.mcap"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = mirrorscope(&[
        "gap",
        &out("lab.mcap"),
        "--world",
        "assets/worlds/lab.toml",
        "--out-model",
        &out("m2.toml"),
        "--report",
        &out("g.json"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(text.contains("1. motion_distortion"), "{text}");
    let section = laser_section(&text, "the laser is sweeping while the robot moves");
    assert_eq!(section, "[laser]\ndeskew = true\n", "{text}");
    std::fs::write(out("deskew.toml"), &section).unwrap();
    let lengths = |params: Option<&str>| {
        let mut args = vec![
            "run".to_string(),
            out("lab.mcap"),
            "--report".into(),
            out("r.json"),
        ];
        if let Some(p) = params {
            args.extend(["--params".to_string(), out(p)]);
        }
        let o = mirrorscope(&args.iter().map(String::as_str).collect::<Vec<&str>>());
        assert!(o.status.success(), "{}", stderr(&o));
        let run: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out("r.json")).unwrap()).unwrap();
        let lengths: Vec<f64> = run["evaluation"]["true_mirrors"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["length_accuracy"].as_f64().unwrap())
            .collect();
        (lengths, run["laser"]["deskew"].as_bool())
    };
    let (smeared, none) = lengths(None);
    assert_eq!(none, None, "no calibration, none reported");
    assert!(smeared.iter().any(|&l| l > 1.1), "{smeared:?}");
    let (fixed, deskew) = lengths(Some("deskew.toml"));
    assert_eq!(deskew, Some(true));
    assert_eq!(fixed.len(), 2);
    assert!(fixed.iter().all(|l| (0.98..=1.05).contains(l)), "{fixed:?}");
    // Asked of scans that give no beam times (a CARMEN log), it warns.
    let o = mirrorscope(&[
        "run",
        "recordings/intel.mcap",
        "--params",
        &out("deskew.toml"),
        "--report",
        &out("intel.json"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("intel.mcap: [laser] deskew, but no scan gives its beams' times"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn gap_in_a_world_the_recording_was_not_made_in_warns_and_says_so_in_the_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = |n: &str| dir.path().join(n).display().to_string();
    let world = independent("yw_corridor.world.toml");
    let o = mirrorscope(&[
        "gap",
        &independent("hidden_none.mcap"),
        "--world",
        &world,
        "--out-model",
        &out("m2.toml"),
        "--report",
        &out("g.json"),
        "--max-frames",
        "60",
    ]);
    // The outputs are still written (the workflow ran); the warning names both files.
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("warning: {world} does not explain"))
            && err.contains("hidden_none.mcap"),
        "{err}"
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out("g.json")).unwrap()).unwrap();
    let fit = &r["world_fit"];
    assert_eq!(fit["world_mismatch"], true);
    assert!(fit["disagreeing_share"].as_f64().unwrap() > 0.5, "{fit}");
}

#[test]
fn run_writes_every_tracked_line_with_tracks() {
    let dir = tempfile::tempdir().unwrap();
    let (report, tracks) = (dir.path().join("r.json"), dir.path().join("t.json"));
    let o = mirrorscope(&[
        "run",
        "recordings/zhu_classroom.mcap",
        "--detector",
        "zhu",
        "--report",
        report.to_str().unwrap(),
        "--tracks",
        tracks.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let read = |p: &Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap()
    };
    let (r, t) = (read(&report), read(&tracks));
    assert_eq!(
        (
            &t["recording"],
            &t["detector"],
            &t["frames"],
            &t["min_observations"]
        ),
        (
            &r["recording"],
            &r["detector"],
            &r["frames"],
            &serde_json::json!(3)
        )
    );
    let lines = t["tracks"].as_array().unwrap();
    // The printed count: as many lines as the file holds, by fate.
    let stdout = String::from_utf8_lossy(&o.stdout);
    let count = stdout
        .lines()
        .find(|l| {
            l.starts_with(&format!(
                "{}: {} lines tracked: ",
                tracks.display(),
                lines.len()
            ))
        })
        .unwrap_or_else(|| panic!("no count of the lines: {stdout}"));
    let mirrors = lines.iter().filter(|l| l["fate"] == "mirror").count();
    for each in [format!("mirror {mirrors}"), "merged 1".to_string()] {
        assert!(count.contains(&each), "{count}: {each}");
    }
    let of_fate = |fate: &str| -> Vec<&serde_json::Value> {
        lines.iter().filter(|l| l["fate"] == fate).collect()
    };
    // The reported mirrors, with the report's numbers.
    let reported = of_fate("mirror");
    let listed = r["mirrors"].as_array().unwrap();
    assert_eq!(reported.len(), listed.len());
    for (l, m) in reported.iter().zip(listed) {
        for key in ["id", "start", "end", "alpha", "rho", "observations"] {
            assert_eq!(l[key], m[key], "{key}");
        }
        assert!(l["states"].as_array().unwrap().len() >= 3, "{l}");
    }
    // The classroom's mirror seen in two parts first: the part folded into
    // the mirror that grew over it lies on the same true mirror.
    let merged = of_fate("merged");
    assert_eq!(merged.len(), 1, "{t}");
    let into = &merged[0]["into"];
    let survivor = listed
        .iter()
        .find(|m| &m["id"] == into)
        .unwrap_or_else(|| panic!("merged into #{into}, not a reported mirror"));
    let point = |v: &serde_json::Value| [v[0].as_f64().unwrap(), v[1].as_f64().unwrap()];
    let truth = r["evaluation"]["true_mirrors"].as_array().unwrap();
    let nearest = |a: [f64; 2], b: [f64; 2]| -> (usize, f64) {
        let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
        truth
            .iter()
            .enumerate()
            .map(|(k, m)| {
                (
                    k,
                    common::truth::to_segment(mid, [point(&m["from"]), point(&m["to"])]),
                )
            })
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap()
    };
    let part = nearest(point(&merged[0]["start"]), point(&merged[0]["end"]));
    let whole = nearest(point(&survivor["start"]), point(&survivor["end"]));
    assert_eq!(
        part.0, whole.0,
        "{merged:?} on another mirror than {survivor}"
    );
    assert!(part.1 < 0.05, "{} m off the true mirror", part.1);
    let words = merged[0]["words"].as_str().unwrap();
    assert!(
        words.contains(&format!("later joined into mirror #{into}")),
        "{words}"
    );
}

/// Over many recordings `--tracks DIR` writes each recording's tracks file,
/// RECORDING.tracks.json, the very file a run of that recording alone writes;
/// a recording that failed has none. Two recordings of one file name in a
/// list would write one file: refused before any run.
#[test]
fn run_over_many_recordings_writes_a_tracks_file_for_each() {
    let dir = tempfile::tempdir().unwrap();
    let many = dir.path().join("many");
    std::fs::create_dir(&many).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (from, to) in [
        ("recordings/zhu_box.mcap", "a.mcap"),
        ("recordings/zhu_corridor.mcap", "b.mcap"),
    ] {
        std::fs::copy(root.join(from), many.join(to)).unwrap();
    }
    std::fs::write(many.join("c.mcap"), b"\x89MCAP0\r\nnot really").unwrap();
    let (summary, tracks) = (dir.path().join("s.json"), dir.path().join("tracks"));
    let o = mirrorscope(&[
        "run",
        many.to_str().unwrap(),
        "--report",
        summary.to_str().unwrap(),
        "--tracks",
        tracks.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "c.mcap failed: {}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    let recs = s["recordings"].as_array().unwrap();
    for (rec, name) in recs.iter().zip(["a.mcap", "b.mcap"]) {
        let file = tracks.join(format!("{name}.tracks.json"));
        assert_eq!(rec["tracks"], file.display().to_string());
        let many_file: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&file).unwrap()).unwrap();
        // The same file as the recording's own run writes.
        let (r1, t1) = (dir.path().join("r1.json"), dir.path().join("t1.json"));
        let one = mirrorscope(&[
            "run",
            many.join(name).to_str().unwrap(),
            "--report",
            r1.to_str().unwrap(),
            "--tracks",
            t1.to_str().unwrap(),
        ]);
        assert!(one.status.success(), "{}", stderr(&one));
        let alone: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&t1).unwrap()).unwrap();
        assert_eq!(many_file, alone, "{name}");
        // Its reported lines are the summary's mirrors for it.
        let reported: Vec<&serde_json::Value> = many_file["tracks"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|t| t["fate"] == "mirror")
            .map(|t| &t["id"])
            .collect();
        let in_summary: Vec<&serde_json::Value> = rec["report"]["mirrors"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| &m["id"])
            .collect();
        assert_eq!(reported, in_summary, "{name}");
    }
    assert!(recs[2]["error"].is_string() && recs[2].get("tracks").is_none());
    assert!(!tracks.join("c.mcap.tracks.json").exists());
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("a tracks file for each of the 2 that ran"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    // A list naming a.mcap twice, from two folders: one tracks file for both.
    let other = dir.path().join("other");
    std::fs::create_dir(&other).unwrap();
    std::fs::copy(many.join("a.mcap"), other.join("a.mcap")).unwrap();
    let list = dir.path().join("runs.txt");
    std::fs::write(&list, "many/a.mcap\nother/a.mcap\n").unwrap();
    let (summary2, tracks2) = (dir.path().join("s2.json"), dir.path().join("tracks2"));
    let o = mirrorscope(&[
        "run",
        list.to_str().unwrap(),
        "--report",
        summary2.to_str().unwrap(),
        "--tracks",
        tracks2.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("would write one tracks file")
            && stderr(&o).contains("a.mcap.tracks.json"),
        "{}",
        stderr(&o)
    );
    assert!(!summary2.exists() && !tracks2.exists());
}

/// `mirrorscope run ... | head -1`: the reader goes away before the table is
/// printed. The run still writes its files and exits 0, without a panic.
#[test]
fn run_whose_reader_went_away_still_writes_its_files() {
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().unwrap();
    let (report, tracks) = (dir.path().join("r.json"), dir.path().join("t.json"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(["run", "recordings/zhu_box.mcap", "--report"])
        .arg(&report)
        .arg("--tracks")
        .arg(&tracks)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Nobody reads stdout from the start.
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{:?}: {}", o.status, stderr(&o));
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    for f in [&report, &tracks] {
        let v: serde_json::Value = serde_json::from_slice(&std::fs::read(f).unwrap()).unwrap();
        assert_eq!(v["frames"], 443, "{}", f.display());
    }
}

/// `mirrorscope run ... 2>&1 | head -0`: nobody reads stderr either, and the
/// run has a warning to print there (Zhu on a log without intensities). It
/// still writes its report and exits 0: before `errln!` the warning's
/// `eprintln!` panicked on the broken pipe and the run exited 101.
#[test]
fn run_whose_stderr_went_away_still_writes_its_report() {
    use std::process::{Command, Stdio};
    let dir = tempfile::tempdir().unwrap();
    let report = dir.path().join("r.json");
    let mut child = Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args([
            "run",
            "recordings/intel.mcap",
            "--detector",
            "zhu",
            "--report",
        ])
        .arg(&report)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    drop(child.stderr.take());
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    assert_eq!(v["detector"], "zhu");
    assert_eq!(v["mirrors"].as_array().map(Vec::len), Some(0));
}

#[test]
fn run_over_a_directory_or_a_list_writes_one_summary() {
    let dir = tempfile::tempdir().unwrap();
    let many = dir.path().join("many");
    std::fs::create_dir(&many).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(
        root.join(independent("corridor60.mcap")),
        many.join("a_corridor60.mcap"),
    )
    .unwrap();
    std::fs::copy(
        root.join(independent("box4.mcap")),
        many.join("b_box4.mcap"),
    )
    .unwrap();
    // A damaged recording is listed with its error; the others still run.
    std::fs::write(many.join("c_broken.mcap"), b"\x89MCAP0\r\nnot really").unwrap();
    std::fs::write(many.join("notes.md"), "not a recording").unwrap();
    let summary = dir.path().join("summary.json");
    let o = mirrorscope(&[
        "run",
        &many.display().to_string(),
        "--report",
        &summary.display().to_string(),
        "--jobs",
        "2",
        "--detector",
        "zhu",
    ]);
    // The summary is written with every recording, and the failure still
    // exits 1 (a user error naming the directory and the count), so that a
    // script does not take a damaged fleet for a clean one.
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("c_broken.mcap: failed: ")
            && stderr(&o).contains("1 of 3 recording(s) failed"),
        "{}",
        stderr(&o)
    );
    assert!(!String::from_utf8_lossy(&o.stdout).contains("c_broken"));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!(
        (s["ok"].as_u64(), s["failed"].as_u64()),
        (Some(2), Some(1)),
        "{s}"
    );
    let recs = s["recordings"].as_array().unwrap();
    assert_eq!(recs.len(), 3, "notes.md is not a recording");
    assert!(
        recs[0]["path"]
            .as_str()
            .unwrap()
            .ends_with("a_corridor60.mcap")
    );
    // Each report is the single run's, in the order listed.
    assert_eq!(recs[0]["report"]["frames"], 399);
    assert_eq!(recs[0]["report"]["detector"], "zhu");
    assert_eq!(recs[0]["report"]["mirrors"].as_array().unwrap().len(), 1);
    assert!(
        recs[2]["error"].as_str().unwrap().contains("c_broken.mcap"),
        "{}",
        recs[2]
    );
    assert_eq!(
        s["mirrors"].as_u64().unwrap() as usize,
        recs.iter()
            .filter_map(|r| r["report"]["mirrors"].as_array())
            .map(|m| m.len())
            .sum::<usize>()
    );
    // A list file: comments and blank lines skipped, paths relative to the list.
    let list = dir.path().join("runs.txt");
    std::fs::write(
        &list,
        "# two of them\nmany/a_corridor60.mcap\n\nmany/b_box4.mcap\n",
    )
    .unwrap();
    let o = mirrorscope(&[
        "run",
        &list.display().to_string(),
        "--report",
        &summary.display().to_string(),
        "--detector",
        "zhu",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    assert_eq!((s["ok"].as_u64(), s["failed"].as_u64()), (Some(2), Some(0)));
    // Outputs that belong to one recording are refused over many.
    let o = mirrorscope(&[
        "run",
        &list.display().to_string(),
        "--report",
        &summary.display().to_string(),
        "--out",
        "x.mcap",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("summary report only"), "{}", stderr(&o));
}

#[test]
fn an_output_never_replaces_an_input_nor_another_output() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let (rec, log, world) = (p("rec.mcap"), p("intel.log.gz"), p("lab.toml"));
    std::fs::copy("recordings/zhu_box.mcap", &rec).unwrap();
    std::fs::copy("../shared/data/carmen/intel-corrected.log.gz", &log).unwrap();
    std::fs::copy("assets/worlds/lab.toml", &world).unwrap();
    // A recording named like the sidecar of the image it would be drawn to.
    let (rec_json, rec_png) = (p("rec.json"), p("rec.png"));
    std::fs::copy(&rec, &rec_json).unwrap();
    let inputs = [&rec, &log, &world, &rec_json];
    let before: Vec<Vec<u8>> = inputs.iter().map(|f| std::fs::read(f).unwrap()).collect();
    let (r_json, m_pgm, m_yaml, g_json) = (p("r.json"), p("m.pgm"), p("m.yaml"), p("g.json"));
    let here = dir.path().to_str().unwrap();
    // (arguments, the output named, what it would replace)
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (vec!["run", &rec, "--report", &rec], &rec, "it is the input"),
        (
            vec!["run", &rec, "--report", &r_json, "--map-before", &rec],
            &rec,
            "it is the input",
        ),
        (
            vec!["run", &rec, "--report", &m_yaml, "--map-after", &m_pgm],
            &m_yaml,
            "is written there too",
        ),
        (
            vec![
                "run",
                &rec,
                "--report",
                &r_json,
                "--map-before",
                &m_pgm,
                "--map-after",
                &m_pgm,
            ],
            &m_pgm,
            "is written there too",
        ),
        (vec!["run", here, "--report", &rec], &rec, "it is the input"),
        (
            vec!["run", &rec, "--report", &r_json, "--tracks", &rec],
            &rec,
            "it is the input",
        ),
        (
            vec!["run", &rec, "--report", &r_json, "--tracks", &r_json],
            &r_json,
            "is written there too",
        ),
        (
            vec!["snapshot", &rec, "--frame", "1", "--out", &rec],
            &rec,
            "it is the input",
        ),
        (
            vec!["snapshot", &rec_json, "--frame", "1", "--out", &rec_png],
            &rec_json,
            "it is the input",
        ),
        (vec!["import", &log, "--out", &log], &log, "it is the input"),
        (
            vec!["sim", &world, "--out", &world],
            &world,
            "it is the input",
        ),
        (
            vec![
                "gap",
                &rec,
                "--world",
                &world,
                "--out-model",
                &world,
                "--report",
                &g_json,
            ],
            &world,
            "it is the input",
        ),
    ];
    for (args, named, says) in &cases {
        let o = mirrorscope(args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        let e = stderr(&o);
        assert!(
            e.contains(&format!("{named}: cannot write: ")) && e.contains(says),
            "{args:?}: {e}"
        );
    }
    for (f, bytes) in inputs.iter().zip(&before) {
        assert_eq!(&std::fs::read(f).unwrap(), bytes, "{f} changed");
    }
    for never in [&r_json, &m_pgm, &m_yaml, &g_json, &rec_png] {
        assert!(!Path::new(never).exists(), "{never} was written");
    }
}

/// A recording of `n` three-beam scans with 16-bit intensities (as some
/// sensors report them), no poses.
fn sixteen_bit_intensities(path: &Path, n: usize) {
    use mirrorscope::io::ros::{Header, LaserScanMsg, RosType, Time, encode_cdr, schema_text};
    use mirrorscope::record::{RawChannel, RawMessage, RawStore};
    let mut store = RawStore::default();
    store.channels.push(RawChannel {
        topic: "/scan".into(),
        schema_name: RosType::LaserScan.schema_name().into(),
        schema_encoding: "ros2msg".into(),
        schema_data: schema_text(RosType::LaserScan).as_bytes().to_vec(),
        message_encoding: "cdr".into(),
        metadata: Default::default(),
    });
    for i in 0..n {
        let scan = LaserScanMsg {
            header: Header {
                stamp: Time {
                    sec: i as i32,
                    nanosec: 0,
                },
                frame_id: "laser".into(),
            },
            angle_min: -0.1,
            angle_max: 0.1,
            angle_increment: 0.1,
            range_min: 0.1,
            range_max: 10.0,
            ranges: vec![2.0, 2.0, 2.0],
            intensities: vec![100.0, 4000.0, 30.0],
            ..Default::default()
        };
        store.messages.push(RawMessage {
            channel: 0,
            sequence: i as u32,
            log_time: i as u64 * 1_000_000_000,
            publish_time: 0,
            data: encode_cdr(&scan).unwrap(),
        });
    }
    mirrorscope::io::write_mcap(&store, path).unwrap();
}

#[test]
fn intensities_beyond_the_8_bit_scale_are_pointed_out() {
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("bright.mcap");
    sixteen_bit_intensities(&rec, 5);
    let rec = rec.to_str().unwrap();
    let o = mirrorscope(&["info", rec]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("intensities yes, 30 to 4000: beyond the 8-bit scale (0-255)"),
        "{text}"
    );
    let o = mirrorscope(&["info", rec, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["intensities"], true);
    assert_eq!(v["intensity_range"], serde_json::json!([30.0, 4000.0]));
    // On the 8-bit scale nothing is said.
    let o = mirrorscope(&["info", &independent("corridor60.mcap"), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let hi = v["intensity_range"][1].as_f64().unwrap();
    assert!(hi > 250.0 && hi <= 255.0, "{hi}");
    // Zhu's detector (and the fused one) would take most returns for mirror
    // hits: run says so (the recording has no poses, so the run then stops);
    // Yang & Wang's reads no intensities and says nothing.
    let report = dir.path().join("r.json");
    for (detector, warned) in [("zhu", true), ("fused", true), ("yang-wang", false)] {
        let o = mirrorscope(&[
            "run",
            rec,
            "--report",
            report.to_str().unwrap(),
            "--detector",
            detector,
        ]);
        let said = stderr(&o);
        assert_eq!(
            said.contains("intensities reach 4000, beyond the 8-bit scale (0-255)"),
            warned,
            "{detector}: {said}"
        );
        // It says what puts them on the scale: 255 / 4000 = 0.06375.
        assert_eq!(
            said.contains("`[laser] intensity_scale = 0.063750`"),
            warned,
            "{detector}: {said}"
        );
    }
    assert!(
        text.contains("`[laser] intensity_scale = 0.063750` in the parameters"),
        "{text}"
    );
}

/// A driver that reports intensities from 0 to 1 (the lab's divided by 255):
/// no beam passes Zhu's threshold, and `info` and `run` say so with the
/// factor; given it, Zhu finds the lab's two mirrors again.
#[test]
fn intensities_a_fraction_of_the_scale_are_scaled_by_the_laser_calibration() {
    let dir = tempfile::tempdir().unwrap();
    let store = common::robot_files::lab_intensities_times(1.0 / 255.0);
    let rec = dir.path().join("unit.mcap");
    mirrorscope::io::write_mcap(&store, &rec).unwrap();
    let rec = rec.to_str().unwrap();
    let o = mirrorscope(&["info", rec]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("a fraction of the 8-bit scale (0-255)"),
        "{text}"
    );
    let report = dir.path().join("r.json");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "run",
            rec,
            "--report",
            report.to_str().unwrap(),
            "--detector",
            "zhu",
        ];
        args.extend_from_slice(extra);
        let o = mirrorscope(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let r: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
        let said = format!("{}{}", String::from_utf8_lossy(&o.stdout), stderr(&o));
        (said, r["mirrors"].as_array().unwrap().len())
    };
    let (said, mirrors) = run(&[]);
    assert_eq!(mirrors, 0);
    assert!(
        said.contains("no beam will look like a head-on mirror hit"),
        "{said}"
    );
    assert!(
        said.contains("`[laser] intensity_scale = 255.00`"),
        "{said}"
    );
    let params = dir.path().join("p.toml");
    std::fs::write(&params, "[laser]\nintensity_scale = 255.0\n").unwrap();
    let (said, mirrors) = run(&["--params", params.to_str().unwrap()]);
    assert_eq!(mirrors, 2, "{said}");
    assert!(!said.contains("a fraction of the 8-bit scale"), "{said}");
    assert!(
        said.contains("reporting intensities on a scale of 0 to 1"),
        "{said}"
    );
}

/// `view --last` without a display (the window cannot open: exit 1), with
/// the session at `session`; its standard error.
fn view_last(session: &Path) -> String {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(["view", "--last"])
        .env("MIRRORSCOPE_SESSION", session)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run mirrorscope");
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    stderr(&o)
}

/// `view --last` that cannot reopen the last file says why before it opens
/// the bundled recording instead; one that can says nothing of it.
#[test]
fn view_last_says_why_it_opens_the_bundled_recording() {
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("session.toml");
    let said = view_last(&session);
    assert!(
        said.contains(&format!(
            "--last: no session yet ({} does not exist); opening the bundled recording",
            session.display()
        )),
        "{said}"
    );
    std::fs::write(&session, "last_file = \"/nowhere/gone.mcap\"\n").unwrap();
    let said = view_last(&session);
    assert!(
        said.contains("--last: the last file, /nowhere/gone.mcap, is gone; opening the bundled"),
        "{said}"
    );
    std::fs::write(&session, "light = yes\n").unwrap();
    let said = view_last(&session);
    assert!(
        said.contains("--last: the session cannot be read: "),
        "{said}"
    );
    std::fs::write(&session, "last_file = \"recordings/lab.mcap\"\n").unwrap();
    let said = view_last(&session);
    assert!(!said.contains("--last"), "{said}");
    assert!(said.contains("the GUI could not start"), "{said}");
}

#[test]
fn a_map_interval_longer_than_the_recording_latches_only_the_final_maps() {
    use mirrorscope::io::read_raw;
    let dir = tempfile::tempdir().unwrap();
    let (report, out) = (dir.path().join("r.json"), dir.path().join("out.mcap"));
    let (r, o_path) = (report.to_str().unwrap(), out.to_str().unwrap());
    let corridor = independent("corridor60.mcap");
    let maps = |interval: &str| {
        let o = run_out_every(&corridor, r, o_path, interval);
        assert!(
            o.status.success(),
            "--map-interval {interval}: {}",
            stderr(&o)
        );
        let written = read_raw(&out, &|_| {}).unwrap().store;
        let c = written.channel_by_topic("/map_before").unwrap();
        written.messages_of(c).count()
    };
    // 1e20 s is past what nanoseconds in an i64 hold (it overflowed the
    // next map's time and panicked): no map before the final ones.
    assert_eq!(maps("1e20"), 1);
    // The corridor's 399 frames at 10 Hz, a map every 10 s and the final ones.
    assert!(maps("10") > 1);
}
