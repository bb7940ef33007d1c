//! Plots whose x axis is the frame number go to the frame clicked: a user who
//! sees a spike in the observations or the timing, or a burst of votes in a
//! mirror's history, goes there with one click instead of counting frames on
//! the timeline. A drag still pans the plot (egui reports no click for it).

use egui_plot::{HoverPosition, Legend, Plot, PlotPoint, PlotResponse};

use super::plot_grid::NiceGrid;

use super::pick::nearest_within;

/// A plot over frames, `id` its egui id and `y` its y axis: the grid, a
/// legend, the frame axis, y from 0, and the hover label that names the
/// frame a click goes to ([`hover_label`]).
pub fn frames_plot<'a>(id: &str, y: &str) -> Plot<'a> {
    Plot::new(id)
        .nice_grid()
        .label_formatter(hover_label)
        .legend(Legend::default())
        .x_axis_label("frame")
        .y_axis_label(y.to_string())
        .include_y(0.0)
}

/// The frame a click on `plot` (x axis: frames) asks for, in a recording of
/// `len` frames; `None` without a click. A click left of the first frame or
/// right of the last goes to that end. The plot is named `name` for a screen
/// reader (and a test), with what a click does.
pub fn clicked_frame<R>(plot: &PlotResponse<R>, name: &str, len: usize) -> Option<usize> {
    let pos = named_click(plot, format!("{name} (click: go to a frame)"))?;
    frame_at(plot.transform.value_from_position(pos).x, len)
}

/// Names `plot` `label` for a screen reader (and a test); where it was
/// clicked, if it was.
fn named_click<R>(plot: &PlotResponse<R>, label: String) -> Option<egui::Pos2> {
    name_figure(&plot.response, label);
    plot.response
        .clicked()
        .then(|| plot.response.interact_pointer_pos())
        .flatten()
}

/// Names the figure (a plot) behind `response` `label`, for a screen reader.
pub fn name_figure(response: &egui::Response, label: String) {
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Figure, true, label.clone()));
}

/// The point of `points` (plot units) within [`NEAR_POINT_PX`] of a click
/// on `plot`, nearest first, by its index: a scatter whose points each
/// stand for a frame (a mirror's observations) goes to the frame clicked.
/// The plot is named `name` for a screen reader (and a test).
pub fn clicked_point<R>(plot: &PlotResponse<R>, name: &str, points: &[[f64; 2]]) -> Option<usize> {
    let at = named_click(plot, format!("{name} (click one: go to its frame)"))?;
    let to_screen = |p: [f64; 2]| {
        plot.transform
            .position_from_point(&PlotPoint::new(p[0], p[1]))
    };
    nearest_point(points, to_screen, at)
}

/// The point of `points` whose screen position (`to_screen`) lies within
/// [`NEAR_POINT_PX`] of `at`, nearest first, by its index.
pub fn nearest_point(
    points: &[[f64; 2]],
    to_screen: impl Fn([f64; 2]) -> egui::Pos2,
    at: egui::Pos2,
) -> Option<usize> {
    let distances = points.iter().map(|p| to_screen(*p).distance(at));
    nearest_within(distances.enumerate(), NEAR_POINT_PX)
}

/// How near a point a click must be to take it, pixels.
pub const NEAR_POINT_PX: f32 = 8.0;

/// The frame nearest `x` (plot units: frames), clamped to `0..len`; `None`
/// for an empty recording or an `x` that is not a number.
pub fn frame_at(x: f64, len: usize) -> Option<usize> {
    if len == 0 || x.is_nan() {
        return None;
    }
    let last = (len - 1) as f64;
    Some(x.round().clamp(0.0, last) as usize)
}

/// The hover label of a plot over frames: what lies under the pointer, and
/// that a click goes to its frame (the one sign that it does).
pub fn hover_label(at: &HoverPosition<'_>) -> Option<String> {
    Some(match at {
        HoverPosition::NearDataPoint {
            plot_name,
            position,
            ..
        } => format!(
            "{plot_name}\nframe {:.0}: {:.2}\nclick: go to frame {:.0}",
            position.x, position.y, position.x
        ),
        HoverPosition::Elsewhere { position } => {
            format!("frame {:.0}\nclick: go there", position.x.max(0.0))
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_click_takes_the_nearest_point_within_eight_pixels() {
        // 10 pixels a unit, y down: (1, 1) at (10, -10), (2, 1) at (20, -10).
        let to_screen = |p: [f64; 2]| egui::pos2(p[0] as f32 * 10.0, -p[1] as f32 * 10.0);
        let points = [[1.0, 1.0], [2.0, 1.0], [5.0, 5.0]];
        assert_eq!(
            nearest_point(&points, to_screen, egui::pos2(14.0, -10.0)),
            Some(0)
        );
        assert_eq!(
            nearest_point(&points, to_screen, egui::pos2(16.0, -10.0)),
            Some(1)
        );
        // 3-4-5: (50, -50) is 5 pixels from (53, -54), 10 from (56, -58).
        assert_eq!(
            nearest_point(&points, to_screen, egui::pos2(53.0, -54.0)),
            Some(2)
        );
        assert_eq!(
            nearest_point(&points, to_screen, egui::pos2(56.0, -58.0)),
            None
        );
        assert_eq!(nearest_point(&[], to_screen, egui::pos2(0.0, 0.0)), None);
    }

    #[test]
    fn a_click_goes_to_the_nearest_frame_and_the_ends_hold_clicks_beyond_them() {
        assert_eq!(frame_at(41.4, 100), Some(41));
        assert_eq!(frame_at(41.6, 100), Some(42));
        // Left of frame 0 and right of the last (a plot zoomed out).
        assert_eq!(frame_at(-30.0, 100), Some(0));
        assert_eq!(frame_at(250.0, 100), Some(99));
        assert_eq!(frame_at(f64::INFINITY, 100), Some(99));
        assert_eq!(frame_at(f64::NAN, 100), None);
        assert_eq!(frame_at(3.0, 0), None);
    }
}
