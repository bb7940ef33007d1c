//! `run --out`, `--map-before`/`--map-after` read back by third-party tools:
//! the Python `mcap` + `mcap-ros2-support` readers (tests/python/check_run_mcap.py)
//! check the output MCAP against the input and the report. The readers live in
//! a venv at `target/py-venv` (`.ci/run` makes it; this test makes it too when
//! it is missing), or wherever `MIRRORSCOPE_PYTHON` points.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

/// The Python with the readers, made on first use.
fn python() -> PathBuf {
    if let Ok(p) = std::env::var("MIRRORSCOPE_PYTHON") {
        return PathBuf::from(p);
    }
    let venv = root().join("target/py-venv");
    let py = venv.join("bin/python");
    let ready = Command::new(&py)
        .args(["-c", "import mcap, mcap_ros2"])
        .status()
        .is_ok_and(|s| s.success());
    if !ready {
        let made = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .status()
            .expect("python3 -m venv");
        assert!(made.success(), "could not make {}", venv.display());
        let pip = Command::new(&py)
            .args(["-m", "pip", "install", "-q", "-r"])
            .arg(root().join("tests/python/requirements.txt"))
            .status()
            .expect("pip");
        assert!(pip.success(), "pip install of the readers failed");
    }
    py
}

fn run_and_check(input: &str) {
    let dir = tempfile::tempdir().unwrap();
    let (out, report) = (dir.path().join("out.mcap"), dir.path().join("r.json"));
    let (before, after) = (dir.path().join("before.pgm"), dir.path().join("after.pgm"));
    let input = root().join(input);
    let status = Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .arg("run")
        .arg(&input)
        .arg("--report")
        .arg(&report)
        .arg("--out")
        .arg(&out)
        .arg("--map-before")
        .arg(&before)
        .arg("--map-after")
        .arg(&after)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let check = Command::new(python())
        .arg(root().join("tests/python/check_run_mcap.py"))
        .arg(&input)
        .arg(&out)
        .arg(&report)
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&check.stdout).to_string()
        + &String::from_utf8_lossy(&check.stderr);
    eprintln!("{said}");
    assert!(check.status.success(), "{said}");
    // The PGMs: P5, the report's size, only map_saver's three grey levels,
    // and a YAML naming the image beside each.
    let r: serde_json::Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    let (w, h) = (
        r["maps"]["width"].as_u64().unwrap(),
        r["maps"]["height"].as_u64().unwrap(),
    );
    for (pgm, name) in [(&before, "before.pgm"), (&after, "after.pgm")] {
        let bytes = std::fs::read(pgm).unwrap();
        let header = format!("{w} {h}\n255\n");
        let at = bytes
            .windows(header.len())
            .position(|x| x == header.as_bytes())
            .unwrap();
        let pixels = &bytes[at + header.len()..];
        assert!(bytes.starts_with(b"P5\n"));
        assert_eq!(pixels.len() as u64, w * h);
        assert!(pixels.iter().all(|&p| p == 0 || p == 205 || p == 254));
        let yaml = std::fs::read_to_string(pgm.with_extension("yaml")).unwrap();
        assert!(yaml.starts_with(&format!("image: {name}\n")), "{yaml}");
        assert!(yaml.contains("resolution: 0.05\n") && yaml.contains("negate: 0\n"));
    }
}

#[test]
fn outputs_read_back_with_the_python_mcap_readers() {
    run_and_check("recordings/zhu_corridor.mcap");
    // With sonar, a window and sixteen sonar topics to pass through.
    run_and_check("recordings/yw_corridor.mcap");
}
