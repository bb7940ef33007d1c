//! Arbitrary bytes as an MCAP file: read every record (lengths capped by the
//! file's size), decode the ROS 2 CDR messages, assemble the recording.
#![no_main]
use std::path::Path;

use libfuzzer_sys::fuzz_target;
use mirrorscope::io::{TopicChoice, assemble, inside_guard, read_mcap_bytes};

fuzz_target!(
    init: {
        // libFuzzer's hook aborts on every panic; a panic inside the reader's
        // guard is caught and reported as an error (the tool's behaviour), so
        // only the others are crashes.
        let abort = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !inside_guard() {
                abort(info);
            }
        }));
    },
    |data: &[u8]| {
        let path = Path::new("fuzz.mcap");
        if let Ok(read) = read_mcap_bytes(data, path, &|_| {}) {
            let _ = assemble(read.store, path, &TopicChoice::default(), Vec::new());
        }
    }
);
