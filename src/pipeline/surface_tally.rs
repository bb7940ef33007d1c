//! One sweep's say on one tracked surface: the beams that cross it, return
//! from it at a slant, or are lost through it (`track::crossings`,
//! `track::lost_beams`), and the vote the frame casts from them. The
//! whole-recording run tallies every live track this way on every frame
//! (`mirror_run`) and keeps what each frame said; the viewer asks for a
//! frame's tallies beam by beam ([`surface_beams_at`]), recomputed the same
//! way from the same inputs, to draw why a track became a mirror or a window.
//! A frame's sonar readings say their part too ([`SonarTally`]: an echo from
//! a track's line, or an answer from beyond it).

use std::cell::OnceCell;

use super::MirrorRun;
use crate::detect::{BeamIndex, Line2};
use crate::geom::{Point2, Pose2};
use crate::record::{Recording, Scan};
use crate::track::{
    BeamVote, CrossingTally, SonarVerdict, SurfaceVote, beams_toward, lost_beams_by_beam,
    tally_crossings_by_beam,
};

/// A track's crossings are tallied only while its middle is this near the laser,
/// metres (farther, the beams across it are too sparse to vote).
pub(super) const TALLY_RANGE_M: f64 = 8.0;

/// A frame votes on a track when at least this many beams cross it (or, for
/// `MirrorTrack::opaque_frames`, return from its surface at a slant).
pub(super) const MIN_CROSSING_BEAMS: usize = 3;

/// What one frame's sweep said of one track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceTally {
    /// The frame.
    pub frame: usize,
    /// The track's id (a mirror's or window's id in the report, when it became one).
    pub track: usize,
    /// The extent tallied over (map frame): the track's seen extent, a little
    /// wider for a track seen only head on.
    pub ends: [Point2; 2],
    /// The track's seen extent at that frame (map frame).
    pub surface: [Point2; 2],
    /// The beams that crossed the line or returned from it at a slant
    /// (`mean_crossing` in the laser frame).
    pub crossing: CrossingTally,
    /// Beams lost through it at a slant, counted only when the frame cast
    /// no opaque or crossing vote (`track::lost_beams`).
    pub lost: usize,
    /// The frame's vote: opaque, reflected (more crossing beams reflected
    /// than passed), passed, or lost; `None` when too few beams said anything.
    pub vote: Option<SurfaceVote>,
    /// Where the vote was cast (map frame): the crossing or lost beams' mean
    /// meeting point with the line (the laser's position for an opaque vote).
    pub at: Point2,
}

impl SurfaceTally {
    /// The beams that said `vote`.
    pub fn beams(&self, vote: SurfaceVote) -> usize {
        let c = &self.crossing;
        match vote {
            SurfaceVote::Reflected => c.reflected,
            SurfaceVote::Passed => c.passed,
            SurfaceVote::Opaque => c.opaque,
            SurfaceVote::Lost => self.lost,
        }
    }

    /// Whether any beam said anything.
    pub fn any(&self) -> bool {
        SurfaceVote::ALL.iter().any(|v| self.beams(*v) > 0)
    }
}

/// What one sonar reading of a frame said of one tracked line its axis met
/// (`track::sonar_echo`): an echo from it, or an answer from beyond it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SonarTally {
    /// The frame.
    pub frame: usize,
    /// Which of the frame's valid readings (`Recording::sonar_readings`, in order).
    pub reading: usize,
    /// The track's id.
    pub track: usize,
    /// What it said.
    pub verdict: SonarVerdict,
}

/// A frame's [`SurfaceTally`] with the beams that made it (map frame).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceBeams {
    /// The tally, as the run kept it.
    pub tally: SurfaceTally,
    /// Each counted beam: its vote, where it met the line, and its return
    /// (`None` when lost), in the map frame.
    pub beams: Vec<(BeamVote, Option<Point2>)>,
    /// The laser's position (map frame).
    pub laser: Point2,
}

