//! Writes that never leave a half-written file: into a temporary file beside
//! the destination, renamed over it once complete.
//!
//! A destination that is no regular file, such as `/dev/null` or a FIFO, is
//! written into instead: renaming over it would replace the device with a
//! file (run as root, `--report /dev/null` turned `/dev/null` into a regular
//! file that every later reader of it read, compilers included). A symbolic
//! link to a file keeps pointing there: its target is replaced, beside itself.

use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use super::IoError;

/// Whether `path` is something to write into rather than replace: it exists
/// and (its link followed) is neither a regular file nor a directory.
fn is_stream(path: &Path) -> bool {
    std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// The file a write to `path` replaces: `path`, or the file it links to.
fn resolved(path: &Path) -> PathBuf {
    let is_link = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    match std::fs::canonicalize(path) {
        Ok(target) if is_link && target.is_file() => target,
        _ => path.to_path_buf(),
    }
}

/// A temporary file in the destination's directory (the directory of the
/// file it links to, when it is a link). For a device or a FIFO, which is
/// copied into rather than renamed over, in the system's temporary
/// directory: a user may write to /dev/null but not create files in /dev.
pub fn temp_beside(path: &Path) -> Result<NamedTempFile, IoError> {
    let path = &resolved(path);
    let system = std::env::temp_dir();
    let dir = match path.parent() {
        _ if is_stream(path) => system.as_path(),
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    tempfile::Builder::new()
        .prefix(".mirrorscope-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(|e| IoError::Write {
            path: path.to_path_buf(),
            what: format!(
                "cannot create a file in {}: {}",
                dir.display(),
                std::io::Error::from(e.kind())
            ),
        })
}

/// Flushes `tmp` to disk, gives it ordinary permissions and renames it to
/// `path` (to the file `path` links to); copies it into `path` when that is
/// a device or a FIFO.
pub fn persist(tmp: NamedTempFile, path: &Path) -> Result<(), IoError> {
    finish(&tmp, path)?;
    if is_stream(path) {
        let os = |e: std::io::Error| IoError::os(path, e);
        let mut from = tmp.reopen().map_err(os)?;
        let mut into = std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .map_err(os)?;
        std::io::copy(&mut from, &mut into).map_err(os)?;
        return Ok(());
    }
    tmp.persist(resolved(path))
        .map_err(|e| IoError::os(path, e.error))?;
    Ok(())
}

/// Flushes `tmp`, to become `path`, to disk and gives it ordinary permissions.
fn finish(tmp: &NamedTempFile, path: &Path) -> Result<(), IoError> {
    let os = |e: std::io::Error| IoError::os(path, e);
    tmp.as_file().sync_all().map_err(os)?;
    // Temporary files are private (0600); outputs are ordinary files.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))
            .map_err(os)?;
    }
    Ok(())
}

/// How many names [`write_new`] tries.
const NEW_NAMES: usize = 1000;

/// Writes `bytes` atomically to `path`, or, when a file is there already, to
/// the first free `STEM-2.EXT`, `STEM-3.EXT`, ...: never over a file (for
/// exports a user makes again after changing something, to compare).
/// Returns the path written.
pub fn write_new(path: &Path, bytes: &[u8]) -> Result<PathBuf, IoError> {
    write_numbered(path, bytes, false)
}

/// [`write_new`], except that a file holding `bytes` already, at `path` or
/// at one of its numbered names, is kept and named instead: for a file a
/// copied command line names, which must go on holding what it held when
/// the command was copied.
pub fn write_new_or_same(path: &Path, bytes: &[u8]) -> Result<PathBuf, IoError> {
    write_numbered(path, bytes, true)
}

