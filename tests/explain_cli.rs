//! `mirrorscope explain FILE --frame N`: the side panel's story of one frame
//! on the command line, checked against the file's own ranges.

mod common;

use std::path::Path;

use common::mirrorscope;
use mirrorscope::io::{TopicChoice, read_recording};

fn text(o: &std::process::Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Frame `frame`'s ranges of a bundled recording, as the file holds them,
/// and its limits.
fn ranges(name: &str, frame: usize) -> (Vec<f32>, f32, f32) {
    let rec = read_recording(Path::new(name), &TopicChoice::default(), &|_| {}).unwrap();
    let s = &rec.frames[frame].scan;
    (s.ranges.clone(), s.range_min, s.range_max)
}

/// On yw_corridor's frame 275 the mirror's gap is beams 2-22, and beam 147
/// jumps out (4.39 m) with no jump back: the first
/// beam within d of it again is 205, its neighbour 204 within d of that. The
/// text says so with the file's ranges.
#[test]
fn explain_tells_a_frames_gaps_and_jumps_out_in_the_files_ranges() {
    let o = mirrorscope(&["explain", "recordings/yw_corridor.mcap", "--frame", "275"]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        out.starts_with(
            "recordings/yw_corridor.mcap, frame 275 of 1347 (0 to 1346), detector fused\n"
        ),
        "{out}"
    );
    let (r, lo, hi) = ranges("recordings/yw_corridor.mcap", 275);
    let returns = |k: usize| r[k].is_finite() && r[k] >= lo && r[k] <= hi;
    // Worked out from the file: 148..205 all lie over 1.5 m beyond beam 147
    // (or return nothing), 205 comes back, 204 is within 1.5 m of it.
    assert!((148..205).all(|k| !returns(k) || r[k] - r[147] > 1.5));
    assert!(r[205] - r[147] <= 1.5 && (r[204] - r[205]).abs() <= 1.5);
    let line = format!(
        "  beam 147: beam 205 ({:.2} m) is the first back within d (1.50 m) of its {:.2} m, but \
         beam 204 ({:.2} m) lies within d of it: the ranges come back gradually, with no jump \
         back (Eq. 4): no gap\n",
        r[205], r[147], r[204]
    );
    assert!(out.contains(&line), "{out}");
    assert!(
        out.contains("  beams 2-22: 19 restored, likelihood "),
        "{out}"
    );
    assert!(out.contains(" vs l 0.50: mirror\n"), "{out}");
    assert!(
        out.contains("checked against this scan alone; --run checks"),
        "{out}"
    );
    // Zhu's detection point at the sweep's edge.
    assert!(
        out.contains("Zhu et al. detection points:\n  beam 1 (beams 0-2 above 250)"),
        "{out}"
    );
}

/// `--json --run`: every jump out over d the file's ranges give (Eq. 3: a
/// return whose neighbour returns nothing or lies more than d beyond it),
/// in beam order, each with its fate; the gaps checked against the map
/// built before the frame; the run's story at the frame.
#[test]
fn explain_json_lists_every_jump_out_the_file_gives_and_the_runs_story() {
    let o = mirrorscope(&[
        "explain",
        "recordings/yw_corridor.mcap",
        "--frame",
        "275",
        "--run",
        "--json",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let (r, lo, hi) = ranges("recordings/yw_corridor.mcap", 275);
    let returns = |k: usize| r[k].is_finite() && r[k] >= lo && r[k] <= hi;
    let expected: Vec<u64> = (0..r.len() - 1)
        .filter(|&k| returns(k) && (!returns(k + 1) || r[k + 1] - r[k] > 1.5))
        .map(|k| k as u64)
        .collect();
    let outs = j["jump_outs"].as_array().unwrap();
    let beams: Vec<u64> = outs.iter().map(|o| o["beam"].as_u64().unwrap()).collect();
    assert_eq!(beams, expected);
    let fate = |b: u64| outs.iter().find(|o| o["beam"] == b).unwrap()["fate"].clone();
    assert_eq!(fate(2), "gap");
    assert_eq!(fate(147), "no_gap");
    assert_eq!(
        j["yang_wang_checked_against"],
        "this scan and the map built before this frame"
    );
    let run: Vec<&str> = j["run"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap())
        .collect();
    assert_eq!(run[0], "1 observation on this frame", "{run:?}");
    assert!(run.iter().any(|l| l.contains("mirror #0")), "{run:?}");
    assert_eq!(j["frames"], 1347);
    // Without --run there is no story.
    let o = mirrorscope(&[
        "explain",
        "recordings/yw_corridor.mcap",
        "--frame",
        "0",
        "--json",
    ]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(j["run"].is_null());
}

/// A scan without intensities: Zhu's detector is said to need them.
#[test]
fn explain_says_zhu_needs_intensities_on_a_carmen_log() {
    let o = mirrorscope(&["explain", "recordings/intel.mcap", "--frame", "2"]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        out.contains("  the recording has no intensities: Zhu's detector needs them\n"),
        "{out}"
    );
}

/// A frame past the end, a file that is not there, parameters out of range:
/// exit 1, the file and the problem named, nothing on stdout.
#[test]
fn explain_names_the_file_and_the_problem() {
    let o = mirrorscope(&["explain", "recordings/yw_corridor.mcap", "--frame", "1347"]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(out.is_empty());
    assert!(
        err.contains(
            "recordings/yw_corridor.mcap: no frame 1347 (the recording has 1347 frames: 0 to 1346)"
        ),
        "{err}"
    );
    let o = mirrorscope(&["explain", "recordings/no_such.mcap", "--frame", "0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o).1.contains("recordings/no_such.mcap"),
        "{}",
        text(&o).1
    );
    let dir = std::env::temp_dir().join(format!("explain_cli_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[yang_wang]\ngap_jump_m = -1.0\n").unwrap();
    let o = mirrorscope(&[
        "explain",
        "recordings/yw_corridor.mcap",
        "--frame",
        "0",
        "--params",
        bad.to_str().unwrap(),
    ]);
    let err = text(&o).1;
    assert_eq!(o.status.code(), Some(1));
    assert!(
        err.contains("bad.toml") && err.contains("gap_jump_m"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