/// A sweep's end points by beam and the nearest-return index over them,
/// made when first asked and then shared by the frame's tallies and its
/// corner pass (building the index turns every beam into a direction).
pub(super) struct SweepIndex<'a> {
    /// The sweep.
    pub(super) scan: &'a Scan,
    /// Where its end points are kept once made.
    pub(super) points: &'a OnceCell<Vec<Point2>>,
    /// Where the index is kept once made.
    pub(super) index: &'a OnceCell<BeamIndex<'a>>,
}

impl<'a> SweepIndex<'a> {
    /// The end points by beam (NaN without a return).
    pub(super) fn points(&self) -> &'a [Point2] {
        self.points.get_or_init(|| self.scan.points_by_beam())
    }

    /// The index over [`SweepIndex::points`].
    pub(super) fn index(&self) -> &'a BeamIndex<'a> {
        self.index
            .get_or_init(|| BeamIndex::new(self.scan, self.points()))
    }
}

/// What the sweep `sweep`, taken by the laser at `laser`, says of the
/// surface seen over `surface` tallied over `ends` (both map frame), each
/// counted beam handed to `vote`; `None` when it is not tallied (its middle
/// farther than [`TALLY_RANGE_M`], shorter than 15 cm). The vote: opaque when
/// [`MIN_CROSSING_BEAMS`] return from its middle at a slant (the beams past
/// it crossed its line beyond its ends), else reflected or passed when that
/// many cross it, else lost when that many are lost through it.
pub(super) fn tally_surface(
    sweep: &SweepIndex<'_>,
    laser: &Pose2,
    ends: [Point2; 2],
    surface: [Point2; 2],
    likelihood_sigma: f64,
    vote: &mut impl FnMut(BeamVote),
) -> Option<(CrossingTally, usize, Option<SurfaceVote>, Point2)> {
    let inv = laser.inverse();
    let surface = surface.map(|p| inv.transform_point(p));
    let ends = ends.map(|p| inv.transform_point(p));
    let mid = [
        (ends[0][0] + ends[1][0]) / 2.0,
        (ends[0][1] + ends[1][1]) / 2.0,
    ];
    if mid[0].hypot(mid[1]) > TALLY_RANGE_M {
        return None;
    }
    if (ends[1][0] - ends[0][0]).hypot(ends[1][1] - ends[0][1]) < 0.15 {
        return None;
    }
    let line = Line2::through_points(ends[0], ends[1])?.facing_away_from_origin();
    let scan = sweep.scan;
    let (points, real) = (sweep.points(), sweep.index());
    let beams = beams_toward(scan, ends);
    let tally = tally_crossings_by_beam(
        points,
        beams.clone(),
        &line,
        ends,
        surface,
        real,
        likelihood_sigma,
        vote,
    );
    let here = [laser.x, laser.y];
    if tally.opaque >= MIN_CROSSING_BEAMS {
        return Some((tally, 0, Some(SurfaceVote::Opaque), here));
    }
    if tally.reflected + tally.passed >= MIN_CROSSING_BEAMS {
        let kind = if tally.reflected >= tally.passed {
            SurfaceVote::Reflected
        } else {
            SurfaceVote::Passed
        };
        return Some((
            tally,
            0,
            Some(kind),
            laser.transform_point(tally.mean_crossing),
        ));
    }
    // Nothing came back from beyond it: a pane onto open space, if the
    // beams that met it at a slant were lost.
    let lost = lost_beams_by_beam(scan, &beams, &line, ends, vote);
    let cast = (lost.count >= MIN_CROSSING_BEAMS).then_some(SurfaceVote::Lost);
    Some((
        tally,
        lost.count,
        cast,
        laser.transform_point(lost.mean_crossing),
    ))
}

