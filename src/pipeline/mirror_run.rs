//! Running a detector and its mirror map over a whole recording.

use std::cell::OnceCell;
use std::collections::HashMap;
use std::sync::Arc;
use std::time::Instant;

use super::corner_tally::{CornerTally, corner_pass};
use super::detector::DetectorKind;
use super::end_of_run::{EndOfRunEdit, finish_tracks};
use super::observation_outcome::{Fate, ObservationOutcome, of_frame};
use super::observations::frame_observations;
use super::params::Params;
use super::surface_tally::{SonarTally, SurfaceTally, SweepIndex, TALLY_RANGE_M, tally_surface};
use super::track_log::{TrackLogger, TrackState};
use crate::detect::yang_wang::{MapContext, MapField, predict_in_map};
use crate::detect::zhu::detect_segments;
use crate::detect::{Evidence, Line2, LineObservation};
use crate::geom::{Point2, Pose2};
use crate::record::{Recording, Scan};
use crate::track::{
    EkfMirrorMap, MergeOutcome, SonarVerdict, SurfaceVote, TrackOutcome, ZhuMirrorMap,
    seen_through, sonar_verdict,
};

pub use crate::track::{SurfaceKind, surface_kind};

/// The map a run builds.
#[derive(Debug, Clone, PartialEq)]
pub enum RunMap {
    /// Zhu et al.'s Sec. V map.
    Zhu(ZhuMirrorMap),
    /// Yang & Wang's EKF tracks (also the fused detector's).
    Tracks(EkfMirrorMap),
}

/// What the run found.
#[derive(Debug, Clone, PartialEq)]
pub struct MirrorRun {
    /// The detector.
    pub detector: DetectorKind,
    /// The map at the end.
    pub map: RunMap,
    /// Per frame: detection time, microseconds.
    pub detect_us: Vec<f64>,
    /// Per frame: detection plus map update, microseconds.
    pub frame_us: Vec<f64>,
    /// Per frame: observations made (segments for Zhu, observations for the EKF).
    pub detections: Vec<usize>,
    /// What the tracker did with each observation, in frame order (for the
    /// viewer's "the run at this frame": the map at the end keeps only what
    /// survived).
    pub outcomes: Vec<ObservationOutcome>,
    /// The map built so far that Yang & Wang's likelihood asked, filled to the
    /// end, each cell stamped with the frame that first saw it (`None` for
    /// Zhu, or with `yang_wang.map_likelihood` off): asking it before frame
    /// `i` gives what the run asked at frame `i`.
    pub map_field: Option<Arc<MapField>>,
    /// What each frame's beams said of each live track's surface, in frame
    /// order (the fused detector's; empty for the others): the votes that
    /// made it a mirror or a window, for the viewer to show frame by frame.
    pub surface_tallies: Vec<SurfaceTally>,
    /// What each frame's corner pass found for each pair of confirmed
    /// mirrors meeting in a corner, in frame order (the fused detector's;
    /// only passes where some beam bounced off both).
    pub corner_tallies: Vec<CornerTally>,
    /// What each frame's sonar readings said of each live track whose line
    /// their axis met, in frame order (the fused detector's).
    pub sonar_tallies: Vec<SonarTally>,
    /// What the steps after the last frame did to the tracks, step by step
    /// (empty for Zhu): the map at the end is the tracks after them.
    pub end_of_run: Vec<EndOfRunEdit>,
    /// The tracks (Zhu: the map's mirrors) as they stood at the end of each
    /// frame, each logged on the frames it changed and the frame it went, in
    /// frame order (see [`crate::pipeline::tracks_at`]).
    pub track_states: Vec<TrackState>,
}

impl MirrorRun {
    /// The [`MirrorRun::surface_tallies`] of frame `frame`.
    pub fn surface_tallies_at(&self, frame: usize) -> &[SurfaceTally] {
        of_frame(&self.surface_tallies, frame, |t| t.frame)
    }

