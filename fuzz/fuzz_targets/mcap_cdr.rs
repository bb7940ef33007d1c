//! Arbitrary bytes as an MCAP file: read every record (lengths capped by the
//! file's size), decode the ROS 2 CDR messages, assemble the recording.
#![no_main]
use std::path::Path;

use libfuzzer_sys::fuzz_target;
use mirrorscope::io::{TopicChoice, assemble, read_mcap_bytes};

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.mcap");
    if let Ok(read) = read_mcap_bytes(data, path, &|_| {}) {
        let _ = assemble(read.store, path, &TopicChoice::default(), Vec::new());
    }
});
