//! Keeping a file the program is about to replace but could not read: moved
//! aside under a name of its own, never over another file.

use std::path::{Path, PathBuf};

use super::IoError;

/// How many set-aside names are tried before giving up.
const TRIES: usize = 100;

/// Moves `path` to `PATH.unreadable` (or `PATH.unreadable-2`, `-3`, ... when
/// that is taken: an older one is not replaced) and returns where it went.
/// For a file the program reads at start and writes again later, such as the
/// GUI's session: what it could not read (a hand edit gone wrong) is still
/// there to mend after the write.
pub fn set_aside(path: &Path) -> Result<PathBuf, IoError> {
    for k in 1..=TRIES {
        let mut name = path.as_os_str().to_owned();
        name.push(".unreadable");
        if k > 1 {
            name.push(format!("-{k}"));
        }
        let to = PathBuf::from(name);
        if to.symlink_metadata().is_ok() {
            continue;
        }
        std::fs::rename(path, &to).map_err(|e| IoError::os(path, e))?;
        return Ok(to);
    }
    Err(IoError::Write {
        path: path.to_path_buf(),
        what: format!("{TRIES} set-aside names beside it are taken"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_set_aside_keeps_its_bytes_and_never_replaces_an_older_one() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("session.toml");
        std::fs::write(&path, "first = ").unwrap();
        let first = set_aside(&path).unwrap();
        assert_eq!(first, dir.path().join("session.toml.unreadable"));
        assert!(!path.exists());
        std::fs::write(&path, "second = ").unwrap();
        let second = set_aside(&path).unwrap();
        assert_eq!(second, dir.path().join("session.toml.unreadable-2"));
        assert_eq!(std::fs::read_to_string(first).unwrap(), "first = ");
        assert_eq!(std::fs::read_to_string(second).unwrap(), "second = ");
        // Nothing there: the error names the file.
        let e = set_aside(&path).unwrap_err().to_string();
        assert!(e.starts_with(&path.display().to_string()), "{e}");
    }
}
