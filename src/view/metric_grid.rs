//! Metric grid lines and the scale bar, in 1-2-5 steps so labels stay round.

use super::{Camera, Color, Layer, LayerKind, Shape};

/// Smallest spacing of grid lines on screen, pixels.
const MIN_SPACING_PX: f64 = 50.0;
/// Longest scale bar, pixels.
const SCALE_BAR_MAX_PX: f64 = 160.0;

/// The smallest 1-2-5 step (metres) that is at least `min_px` pixels on screen.
fn nice_step(px_per_m: f64, min_px: f64) -> f64 {
    let raw = min_px / px_per_m;
    let decade = 10f64.powf(raw.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * decade >= raw {
            return m * decade;
        }
    }
    10.0 * decade
}

/// Grid spacing for a zoom, metres.
pub fn grid_step(px_per_m: f64) -> f64 {
    nice_step(px_per_m, MIN_SPACING_PX)
}

/// Grid lines over the visible part of the map: every step, stronger every fifth.
pub fn grid_layer(camera: &Camera, size: [f64; 2]) -> Layer {
    let step = grid_step(camera.px_per_m);
    let [lo, hi] = camera.visible(size);
    let mut segments = Vec::new();
    let mut colors = Vec::new();
    let mut lines = |axis: usize| {
        let first = (lo[axis] / step).floor() as i64;
        let last = (hi[axis] / step).ceil() as i64;
        for k in first..=last {
            let v = k as f64 * step;
            let (a, b) = if axis == 0 {
                ([v, lo[1]], [v, hi[1]])
            } else {
                ([lo[0], v], [hi[0], v])
            };
            segments.push([a, b]);
            colors.push(if k.rem_euclid(5) == 0 {
                Color::GRID_MAJOR
            } else {
                Color::GRID_MINOR
            });
        }
    };
    lines(0);
    lines(1);
    Layer {
        kind: LayerKind::Grid,
        shapes: vec![Shape::Segments {
            segments,
            colors,
            width_px: 1.0,
        }],
    }
}

/// A scale bar: a round length and how long it is on screen.
#[derive(Debug, Clone, PartialEq)]
pub struct ScaleBar {
    /// Length, metres.
    pub length_m: f64,
    /// Length, pixels.
    pub length_px: f64,
    /// Label with unit, e.g. `2 m` or `50 cm`.
    pub label: String,
}

/// The longest round scale bar that fits in `SCALE_BAR_MAX_PX`.
pub fn scale_bar(camera: &Camera) -> ScaleBar {
    let mut length_m = nice_step(camera.px_per_m, SCALE_BAR_MAX_PX);
    // nice_step rounds up; step down once to fit.
    if length_m * camera.px_per_m > SCALE_BAR_MAX_PX {
        let d = 10f64.powf(length_m.log10().floor());
        let mantissa = (length_m / d).round();
        length_m = match mantissa as i64 {
            1 => 0.5 * d,
            2 => d,
            5 => 2.0 * d,
            _ => 5.0 * d,
        };
    }
    let label = if length_m >= 1000.0 {
        format!("{} km", length_m / 1000.0)
    } else if length_m >= 1.0 {
        format!("{} m", length_m)
    } else if length_m >= 0.01 {
        format!("{} cm", (length_m * 100.0).round())
    } else {
        format!("{} mm", (length_m * 1000.0).round())
    };
    ScaleBar {
        length_m,
        length_px: length_m * camera.px_per_m,
        label,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_one_two_five() {
        assert_eq!(grid_step(50.0), 1.0); // 1 m = 50 px
        assert_eq!(grid_step(40.0), 2.0); // 1 m = 40 px is too tight
        assert_eq!(grid_step(12.0), 5.0);
        assert_eq!(grid_step(600.0), 0.1);
    }

    #[test]
    fn scale_bar_fits_and_is_round() {
        for zoom in [0.3, 3.0, 17.0, 40.0, 333.0, 4000.0] {
            let c = Camera {
                center: [0.0, 0.0],
                px_per_m: zoom,
            };
            let s = scale_bar(&c);
            assert!(
                s.length_px <= SCALE_BAR_MAX_PX + 1e-9 && s.length_px >= SCALE_BAR_MAX_PX / 5.0,
                "{zoom}: {s:?}"
            );
        }
        let s = scale_bar(&Camera {
            center: [0.0, 0.0],
            px_per_m: 40.0,
        });
        assert_eq!((s.length_m, s.label.as_str()), (2.0, "2 m"));
        let s = scale_bar(&Camera {
            center: [0.0, 0.0],
            px_per_m: 1000.0,
        });
        assert_eq!(s.label, "10 cm");
    }

    #[test]
    fn grid_covers_the_view() {
        let c = Camera {
            center: [0.0, 0.0],
            px_per_m: 50.0,
        };
        let l = grid_layer(&c, [500.0, 300.0]);
        let Shape::Segments { segments, .. } = &l.shapes[0] else {
            panic!()
        };
        // x from -5 to 5 (11 lines), y from -3 to 3 (7 lines), step 1 m.
        assert_eq!(segments.len(), 11 + 7);
    }
}
