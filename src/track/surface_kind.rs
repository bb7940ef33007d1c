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

/// The evidence the fused detector weighs for one track, counted as
/// [`surface_kind`] counts it: what a user asking why a line came out
/// neither mirror nor window needs to see.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SurfaceEvidence {
    /// Zhu segments (intensity + symmetry) on it.
    pub zhu_segments: usize,
    /// Yang & Wang gaps verified on it.
    pub gaps: usize,
    /// Beams that crossed it and were restored onto a real surface (a reflection).
    pub reflected: usize,
    /// Frames whose beams were lost through it and count as phantom
    /// evidence (a mirror saturating head on, onto open space).
    pub sent_away: usize,
    /// Beams that crossed it onto a real surface behind (seen through),
    /// with the lost frames counted as see-through (glass onto open space).
    pub passed: usize,
    /// Of `passed`, the frames of lost beams.
    pub lost_as_passed: usize,
    /// Head-on returns.
    pub head_on: usize,
    /// Of those, the ones at or above Zhu's threshold.
    pub saturated_head_on: usize,
    /// Frames that saw it solid at a slant.
    pub opaque: usize,
    /// Sonar readings that echoed from it.
    pub sonar_echoes: usize,
    /// Sonar readings answered from beyond it.
    pub sonar_through: usize,
    /// `min_window_frames` (see-through frames a window needs).
    pub min_window_frames: usize,
}

/// Why [`surface_kind`] said what it said.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KindReason {
    /// Sound passed where the line is (3 or more readings, more than echoed):
    /// an opening, neither.
    SoundPasses,
    /// Phantom evidence outweighs both the see-through and the solid: a mirror.
    PhantomOutweighs,
    /// Seen through more than phantom or solid, on `min_window_frames` frames
    /// or more, and seen head on: a window.
    SeenThrough,
    /// Seen solid at a slant on as many frames as phantom or see-through
    /// evidence (a wall, a metal face): neither.
    SolidOutvotes,
    /// Seen through most, but never head on: neither.
    NeverHeadOn,
    /// Seen through most, but on fewer than `min_window_frames` frames: neither.
    TooFewSeenThrough,
    /// Phantom and see-through evidence tie (none of either, say): neither.
    Undecided,
}

impl SurfaceEvidence {
    /// The evidence gathered on `track`. A pane onto open space sends its
    /// crossing beams to nothing: frames whose beams were lost through it
    /// at a slant ([`MirrorTrack::lost_frames`]) count as see-through when
    /// its head-on returns were mostly glass's, below Zhu's threshold. A
    /// mirror reflecting into open space (a mirror panel in a building's
    /// front on a plaza) loses its beams too, but saturates head on
    /// ([`MirrorTrack::saturated_head_on`]): there, `min_window_frames`
    /// frames of lost beams count as phantom evidence.
    pub fn of(track: &MirrorTrack, params: &TrackParams) -> Self {
        let (reflected, mut passed) = track.crossing_counts();
        let head_on = track.count(Evidence::HeadOn);
        let lost = track.lost_frames();
        let (mut sent_away, mut lost_as_passed) = (0, 0);
        if 2 * track.saturated_head_on < head_on {
            passed += lost;
            lost_as_passed = lost;
        } else if track.saturated_head_on > 0 && lost >= params.min_window_frames {
            sent_away = lost;
        }
        let (sonar_echoes, sonar_through) = track.sonar;
        SurfaceEvidence {
            zhu_segments: track.count(Evidence::Intensity),
            gaps: track.count(Evidence::Gap),
            reflected,
            sent_away,
            passed,
            lost_as_passed,
            head_on,
            saturated_head_on: track.saturated_head_on,
            opaque: track.opaque_frames,
            sonar_echoes,
            sonar_through,
            min_window_frames: params.min_window_frames,
        }
    }

    /// Zhu segments, gaps, reflections and beams sent away: what says mirror.
    pub fn phantom(&self) -> usize {
        self.zhu_segments + self.gaps + self.reflected + self.sent_away
    }

