//! Progress bars on a terminal's stderr, none when stderr is not a terminal.

use indicatif::{ProgressBar, ProgressStyle};

/// A bar counting to 1000 (fractions times 1000); hidden off a terminal.
pub fn bar(message: &str) -> ProgressBar {
    let bar = ProgressBar::new(1000);
    // indicatif draws to stderr and hides itself when stderr is not a terminal.
    if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {percent}%") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(message.to_string());
    bar
}