/// The tallies `run` kept for frame `frame` of `recording` (the recording it
/// ran over, calibrated as it was), beam by beam: each recomputed from the
/// tally's own inputs, so its beams are the ones the run counted.
pub fn surface_beams_at(
    run: &MirrorRun,
    recording: &Recording,
    frame: usize,
    likelihood_sigma: f64,
) -> Vec<SurfaceBeams> {
    let tallies = run.surface_tallies_at(frame);
    if tallies.is_empty() {
        return Vec::new();
    }
    with_sweep_of(recording, frame, |sweep, laser| {
        let points = sweep.points();
        let beams_of = |t: &SurfaceTally| {
            let mut beams = Vec::new();
            tally_surface(
                sweep,
                &laser,
                t.ends,
                t.surface,
                likelihood_sigma,
                &mut |b: BeamVote| {
                    let ret = points
                        .get(b.beam)
                        .filter(|p| p[0].is_finite() && p[1].is_finite())
                        .map(|p| laser.transform_point(*p));
                    let at = laser.transform_point(b.at);
                    beams.push((BeamVote { at, ..b }, ret));
                },
            );
            SurfaceBeams {
                tally: *t,
                beams,
                laser: [laser.x, laser.y],
            }
        };
        tallies.iter().map(beams_of).collect()
    })
    .unwrap_or_default()
}