    /// The [`MirrorRun::sonar_tallies`] of frame `frame`.
    pub fn sonar_tallies_at(&self, frame: usize) -> &[SonarTally] {
        of_frame(&self.sonar_tallies, frame, |t| t.frame)
    }

    /// The [`MirrorRun::corner_tallies`] of frame `frame`.
    pub fn corner_tallies_at(&self, frame: usize) -> &[CornerTally] {
        of_frame(&self.corner_tallies, frame, |t| t.frame)
    }

    /// The ids of every line the run tracked (standing at the end, dropped,
    /// or merged into another), in order.
    pub fn tracked_ids(&self) -> Vec<usize> {
        let mut ids: Vec<usize> = match &self.map {
            RunMap::Tracks(map) => map
                .tracks
                .iter()
                .map(|t| t.id)
                .chain(map.dropped.iter().map(|(t, _, _)| t.id))
                .collect(),
            RunMap::Zhu(map) => map
                .mirrors
                .iter()
                .map(|m| m.id)
                .chain(map.absorbed.iter().map(|a| a.id))
                .collect(),
        };
        ids.sort_unstable();
        ids
    }
}

/// Runs `params.detector` over every frame.
pub fn run_mirrors(recording: &Recording, params: &Params) -> MirrorRun {
    let mut keep = |_| true;
    run_mirrors_until(recording, params, &mut keep).expect("never cancelled")
}

/// How far past a head-on-only track's ends its crossings are tallied, metres.
const HEAD_ON_MARGIN_M: f64 = 1.0;

/// `ends` moved `margin` apart along their line, each way.
fn widen(ends: [Point2; 2], margin: f64) -> [Point2; 2] {
    let d = [ends[1][0] - ends[0][0], ends[1][1] - ends[0][1]];
    let len = d[0].hypot(d[1]);
    if len < 1e-9 || margin == 0.0 {
        return ends;
    }
    let u = [d[0] / len * margin, d[1] / len * margin];
    [
        [ends[0][0] - u[0], ends[0][1] - u[1]],
        [ends[1][0] + u[0], ends[1][1] + u[1]],
    ]
}

/// `o` (seen from `laser`) without the part at its ends a confirmed track
/// hides ([`EkfMirrorMap::clip_behind_confirmed`]); a cut end is where it is
/// cut, not where a beam crosses the updated line.
fn unhidden(map: &EkfMirrorMap, o: &LineObservation, laser: &Pose2, k: usize) -> LineObservation {
    let ends = o.ends.map(|p| laser.transform_point(p));
    let clipped = map.clip_behind_confirmed(laser, ends, k);
    if clipped == ends {
        return *o;
    }
    let inv = laser.inverse();
    LineObservation {
        ends: clipped.map(|p| inv.transform_point(p)),
        end_beams: None,
        ..*o
    }
}

/// The confirmed track `o` (seen from `laser` in `scan` at `frame`) lies
/// behind ([`EkfMirrorMap::behind_confirmed`]): its fate is to be seen
/// through it. An observation with head-on hits lies where they are
/// ([`EkfMirrorMap::hiding_a_hit`], which cuts the tracks the laser saw past).
fn behind_confirmed(
    tracks: &mut EkfMirrorMap,
    o: &LineObservation,
    laser: &Pose2,
    frame: usize,
    scan: &Scan,
    k: usize,
) -> Option<usize> {
    if o.head_on.is_none() {
        return tracks.behind_confirmed(laser, o.ends.map(|p| laser.transform_point(p)), k);
    }
    let hits: Vec<Point2> = o
        .hits()
        .into_iter()
        .map(|p| laser.transform_point(p))
        .collect();
    let inv = laser.inverse();
    let through_here = |_: usize, image: Point2| seen_through(scan, inv.transform_point(image));
    tracks.hiding_a_hit(laser, &hits, frame, k, &through_here)
}

