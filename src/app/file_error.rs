//! An error about a file, as a panel shows it.

/// `error` as a label's text: in a fixed-width font when it spans lines, as a
/// TOML error does (it draws the place in the file under its line, a caret
/// under the column, which only a fixed-width font keeps aligned).
pub fn file_error_text(error: &str) -> egui::RichText {
    let text = egui::RichText::new(error);
    if error.contains('\n') {
        text.monospace()
    } else {
        text
    }
}
