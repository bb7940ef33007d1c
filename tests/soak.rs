//! The soak test (ignored by default): a simulated one-hour recording (the
//! lab world, its trajectory driven for an hour, 10 Hz sweeps of 720 beams)
//! written as MCAP and put through `mirrorscope run` with `--out` and both
//! maps; prints wall time, time per frame and peak memory, and checks the run
//! finished with every output written.
//!
//! `cargo test --release --test soak -- --ignored --nocapture` (figures in BENCHMARKS.md).

use std::path::Path;
use std::process::Command;

use mirrorscope::io::{read_trajectory_file, read_world_file, sim_run_to_store, write_mcap};
use mirrorscope::sim::{SensorModel, simulate_run};

#[test]
#[ignore = "an hour of recording: minutes in a release build (see the file's doc)"]
fn an_hour_of_recording_through_run() {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let world = read_world_file(&assets.join("worlds/lab.toml")).unwrap();
    let mut trajectory = read_trajectory_file(&assets.join("trajectories/lab.toml")).unwrap();
    // One lap of the lab takes about 48 s.
    trajectory.laps = 75;
    let started = std::time::Instant::now();
    let run = simulate_run(&world, &SensorModel::default(), &trajectory, 1);
    let frames = run.frames.len();
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("hour.mcap");
    write_mcap(&sim_run_to_store(&run), &rec).unwrap();
    drop(run);
    let made = started.elapsed().as_secs_f64();
    let size_mb = std::fs::metadata(&rec).unwrap().len() as f64 / 1e6;
    let out = |n: &str| dir.path().join(n).display().to_string();
    let started = std::time::Instant::now();
    let o = Command::new("/usr/bin/time")
        .args(["-f", "%M", env!("CARGO_BIN_EXE_mirrorscope"), "run"])
        .arg(&rec)
        .args(["--report", &out("r.json"), "--out", &out("o.mcap")])
        .args(["--map-before", &out("b.pgm"), "--map-after", &out("a.pgm")])
        .output()
        .unwrap();
    let wall = started.elapsed().as_secs_f64();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let peak_mb = stderr
        .lines()
        .last()
        .and_then(|l| l.trim().parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out("r.json")).unwrap()).unwrap();
    assert_eq!(report["frames"].as_u64(), Some(frames as u64));
    for f in ["o.mcap", "b.pgm", "a.pgm", "b.yaml", "a.yaml"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    println!(
        "soak: {frames} frames ({:.0} s of recording, {size_mb:.0} MB, simulated and written in {made:.1} s); \
         run with --out and both maps: {wall:.1} s wall, {:.2} ms per frame, peak {peak_mb:.0} MB resident; \
         {} mirror(s), {} window(s); detect mean {:.1} us, frame mean {:.1} us",
        frames as f64 * 0.1,
        1e3 * wall / frames as f64,
        report["mirrors"].as_array().map_or(0, |m| m.len()),
        report["windows"].as_array().map_or(0, |m| m.len()),
        report["timing_us"]["detect_mean"]
            .as_f64()
            .unwrap_or(f64::NAN),
        report["timing_us"]["frame_mean"]
            .as_f64()
            .unwrap_or(f64::NAN),
    );
}