/// Tallies the crossings of every live track the laser at `laser` sees.
fn tally_tracks(
    map: &mut EkfMirrorMap,
    sweep: &SweepIndex<'_>,
    laser: &Pose2,
    frame: usize,
    params: &Params,
    kept: &mut Vec<SurfaceTally>,
) {
    for t in &mut map.tracks {
        // Only from the side it was seen from: from behind, a pillar's far face
        // is hidden by its near ones, and its beams say nothing about it.
        if t.state.line().distance([laser.x, laser.y]).signum() != t.seen_from {
            continue;
        }
        // A track seen only head on knows its surface only where the laser met it
        // square; the beams just past that are the ones that say glass or mirror
        // (and, as for the beams through it, its extent grows over where they met it).
        let head_on_only = t.count(Evidence::Intensity) + t.count(Evidence::Gap) == 0;
        let margin = if head_on_only { HEAD_ON_MARGIN_M } else { 0.0 };
        let ends = widen(t.ends, margin);
        let sigma = params.yang_wang.likelihood_sigma_m;
        let Some((crossing, lost, vote, at)) =
            tally_surface(sweep, laser, ends, t.ends, sigma, &mut |_| {})
        else {
            continue;
        };
        match vote {
            Some(SurfaceVote::Opaque) => t.opaque_frames += 1,
            Some(SurfaceVote::Reflected) => t.crossing_votes.push((at, true)),
            Some(SurfaceVote::Passed) => t.crossing_votes.push((at, false)),
            Some(SurfaceVote::Lost) => t.lost_votes.push(at),
            None => {}
        }
        let tally = SurfaceTally {
            frame,
            track: t.id,
            ends,
            surface: t.ends,
            crossing,
            lost,
            vote,
            at,
        };
        if tally.any() {
            kept.push(tally);
        }
    }
}

/// Grows pairs of confirmed mirrors the laser at `laser` sees from their
/// faces into the concave corner their lines make, where this sweep's beams
/// bounce off both and land on real surfaces ([`crate::track::corner`]);
/// what each pair's pass found is added to `kept`.
fn grow_into_corners(
    map: &mut EkfMirrorMap,
    sweep: &SweepIndex<'_>,
    laser: &Pose2,
    frame: usize,
    params: &Params,
    kept: &mut Vec<CornerTally>,
) {
    let reach = params.track.corner_reach_m;
    if reach <= 0.0 {
        return;
    }
    let inv = laser.inverse();
    let here = [laser.x, laser.y];
    let k = params.map.min_observations;
    let mirrors: Vec<usize> = map
        .tracks
        .iter()
        .enumerate()
        .filter(|(_, t)| {
            t.observations() >= k
                && t.reflects()
                && t.side_of(here) == t.seen_from
                && surface_kind(t, &params.track) != SurfaceKind::Window
        })
        .filter(|(_, t)| {
            let ends = t.ends.map(|p| inv.transform_point(p));
            let mid = [
                (ends[0][0] + ends[1][0]) / 2.0,
                (ends[0][1] + ends[1][1]) / 2.0,
            ];
            Line2::through_points(ends[0], ends[1]).is_some()
                && mid[0].hypot(mid[1]) <= TALLY_RANGE_M
        })
        .map(|(i, _)| i)
        .collect();
    if mirrors.len() < 2 {
        return;
    }
    let sigma = params.yang_wang.likelihood_sigma_m;
    let mut growth: Vec<(usize, Point2)> = Vec::new();
    for (a, &ia) in mirrors.iter().enumerate() {
        for &ib in &mirrors[a + 1..] {
            let (ta, tb) = (&map.tracks[ia], &map.tracks[ib]);
            let ends = [ta.ends, tb.ends];
            let Some((corner, bounces, grown)) = corner_pass(sweep, laser, ends, reach, sigma)
            else {
                continue;
            };
            let grown = grown.map(|g| g.map(|p| laser.transform_point(p)));
            for (m, g) in grown.iter().enumerate() {
                if let Some(p) = g {
                    growth.push(([ia, ib][m], *p));
                }
            }
            if !bounces.is_empty() {
                kept.push(CornerTally {
                    frame,
                    mirrors: [ta.id, tb.id],
                    ends,
                    corner: laser.transform_point(corner),
                    bounces: bounces.len(),
                    verified: bounces.iter().filter(|b| b.verified).count(),
                    grown,
                });
            }
        }
    }
    // A mirror in two corners (a lift's back wall) grows at both in one frame.
    growth.sort_by_key(|g| g.0);
    for grown in growth.chunk_by(|a, b| a.0 == b.0) {
        let points: Vec<Point2> = grown.iter().map(|g| g.1).collect();
        map.tracks[grown[0].0].grow_into_corner(&points);
    }
}

