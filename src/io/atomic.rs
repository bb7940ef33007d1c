//! Writes that never leave a half-written file: into a temporary file beside
//! the destination, renamed over it once complete.

use std::path::Path;

use tempfile::NamedTempFile;

use super::IoError;

/// A temporary file in the destination's directory.
pub fn temp_beside(path: &Path) -> Result<NamedTempFile, IoError> {
    let dir = match path.parent() {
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

/// Flushes `tmp` to disk, gives it ordinary permissions and renames it to `path`.
pub fn persist(tmp: NamedTempFile, path: &Path) -> Result<(), IoError> {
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
    tmp.persist(path).map_err(|e| os(e.error))?;
    Ok(())
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    let mut tmp = temp_beside(path)?;
    std::io::Write::write_all(&mut tmp, bytes).map_err(|e| IoError::os(path, e))?;
    persist(tmp, path)
}
