//! Occupancy grids of a whole recording, before and after the mirrors are
//! known: the raw laser map, Zhu et al.'s online correction (Sec. VII), Yang &
//! Wang's offline rebuild (Sec. V-A), the sonar map and Yang & Wang's fusion
//! (Sec. II, Eq. 1-2).

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use super::report::ReportMirror;
use crate::correct::{CorrectionMode, for_each_leg, through_mirrors};
use crate::geom::{Point2, Pose2};
use crate::grid::{GridGeometry, GridParams, OccupancyGrid, fuse, insert_sonar};
use crate::record::{Recording, Scan};
use crate::validate::require;

/// How the "after" map is made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AfterMethod {
    /// Zhu et al. Sec. VII, online: the map is built frame by frame; when a
    /// mirror is confirmed its phantom cells become unknown and later scans are cut.
    Online,
    /// Yang & Wang Sec. V-A, offline: the whole map rebuilt from scans
    /// corrected with the confirmed mirrors (by `mode`).
    #[default]
    Offline,
}

/// Scan correction and mapping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CorrectionParams {
    /// How the "after" map is made (`online` or `offline`).
    pub after: AfterMethod,
    /// How the offline rebuild and `/scan_corrected`'s points treat a beam
    /// through a mirror (`cut` or `reflect`); the online method always cuts (Zhu Sec. VI).
    pub mode: CorrectionMode,
    /// Yang & Wang Eq. 1: a cell is a potential obstacle when the laser map's
    /// probability is below this (paper: kappa_l = 0.05)...
    pub kappa_l: f64,
    /// ...and the sonar map's above this (paper: kappa_s = 0.95, Eq. 1).
    pub kappa_s: f64,
    /// End the corrected scan's beams through a confirmed window at the pane
    /// (`/scan_corrected`, the `scan_corrected` layer), as the corrected map
    /// holds it, for a localizer matching scans against that map; off (the
    /// default, neither paper cuts there): they keep the room seen through
    /// the glass. The maps are never cut at windows.
    pub cut_at_windows: bool,
}

impl Default for CorrectionParams {
    fn default() -> Self {
        Self {
            after: AfterMethod::Offline,
            mode: CorrectionMode::Cut,
            kappa_l: 0.05,
            kappa_s: 0.95,
            cut_at_windows: false,
        }
    }
}

impl CorrectionParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), String> {
        let check = |ok: bool, what: &str| require(ok, "correction", what);
        check(
            self.kappa_l > 0.0 && self.kappa_l < 0.5,
            "kappa_l must be in (0, 0.5)",
        )?;
        check(
            self.kappa_s > 0.5 && self.kappa_s < 1.0,
            "kappa_s must be in (0.5, 1)",
        )
    }
}

/// The grid covering every laser pose and every return of `recording`, or
/// `None` when there is nothing to cover or it would exceed `params.max_cells`.
pub fn recording_geometry(recording: &Recording, params: &GridParams) -> Option<GridGeometry> {
    let mut bounds = GridBounds::default();
    for i in 0..recording.len() {
        bounds.add(recording.laser_pose(i), &recording.scan(i), params);
    }
    bounds.geometry(params)
}

/// What [`recording_geometry`] covers, gathered a frame at a time, and the
/// longest range reported (what [`super::maps_report`] needs of the scans).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridBounds {
    lo: Point2,
    hi: Point2,
    /// The longest range any return reported, metres.
    pub longest_range_m: f64,
}

impl Default for GridBounds {
    fn default() -> Self {
        GridBounds {
            lo: [f64::INFINITY; 2],
            hi: [f64::NEG_INFINITY; 2],
            longest_range_m: 0.0,
        }
    }
}

impl GridBounds {
    fn grow(&mut self, p: Point2) {
        if p[0].is_finite() && p[1].is_finite() {
            self.lo = [self.lo[0].min(p[0]), self.lo[1].min(p[1])];
            self.hi = [self.hi[0].max(p[0]), self.hi[1].max(p[1])];
        }
    }

    /// Adds a frame: the laser's pose (`None`: the frame is not placed) and its sweep.
    pub fn add(&mut self, laser: Option<Pose2>, scan: &Scan, params: &GridParams) {
        self.longest_range_m = self.longest_range_m.max(scan.longest_return());
        let Some(laser) = laser else {
            return;
        };
        self.grow([laser.x, laser.y]);
        for (_, p) in params.within_reach(scan).returns() {
            self.grow(laser.transform_point(p));
        }
        if params.no_return_free_m > 0.0 {
            let r = params.no_return_free_m;
            self.grow([laser.x - r, laser.y - r]);
            self.grow([laser.x + r, laser.y + r]);
        }
    }