/// Tallies the sonar readings of frame `i` against every live track, each
/// verdict added to `kept`.
fn tally_sonar(
    map: &mut EkfMirrorMap,
    recording: &Recording,
    i: usize,
    kept: &mut Vec<SonarTally>,
) {
    for (k, (sonar, reading)) in recording.sonar_readings(i).enumerate() {
        for t in &mut map.tracks {
            let Some(verdict) = sonar_verdict(&sonar, reading.range as f64, t.ends) else {
                continue;
            };
            match verdict {
                SonarVerdict::Echo => t.sonar.0 += 1,
                SonarVerdict::Through => t.sonar.1 += 1,
            }
            kept.push(SonarTally {
                frame: i,
                reading: k,
                track: t.id,
                verdict,
            });
        }
    }
}

/// [`run_mirrors`] that asks `keep_going(frame)` before each frame and gives up
/// (`None`) when it says no: a newer parameter change supersedes this run.
pub fn run_mirrors_until(
    recording: &Recording,
    params: &Params,
    keep_going: &mut dyn FnMut(usize) -> bool,
) -> Option<MirrorRun> {
    let recording = &*recording.calibrated(&params.laser);
    let mut runner = MirrorRunner::new(params, recording.len());
    for i in 0..recording.len() {
        if !keep_going(i) {
            return None;
        }
        runner.step(recording, i, &recording.scan(i));
    }
    Some(runner.finish(recording))
}

/// The run frame by frame, for callers that hand each frame's scan in
/// themselves (`run` on a recording too large to hold reads them from the
/// file as it goes): [`MirrorRunner::step`] for frames `0, 1, ...` in order,
/// then [`MirrorRunner::finish`]. [`run_mirrors_until`] is this over the
/// recording's own scans.
pub struct MirrorRunner<'p> {
    params: &'p Params,
    zhu_map: ZhuMirrorMap,
    tracks: EkfMirrorMap,
    map_field: Option<MapField>,
    detect_us: Vec<f64>,
    frame_us: Vec<f64>,
    detections: Vec<usize>,
    outcomes: Vec<ObservationOutcome>,
    /// The ranges of each frame with a head-on observation: at the end,
    /// whether those hits show mirrors confirmed after them shorter asks what
    /// the laser saw through then ([`EkfMirrorMap::cut_by_sightlines`]; the
    /// caller's frames need not hold their scans).
    anchor_sweeps: HashMap<usize, Scan>,
    surface_tallies: Vec<SurfaceTally>,
    corner_tallies: Vec<CornerTally>,
    sonar_tallies: Vec<SonarTally>,
    track_log: TrackLogger,
}

/// The beams of `scan` without their intensities and headings (all
/// [`seen_through`] reads).
fn ranges_only(scan: &Scan) -> Scan {
    Scan {
        frame_id: String::new(),
        ranges: scan.ranges.clone(),
        intensities: Vec::new(),
        headings: Vec::new(),
        ..*scan
    }
}

impl<'p> MirrorRunner<'p> {
    /// A run of `params.detector` over a recording of `frames` frames.
    pub fn new(params: &'p Params, frames: usize) -> Self {
        let y = &params.yang_wang;
        MirrorRunner {
            params,
            zhu_map: ZhuMirrorMap::default(),
            tracks: EkfMirrorMap::default(),
            map_field: (params.detector != DetectorKind::Zhu && y.map_likelihood)
                .then(|| MapField::new(y.map_cell_m, y.map_min_frames)),
            detect_us: Vec::with_capacity(frames),
            frame_us: Vec::with_capacity(frames),
            detections: Vec::with_capacity(frames),
            outcomes: Vec::new(),
            anchor_sweeps: HashMap::new(),
            surface_tallies: Vec::new(),
            corner_tallies: Vec::new(),
            sonar_tallies: Vec::new(),
            track_log: TrackLogger::default(),
        }
    }