/// `f` of frame `frame`'s sweep of `recording` (its index made when first
/// asked) and its laser pose; `None` for a frame past the end or without a pose.
pub(super) fn with_sweep_of<R>(
    recording: &Recording,
    frame: usize,
    f: impl FnOnce(&SweepIndex<'_>, Pose2) -> R,
) -> Option<R> {
    let laser = recording.laser_pose(frame)?;
    if frame >= recording.len() {
        return None;
    }
    let scan = recording.scan(frame);
    let (points, index) = (OnceCell::new(), OnceCell::new());
    let sweep = SweepIndex {
        scan: &scan,
        points: &points,
        index: &index,
    };
    Some(f(&sweep, laser))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::Pose2;
    use crate::pipeline::story_scene::mirror_room;
    use crate::pipeline::{DetectorKind, Params, run_mirrors};

    /// The story room (a mirror on x = 2, |y| <= 0.5; beam k at (k - 360) / 2
    /// degrees) seen `frames` times from `pose`, under the fused detector.
    fn fused_room(frames: usize, pose: Pose2) -> (crate::record::Recording, MirrorRun) {
        let rec = mirror_room(&vec![Some(pose); frames]);
        let params = Params {
            detector: DetectorKind::Fused,
            ..Params::default()
        };
        let run = run_mirrors(&rec, &params);
        (rec, run)
    }

    /// The beams at `deg` (laser frame), as the story room numbers them.
    fn beam_at(deg: f64) -> usize {
        (360.0 + 2.0 * deg).round() as usize
    }

    #[test]
    fn the_mirror_rooms_phantoms_vote_mirror_beam_by_beam() {
        let pose = Pose2::new(1.0, -0.5, 30f64.to_radians());
        let (rec, run) = fused_room(6, pose);
        let sigma = Params::default().yang_wang.likelihood_sigma_m;
        for frame in 0..6 {
            let tallies = run.surface_tallies_at(frame);
            assert_eq!(tallies.len(), 1, "frame {frame}: {tallies:?}");
            let t = &tallies[0];
            assert_eq!(t.frame, frame);
            // The track spans the mirror (to Zhu's cluster, 1.4 mm short of
            // each end), so its crossings count within 5 cm of that: |y| under
            // 0.4487 on x = 2, |angle| < atan(0.2243) = 12.64 deg. Within 1.5
            // deg the mirror answers itself (range 2, on the line). The beams
            // at 2..=12.5 deg each side, 44, return from the phantom wall x = 5,
            // whose reflection x = -1 the laser sees directly.
            assert_eq!(
                (
                    t.crossing.reflected,
                    t.crossing.passed,
                    t.crossing.opaque,
                    t.lost
                ),
                (44, 0, 0, 0),
                "frame {frame}"
            );
            assert_eq!(t.vote, Some(SurfaceVote::Reflected));
            // Symmetric about the normal: the vote is cast on it, at (2, 0).
            let at = pose.inverse().transform_point(t.at);
            assert!((at[0] - 2.0).abs() < 1e-6 && at[1].abs() < 1e-5, "{at:?}");
        }
        let beams = surface_beams_at(&run, &rec, 3, sigma);
        assert_eq!(beams.len(), 1);
        let b = &beams[0];
        assert_eq!(b.laser, [1.0, -0.5]);
        let mut expected: Vec<usize> = (4..=25)
            .flat_map(|h| [beam_at(-0.5 * h as f64), beam_at(0.5 * h as f64)])
            .collect();
        expected.sort_unstable();
        let got: Vec<usize> = b.beams.iter().map(|(v, _)| v.beam).collect();
        assert_eq!(got, expected);
        for (v, ret) in &b.beams {
            assert_eq!(v.vote, SurfaceVote::Reflected);
            let a = ((v.beam as f64 - 360.0) / 2.0).to_radians();
            // In the map frame: met on the mirror at (2, 2 tan a), returned
            // from the phantom at (5, 5 tan a), both in the laser's frame.
            let at = pose.inverse().transform_point(v.at);
            let ret = pose.inverse().transform_point(ret.expect("a return"));
            assert!(
                (at[0] - 2.0).abs() < 1e-6 && (at[1] - 2.0 * a.tan()).abs() < 1e-5,
                "{at:?}"
            );
            assert!(
                (ret[0] - 5.0).abs() < 1e-5 && (ret[1] - 5.0 * a.tan()).abs() < 1e-5,
                "{ret:?}"
            );
        }
    }

    #[test]
    fn beams_lost_behind_the_mirror_vote_lost_and_a_frame_without_a_pose_has_none() {
        // Three frames as before, then three whose phantoms are lost (nothing
        // within range behind the mirror).
        let mut rec = mirror_room(&[Some(Pose2::IDENTITY); 7]);
        rec.frames[6].pose = None;
        for f in &mut rec.frames[3..] {
            for (k, r) in f.scan.ranges.iter_mut().enumerate() {
                if *r > 4.0 && (k as i64 - 360).abs() <= 30 {
                    *r = f32::INFINITY;
                }
            }
        }
        let params = Params {
            detector: DetectorKind::Fused,
            ..Params::default()
        };
        let run = run_mirrors(&rec, &params);
        let sigma = params.yang_wang.likelihood_sigma_m;
        for frame in 3..6 {
            let tallies = run.surface_tallies_at(frame);
            assert_eq!(tallies.len(), 1, "frame {frame}");
            let t = &tallies[0];
            // Lost at 10 deg and more off the mirror's normal, up to 12.5 deg
            // (as above): 10.5..=12.5 deg each side, 10 beams. 10 deg itself
            // lies on the bound: its f32 direction falls just inside 10 deg.
            assert_eq!((t.crossing.reflected, t.crossing.passed), (0, 0));
            assert_eq!(t.lost, 10, "frame {frame}: {t:?}");
            assert_eq!(t.vote, Some(SurfaceVote::Lost));
            let beams = surface_beams_at(&run, &rec, frame, sigma);
            let b = &beams[0].beams;
            assert_eq!(b.len(), t.lost);
            for (v, ret) in b {
                let deg = (v.beam as f64 - 360.0) / 2.0;
                assert!((10.5..=12.5).contains(&deg.abs()), "{deg}");
                assert_eq!((v.vote, *ret), (SurfaceVote::Lost, None));
                assert!((v.at[0] - 2.0).abs() < 1e-6, "{:?}", v.at);
            }
        }
        // No pose, no placed line: nothing tallied, nothing drawn.
        assert!(run.surface_tallies_at(6).is_empty());
        assert!(surface_beams_at(&run, &rec, 6, sigma).is_empty());
        assert!(surface_beams_at(&run, &rec, 60, sigma).is_empty());
    }
}