    /// The grid covering what was added (see [`recording_geometry`]).
    pub fn geometry(&self, params: &GridParams) -> Option<GridGeometry> {
        GridGeometry::covering(
            self.lo,
            self.hi,
            params.resolution_m,
            params.margin_m,
            params.max_cells,
        )
    }
}

/// The segments of `surfaces` in the laser frame of `laser`.
fn in_laser_frame(surfaces: &[[Point2; 2]], laser: &Pose2) -> Vec<[Point2; 2]> {
    let inv = laser.inverse();
    surfaces
        .iter()
        .map(|s| s.map(|p| inv.transform_point(p)))
        .collect()
}

/// Inserts frame `i`'s scan (`scan`) into `grid`, its beams corrected by
/// `mirrors` (map frame) in `mode`. Returns the cells updated.
fn insert_frame(
    grid: &mut OccupancyGrid,
    (recording, i, scan): (&Recording, usize, &Scan),
    mirrors: &[[Point2; 2]],
    mode: CorrectionMode,
    params: &GridParams,
) -> usize {
    let Some(laser) = recording.laser_pose(i) else {
        return 0;
    };
    let local = in_laser_frame(mirrors, &laser);
    let mut cells = 0;
    for_each_leg(
        &params.within_reach(scan),
        &local,
        mode,
        params.no_return_free_m,
        |from, to, hit| {
            cells += grid.insert_beam(
                laser.transform_point(from),
                laser.transform_point(to),
                hit,
                params,
            );
        },
    );
    cells
}

/// Marks the cells of each segment (map frame) occupied (the upper clamp).
pub fn mark_surfaces(grid: &mut OccupancyGrid, surfaces: &[[Point2; 2]], params: &GridParams) {
    let geometry = grid.geometry;
    for &[a, b] in surfaces {
        geometry.line_cells(a, b, |c| grid.set(c, params.max_log_odds));
    }
}

/// What the maps of a recording are built from.
#[derive(Debug, Clone, Copy)]
pub struct MapInputs<'a> {
    /// The recording.
    pub recording: &'a Recording,
    /// Its confirmed mirrors (a run report's).
    pub mirrors: &'a [ReportMirror],
    /// Its confirmed windows.
    pub windows: &'a [ReportMirror],
    /// Grid parameters.
    pub grid: &'a GridParams,
    /// How "after" is made.
    pub after: AfterMethod,
    /// How the offline method corrects a beam through a mirror (online always cuts).
    pub mode: CorrectionMode,
}

/// The maps as they stood after some frames, grown frame by frame (the GUI
/// steps through them, `run --out` latches them at intervals): the raw laser
/// map, the corrected one and, when the recording has sonar, the sonar map.
///
/// The corrected map by [`AfterMethod::Offline`] (Yang & Wang Sec. V-A) is
/// every frame corrected by every confirmed mirror (`mode`: cut, or the
/// phantoms reflected back); by [`AfterMethod::Online`] (Zhu et al. Sec.
/// VII) each frame is cut by the mirrors confirmed so far, and when a mirror
/// is confirmed (at its `confirmed_frame`) what the earlier frames saw
/// through it is undone: along every earlier beam that crossed it and
/// returned beyond it, the cells from just past the mirror to the phantom end
/// (the phantom obstacle and the free cells the Bresenham line gave it)
/// become unknown. Either way the mirrors' cells, and the windows' once
/// confirmed, are occupied: a robot must not drive into them.
#[derive(Debug, Clone, PartialEq)]
pub struct IncrementalMaps {
    /// Frames inserted so far: `0..frames`.
    pub frames: usize,
    /// The raw laser map so far.
    pub before: OccupancyGrid,
    /// The corrected map so far.
    pub after: OccupancyGrid,
    /// The sonar map so far (recordings with sonar).
    pub sonar: Option<OccupancyGrid>,
    active: Vec<[Point2; 2]>,
    /// The online method's mirrors not yet confirmed, each with the cells the
    /// frames so far saw through it (what its confirmation sets to unknown):
    /// gathered as the frames go in, so no frame is looked at twice.
    pending: Vec<PendingMirror>,
}

/// A mirror the online method will confirm at `frame`, and the cells past it
/// along the beams of the frames inserted so far that crossed it and returned
/// beyond it (one bit per cell of the grid).
#[derive(Debug, Clone, PartialEq)]
struct PendingMirror {
    frame: usize,
    segment: [Point2; 2],
    seen_through: Vec<u64>,
}

impl<'a> MapInputs<'a> {
    /// The inputs `params` (grid and correction) give for `recording` and its
    /// confirmed `mirrors` and `windows`.
    pub fn new(
        recording: &'a Recording,
        mirrors: &'a [ReportMirror],
        windows: &'a [ReportMirror],
        params: &'a super::Params,
    ) -> Self {
        MapInputs {
            recording,
            mirrors,
            windows,
            grid: &params.grid,
            after: params.correction.after,
            mode: params.correction.mode,
        }
    }
}

