//! Third-party decoders that panic on some malformed input (instead of
//! returning an error) are called inside [`guarded`]: the panic becomes an
//! error naming the file, and [`inside_guard`] lets the binary's panic hook
//! stay quiet about a panic that is about to be reported as that error.

use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use super::IoError;

thread_local! {
    static GUARDED: Cell<bool> = const { Cell::new(false) };
}

/// Whether this thread is inside `guarded` (a panic now is a corrupt file).
pub fn inside_guard() -> bool {
    GUARDED.with(Cell::get)
}

/// Runs `f`; a panic in it is returned as a corrupt-MCAP error naming `path`.
pub fn guarded<T>(path: &Path, f: impl FnOnce() -> Result<T, IoError>) -> Result<T, IoError> {
    let outer = GUARDED.with(|g| g.replace(true));
    let result = catch_unwind(AssertUnwindSafe(f));
    GUARDED.with(|g| g.set(outer));
    result.unwrap_or_else(|payload| {
        let why = payload
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "a malformed record".into());
        Err(IoError::Mcap {
            path: path.to_path_buf(),
            what: format!("the reader failed on a malformed record ({why})"),
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_inside_is_an_error_naming_the_file() {
        let r: Result<(), IoError> = guarded(Path::new("bad.mcap"), || {
            assert!(inside_guard());
            let v: Vec<u8> = Vec::new();
            let _ = v[3];
            Ok(())
        });
        let msg = r.unwrap_err().to_string();
        assert!(
            msg.starts_with("bad.mcap: corrupt MCAP: the reader failed"),
            "{msg}"
        );
        assert!(!inside_guard());
        assert_eq!(guarded(Path::new("ok.mcap"), || Ok(7)).unwrap(), 7);
    }
}
