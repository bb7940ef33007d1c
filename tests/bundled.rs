//! The bundled default recording is the intel CARMEN log converted by `mirrorscope import`.

use std::path::Path;

use mirrorscope::cli::bundled_recording;
use mirrorscope::io::{TopicChoice, read_recording};

#[test]
fn bundled_recording_loads_and_matches_its_source_log() {
    let path = bundled_recording();
    assert!(
        path.ends_with("recordings/intel.mcap"),
        "{}",
        path.display()
    );
    let rec = read_recording(&path, &TopicChoice::default(), &|_| {}).unwrap();
    assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
    assert_eq!(rec.len(), 910);
    assert_eq!(rec.frames_with_pose(), 910);
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(
        size < 2_000_000,
        "keep the bundled recording small ({size} bytes)"
    );
    let log =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/carmen/intel-corrected.log.gz");
    let source = read_recording(&log, &TopicChoice::default(), &|_| {}).unwrap();
    assert!(
        rec.frames == source.frames,
        "the bundled file is out of date: re-run mirrorscope import"
    );
}