    /// The verdict and why: a mirror needs phantom evidence outweighing
    /// see-through crossings; a window needs head-on returns, more
    /// see-through than phantom evidence, and see-through crossings on
    /// `min_window_frames` frames; neither is outvoted by the frames that
    /// saw the surface solid at a slant. Where the recording has sonar, a
    /// line the sound mostly passes is neither.
    pub fn verdict(&self) -> (SurfaceKind, KindReason) {
        // Sound that keeps passing where the line is says there is no surface.
        if self.sonar_through >= 3 && self.sonar_through > self.sonar_echoes {
            return (SurfaceKind::Unknown, KindReason::SoundPasses);
        }
        let (phantom, passed, opaque) = (self.phantom(), self.passed, self.opaque);
        // Frames that saw it solid at a slant outvote either (a metal face, a wall).
        if phantom > passed && phantom > opaque {
            (SurfaceKind::Mirror, KindReason::PhantomOutweighs)
        } else if passed > phantom && passed > opaque {
            if self.head_on == 0 {
                (SurfaceKind::Unknown, KindReason::NeverHeadOn)
            } else if passed < self.min_window_frames {
                (SurfaceKind::Unknown, KindReason::TooFewSeenThrough)
            } else {
                (SurfaceKind::Window, KindReason::SeenThrough)
            }
        } else if opaque > 0 && opaque >= phantom && opaque >= passed {
            (SurfaceKind::Unknown, KindReason::SolidOutvotes)
        } else {
            (SurfaceKind::Unknown, KindReason::Undecided)
        }
    }
}

/// The fused detector's verdict on a track ([`SurfaceEvidence::verdict`]):
/// a mirror needs phantom evidence (Zhu segments, verified gaps, reflected
/// crossings) outweighing see-through crossings; a window needs head-on
/// returns, more see-through than phantom evidence, and see-through
/// crossings on `min_window_frames` frames; neither is outvoted by the
/// frames that saw the surface solid at a slant. Either way a wall or a
/// retroreflector would have answered at the slant.
pub fn surface_kind(track: &MirrorTrack, params: &TrackParams) -> SurfaceKind {
    SurfaceEvidence::of(track, params).verdict().0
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

    #[test]
    fn each_verdict_gives_its_reason_by_hand() {
        let params = TrackParams::default();
        let verdict = |t: &MirrorTrack| SurfaceEvidence::of(t, &params).verdict();
        // One verified gap, nothing else: phantom 1 > 0.
        let gap = pane(Evidence::Gap);
        assert_eq!(
            verdict(&gap),
            (SurfaceKind::Mirror, KindReason::PhantomOutweighs)
        );
        // The same with one frame solid at a slant: 1 against 1.
        let mut solid = gap.clone();
        solid.opaque_frames = 1;
        assert_eq!(
            verdict(&solid),
            (SurfaceKind::Unknown, KindReason::SolidOutvotes)
        );
        // Seen head on (below Zhu's threshold) and through on 19 frames, then 20.
        let mut glass = pane(Evidence::HeadOn);
        lost_at(&mut glass, 19, 3.0);
        let e = SurfaceEvidence::of(&glass, &params);
        assert_eq!((e.passed, e.lost_as_passed, e.phantom()), (19, 19, 0));
        assert_eq!(
            e.verdict(),
            (SurfaceKind::Unknown, KindReason::TooFewSeenThrough)
        );
        lost_at(&mut glass, 1, 3.0);
        assert_eq!(
            verdict(&glass),
            (SurfaceKind::Window, KindReason::SeenThrough)
        );
        // Crossed onto real surfaces 25 times but never seen head on.
        let mut never = pane(Evidence::Gap);
        never.crossing_votes = vec![([2.0, 0.0], false); 25];
        assert_eq!(
            verdict(&never),
            (SurfaceKind::Unknown, KindReason::NeverHeadOn)
        );
        // Head on once and nothing more: no phantom, nothing seen through.
        assert_eq!(
            verdict(&pane(Evidence::HeadOn)),
            (SurfaceKind::Unknown, KindReason::Undecided)
        );
        // Sound passing three times against two echoes.
        let mut opening = glass.clone();
        opening.sonar = (2, 3);
        assert_eq!(
            verdict(&opening),
            (SurfaceKind::Unknown, KindReason::SoundPasses)
        );
    }
}