impl IncrementalMaps {
    /// Nothing inserted yet; a sonar map when `inputs`' recording has sonar.
    pub fn new(geometry: GridGeometry, inputs: &MapInputs<'_>) -> Self {
        let rec = inputs.recording;
        let has_sonar =
            !rec.sonar_mounts.is_empty() && rec.frames.iter().any(|f| !f.sonar.is_empty());
        let (active, pending) = match inputs.after {
            AfterMethod::Offline => (
                inputs.mirrors.iter().map(|m| [m.start, m.end]).collect(),
                Vec::new(),
            ),
            AfterMethod::Online => (
                Vec::new(),
                inputs
                    .mirrors
                    .iter()
                    .map(|m| PendingMirror {
                        frame: m.confirmed_frame,
                        segment: [m.start, m.end],
                        seen_through: vec![0; geometry.len().div_ceil(64)],
                    })
                    .collect(),
            ),
        };
        IncrementalMaps {
            frames: 0,
            before: OccupancyGrid::new(geometry),
            after: OccupancyGrid::new(geometry),
            sonar: has_sonar.then(|| OccupancyGrid::new(geometry)),
            active,
            pending,
        }
    }

    /// Inserts frames up to (not including) `frames` (no-op when already past it).
    pub fn advance_to(&mut self, inputs: &MapInputs<'_>, frames: usize) {
        let rec = inputs.recording;
        let end = frames.min(rec.len());
        let held: Vec<(usize, Cow<'_, Scan>)> = (self.frames.min(end)..end)
            .map(|i| (i, rec.scan(i)))
            .collect();
        let scans: Vec<(usize, &Scan)> = held.iter().map(|(i, s)| (*i, s.as_ref())).collect();
        self.advance_with(inputs, &scans);
    }

    /// Inserts the next frames, each with its scan (`scans`: frames
    /// `self.frames, self.frames + 1, ...` of `inputs`' recording, which need
    /// not hold the scans itself). Frames out of turn are left out.
    pub fn advance_with(&mut self, inputs: &MapInputs<'_>, scans: &[(usize, &Scan)]) {
        let (rec, params) = (inputs.recording, inputs.grid);
        let start = self.frames;
        let turn = scans
            .iter()
            .enumerate()
            .take_while(|(k, (i, _))| *i == start + k && *i < rec.len())
            .count();
        let scans = &scans[..turn];
        if !scans.is_empty() {
            // The three maps are independent: built side by side on the cores.
            let IncrementalMaps {
                before,
                after,
                sonar,
                active,
                pending,
                ..
            } = self;
            let raw = || {
                for &(i, scan) in scans {
                    insert_frame(before, (rec, i, scan), &[], CorrectionMode::Cut, params);
                }
            };
            let corrected = || {
                for &(i, scan) in scans {
                    let mode = match inputs.after {
                        AfterMethod::Offline => inputs.mode,
                        AfterMethod::Online => {
                            confirm_pending(after, pending, active, i);
                            let scan = params.within_reach(scan);
                            remember_seen_through(after.geometry, pending, (rec, i, &scan));
                            CorrectionMode::Cut
                        }
                    };
                    insert_frame(after, (rec, i, scan), active, mode, params);
                }
            };
            let sound = || {
                if let Some(sonar) = sonar {
                    for &(i, _) in scans {
                        insert_sonar_frame(sonar, rec, i, params);
                    }
                }
            };
            rayon::join(raw, || rayon::join(corrected, sound));
            self.frames = start + scans.len();
        }
        // The surfaces on top, re-marked after every insertion (beams may have cleared them).
        mark_surfaces(&mut self.after, &self.active, params);
        let last = self.frames.checked_sub(1);
        let panes: Vec<[Point2; 2]> = inputs
            .windows
            .iter()
            .filter(|w| {
                inputs.after == AfterMethod::Offline || last.is_some_and(|l| w.confirmed_frame <= l)
            })
            .map(|w| [w.start, w.end])
            .collect();
        mark_surfaces(&mut self.after, &panes, params);
    }
}

/// The online method at frame `i`: each mirror confirmed there undoes what
/// the earlier frames saw through it (its remembered cells become unknown)
/// and cuts the scans from then on.
fn confirm_pending(
    grid: &mut OccupancyGrid,
    pending: &mut Vec<PendingMirror>,
    active: &mut Vec<[Point2; 2]>,
    i: usize,
) {
    let mut k = 0;
    while k < pending.len() {
        if pending[k].frame != i {
            k += 1;
            continue;
        }
        let m = pending.remove(k);
        for (word, bits) in m.seen_through.iter().enumerate() {
            let mut bits = *bits;
            while bits != 0 {
                let cell = word * 64 + bits.trailing_zeros() as usize;
                grid.set(grid.geometry.cell_at(cell), 0.0);
                bits &= bits - 1;
            }
        }
        active.push(m.segment);
    }
}

/// Adds to each pending mirror the cells past it along the beams of frame
/// `i` (with its `scan`, read within the map's reach as every insertion
/// reads it: a phantom end 1e30 m out would walk that far) that crossed it
/// and returned beyond it, from one cell past the crossing (so the mirror's
/// own cell stays) to the phantom end.
fn remember_seen_through(
    geometry: GridGeometry,
    pending: &mut [PendingMirror],
    (recording, i, scan): (&Recording, usize, &Scan),
) {
    let Some(laser) = recording.laser_pose(i) else {
        return;
    };
    if pending.is_empty() {
        return;
    }
    let dirs = scan.directions();
    for m in pending.iter_mut() {
        let through = through_mirrors(scan, &in_laser_frame(&[m.segment], &laser));
        for (k, c) in through.into_iter().enumerate() {
            // A beam that returned nothing left nothing to forget.
            let (Some((t, _)), true) = (c, scan.is_return(k)) else {
                continue;
            };
            let d = dirs[k];
            let r = scan.ranges[k] as f64;
            let past = t + geometry.resolution;
            if past >= r {
                continue;
            }
            let from = laser.transform_point([d[0] * past, d[1] * past]);
            let to = laser.transform_point([d[0] * r, d[1] * r]);
            geometry.line_cells(from, to, |c| {
                if let Some(n) = geometry.index(c) {
                    m.seen_through[n / 64] |= 1 << (n % 64);
                }
            });
        }
    }
}

/// Inserts frame `i`'s valid sonar readings (within their min and max range,
/// from a sonar whose mount is known) into `grid`.
fn insert_sonar_frame(
    grid: &mut OccupancyGrid,
    recording: &Recording,
    i: usize,
    params: &GridParams,
) {
    for (sonar, reading) in recording.sonar_readings(i) {
        insert_sonar(
            grid,
            &sonar,
            reading.range as f64,
            reading.field_of_view as f64,
            params,
        );
    }
}

/// The raw laser map: frames `0..frames` as recorded.
pub fn map_before(
    recording: &Recording,
    geometry: GridGeometry,
    frames: usize,
    params: &GridParams,
) -> OccupancyGrid {
    let mut grid = OccupancyGrid::new(geometry);
    for i in 0..frames.min(recording.len()) {
        let scan = recording.scan(i);
        insert_frame(
            &mut grid,
            (recording, i, &scan),
            &[],
            CorrectionMode::Cut,
            params,
        );
    }
    grid
}

/// The corrected map of frames `0..frames` by `inputs.after` (see [`IncrementalMaps`]).
pub fn map_after(geometry: GridGeometry, frames: usize, inputs: &MapInputs<'_>) -> OccupancyGrid {
    let mut maps = IncrementalMaps::new(geometry, inputs);
    maps.sonar = None;
    maps.advance_to(inputs, frames);
    maps.after
}

/// Every map of a recording at one frame: the laser maps before and after
/// correction, and where there is sonar, the sonar map and both fusions.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingMaps {
    /// Frames `0..frames` went in.
    pub frames: usize,
    /// The raw laser map.
    pub before: OccupancyGrid,
    /// The corrected laser map (`params.correction.after`).
    pub after: OccupancyGrid,
    /// The sonar map.
    pub sonar: Option<OccupancyGrid>,
    /// Yang & Wang's fusion of the raw laser map with the sonar map.
    pub fused_before: Option<OccupancyGrid>,
    /// The fusion of the corrected map with the sonar map.
    pub fused_after: Option<OccupancyGrid>,
}

/// Builds every map of frames `0..frames` (see [`IncrementalMaps`]) and,
/// where there is sonar, both fusions (Yang & Wang Eq. 1-2 with
/// `params.correction`'s kappas).
pub fn recording_maps(
    geometry: GridGeometry,
    frames: usize,
    inputs: &MapInputs<'_>,
    kappas: (f64, f64),
) -> RecordingMaps {
    let mut maps = IncrementalMaps::new(geometry, inputs);
    maps.advance_to(inputs, frames);
    RecordingMaps::from_incremental(maps, kappas)
}

impl RecordingMaps {
    /// The maps of `maps` with the fusions (`kappas`: kappa_l, kappa_s).
    pub fn from_incremental(maps: IncrementalMaps, kappas: (f64, f64)) -> Self {
        let (kl, ks) = kappas;
        let fused_before = maps.sonar.as_ref().map(|s| fuse(&maps.before, s, kl, ks));
        let fused_after = maps.sonar.as_ref().map(|s| fuse(&maps.after, s, kl, ks));
        RecordingMaps {
            frames: maps.frames,
            before: maps.before,
            after: maps.after,
            sonar: maps.sonar,
            fused_before,
            fused_after,
        }
    }
}
