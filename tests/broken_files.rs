//! A corpus of broken recordings, each through every command (and the GUI in
//! tests/gui.rs): a clear message naming the file, exit 0 or 1, never a
//! panic; `run --out` never leaves a half-written file behind.
//!
//! The corpus (tests/common/corpus.rs) is made from the first frames of the
//! independent corridor60 recording, so each file differs from a good one in
//! one way: truncated, a wrong schema, NaN and infinities everywhere, zero beams,
//! 100,000 beams, time going backwards, duplicate stamps, no poses,
//! intensities of the wrong length, a zero angle increment; and two CARMEN
//! logs (a line cut short, NaN readings). Set `MIRRORSCOPE_CORPUS_DIR` to keep
//! the files there.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::corpus::{corpus, world};

fn mirrorscope(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("WGPU_BACKEND", "gl")
        .output()
        .expect("run mirrorscope")
}

/// Exit 0, or exit 1 with a message naming `file`; never a panic.
fn held(o: &Output, file: &Path, command: &str, what: &str) -> bool {
    let err = String::from_utf8_lossy(&o.stderr);
    let name = file.file_name().unwrap().to_string_lossy();
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{command} on {name} ({what}) panicked:\n{err}"
    );
    let said = err.lines().last().unwrap_or("").to_string();
    eprintln!(
        "{command:>12} {name:<24} exit {:?}: {said}",
        o.status.code()
    );
    match o.status.code() {
        Some(0) => true,
        Some(1) => {
            assert!(
                err.contains(&*name),
                "{command} on {name} ({what}): the message does not name the file:\n{err}"
            );
            false
        }
        other => panic!("{command} on {name} ({what}): exit {other:?}\n{err}"),
    }
}

/// What is left in `dir` besides `keep`.
fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

/// What `info` must say about each file (on stderr), by file name.
const SAYS: [(&str, &str); 8] = [
    ("time_backwards.mcap", "scan stamps go backwards 29 time(s)"),
    ("duplicate_stamps.mcap", "29 scan(s) repeat the stamp"),
    (
        "mismatched_lengths.mcap",
        "intensities dropped, ranges kept",
    ),
    ("zero_increment.mcap", "none of its 30 scans can be used"),
    (
        "wrong_schema.mcap",
        "/scan (sensor_msgs/msg/PointCloud2, json)",
    ),
    ("truncated.mcap", "the file was probably cut short"),
    ("header_only.mcap", "corrupt MCAP"),
    ("short_line.log", "too few numbers"),
];

#[test]
fn info_on_every_broken_file() {
    for b in corpus() {
        let o = mirrorscope(&["info".as_ref(), b.path.as_os_str()]);
        let name = b.path.file_name().unwrap().to_string_lossy();
        if let Some((_, says)) = SAYS.iter().find(|(f, _)| *f == name) {
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(
                err.contains(says),
                "info on {name}: no \"{says}\" in\n{err}"
            );
        }
        if held(&o, &b.path, "info", b.what) {
            // What it read, it reports.
            assert!(
                String::from_utf8_lossy(&o.stdout).contains("frames"),
                "{}",
                b.what
            );
        }
    }
}

