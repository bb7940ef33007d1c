//! Yang & Wang and the fused detector over the real CARMEN logs (buildings
//! with few real mirrors): both run to the end, and what they confirm stays
//! rare. Confirmed mirrors per 1000 frames are printed for the closing note.

use std::path::Path;

use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::pipeline::{DetectorKind, Params, run_mirrors, run_report};

#[test]
fn yang_wang_and_fused_run_every_log_to_the_end() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/carmen");
    let mut logs: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(".log.gz"))
        .collect();
    logs.sort();
    assert_eq!(logs.len(), 5, "{logs:?}");
    for log in logs {
        let rec = read_recording(&log, &TopicChoice::default(), &|_| {}).unwrap();
        for detector in [DetectorKind::YangWang, DetectorKind::Fused] {
            let params = Params {
                detector,
                ..Params::default()
            };
            let run = run_mirrors(&rec, &params);
            assert_eq!(run.detect_us.len(), rec.len(), "{}", log.display());
            let report = run_report(&rec.file_name(), &rec, &run, &params);
            let per_1000 = 1000.0 * report.mirrors.len() as f64 / rec.len() as f64;
            eprintln!(
                "{} {}: {} frames, {} confirmed mirrors ({per_1000:.2} per 1000 frames), {} windows",
                rec.file_name(),
                detector.name(),
                rec.len(),
                report.mirrors.len(),
                report.windows.len()
            );
            // Real buildings: a handful of mirrors or panes at most, not one per corridor.
            assert!(per_1000 < 10.0, "{}: {per_1000}", log.display());
        }
    }
}
