//! Parameter checks: every `validate()` reports its first failed field as
//! `section.field must be ...`, the message the GUI and `--params` show.

/// `Ok` when `ok`, else the message `"{section}.{what}"`.
pub fn require(ok: bool, section: &str, what: &str) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("{section}.{what}"))
    }
}
