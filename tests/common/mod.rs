//! Helpers shared by test binaries.

#![allow(dead_code)]

pub mod corpus;

/// Runs the binary with `args` in the package root (cargo's directory for tests).
pub fn mirrorscope(args: &[&str]) -> std::process::Output {
    mirrorscope_with_env(args, &[])
}

/// [`mirrorscope`] with environment variables set.
pub fn mirrorscope_with_env(args: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(args)
        .envs(env.iter().copied())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run mirrorscope")
}

/// The one beginning an opener handed over before the rest of a recording of
/// `whole` frames: handed over once, not empty, shorter than the whole.
pub fn the_one_beginning(
    handed: &[mirrorscope::record::Recording],
    whole: usize,
) -> &mirrorscope::record::Recording {
    assert_eq!(handed.len(), 1, "the beginning is handed over once");
    let first = &handed[0];
    assert!(
        !first.is_empty() && first.len() < whole,
        "{} of {whole} frames",
        first.len()
    );
    first
}
