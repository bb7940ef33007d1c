//! `run` on a recording read a pass at a time (the scans left in the file,
//! read again for each pass) gives what it gives on the recording held whole
//! (`--in-memory`): the same report, maps and `--out` file, byte for byte.

mod common;

use std::path::{Path, PathBuf};

use common::mirrorscope;

use mirrorscope::io::{TopicChoice, open_streamed, read_recording};

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The report without its timings (which differ run to run).
fn report_without_timing(file: &Path) -> serde_json::Value {
    let mut r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    r.as_object_mut().unwrap().remove("timing_us");
    r
}

#[test]
fn a_recording_read_a_pass_at_a_time_gives_what_it_gives_held_whole() {
    // A world (every method's map measured), sonar (the fused maps), a
    // recording from the independent simulator, and a laser calibration
    // (turned, its ranges offset and scaled, its beams deskewed: each pass's
    // scans corrected as the held ones are).
    let calibration =
        "[laser]\nmount_yaw_deg = 0.5\nrange_bias_m = 0.03\nrange_scale = 1.005\ndeskew = true\n";
    let mut reports = Vec::new();
    for (rec, params) in [
        ("recordings/lab.mcap", None),
        ("recordings/yw_corridor.mcap", None),
        ("../shared/data/independent/corridor60.mcap", None),
        ("recordings/lab.mcap", Some(calibration)),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let params_file = dir.path().join("p.toml").display().to_string();
        std::fs::write(&params_file, params.unwrap_or("")).unwrap();
        let run = |name: &str, extra: &[&str]| {
            let d = dir.path().join(name);
            std::fs::create_dir(&d).unwrap();
            let p = |f: &str| d.join(f).display().to_string();
            let mut args = vec!["run", rec, "--report"];
            let (r, o, b, a) = (p("r.json"), p("o.mcap"), p("b.pgm"), p("a.pgm"));
            args.extend([
                r.as_str(),
                "--out",
                &o,
                "--map-before",
                &b,
                "--map-after",
                &a,
            ]);
            args.extend(extra);
            args.extend(["--params", &params_file]);
            let out = mirrorscope(&args);
            assert!(
                out.status.success(),
                "{rec}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            d
        };
        let (passes, whole) = (run("passes", &[]), run("whole", &["--in-memory"]));
        let report = report_without_timing(&passes.join("r.json"));
        assert_eq!(
            report,
            report_without_timing(&whole.join("r.json")),
            "{rec}"
        );
        reports.push(report);
        for f in ["o.mcap", "b.pgm", "a.pgm", "b.yaml", "a.yaml"] {
            let (x, y) = (
                std::fs::read(passes.join(f)).unwrap(),
                std::fs::read(whole.join(f)).unwrap(),
            );
            assert!(
                x == y,
                "{rec}: {f} differs ({} vs {} bytes)",
                x.len(),
                y.len()
            );
        }
    }
    // The calibration did change the run, and says so.
    assert_ne!(reports[0]["mirrors"], reports[3]["mirrors"]);
    assert_eq!(reports[0].get("laser"), None);
    assert_eq!(reports[3]["laser"]["range_bias_m"], 0.03);
    assert_eq!(reports[3]["laser"]["deskew"], true);
}

#[test]
fn the_frames_without_their_scans_and_the_scans_of_a_pass_are_the_whole_read() {
    let file = path("recordings/yw_corridor.mcap");
    let whole = read_recording(&file, &TopicChoice::default(), &|_| {}).unwrap();
    let (rec, scans) = open_streamed(&file, &TopicChoice::default(), &|_| {})
        .unwrap()
        .expect("an indexed MCAP in stamp order");
    assert_eq!(rec.len(), whole.len());
    assert!(rec.raw.messages.is_empty(), "no message is held");
    assert_eq!(rec.raw.channels, whole.raw.channels);
    assert_eq!(
        (rec.laser_mount, &rec.sonar_mounts, &rec.warnings),
        (whole.laser_mount, &whole.sonar_mounts, &whole.warnings)
    );
    for (a, b) in rec.frames.iter().zip(&whole.frames) {
        assert_eq!(
            (a.stamp_ns, a.pose, &a.sonar),
            (b.stamp_ns, b.pose, &b.sonar)
        );
        assert!(a.scan.ranges.is_empty() && a.scan.intensities.is_empty());
        assert_eq!(
            (a.scan.angle_min, a.scan.angle_increment, &a.scan.frame_id),
            (b.scan.angle_min, b.scan.angle_increment, &b.scan.frame_id)
        );
    }
    // Two passes, each every scan in order.
    for _ in 0..2 {
        let mut pass = scans.pass();
        let mut n = 0;
        for (i, scan) in pass.by_ref() {
            assert_eq!(i, n);
            assert!(scan == whole.frames[i].scan, "frame {i}");
            n += 1;
        }
        assert_eq!(n, whole.len());
        assert!(pass.error().is_none());
    }
    // A pass dropped early stops its reader (nothing hangs).
    assert_eq!(scans.pass().take(3).count(), 3);
}

#[test]
fn a_file_cut_after_it_was_opened_ends_the_pass_with_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("lab.mcap");
    std::fs::copy(path("recordings/lab.mcap"), &file).unwrap();
    let (rec, scans) = open_streamed(&file, &TopicChoice::default(), &|_| {})
        .unwrap()
        .unwrap();
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&file, &bytes[..bytes.len() / 2]).unwrap();
    let mut pass = scans.pass();
    let got = pass.by_ref().count();
    assert!(got < rec.len(), "{got} of {}", rec.len());
    let e = pass
        .error()
        .expect("the pass says why it ended")
        .to_string();
    assert!(e.contains("lab.mcap"), "{e}");
}