    /// Frame `i` of `recording` (its pose and sonar; `scan` is its sweep,
    /// which `recording` need not hold). The recording's laser must be
    /// calibrated by the parameters ([`Recording::calibrated`]).
    pub fn step(&mut self, recording: &Recording, i: usize, scan: &Scan) {
        let (params, detector) = (self.params, self.params.detector);
        debug_assert_eq!(
            recording.laser_calibration, params.laser,
            "the recording's laser is not calibrated by the run's parameters"
        );
        let start = Instant::now();
        let laser = recording.laser_pose(i);
        let zhu = match detector {
            DetectorKind::YangWang => Vec::new(),
            _ => detect_segments(scan, &params.zhu),
        };
        if detector == DetectorKind::Zhu {
            self.detect_us.push(start.elapsed().as_secs_f64() * 1e6);
            let mut made = 0;
            for d in zhu.iter().filter(|d| d.segment.is_some()) {
                let fate = match laser.and_then(|l| d.segment_in_map(&l)) {
                    Some(seg) => {
                        made += 1;
                        match self.zhu_map.add(seg, i, &params.zhu) {
                            MergeOutcome::Merged(id) => Fate::Joined(id),
                            MergeOutcome::New(id) => Fate::Started(id),
                            MergeOutcome::Waiting => Fate::Waiting,
                        }
                    }
                    None => Fate::NoPose,
                };
                self.outcomes.push(ObservationOutcome {
                    frame: i,
                    evidence: Evidence::Intensity,
                    cut_run: false,
                    fate,
                });
            }
            self.detections.push(made);
            self.frame_us.push(start.elapsed().as_secs_f64() * 1e6);
            self.track_log
                .log_zhu(&self.zhu_map, i, params.map.min_observations);
            return;
        }
        let tracks = &mut self.tracks;
        let map = MapContext::of_frame(self.map_field.as_ref(), laser, i);
        let yw = predict_in_map(scan, &params.yang_wang, map.as_ref());
        let observations = frame_observations(detector, scan, &zhu, &yw, params);
        self.detect_us.push(start.elapsed().as_secs_f64() * 1e6);
        self.detections.push(observations.len());
        if laser.is_some() && observations.iter().any(|o| o.head_on.is_some()) {
            self.anchor_sweeps.insert(i, ranges_only(scan));
        }
        for o in &observations {
            let fate = match laser {
                None => Fate::NoPose,
                Some(l) => {
                    let k = params.map.min_observations;
                    match behind_confirmed(tracks, o, &l, i, scan, k) {
                        Some(mirror) => Fate::SeenThrough(mirror),
                        None => match tracks.add(&unhidden(tracks, o, &l, k), &l, i, &params.track)
                        {
                            TrackOutcome::Updated(id) => Fate::Joined(id),
                            TrackOutcome::New(id) => Fate::Started(id),
                        },
                    }
                }
            };
            self.outcomes.push(ObservationOutcome {
                frame: i,
                evidence: o.evidence,
                cut_run: o.cut_run,
                fate,
            });
        }
        if let Some(l) = laser
            && detector == DetectorKind::Fused
            && !tracks.tracks.is_empty()
        {
            let (points, index) = (OnceCell::new(), OnceCell::new());
            let sweep = SweepIndex {
                scan,
                points: &points,
                index: &index,
            };
            tally_tracks(tracks, &sweep, &l, i, params, &mut self.surface_tallies);
            tally_sonar(tracks, recording, i, &mut self.sonar_tallies);
            grow_into_corners(tracks, &sweep, &l, i, params, &mut self.corner_tallies);
        }
        tracks.end_frame(i, params.map.min_observations, &params.track);
        if let (Some(field), Some(l)) = (&mut self.map_field, laser) {
            let y = &params.yang_wang;
            field.add_sweep(scan, &l, i as u32, y.gap_jump_m, y.min_gap_beams);
        }
        self.frame_us.push(start.elapsed().as_secs_f64() * 1e6);
        // For the viewer, not the detector: outside the frame's time.
        self.track_log
            .log_tracks(&self.tracks, i, params.map.min_observations);
    }

