//! A command's outputs must not replace its inputs, nor one another: a
//! report written over the recording it describes loses the recording, and
//! the atomic rename (`atomic.rs`) makes that complete. Checked before any
//! work is done, so a mistyped path costs nothing.

use std::path::{Path, PathBuf};

use super::IoError;

/// Whether `a` and `b` name one file: the same inode when both exist (hard
/// links and symlinks included), else the same path once their directories
/// are resolved (two outputs not written yet).
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(ma), Ok(mb)) => same_inode(&ma, &mb),
        (Err(_), Err(_)) => resolved(a) == resolved(b),
        // One exists, the other does not: different files.
        _ => false,
    }
}

#[cfg(unix)]
fn same_inode(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_inode(_: &std::fs::Metadata, _: &std::fs::Metadata) -> bool {
    false
}

/// A file that may not exist yet, by its directory's real path and its
/// name; as given, made absolute, when the directory does not exist either.
fn resolved(p: &Path) -> PathBuf {
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match (std::fs::canonicalize(dir), p.file_name()) {
        (Ok(dir), Some(name)) => dir.join(name),
        _ => std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()),
    }
}

/// Refuses when an output names an input or another output. Errors name the
/// output and what it would replace.
pub fn refuse_overwriting(inputs: &[&Path], outputs: &[&Path]) -> Result<(), IoError> {
    let refuse = |out: &Path, what: String| IoError::Write {
        path: out.to_path_buf(),
        what,
    };
    for (k, out) in outputs.iter().enumerate() {
        if let Some(input) = inputs.iter().find(|i| same_file(i, out)) {
            return Err(refuse(
                out,
                format!(
                    "it is the input {}: refusing to write over it",
                    input.display()
                ),
            ));
        }
        if let Some(other) = outputs[..k].iter().find(|o| same_file(o, out)) {
            return Err(refuse(
                out,
                format!(
                    "{} is written there too: give each output its own path",
                    other.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Refuses to replace an existing `path` that is not a TOML document: a
/// parameter or model file is saved over another one, never over a
/// recording or an image whose path was typed by mistake (the GUI's save
/// field, `gap --out-model`).
pub(crate) fn refuse_replacing_non_toml(path: &Path) -> Result<(), IoError> {
    let Ok(bytes) = std::fs::read(path) else {
        // Not there (or not readable: the write will say so).
        return Ok(());
    };
    let is_toml = std::str::from_utf8(&bytes).is_ok_and(|t| t.parse::<toml::Table>().is_ok());
    if is_toml {
        return Ok(());
    }
    Err(IoError::Write {
        path: path.to_path_buf(),
        what: "it exists and is not a TOML file: not replaced (a mistyped path?)".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_toml_file_is_replaced_and_anything_else_is_not_by_hand() {
        let dir = tempfile::tempdir().unwrap();
        let at = |name: &str, bytes: &[u8]| {
            let p = dir.path().join(name);
            std::fs::write(&p, bytes).unwrap();
            p
        };
        for ok in [
            at("p.toml", b"[zhu]\nk_min = -1.0\n"),
            at("empty.toml", b""),
        ] {
            refuse_replacing_non_toml(&ok).unwrap();
        }
        refuse_replacing_non_toml(&dir.path().join("new.toml")).unwrap();
        for bad in [
            at("rec.mcap", b"\x89MCAP0\r\n\x00\x01"),
            at("notes.md", b"# notes\n\nsome text"),
        ] {
            let e = refuse_replacing_non_toml(&bad).unwrap_err().to_string();
            assert!(e.contains("is not a TOML file: not replaced"), "{e}");
        }
    }

    #[test]
    fn outputs_over_inputs_or_each_other_are_refused_by_hand() {
        let dir = tempfile::tempdir().unwrap();
        let rec = dir.path().join("rec.mcap");
        std::fs::write(&rec, b"recording").unwrap();
        let report = dir.path().join("r.json");
        // The same file by another spelling, and by a hard link.
        let dotted = dir.path().join(".").join("rec.mcap");
        let link = dir.path().join("link.mcap");
        std::fs::hard_link(&rec, &link).unwrap();
        assert!(same_file(&rec, &dotted) && same_file(&rec, &link));
        assert!(!same_file(&rec, &report));
        let e = refuse_overwriting(&[&rec], &[&report, &link]).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!(
                "{}: cannot write: it is the input {}: refusing to write over it",
                link.display(),
                rec.display()
            )
        );
        // Two outputs that do not exist yet, one path.
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        let again = dir.path().join("sub").join("..").join("r.json");
        let e = refuse_overwriting(&[&rec], &[&report, &again]).unwrap_err();
        assert!(e.to_string().contains("is written there too"), "{e}");
        // Distinct paths pass, and nothing was touched.
        refuse_overwriting(&[&rec], &[&report, &dir.path().join("m.pgm")]).unwrap();
        assert_eq!(std::fs::read(&rec).unwrap(), b"recording");
        assert!(!report.exists());
    }
}