#[test]
fn files_that_cannot_be_read_a_pass_at_a_time_are_read_whole() {
    // A CARMEN log, and an MCAP without its summary (cut short): no index to read by.
    let carmen = path("../shared/data/carmen/intel-corrected.log.gz");
    assert!(
        open_streamed(&carmen, &TopicChoice::default(), &|_| {})
            .unwrap()
            .is_none()
    );
    let dir = tempfile::tempdir().unwrap();
    let cut = dir.path().join("cut.mcap");
    let bytes = std::fs::read(path("recordings/lab.mcap")).unwrap();
    std::fs::write(&cut, &bytes[..bytes.len() * 6 / 10]).unwrap();
    assert!(
        open_streamed(&cut, &TopicChoice::default(), &|_| {})
            .unwrap()
            .is_none()
    );
    // `run` still runs them (whole).
    let r = dir.path().join("r.json").display().to_string();
    let o = mirrorscope(&["run", &cut.display().to_string(), "--report", &r]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// The viewer's way for a large file: the frames without their scans, each
/// scan read from the file when asked for. Every scan, the whole run and the
/// maps are what the recording held whole gives.
#[test]
fn a_paged_recording_reads_each_scan_and_runs_as_the_whole_one() {
    use mirrorscope::io::open_paged;
    use mirrorscope::pipeline::{
        MapInputs, Params, recording_geometry, recording_maps, run_mirrors, run_report,
    };
    // Another simulator's file too: its chunks as its writer cut them.
    for other in [
        "../shared/data/independent/corridor60.mcap",
        "recordings/yw_corridor.mcap",
    ] {
        let file = path(other);
        let whole = read_recording(&file, &TopicChoice::default(), &|_| {}).unwrap();
        let paged = open_paged(&file, &TopicChoice::default(), &|_| {})
            .unwrap()
            .unwrap();
        for i in (0..whole.len()).rev().step_by(5) {
            assert!(*paged.scan(i) == whole.frames[i].scan, "{other} frame {i}");
        }
    }
    let file = path("recordings/lab.mcap");
    let whole = read_recording(&file, &TopicChoice::default(), &|_| {}).unwrap();
    let paged = open_paged(&file, &TopicChoice::default(), &|_| {})
        .unwrap()
        .unwrap();
    assert!(paged.scans.is_some());
    assert_eq!(paged.has_intensities(), whole.has_intensities());
    // Out of order too: the chunks are read again as asked.
    for i in (0..whole.len()).rev().step_by(7).chain(0..whole.len()) {
        assert!(*paged.scan(i) == whole.frames[i].scan, "frame {i}");
    }
    let params = Params::default();
    let report = |rec| {
        let mut r =
            serde_json::to_value(run_report("lab", rec, &run_mirrors(rec, &params), &params))
                .unwrap();
        r.as_object_mut().unwrap().remove("timing_us");
        r
    };
    assert_eq!(report(&paged), report(&whole));
    let g = recording_geometry(&paged, &params.grid).unwrap();
    assert_eq!(Some(g), recording_geometry(&whole, &params.grid));
    let run = run_mirrors(&whole, &params);
    let r = run_report("lab", &whole, &run, &params);
    let maps = |rec| {
        let inputs = MapInputs::new(rec, &r.mirrors, &r.windows, &params);
        recording_maps(g, rec.len(), &inputs, (0.05, 0.95))
    };
    assert!(maps(&paged) == maps(&whole));
}

/// A paged recording whose file is cut after it was opened shows the frames it
/// can no longer read without beams, and says why, naming the file.
#[test]
fn a_paged_recording_whose_file_was_cut_says_so() {
    use mirrorscope::io::open_paged;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("lab.mcap");
    std::fs::copy(path("recordings/lab.mcap"), &file).unwrap();
    let rec = open_paged(&file, &TopicChoice::default(), &|_| {})
        .unwrap()
        .unwrap();
    assert_eq!(rec.scan(0).len(), 720);
    let bytes = std::fs::read(&file).unwrap();
    std::fs::write(&file, &bytes[..bytes.len() / 2]).unwrap();
    let last = rec.len() - 1;
    assert_eq!(
        rec.scan(last).len(),
        0,
        "no beams for a frame that cannot be read"
    );
    let problem = rec
        .scans
        .as_ref()
        .unwrap()
        .last_problem()
        .expect("says why");
    assert!(
        problem.contains("lab.mcap") && problem.contains(&format!("frame {last}")),
        "{problem}"
    );
    // What was read before is still shown.
    assert_eq!(rec.scan(0).len(), 720);
}

/// `info`, `snapshot` and the viewer open a large file paged: `info` says the
/// same of it either way (topics with their message counts, beams per scan,
/// intensities, warnings), here with the threshold set to page every file.
#[test]
fn info_on_a_paged_recording_says_what_it_says_of_the_whole_one() {
    let info = |paged: bool| {
        let env: &[(&str, &str)] = if paged {
            &[("MIRRORSCOPE_PAGED_FROM_MB", "0")]
        } else {
            &[]
        };
        let o =
            common::mirrorscope_with_env(&["info", "--json", "recordings/yw_corridor.mcap"], env);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let (paged, whole) = (info(true), info(false));
    assert_eq!(paged, whole);
    assert!(
        whole["topics"]
            .as_array()
            .unwrap()
            .iter()
            .all(|t| t["messages"].as_u64() > Some(0))
    );
}

/// The viewer shows a large file's beginning at once: opening it paged hands
/// over the first chunk's frames, their scans held, before the rest is read.
#[test]
fn opening_paged_hands_over_the_beginning_first() {
    use mirrorscope::io::open_paged_with;
    let file = path("recordings/lab.mcap");
    let whole = read_recording(&file, &TopicChoice::default(), &|_| {}).unwrap();
    let mut beginnings = Vec::new();
    let paged = open_paged_with(&file, &TopicChoice::default(), &|_| {}, &mut |r| {
        beginnings.push(r)
    })
    .unwrap()
    .unwrap();
    let first = common::the_one_beginning(&beginnings, whole.len());
    assert!(first.scans.is_none(), "the beginning holds its scans");
    for (i, f) in first.frames.iter().enumerate() {
        assert!(
            f.scan == whole.frames[i].scan && f.pose == whole.frames[i].pose,
            "frame {i}"
        );
    }
    // The whole recording after it is paged, its scans read from the file.
    assert_eq!(paged.len(), whole.len());
    assert!(paged.frames.iter().all(|f| f.scan.ranges.is_empty()));
    assert!(*paged.scan(whole.len() - 1) == whole.frames[whole.len() - 1].scan);
}