    /// What the run found, once every frame of `recording` has been stepped.
    pub fn finish(self, recording: &Recording) -> MirrorRun {
        let MirrorRunner {
            params,
            zhu_map,
            mut tracks,
            map_field,
            detect_us,
            frame_us,
            detections,
            outcomes,
            anchor_sweeps,
            surface_tallies,
            corner_tallies,
            sonar_tallies,
            track_log,
        } = self;
        let end_of_run = finish_tracks(
            &mut tracks,
            recording,
            &anchor_sweeps,
            params.map.min_observations,
        );
        let map = match params.detector {
            DetectorKind::Zhu => RunMap::Zhu(zhu_map),
            _ => RunMap::Tracks(tracks),
        };
        MirrorRun {
            detector: params.detector,
            map,
            detect_us,
            frame_us,
            detections,
            outcomes,
            map_field: map_field.map(Arc::new),
            surface_tallies,
            corner_tallies,
            sonar_tallies,
            end_of_run,
            track_states: track_log.states,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::yang_wang::tests::mirror_facing_what_only_the_last_sweep_saw;
    use crate::pipeline::Pipeline;
    use crate::record::Frame;

    /// The hand-worked scene's sweep behind the laser ten times (a cell is
    /// in the map once ten sweeps saw it), then the mirror; robot = laser.
    fn recording() -> Recording {
        let [behind, ahead] = mirror_facing_what_only_the_last_sweep_saw();
        let frames = std::iter::repeat_n(behind, 10)
            .chain([ahead])
            .enumerate()
            .map(|(i, (scan, pose))| Frame {
                stamp_ns: i as i64 * 100_000_000,
                scan,
                pose: Some(pose),
                sonar: Vec::new(),
            })
            .collect();
        Recording {
            frames,
            ..Default::default()
        }
    }

    fn params_yw() -> Params {
        Params {
            detector: DetectorKind::YangWang,
            ..Params::default()
        }
    }

    #[test]
    fn the_run_and_the_frame_view_check_gaps_against_the_map_built_before_them() {
        let rec = Arc::new(recording());
        let params = params_yw();
        let run = run_mirrors(&rec, &params);
        // Frame 10's mirror shows the wall only frames 0-9 saw.
        let mut expected = vec![0; 11];
        expected[10] = 1;
        assert_eq!(run.detections, expected);
        let field = run
            .map_field
            .clone()
            .expect("Yang & Wang runs build the map");
        // The frame view, before the run's map arrives: the scan alone rejects the gap.
        let pipeline = Pipeline::with_params(rec.clone(), params.clone());
        let alone = pipeline.frame(10).unwrap();
        assert!(!alone.asked_map && !alone.yang_wang[0].is_mirror);
        // With it, the same verdict as the run's.
        pipeline.set_map_field(Some(field));
        let checked = pipeline.frame(10).unwrap();
        assert!(checked.asked_map && checked.yang_wang[0].is_mirror);
        assert!(checked.yang_wang[0].likelihood > 0.9);
        assert_eq!(checked.yang_wang[0].scan_likelihood, 0.0);
        // The paper's switch off: no map, no mirror.
        let mut off = params;
        off.yang_wang.map_likelihood = false;
        let run = run_mirrors(&rec, &off);
        assert!(run.map_field.is_none());
        assert_eq!(run.detections, vec![0; 11]);
        // Nine sweeps behind are not enough for the map.
        let mut nine = recording();
        nine.frames.remove(0);
        assert_eq!(run_mirrors(&nine, &params_yw()).detections, vec![0; 10]);
    }
}