#[test]
fn run_on_every_broken_file_writes_everything_or_nothing() {
    let mut ran = 0;
    for b in corpus() {
        let out = tempfile::tempdir().unwrap();
        let p = |n: &str| out.path().join(n);
        let o = mirrorscope(&[
            "run".as_ref(),
            b.path.as_os_str(),
            "--report".as_ref(),
            p("r.json").as_os_str(),
            "--out".as_ref(),
            p("out.mcap").as_os_str(),
            "--map-before".as_ref(),
            p("b.pgm").as_os_str(),
            "--map-after".as_ref(),
            p("a.pgm").as_os_str(),
        ]);
        let mut left = leftovers(out.path());
        left.sort();
        if held(&o, &b.path, "run", b.what) {
            ran += 1;
            // Every output, whole: the report parses, the recording reads back.
            let r: serde_json::Value =
                serde_json::from_slice(&std::fs::read(p("r.json")).unwrap()).unwrap();
            assert!(r["frames"].as_u64().is_some(), "{}", b.what);
            mirrorscope::io::read_recording(&p("out.mcap"), &Default::default(), &|_| {})
                .unwrap_or_else(|e| panic!("{}: --out does not read back: {e}", b.what));
            // What the input held passes through byte for byte (read again from
            // the file, linearly where the first read was: the truncated file).
            let input = mirrorscope::io::read_raw(&b.path, &|_| {}).unwrap().store;
            let output = mirrorscope::io::read_raw(&p("out.mcap"), &|_| {})
                .unwrap()
                .store;
            for (k, c) in input.channels.iter().enumerate() {
                let o = output
                    .channel_by_topic(&c.topic)
                    .expect("input topic in --out");
                let a: Vec<&[u8]> = input.messages_of(k).map(|m| m.data.as_slice()).collect();
                let z: Vec<&[u8]> = output.messages_of(o).map(|m| m.data.as_slice()).collect();
                assert!(a == z, "{}: {} differs in --out", b.what, c.topic);
            }
            for f in ["a.pgm", "a.yaml", "b.pgm", "b.yaml", "out.mcap", "r.json"] {
                assert!(
                    left.iter().any(|l| l == f),
                    "{}: no {f} in {left:?}",
                    b.what
                );
            }
        }
        // Nothing half-written: only the finished outputs, no temporary files.
        for l in &left {
            assert!(
                ["a.pgm", "a.yaml", "b.pgm", "b.yaml", "out.mcap", "r.json"].contains(&l.as_str()),
                "{}: {l} left in the output directory",
                b.what
            );
        }
    }
    // Most of the corpus is still a recording to run (with warnings).
    assert!(ran >= 6, "only {ran} files ran");
}

#[test]
fn snapshot_on_every_broken_file() {
    for b in corpus() {
        let out = tempfile::tempdir().unwrap();
        let png = out.path().join("f.png");
        let o = mirrorscope(&[
            "snapshot".as_ref(),
            b.path.as_os_str(),
            "--frame".as_ref(),
            "0".as_ref(),
            "--out".as_ref(),
            png.as_os_str(),
            "--size".as_ref(),
            "320x240".as_ref(),
        ]);
        if held(&o, &b.path, "snapshot", b.what) {
            let img = image::open(&png).unwrap();
            assert_eq!((img.width(), img.height()), (320, 240), "{}", b.what);
        } else {
            assert!(!png.exists(), "{}: a PNG after a failure", b.what);
        }
    }
}

#[test]
fn gap_and_replay_on_every_broken_file() {
    for b in corpus() {
        let out = tempfile::tempdir().unwrap();
        let p = |n: &str| out.path().join(n);
        let o = mirrorscope(&[
            "gap".as_ref(),
            b.path.as_os_str(),
            "--world".as_ref(),
            world().as_os_str(),
            "--out-model".as_ref(),
            p("m.toml").as_os_str(),
            "--report".as_ref(),
            p("g.json").as_os_str(),
        ]);
        if held(&o, &b.path, "gap", b.what) {
            let g: serde_json::Value =
                serde_json::from_slice(&std::fs::read(p("g.json")).unwrap()).unwrap();
            assert!(g["verdict"].is_string(), "{}", b.what);
        }
        let o = mirrorscope(&[
            "sim".as_ref(),
            world().as_os_str(),
            "--replay".as_ref(),
            b.path.as_os_str(),
            "--out".as_ref(),
            p("replay.mcap").as_os_str(),
        ]);
        if !held(&o, &b.path, "sim --replay", b.what) {
            assert!(!p("replay.mcap").exists(), "{}", b.what);
        }
    }
}
