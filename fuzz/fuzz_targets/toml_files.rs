//! Arbitrary text as each TOML file the tool reads: world, parameters,
//! sensor model, trajectory (parse, then validate).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = mirrorscope::record::World::from_toml_str(text);
        let _ = mirrorscope::pipeline::Params::from_toml_str(text);
        let _ = mirrorscope::sim::SensorModel::from_toml_str(text);
        let _ = mirrorscope::sim::Trajectory::from_toml_str(text);
    }
});
