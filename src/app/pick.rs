//! What the pointer is at: of the things near it, the nearest. One rule for
//! every view (a beam on a plot, a line on the map, a mark on the timeline),
//! so that each picks alike.

/// The candidate of `candidates` (each with its distance from the pointer,
/// pixels) nearest the pointer, if within `reach` pixels.
pub fn nearest_within<T>(candidates: impl Iterator<Item = (T, f32)>, reach: f32) -> Option<T> {
    candidates
        .filter(|(_, d)| *d <= reach)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(c, _)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_within_reach_the_first_of_equals_and_nothing_out_of_reach() {
        let near = |c: &[(char, f32)], reach| nearest_within(c.iter().copied(), reach);
        assert_eq!(near(&[('a', 5.0), ('b', 2.0), ('c', 7.0)], 8.0), Some('b'));
        assert_eq!(near(&[('a', 8.0)], 8.0), Some('a'));
        assert_eq!(near(&[('a', 8.5)], 8.0), None);
        assert_eq!(near(&[('a', 3.0), ('b', 3.0)], 8.0), Some('a'));
        assert_eq!(near(&[('a', f32::NAN)], 8.0), None);
        assert_eq!(near(&[], 8.0), None);
    }
}
