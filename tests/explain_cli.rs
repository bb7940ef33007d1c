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

/// `--track ID`: a line's life, borne out by `run --tracks` (what became of
/// each line, written by the report's own code) and by `explain --frame
/// --run` on the frames said to observe nothing. On zhu_corridor the fused
/// run's line #0 is two Yang & Wang gaps, dropped unseen; the mirror is
/// found again as line #1 where it lay.
#[test]
fn explain_track_tells_a_lines_life_as_the_tracks_file_has_it() {
    let dir = std::env::temp_dir().join(format!("explain_track_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let t = tracks_of_run(&dir, "fused");
    let line = |id: u64| {
        t["tracks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["id"] == id)
            .unwrap()
            .clone()
    };
    let zero = line(0);
    assert_eq!(zero["fate"], "dropped_unconfirmed");
    let o = mirrorscope(&[
        "explain",
        "recordings/zhu_corridor.mcap",
        "--track",
        "0",
        "--json",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["track"]["fate"], zero["words"]);
    let life = j["track"]["life"].as_array().unwrap();
    let of = |kind: &str| -> Vec<&serde_json::Value> {
        life.iter().filter(|l| l["kind"] == kind).collect()
    };
    assert_eq!(of("started")[0]["from"], zero["first_frame"]);
    let observed = of("observed");
    assert_eq!(observed.len(), 1, "{life:?}");
    assert_eq!(observed[0]["from"], zero["first_frame"]);
    assert_eq!(observed[0]["to"], zero["last_frame"]);
    let n = zero["observations"].as_u64().unwrap();
    assert_eq!(n, 2);
    assert_eq!(observed[0]["words"], "observed twice (Yang & Wang gaps 2)");
    let end = of("end");
    assert_eq!(end[0]["from"], zero["frame"]);
    assert!(
        end[0]["words"]
            .as_str()
            .unwrap()
            .starts_with("dropped: unseen for max_unseen_frames (30) with 2 of the 3"),
        "{end:?}"
    );
    // From the frame after its last observation to the one before its drop,
    // nothing observed: the run's story says so of each frame asked.
    let unseen = of("unseen");
    assert_eq!(unseen.len(), 1);
    let last = zero["last_frame"].as_u64().unwrap();
    let dropped = zero["frame"].as_u64().unwrap();
    assert_eq!(unseen[0]["from"], last + 1);
    assert_eq!(unseen[0]["to"], dropped - 1);
    assert!(
        unseen[0]["words"]
            .as_str()
            .unwrap()
            .ends_with("nothing was observed on them"),
        "{unseen:?}"
    );
    // What lay where it lay on those frames: gaps among all the frames'
    // gaps (`--frames`), here every one of them, rejected, the likeliest the
    // same: the line was lost to the likelihood.
    let place = &unseen[0]["where_it_lies"];
    assert_eq!(place["frames"].as_u64(), Some(dropped - 1 - last));
    let o = mirrorscope(&[
        "explain",
        "recordings/zhu_corridor.mcap",
        "--frames",
        &format!("{}..={}", last + 1, dropped - 1),
        "--run",
        "--json",
    ]);
    let all: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let all = &all["tally"];
    let rejected = place["gaps_rejected"].as_u64().unwrap();
    assert!(rejected > 0 && rejected <= all["gaps_rejected"].as_u64().unwrap());
    assert!(place["gaps_mirror"].as_u64().unwrap() <= all["gaps_mirror"].as_u64().unwrap());
    assert_eq!(place["likeliest_rejected"], all["closest_rejected"]);
    let l = place["likeliest_rejected"][1].as_f64().unwrap();
    assert!(l < 0.5, "{l}");
    assert!(
        unseen[0]["where_it_lies_words"]
            .as_str()
            .unwrap()
            .starts_with(&format!(
                "where it lies: {rejected} Yang & Wang gaps, all rejected"
            )),
        "{unseen:?}"
    );
    for frame in [last + 1, (last + dropped) / 2, dropped - 1] {
        let o = mirrorscope(&[
            "explain",
            "recordings/zhu_corridor.mcap",
            "--frame",
            &frame.to_string(),
            "--run",
            "--json",
        ]);
        let f: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(f["run"][0], "no observation on this frame", "frame {frame}");
    }
    // The line that took its place: the report's mirror, first seen later.
    let one = line(1);
    assert_eq!(one["fate"], "mirror");
    let found = life
        .iter()
        .find(|l| l["words"] == "mirror #1 first seen, where it lies")
        .unwrap();
    assert_eq!(found["from"], one["first_frame"]);
    // The text names where to look next.
    let o = mirrorscope(&["explain", "recordings/zhu_corridor.mcap", "--track", "0"]);
    let out = text(&o).0;
    assert!(
        out.ends_with(&format!(
            "What the detectors made of the frames that did not observe it: mirrorscope explain \
             recordings/zhu_corridor.mcap --frames {}..={} --run\n",
            last + 1,
            dropped - 1
        )),
        "{out}"
    );
    // A line the run never tracked: exit 1, the file and the lines named.
    let count = t["tracks"].as_array().unwrap().len();
    let o = mirrorscope(&["explain", "recordings/zhu_corridor.mcap", "--track", "99"]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(out.is_empty());
    assert!(
        err.contains(&format!(
            "recordings/zhu_corridor.mcap: the fused run tracked no line #99 (it tracked {count} \
             lines, #0 to #{})",
            count - 1
        )),
        "{err}"
    );
    // Neither --frame nor --track: what is missing is said (exit 1, a user error).
    let o = mirrorscope(&["explain", "recordings/zhu_corridor.mcap"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).1.contains("--frame"), "{}", text(&o).1);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--frames A..=B --run --json`: a line per frame and the sum. Over
/// zhu_corridor's frames 25-58, every jump out over d the file's ranges
/// give (Eq. 3, round the seam of a full turn) is counted once; the frames
/// that observed nothing are the ones `--track 0` says did not observe the
/// lost line; the gaps are those `--frame N --run` lists.
#[test]
fn explain_frames_counts_what_the_file_gives() {
    let o = mirrorscope(&[
        "explain",
        "recordings/zhu_corridor.mcap",
        "--frames",
        "25..=58",
        "--run",
        "--json",
    ]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let per_frame = j["per_frame"].as_array().unwrap();
    assert_eq!(per_frame.len(), 34);
    assert_eq!((j["from"].as_u64(), j["to"].as_u64()), (Some(25), Some(58)));
    let rec = read_recording(
        Path::new("recordings/zhu_corridor.mcap"),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    let mut total = 0;
    for (f, counted) in (25..=58).zip(per_frame) {
        assert_eq!(counted["frame"], f);
        let s = &rec.frames[f].scan;
        let n = s.ranges.len();
        let returns = |k: usize| {
            s.ranges[k].is_finite() && s.ranges[k] >= s.range_min && s.ranges[k] <= s.range_max
        };
        let next = if s.covers_full_turn() { n } else { n - 1 };
        let outs = (0..next)
            .filter(|&k| {
                let m = (k + 1) % n;
                returns(k) && (!returns(m) || (s.ranges[m] - s.ranges[k]) as f64 > 1.5)
            })
            .count();
        let jumps = &counted["jump_outs"];
        let sum: u64 = jumps
            .as_object()
            .unwrap()
            .values()
            .map(|v| v.as_u64().unwrap())
            .sum();
        assert_eq!(sum as usize, outs, "frame {f}");
        total += outs;
    }
    let tally = &j["tally"];
    let tally_sum: u64 = tally["jump_outs"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert_eq!(tally_sum as usize, total);
    // The lost line's unseen frames (27-55) gave the map nothing; its two
    // observed frames gave it something.
    let observations = |f: usize| per_frame[f - 25]["observations"].as_u64().unwrap();
    assert!((27..=55).all(|f| observations(f) == 0));
    assert!(observations(25) >= 1 && observations(26) >= 1);
    // One frame's gaps as `--frame N --run` lists them.
    let o = mirrorscope(&[
        "explain",
        "recordings/zhu_corridor.mcap",
        "--frame",
        "40",
        "--run",
    ]);
    let frame = text(&o).0;
    let rejected = frame.matches(": rejected\n").count() as u64;
    let mirrors = frame.matches(": mirror\n").count() as u64;
    assert_eq!(per_frame[15]["gaps_rejected"].as_u64(), Some(rejected));
    assert_eq!(per_frame[15]["gaps_mirror"].as_u64(), Some(mirrors));
    assert_eq!(
        tally["gaps_rejected"].as_u64().unwrap() + tally["gaps_mirror"].as_u64().unwrap(),
        per_frame
            .iter()
            .map(|f| f["gaps_rejected"].as_u64().unwrap() + f["gaps_mirror"].as_u64().unwrap())
            .sum::<u64>()
    );
    // The text ends with the sum; a range outside the recording is refused.
    let o = mirrorscope(&[
        "explain",
        "recordings/zhu_corridor.mcap",
        "--frames",
        "25..=58",
    ]);
    let out = text(&o).0;
    assert!(out.contains("Over these 34 frames:\n"), "{out}");
    let o = mirrorscope(&[
        "explain",
        "recordings/zhu_corridor.mcap",
        "--frames",
        "500..600",
    ]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(out.is_empty());
    assert!(
        err.contains("recordings/zhu_corridor.mcap")
            && err.contains("--frames 500..600: the recording has 508 frames"),
        "{err}"
    );
}

/// `run recordings/zhu_corridor.mcap --detector DETECTOR --tracks` in `dir`:
/// the tracks file it wrote.
fn tracks_of_run(dir: &Path, detector: &str) -> serde_json::Value {
    let tracks = dir.join(format!("{detector}.tracks.json"));
    let report = dir.join(format!("{detector}.json"));
    let o = mirrorscope(&[
        "run",
        "recordings/zhu_corridor.mcap",
        "--detector",
        detector,
        "--report",
        report.to_str().unwrap(),
        "--tracks",
        tracks.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    serde_json::from_str(&std::fs::read_to_string(&tracks).unwrap()).unwrap()
}

/// The observations a life's "observed" lines count, and whether any names
/// Zhu's segments.
fn observed_in(life: &[serde_json::Value]) -> (u64, bool) {
    let mut n = 0;
    let mut zhu = false;
    for l in life.iter().filter(|l| l["kind"] == "observed") {
        let words = l["words"].as_str().unwrap();
        n += if words.starts_with("observed once") {
            1
        } else if words.starts_with("observed twice") {
            2
        } else {
            let count = words
                .strip_prefix("observed ")
                .unwrap()
                .split(' ')
                .next()
                .unwrap();
            count.parse::<u64>().unwrap()
        };
        zhu |= words.contains("Zhu segment");
    }
    (n, zhu)
}

/// `explain --detector` picks the run as `run --detector` does, so a track id
/// from `run --detector yang-wang --tracks` tells that run's line: on
/// zhu_corridor mirror #1 is 191 gaps under yang-wang, and the fused run's
/// line of the same id also took 26 of Zhu's segments. The flag wins over the
/// parameter file's `detector`, as it does for `run`.
#[test]
fn explain_takes_the_detector_as_run_does() {
    let dir = std::env::temp_dir().join(format!("explain_detector_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tracks_of = |detector: &str| {
        tracks_of_run(&dir, detector)["tracks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|l| l["id"] == 1)
            .unwrap()
            .clone()
    };
    let explained = |extra: &[&str]| {
        let mut args = vec![
            "explain",
            "recordings/zhu_corridor.mcap",
            "--track",
            "1",
            "--json",
        ];
        args.extend_from_slice(extra);
        let o = mirrorscope(&args);
        let (out, err) = text(&o);
        assert!(o.status.success(), "{err}");
        serde_json::from_str::<serde_json::Value>(&out).unwrap()
    };
    let zhu_params = dir.join("zhu.toml");
    std::fs::write(&zhu_params, "detector = \"zhu\"\n").unwrap();
    let zhu_params = zhu_params.to_str().unwrap();
    for (detector, zhu_segments) in [("yang-wang", false), ("fused", true)] {
        let line = tracks_of(detector);
        assert_eq!(line["fate"], "mirror");
        assert_eq!(
            line["evidence"]["intensity"].as_u64().unwrap() > 0,
            zhu_segments
        );
        for extra in [
            &["--detector", detector][..],
            &["--params", zhu_params, "--detector", detector],
        ] {
            let j = explained(extra);
            assert_eq!(j["detector"], detector, "{extra:?}");
            assert_eq!(j["track"]["fate"], line["words"], "{extra:?}");
            let (n, zhu) = observed_in(j["track"]["life"].as_array().unwrap());
            assert_eq!(
                n,
                line["observations"].as_u64().unwrap(),
                "{detector} {extra:?}"
            );
            assert_eq!(zhu, zhu_segments, "{detector} {extra:?}");
        }
    }
    // Without the flag, the parameters' detector (fused by default).
    assert_eq!(explained(&[])["detector"], "fused");
    std::fs::remove_dir_all(&dir).ok();
}
