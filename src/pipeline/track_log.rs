//! The tracker's lines as they stood at the end of each frame (Yang & Wang
//! Sec. IV, Fig. 6: the EKF's estimate of a mirror settling, its endpoints
//! growing by the farthest pair, Eq. 12, and its covariance shrinking; Zhu et
//! al. Sec. V: a mirror of the map refitted as segments merge into it,
//! Eq. 17, Fig. 18), so the viewer can show the map as the run knew it at any
//! frame, tentative lines too: why a mirror was not confirmed yet, or never.
//! The run logs a line only on the frames it changed, and once more on the
//! frame it went (dropped, or merged into another), so the log is about as
//! long as the lines' histories.

use std::collections::{HashMap, HashSet};

use nalgebra::Matrix2;

use super::MirrorRun;
use crate::geom::Point2;
use crate::track::{EkfMirrorMap, MapLine, ZhuMirrorMap};

/// A tracked line as it stood at the end of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackState {
    /// The frame.
    pub frame: usize,
    /// The track's id (the mirror's, in Zhu's map).
    pub track: usize,
    /// Its line and covariance (map frame).
    pub line: MapLine,
    /// Its seen extent (map frame).
    pub ends: [Point2; 2],
    /// Its observations so far.
    pub observations: usize,
    /// Whether it had `min_observations` by then (a confirmed mirror or window).
    pub confirmed: bool,
    /// Whether it went in this frame (dropped, or merged into another): the
    /// rest is as it last stood.
    pub gone: bool,
}

/// Logs the lines of a run frame by frame, each only when it changed.
#[derive(Debug, Clone, Default)]
pub(super) struct TrackLogger {
    /// The log, in frame order.
    pub states: Vec<TrackState>,
    /// Per line standing at the last frame logged: its last entry in `states`.
    latest: HashMap<usize, usize>,
}

impl TrackLogger {
    /// Logs the tracks of `map` as they stand at the end of frame `frame`.
    pub fn log_tracks(&mut self, map: &EkfMirrorMap, frame: usize, min_observations: usize) {
        let lines = map
            .tracks
            .iter()
            .map(|t| (t.id, t.state, t.ends, t.observations()));
        self.log(lines, frame, min_observations);
    }

    /// Logs the mirrors of Zhu's `map` as they stand at the end of frame `frame`.
    pub fn log_zhu(&mut self, map: &ZhuMirrorMap, frame: usize, min_observations: usize) {
        let lines = map.mirrors.iter().map(|m| {
            let [[a, c], [_, b]] = m.fit.covariance;
            let line = MapLine {
                alpha: m.fit.alpha(),
                rho: m.fit.rho(),
                covariance: Matrix2::new(a, c, c, b),
            };
            (m.id, line, m.ends, m.observations)
        });
        self.log(lines, frame, min_observations);
    }

    /// Logs each of `lines` (id, line, ends, observations) that changed in
    /// frame `frame` or is new, confirmed at `min_observations`, and each
    /// line logged before that is no longer among them as gone.
    fn log(
        &mut self,
        lines: impl Iterator<Item = (usize, MapLine, [Point2; 2], usize)>,
        frame: usize,
        min_observations: usize,
    ) {
        let mut standing = HashSet::new();
        for (track, line, ends, observations) in lines {
            standing.insert(track);
            let unchanged = self.latest.get(&track).is_some_and(|&k| {
                let s = &self.states[k];
                (s.line, s.ends, s.observations) == (line, ends, observations)
            });
            if !unchanged {
                self.latest.insert(track, self.states.len());
                self.states.push(TrackState {
                    frame,
                    track,
                    line,
                    ends,
                    observations,
                    confirmed: observations >= min_observations,
                    gone: false,
                });
            }
        }
        let mut gone: Vec<usize> = self
            .latest
            .keys()
            .filter(|id| !standing.contains(id))
            .copied()
            .collect();
        gone.sort_unstable();
        for id in gone {
            if let Some(k) = self.latest.remove(&id) {
                let last = self.states[k];
                self.states.push(TrackState {
                    frame,
                    gone: true,
                    ..last
                });
            }
        }
    }
}

