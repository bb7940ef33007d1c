//! Plots whose x axis is the frame number go to the frame clicked: a user who
//! sees a spike in the observations or the timing, or a burst of votes in a
//! mirror's history, goes there with one click instead of counting frames on
//! the timeline. A drag still pans the plot (egui reports no click for it).

use egui_plot::{HoverPosition, PlotResponse};

/// The frame a click on `plot` (x axis: frames) asks for, in a recording of
/// `len` frames; `None` without a click. A click left of the first frame or
/// right of the last goes to that end. The plot is named `name` for a screen
/// reader (and a test), with what a click does.
pub fn clicked_frame<R>(plot: &PlotResponse<R>, name: &str, len: usize) -> Option<usize> {
    plot.response.widget_info(|| {
        egui::WidgetInfo::labeled(
            egui::Role::Figure,
            true,
            format!("{name} (click: go to a frame)"),
        )
    });
    if !plot.response.clicked() {
        return None;
    }
    let pos = plot.response.interact_pointer_pos()?;
    frame_at(plot.transform.value_from_position(pos).x, len)
}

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
