//! The tracker's lines as they stood at the end of each frame (Yang & Wang
//! Sec. IV, Fig. 6: the EKF's estimate of a mirror settling, its endpoints
//! growing by the farthest pair, Eq. 12, and its covariance shrinking), so
//! the viewer can show the map as the run knew it at any frame, tentative
//! tracks too: why a mirror was not confirmed yet, or never. The run logs a
//! track only on the frames it changed, so the log is about as long as the
//! tracks' histories.

use std::collections::{HashMap, HashSet};

use super::{MirrorRun, RunMap};
use crate::geom::Point2;
use crate::track::{EkfMirrorMap, MapLine};

/// A tracked line as it stood at the end of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackState {
    /// The frame.
    pub frame: usize,
    /// The track's id.
    pub track: usize,
    /// Its line and covariance (map frame).
    pub line: MapLine,
    /// Its seen extent (map frame).
    pub ends: [Point2; 2],
    /// Its observations so far.
    pub observations: usize,
    /// Whether it had `min_observations` by then (a confirmed mirror or window).
    pub confirmed: bool,
}

/// Logs the tracks of a run frame by frame, each only when it changed.
#[derive(Debug, Clone, Default)]
pub(super) struct TrackLogger {
    /// The log, in frame order.
    pub states: Vec<TrackState>,
    /// Per track: its last entry in `states`.
    latest: HashMap<usize, usize>,
}

impl TrackLogger {
    /// Logs each track of `map` whose line, extent or observations changed
    /// in frame `frame` (or that is new), confirmed at `min_observations`.
    pub fn log(&mut self, map: &EkfMirrorMap, frame: usize, min_observations: usize) {
        for t in &map.tracks {
            let state = TrackState {
                frame,
                track: t.id,
                line: t.state,
                ends: t.ends,
                observations: t.observations(),
                confirmed: t.observations() >= min_observations,
            };
            let unchanged = self.latest.get(&t.id).is_some_and(|&k| {
                let s = &self.states[k];
                (s.line, s.ends, s.observations) == (state.line, state.ends, state.observations)
            });
            if !unchanged {
                self.latest.insert(t.id, self.states.len());
                self.states.push(state);
            }
        }
    }
}

/// The tracks of `run` as they stood at the end of frame `frame`, by id:
/// each live track's latest state by then, leaving out those dropped or
/// merged into another by then (empty for Zhu's map, which keeps no tracks).
/// The steps after the last frame (`end_of_run`) are not in it.
pub fn tracks_at(run: &MirrorRun, frame: usize) -> Vec<TrackState> {
    let RunMap::Tracks(map) = &run.map else {
        return Vec::new();
    };
    let gone: HashSet<usize> = map
        .dropped
        .iter()
        .filter(|(_, at, _)| *at <= frame)
        .map(|(t, _, _)| t.id)
        .collect();
    let until = run.track_states.partition_point(|s| s.frame <= frame);
    let mut seen = HashSet::new();
    let mut out: Vec<TrackState> = run.track_states[..until]
        .iter()
        .rev()
        .filter(|s| seen.insert(s.track) && !gone.contains(&s.track))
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
    use crate::track::{DropReason, MirrorTrack};
    use nalgebra::Matrix2;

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
        // Frame 4: track 1 is merged into track 0.
        let mut logger = TrackLogger::default();
        let mut map = EkfMirrorMap::default();
        map.tracks.push(on_x(0, 2.0));
        map.tracks.push(on_x(1, 3.0));
        logger.log(&map, 1, 3);
        logger.log(&map, 2, 3);
        assert_eq!(
            logger.states.len(),
            2,
            "unchanged tracks are not logged again"
        );
        map.tracks[0].ends[1] = [2.0, 0.8];
        logger.log(&map, 3, 3);
        let merged = map.tracks.remove(1);
        map.dropped.push((merged, 4, DropReason::Merged(0)));
        logger.log(&map, 4, 3);
        assert_eq!(logger.states.len(), 3);
        let mut run = run_mirrors(&Recording::default(), &Params::default());
        run.map = RunMap::Tracks(map);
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
}