/// The lines of `run` as they stood at the end of frame `frame`, by id:
/// each line's latest state by then, leaving out those gone by then
/// (dropped, or merged into another). The steps after the last frame
/// (`end_of_run`) are not in it.
pub fn tracks_at(run: &MirrorRun, frame: usize) -> Vec<TrackState> {
    let until = run.track_states.partition_point(|s| s.frame <= frame);
    let mut seen = HashSet::new();
    let mut out: Vec<TrackState> = run.track_states[..until]
        .iter()
        .rev()
        .filter(|s| seen.insert(s.track) && !s.gone)
        .copied()
        .collect();
    out.sort_by_key(|s| s.track);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::Evidence;
    use crate::pipeline::{Params, run_mirrors};
    use crate::record::Recording;
    use crate::track::MirrorTrack;

    fn on_x(id: usize, x: f64) -> MirrorTrack {
        let line = MapLine {
            alpha: 0.0,
            rho: x,
            covariance: Matrix2::identity() * 1e-4,
        };
        MirrorTrack::new(id, 0, line, [[x, -0.5], [x, 0.5]], Evidence::Gap)
    }

    #[test]
    fn tracks_stand_as_last_logged_until_dropped() {
        // Frame 1: tracks 0 (x = 2) and 1 (x = 3) start. Frame 2: nothing
        // changes, nothing is logged. Frame 3: track 0 grows to y = 0.8.
        // Frame 4: track 1 is merged into track 0 (gone from the map).
        let mut logger = TrackLogger::default();
        let mut map = EkfMirrorMap::default();
        map.tracks.push(on_x(0, 2.0));
        map.tracks.push(on_x(1, 3.0));
        logger.log_tracks(&map, 1, 3);
        logger.log_tracks(&map, 2, 3);
        assert_eq!(
            logger.states.len(),
            2,
            "unchanged tracks are not logged again"
        );
        map.tracks[0].ends[1] = [2.0, 0.8];
        logger.log_tracks(&map, 3, 3);
        map.tracks.remove(1);
        logger.log_tracks(&map, 4, 3);
        assert_eq!(logger.states.len(), 4, "track 1 logged as gone");
        assert!(logger.states[3].gone && logger.states[3].track == 1);
        logger.log_tracks(&map, 5, 3);
        assert_eq!(logger.states.len(), 4, "gone once");
        let mut run = run_mirrors(&Recording::default(), &Params::default());
        run.track_states = logger.states;
        let at = |frame| -> Vec<(usize, usize, f64)> {
            tracks_at(&run, frame)
                .iter()
                .map(|s| (s.track, s.frame, s.ends[1][1]))
                .collect()
        };
        assert!(at(0).is_empty());
        assert_eq!(at(2), [(0, 1, 0.5), (1, 1, 0.5)]);
        assert_eq!(at(3), [(0, 3, 0.8), (1, 1, 0.5)]);
        assert_eq!(at(4), [(0, 3, 0.8)], "merged at frame 4: gone from then");
        assert_eq!(at(99), at(4));
    }

    #[test]
    fn zhus_mirrors_are_logged_as_segments_merge_into_them() {
        // By hand: a segment on y = 2 from x = 0 to 1 at frame 0 starts
        // mirror 0; one from 0.8 to 1.5 at frame 1 overlaps it on the same
        // line and merges (Sec. V): the mirror reaches 1.5, 2 observations.
        use crate::detect::zhu::ZhuParams;
        let params = ZhuParams::default();
        let mut map = ZhuMirrorMap::default();
        let mut logger = TrackLogger::default();
        map.add([[0.0, 2.0], [1.0, 2.0]], 0, &params);
        logger.log_zhu(&map, 0, 2);
        map.add([[0.8, 2.0], [1.5, 2.0]], 1, &params);
        logger.log_zhu(&map, 1, 2);
        let [first, second] = logger.states[..] else {
            panic!("{:?}", logger.states)
        };
        assert_eq!(
            (first.track, first.observations, first.confirmed),
            (0, 1, false)
        );
        assert_eq!(
            (second.track, second.observations, second.confirmed),
            (0, 2, true)
        );
        let xs = second.ends.map(|p| p[0]);
        assert!((xs[0].min(xs[1])).abs() < 1e-9 && (xs[0].max(xs[1]) - 1.5).abs() < 1e-9);
        // The line y = 2: its normal points up (alpha 90 deg), 2 m out.
        assert!(
            (second.line.rho.abs() - 2.0).abs() < 1e-9,
            "{:?}",
            second.line
        );
        let c = second.line.covariance;
        assert_eq!(c[(0, 1)], c[(1, 0)], "the fit's covariance, symmetric");
    }
}
