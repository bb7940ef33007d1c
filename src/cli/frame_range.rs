//! `--frames A..B` (or `A..=B`), as `snapshot` and `explain` read it.

use anyhow::bail;

/// `A..B` or `A..=B` as the half-open range `[A, B)`, within `0..len`.
pub(super) fn parse_frames(text: &str, len: usize) -> anyhow::Result<(usize, usize)> {
    let bad = || anyhow::anyhow!("--frames {text}: expected A..B or A..=B (frame numbers)");
    let (a, b, inclusive) = if let Some((a, b)) = text.split_once("..=") {
        (a, b, true)
    } else if let Some((a, b)) = text.split_once("..") {
        (a, b, false)
    } else {
        return Err(bad());
    };
    let a: usize = a.trim().parse().map_err(|_| bad())?;
    let b: usize = b.trim().parse::<usize>().map_err(|_| bad())? + usize::from(inclusive);
    if a >= b || b > len {
        bail!(
            "--frames {text}: the recording has {len} frames (0..{}); the range must lie within them and hold at least one frame",
            len.saturating_sub(1)
        );
    }
    Ok((a, b))
}