/// [`write_new`], or [`write_new_or_same`] when `same_will_do`.
fn write_numbered(path: &Path, bytes: &[u8], same_will_do: bool) -> Result<PathBuf, IoError> {
    let mut tmp = holding(path, bytes)?;
    finish(&tmp, path)?;
    for k in 1..=NEW_NAMES {
        let to = numbered(path, k);
        if same_will_do && std::fs::read(&to).is_ok_and(|there| there == bytes) {
            return Ok(to);
        }
        match tmp.persist_noclobber(&to) {
            Ok(_) => return Ok(to),
            Err(e) if e.error.kind() == std::io::ErrorKind::AlreadyExists => tmp = e.file,
            Err(e) => return Err(IoError::os(&to, e.error)),
        }
    }
    Err(IoError::Write {
        path: path.to_path_buf(),
        what: format!(
            "it and {} numbered names beside it are taken",
            NEW_NAMES - 1
        ),
    })
}

/// `path` for `k` 1, else with `-k` after its stem.
fn numbered(path: &Path, k: usize) -> PathBuf {
    if k == 1 {
        return path.to_path_buf();
    }
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let name = match path.extension() {
        Some(ext) => format!("{stem}-{k}.{}", ext.to_string_lossy()),
        None => format!("{stem}-{k}"),
    };
    path.with_file_name(name)
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    persist(holding(path, bytes)?, path)
}

/// A temporary file beside `path` holding `bytes`.
fn holding(path: &Path, bytes: &[u8]) -> Result<NamedTempFile, IoError> {
    let mut tmp = temp_beside(path)?;
    std::io::Write::write_all(&mut tmp, bytes).map_err(|e| IoError::os(path, e))?;
    Ok(tmp)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_file_never_replaces_one_and_takes_the_next_free_number() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("lab_frame000007.png");
        assert_eq!(write_new(&path, b"one").unwrap(), path);
        let second = write_new(&path, b"two").unwrap();
        assert_eq!(second, dir.path().join("lab_frame000007-2.png"));
        std::fs::write(dir.path().join("lab_frame000007-3.png"), "mine").unwrap();
        let fourth = write_new(&path, b"four").unwrap();
        assert_eq!(fourth, dir.path().join("lab_frame000007-4.png"));
        let read = |p: &Path| std::fs::read_to_string(p).unwrap();
        assert_eq!(read(&path), "one");
        assert_eq!(read(&second), "two");
        assert_eq!(read(&dir.path().join("lab_frame000007-3.png")), "mine");
        assert_eq!(read(&fourth), "four");
        // No temporary file is left beside them.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 4);
    }

    #[test]
    fn a_file_of_the_same_bytes_is_kept_and_named_instead() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("lab_frame000007_params.toml");
        assert_eq!(write_new_or_same(&path, b"a = 1").unwrap(), path);
        let b = write_new_or_same(&path, b"a = 2").unwrap();
        assert_eq!(b, dir.path().join("lab_frame000007_params-2.toml"));
        // Each set again: the file that holds it.
        assert_eq!(write_new_or_same(&path, b"a = 1").unwrap(), path);
        assert_eq!(write_new_or_same(&path, b"a = 2").unwrap(), b);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a = 1");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }

    /// A FIFO stands for /dev/null here (a test that broke /dev/null would
    /// break every process after it): written into, and still a FIFO.
    #[cfg(unix)]
    #[test]
    fn a_fifo_is_written_into_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("out.fifo");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        write_atomic(&fifo, b"report").unwrap();
        // Checked first: a FIFO replaced would leave the reader waiting.
        let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(kind.is_fifo(), "{kind:?}");
        assert_eq!(reader.join().unwrap(), b"report");
        // Nothing is left beside it.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn a_link_keeps_pointing_at_the_file_it_links_to() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real");
        std::fs::create_dir(&real).unwrap();
        let target = real.join("report.json");
        std::fs::write(&target, "old").unwrap();
        let link = dir.path().join("latest.json");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        // The temporary file was made beside the target and renamed there.
        assert_eq!(std::fs::read_dir(&real).unwrap().count(), 1);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
        // A new file and a plain one are written as before.
        let plain = dir.path().join("plain.json");
        write_atomic(&plain, b"1").unwrap();
        write_atomic(&plain, b"2").unwrap();
        assert_eq!(std::fs::read_to_string(&plain).unwrap(), "2");
    }
}
