//! The tracker's lines (Zhu's detector: the map's mirrors) as they stood at
//! the end of the frame shown (`pipeline::tracks_at`; Yang & Wang Fig. 6,
//! Zhu et al. Sec. V): each track's seen extent and
//! its 2-sigma band, bright once confirmed and dim while tentative. The
//! mirror map layer shows what they became by the end of the run.

use super::{Color, Layer, LayerKind, Shape};
use crate::pipeline::TrackState;
use crate::track::uncertainty::band_outline;

/// The colour of a track, confirmed by then or not (the legend's).
pub fn track_color(confirmed: bool) -> Color {
    if confirmed {
        Color::TRACK_CONFIRMED
    } else {
        Color::TRACK_TENTATIVE
    }
}

/// The layer for the tracks as they stood at a frame.
pub fn build(tracks: &[TrackState]) -> Layer {
    let mut shapes: Vec<Shape> = tracks
        .iter()
        .map(|t| band_outline(&t.line, t.ends, 2.0, 16))
        .zip(tracks)
        .filter(|(band, _)| !band.is_empty())
        .map(|(band, t)| Shape::Polyline {
            points: band.iter().chain(band.first()).copied().collect(),
            color: track_color(t.confirmed).with_alpha(150),
            width_px: 1.0,
        })
        .collect();
    shapes.push(Shape::Segments {
        segments: tracks.iter().map(|t| t.ends).collect(),
        colors: tracks.iter().map(|t| track_color(t.confirmed)).collect(),
        width_px: 2.0,
    });
    Layer {
        kind: LayerKind::Tracks,
        shapes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::MapLine;
    use nalgebra::Matrix2;

    #[test]
    fn each_track_is_its_extent_inside_its_two_sigma_band() {
        // By hand: a tentative track on x = 2 (alpha 0, rho 2) from y = -0.5
        // to 0.5, sigma rho 5 cm and no angle uncertainty: its band is the
        // rectangle x = 2 +- 0.1 over the extent. A confirmed one on y = 1.
        let state = |alpha: f64, rho, ends, confirmed| TrackState {
            frame: 4,
            track: 0,
            line: MapLine {
                alpha,
                rho,
                covariance: Matrix2::new(0.0, 0.0, 0.0, 0.05 * 0.05),
            },
            ends,
            observations: 1,
            confirmed,
            gone: false,
        };
        let tracks = [
            state(0.0, 2.0, [[2.0, -0.5], [2.0, 0.5]], false),
            state(
                std::f64::consts::FRAC_PI_2,
                1.0,
                [[0.0, 1.0], [1.0, 1.0]],
                true,
            ),
        ];
        let layer = build(&tracks);
        assert_eq!(layer.kind, LayerKind::Tracks);
        assert_eq!(layer.shapes.len(), 3, "two bands and the extents");
        let Shape::Polyline { points, color, .. } = &layer.shapes[0] else {
            panic!("the first band")
        };
        assert_eq!(*color, Color::TRACK_TENTATIVE.with_alpha(150));
        assert_eq!(points.first(), points.last(), "closed");
        for p in points {
            assert!(((p[0] - 2.0).abs() - 0.1).abs() < 1e-9, "{p:?}");
            assert!(p[1].abs() <= 0.5 + 1e-9, "{p:?}");
        }
        let Shape::Segments {
            segments, colors, ..
        } = &layer.shapes[2]
        else {
            panic!("the extents last")
        };
        assert_eq!(segments[..], [tracks[0].ends, tracks[1].ends]);
        assert_eq!(colors[..], [Color::TRACK_TENTATIVE, Color::TRACK_CONFIRMED]);
    }
}
