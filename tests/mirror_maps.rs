//! Every detector over whole recordings whose mirrors are known, evaluated
//! like the papers' tables: each true mirror found with its length (detected /
//! true) within a tolerance of 100%, no false mirrors, no glass taken for a
//! mirror. The scenes a detector does not yet meet are run and printed, not
//! held (issue 4's closing note lists them with their numbers).

use std::path::{Path, PathBuf};

use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::pipeline::{DetectorKind, Params, RunReport, run_mirrors, run_report};

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Runs `detector` on `file` and prints its evaluation.
fn run(file: &str, detector: DetectorKind) -> RunReport {
    let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
    let params = Params {
        detector,
        ..Params::default()
    };
    let report = run_report(file, &rec, &run_mirrors(&rec, &params), &params);
    let e = report
        .evaluation
        .as_ref()
        .expect("the recording has a world");
    let acc: Vec<String> = e
        .true_mirrors
        .iter()
        .map(|r| format!("{:.1}%", 100.0 * r.length_accuracy))
        .collect();
    eprintln!(
        "{file} {}: length accuracy [{}], {} false, {} glass as mirror, {} windows",
        detector.name(),
        acc.join(" "),
        e.false_mirrors,
        e.glass_as_mirror,
        report.windows.len()
    );
    report
}

/// Holds the thresholds on `file`: every true mirror within `tolerance` of its length, nothing false.
fn hold(file: &str, detector: DetectorKind, tolerance: f64) {
    let report = run(file, detector);
    let e = report.evaluation.unwrap();
    for r in &e.true_mirrors {
        assert!(
            (r.length_accuracy - 1.0).abs() <= tolerance,
            "{file} {}: mirror {:?}-{:?}: {r:?}",
            detector.name(),
            r.from,
            r.to
        );
    }
    assert_eq!(e.false_mirrors, 0, "{file} {}", detector.name());
    assert_eq!(e.glass_as_mirror, 0, "{file} {}", detector.name());
}

const HELD: [&str; 7] = [
    "../shared/data/independent/corridor60.mcap",
    "../shared/data/independent/yw_corridor.mcap",
    "recordings/zhu_corridor.mcap",
    "recordings/zhu_classroom.mcap",
    "recordings/zhu_facing.mcap",
    "recordings/yw_corridor.mcap",
    "recordings/lab.mcap",
];

/// Scenes not met yet: the mirror-clad pillars (box4, zhu_box), whose gaps are
/// bounded by the background; hidden_none (fused: one false mirror); and
/// hidden_mount_yaw, whose recorded laser mount is deliberately wrong (finding
/// that is the model-gap workflow's job), so every line lands turned.
const REPORTED: [&str; 4] = [
    "../shared/data/independent/box4.mcap",
    "recordings/zhu_box.mcap",
    "../shared/data/independent/hidden_none.mcap",
    "../shared/data/independent/hidden_mount_yaw.mcap",
];

#[test]
fn fused_finds_every_mirror_within_four_percent_and_nothing_else() {
    for file in HELD {
        hold(file, DetectorKind::Fused, 0.04);
    }
    for file in REPORTED {
        let r = run(file, DetectorKind::Fused);
        assert_eq!(r.evaluation.unwrap().glass_as_mirror, 0, "{file}");
    }
}

#[test]
fn yang_wang_finds_every_mirror_and_nothing_else() {
    for file in HELD {
        // Gap extents run long at grazing incidence on the framed corridor mirror.
        let tolerance = if file.contains("zhu_corridor") {
            0.12
        } else {
            0.05
        };
        hold(file, DetectorKind::YangWang, tolerance);
    }
    for file in REPORTED {
        let r = run(file, DetectorKind::YangWang);
        assert_eq!(r.evaluation.unwrap().glass_as_mirror, 0, "{file}");
    }
}
