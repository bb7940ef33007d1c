//! Mirror, window or neither: the fused detector's verdict on a track from
//! the evidence gathered over the run (in neither paper: Zhu et al. take
//! every intensity peak for a mirror, Yang & Wang every verified gap).

use crate::detect::Evidence;

use super::{MirrorTrack, TrackParams};

/// What a track is, by the fused detector's evidence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceKind {
    /// Phantoms behind it reflect onto real surfaces.
    Mirror,
    /// Strong head-on returns, and beams through it see real surfaces behind.
    Window,
    /// Not enough evidence either way.
    Unknown,
}

/// The fused detector's verdict on a track: a mirror needs phantom evidence (Zhu
/// segments, verified gaps, reflected crossings) outweighing see-through
/// crossings; a window needs head-on returns, more see-through than phantom
/// evidence, and see-through crossings on `min_window_frames` frames; neither
/// is outvoted by the frames that saw the surface solid at a slant. Where
/// the recording has sonar, a line the sound mostly passes is neither.
///
/// A pane onto open space sends its crossing beams to nothing: frames whose
/// beams were lost through it at a slant ([`MirrorTrack::lost_frames`])
/// count as see-through when its head-on returns were mostly glass's, below
/// Zhu's threshold. A mirror reflecting into open space (a mirror panel in a
/// building's front on a plaza) loses its beams too, but saturates head on
/// ([`MirrorTrack::saturated_head_on`]): there, `min_window_frames` frames of
/// lost beams count as phantom evidence. Either way a wall or a
/// retroreflector would have answered at the slant.
pub fn surface_kind(track: &MirrorTrack, params: &TrackParams) -> SurfaceKind {
    let (reflected, mut passed) = track.crossing_counts();
    let head_on = track.count(Evidence::HeadOn);
    let lost = track.lost_frames();
    let mut sent_away = 0;
    if 2 * track.saturated_head_on < head_on {
        passed += lost;
    } else if track.saturated_head_on > 0 && lost >= params.min_window_frames {
        sent_away = lost;
    }
    // Sound that keeps passing where the line is says there is no surface.
    let (echoes, through) = track.sonar;
    if through >= 3 && through > echoes {
        return SurfaceKind::Unknown;
    }
    let phantom =
        track.count(Evidence::Intensity) + track.count(Evidence::Gap) + reflected + sent_away;
    // Frames that saw it solid at a slant outvote either (a metal face, a wall).
    let opaque = track.opaque_frames;
    if phantom > passed && phantom > opaque {
        SurfaceKind::Mirror
    } else if head_on > 0
        && passed > phantom
        && passed > opaque
        && passed >= params.min_window_frames
    {
        SurfaceKind::Window
    } else {
        SurfaceKind::Unknown
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Matrix2;

    use super::*;
    use crate::track::MapLine;

    /// A track on the line y = 0 from x = 0 to 6, first seen by `evidence`.
    fn pane(evidence: Evidence) -> MirrorTrack {
        let z = MapLine {
            alpha: -std::f64::consts::FRAC_PI_2,
            rho: 0.0,
            covariance: Matrix2::new(1e-4, 0.0, 0.0, 1e-4),
        };
        MirrorTrack::new(0, 0, z, [[0.0, 0.0], [6.0, 0.0]], evidence)
    }

    /// `n` frames' lost beams, met along the pane at `x`.
    fn lost_at(t: &mut MirrorTrack, n: usize, x: f64) {
        t.lost_votes.extend(std::iter::repeat_n([x, 0.0], n));
    }

    #[test]
    fn lost_beams_make_glass_a_window_and_a_saturating_surface_a_mirror() {
        let params = TrackParams::default();
        assert_eq!(params.min_window_frames, 20);
        // Seen head on once, below Zhu's threshold, and lost through on 20 frames.
        let mut glass = pane(Evidence::HeadOn);
        lost_at(&mut glass, 19, 3.0);
        assert_eq!(
            surface_kind(&glass, &params),
            SurfaceKind::Unknown,
            "19 frames"
        );
        lost_at(&mut glass, 1, 5.99);
        assert_eq!(glass.lost_frames(), 20);
        assert_eq!(surface_kind(&glass, &params), SurfaceKind::Window);
        // Lost beams met past its ends (beyond 5 cm of slack) say nothing of it.
        let mut past = pane(Evidence::HeadOn);
        lost_at(&mut past, 19, 3.0);
        lost_at(&mut past, 5, 6.06);
        assert_eq!(past.lost_frames(), 19);
        assert_eq!(surface_kind(&past, &params), SurfaceKind::Unknown);
        // Saturated head on: a mirror reflecting into open space, not a window.
        let mut saturated = glass.clone();
        saturated.saturated_head_on = 1;
        assert_eq!(surface_kind(&saturated, &params), SurfaceKind::Mirror);
        let mut few = past.clone();
        few.saturated_head_on = 1;
        assert_eq!(
            surface_kind(&few, &params),
            SurfaceKind::Unknown,
            "19 frames"
        );
        // Solid at a slant on more frames (a white wall, a retroreflector):
        // neither a window nor a mirror.
        let mut wall = glass.clone();
        wall.opaque_frames = 20;
        assert_eq!(surface_kind(&wall, &params), SurfaceKind::Unknown);
        wall.opaque_frames = 19;
        assert_eq!(surface_kind(&wall, &params), SurfaceKind::Window);
        let mut retroreflector = saturated.clone();
        retroreflector.opaque_frames = 20;
        assert_eq!(surface_kind(&retroreflector, &params), SurfaceKind::Unknown);
        // The sound passing where the line is: an opening, not a pane.
        let mut opening = glass.clone();
        opening.sonar = (2, 3);
        assert_eq!(surface_kind(&opening, &params), SurfaceKind::Unknown);
        opening.sonar = (3, 3);
        assert_eq!(surface_kind(&opening, &params), SurfaceKind::Window);
    }

    #[test]
    fn lost_beams_never_make_a_mirror_a_window() {
        let params = TrackParams::default();
        // A verified gap and 30 frames of lost beams: the gap is phantom
        // evidence, the lost beams are not counted (no head-on return).
        let mut mirror = pane(Evidence::Gap);
        lost_at(&mut mirror, 30, 3.0);
        assert_eq!(surface_kind(&mirror, &params), SurfaceKind::Mirror);
        // A mirror seen head on, saturated, with reflections on 2 frames and
        // beams lost on 30: still a mirror.
        let mut seen = pane(Evidence::HeadOn);
        seen.saturated_head_on = 1;
        seen.crossing_votes = vec![([2.0, 0.0], true); 2];
        lost_at(&mut seen, 30, 3.0);
        assert_eq!(surface_kind(&seen, &params), SurfaceKind::Mirror);
    }
}
