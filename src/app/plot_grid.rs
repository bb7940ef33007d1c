//! Grid lines and tick labels for the GUI's plots at 1-2-5 steps.
//!
//! egui_plot's default grid steps by powers of ten, and labels a step only
//! when its lines lie at least 60 points apart (x; 20 for y). When a power
//! of ten spans fewer points than that and the next one is past the range
//! (100 frames in 50 points of a 910-frame recording, say), the axis is left
//! with only "0" labelled. Steps of 1, 2 and 5 times a power of ten always
//! have one that lies 80 to 200 points apart (with egui's finest step of 8 points).

use std::ops::RangeInclusive;

use egui_plot::{GridInput, GridMark, Plot, uniform_grid_spacer};

/// The grid's three steps (fine, middle, coarse) for the finest step egui
/// allows, `base` (data units per 8 points by default). The coarse step is
/// the smallest of 1, 2 or 5 times a power of ten that is at least ten times
/// `base`, so its lines lie 80 points apart or more and are labelled; the
/// middle step divides it (by 2, or by 5 for a 5), and the fine step is a
/// tenth of it.
pub fn steps(base: f64) -> [f64; 3] {
    if !(base.is_finite() && base > 0.0) {
        return [1.0, 5.0, 10.0];
    }
    let want = 10.0 * base;
    let mut power = 10f64.powf(want.log10().floor());
    // Rounding of log10 and powf: step the power until it lies just below `want`.
    while power > want {
        power /= 10.0;
    }
    while power * 10.0 <= want {
        power *= 10.0;
    }
    let coarse = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|&s| s >= want)
        .unwrap_or(10.0 * power);
    let middle = if coarse / power == 5.0 {
        coarse / 5.0
    } else {
        coarse / 2.0
    };
    [coarse / 10.0, middle, coarse]
}

/// [`steps`] for one axis's input.
fn one_two_five(input: GridInput) -> [f64; 3] {
    steps(input.base_step_size)
}

/// A tick's label with the decimals its step needs: a step of 0.5 needs one.
/// (egui_plot's default rounds the step's log10, which suits only powers of
/// ten: it writes 0.5 as "0".)
pub fn tick_label(mark: GridMark, _range: &RangeInclusive<f64>) -> String {
    // The margin keeps a step of 0.1 whose log10 rounds below -1 at one decimal.
    let decimals = (-(mark.step_size.log10() + 1e-9).floor()).max(0.0);
    let decimals = if decimals.is_finite() {
        decimals as usize
    } else {
        0
    };
    egui::emath::format_with_decimals_in_range(mark.value, decimals..=decimals)
}

/// 1-2-5 grid lines and tick labels on both axes of a plot.
pub trait NiceGrid {
    /// The plot with [`steps`] on both axes.
    fn nice_grid(self) -> Self;
}

impl NiceGrid for Plot<'_> {
    fn nice_grid(self) -> Self {
        self.x_grid_spacer(uniform_grid_spacer(one_two_five))
            .y_grid_spacer(uniform_grid_spacer(one_two_five))
            .x_axis_formatter(tick_label)
            .y_axis_formatter(tick_label)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_one_two_five_and_the_coarse_one_is_at_least_ten_fine_ones_by_hand() {
        // 910 frames in 450 points: 8 points are 16.2 frames; ten of them 162,
        // so lines every 200 frames (labelled), 100 and 20.
        assert_eq!(steps(16.2), [20.0, 100.0, 200.0]);
        // Exactly a power of ten: 10 x 10 = 100 is itself the coarse step.
        assert_eq!(steps(10.0), [10.0, 50.0, 100.0]);
        // A 5: 10 x 0.031 = 0.31 -> 0.5, divided by 5 (0.1) and 10 (0.05).
        let [fine, middle, coarse] = steps(0.031);
        assert!((coarse - 0.5).abs() < 1e-12 && (middle - 0.1).abs() < 1e-12);
        assert!((fine - 0.05).abs() < 1e-12);
        // Microseconds up to a few thousand in 120 points: 8 points are 200 us.
        assert_eq!(steps(200.0), [200.0, 1000.0, 2000.0]);
        // Degenerate input still gives a grid.
        assert_eq!(steps(0.0), [1.0, 5.0, 10.0]);
        assert_eq!(steps(f64::NAN), [1.0, 5.0, 10.0]);
    }

    #[test]
    fn tick_labels_carry_the_decimals_of_their_step_by_hand() {
        let label =
            |value: f64, step_size: f64| tick_label(GridMark { value, step_size }, &(0.0..=1.0));
        assert_eq!(label(0.5, 0.5), "0.5");
        assert_eq!(label(1.0, 0.5), "1.0");
        assert_eq!(label(0.3, 0.1), "0.3");
        assert_eq!(label(-0.1, 0.1), "-0.1");
        assert_eq!(label(0.05, 0.05), "0.05");
        assert_eq!(label(0.4, 0.2), "0.4");
        assert_eq!(label(200.0, 200.0), "200");
        assert_eq!(label(1500.0, 500.0), "1500");
        assert_eq!(label(0.0, 5.0), "0");
    }

    #[test]
    fn the_coarse_step_lies_between_ten_and_twenty_five_fine_ones() {
        for k in -60..=60 {
            let base = 1.37f64.powi(k);
            let [fine, middle, coarse] = steps(base);
            assert!(coarse >= 10.0 * base * (1.0 - 1e-12), "{base}: {coarse}");
            assert!(coarse <= 25.0 * base * (1.0 + 1e-12), "{base}: {coarse}");
            assert!(fine >= base * (1.0 - 1e-12), "{base}: {fine}");
            // The middle and fine steps divide the coarse one.
            for s in [fine, middle] {
                let n = coarse / s;
                assert!((n - n.round()).abs() < 1e-9, "{base}: {s} in {coarse}");
            }
        }
    }
}
