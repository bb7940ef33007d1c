//! Arbitrary text as a CARMEN log.
#![no_main]
use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = mirrorscope::io::parse_carmen(text, Path::new("fuzz.log"));
    }
});
