//! Occupancy grids of a whole recording, before and after the mirrors are
//! known: the raw laser map, Zhu et al.'s online correction (Sec. VII), Yang &
//! Wang's offline rebuild (Sec. V-A), the sonar map and Yang & Wang's fusion
//! (Sec. II, Eq. 1-2).

use serde::{Deserialize, Serialize};

use super::report::ReportMirror;
use crate::correct::{CorrectionMode, ON_MIRROR_M, for_each_leg, mirror_beams, ray_meets_segment};
use crate::geom::{Point2, Pose2};
use crate::grid::{GridGeometry, GridParams, OccupancyGrid, fuse, insert_sonar, line_cells};
use crate::record::Recording;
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
}

impl Default for CorrectionParams {
    fn default() -> Self {
        Self {
            after: AfterMethod::Offline,
            mode: CorrectionMode::Cut,
            kappa_l: 0.05,
            kappa_s: 0.95,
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
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut grow = |p: Point2| {
        if p[0].is_finite() && p[1].is_finite() {
            lo = [lo[0].min(p[0]), lo[1].min(p[1])];
            hi = [hi[0].max(p[0]), hi[1].max(p[1])];
        }
    };
    for (i, f) in recording.frames.iter().enumerate() {
        let Some(laser) = recording.laser_pose(i) else {
            continue;
        };
        grow([laser.x, laser.y]);
        for (_, p) in f.scan.returns() {
            grow(laser.transform_point(p));
        }
        if params.no_return_free_m > 0.0 {
            let r = params.no_return_free_m;
            grow([laser.x - r, laser.y - r]);
            grow([laser.x + r, laser.y + r]);
        }
    }
    GridGeometry::covering(
        lo,
        hi,
        params.resolution_m,
        params.margin_m,
        params.max_cells,
    )
}

/// The segments of `surfaces` in the laser frame of `laser`.
fn in_laser_frame(surfaces: &[[Point2; 2]], laser: &Pose2) -> Vec<[Point2; 2]> {
    let inv = laser.inverse();
    surfaces
        .iter()
        .map(|s| s.map(|p| inv.transform_point(p)))
        .collect()
}

/// Inserts frame `i`'s scan into `grid`, its beams corrected by `mirrors`
/// (map frame) in `mode`. Returns the cells updated.
fn insert_frame(
    grid: &mut OccupancyGrid,
    recording: &Recording,
    i: usize,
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
        &recording.frames[i].scan,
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
    for &[a, b] in surfaces {
        let (ca, cb) = (grid.geometry.cell_of(a), grid.geometry.cell_of(b));
        line_cells(ca, cb, |c| grid.set(c, params.max_log_odds));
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
        insert_frame(&mut grid, recording, i, &[], CorrectionMode::Cut, params);
    }
    grid
}

/// Yang & Wang Sec. V-A: every frame of `0..frames` corrected by every
/// confirmed mirror (`mode`: cut or reflected back), then the mirrors' and
/// windows' cells occupied: a robot must not drive into them.
pub fn map_after_offline(
    recording: &Recording,
    geometry: GridGeometry,
    frames: usize,
    mirrors: &[ReportMirror],
    windows: &[ReportMirror],
    mode: CorrectionMode,
    params: &GridParams,
) -> OccupancyGrid {
    let segments: Vec<[Point2; 2]> = mirrors.iter().map(|m| [m.start, m.end]).collect();
    let mut grid = OccupancyGrid::new(geometry);
    for i in 0..frames.min(recording.len()) {
        insert_frame(&mut grid, recording, i, &segments, mode, params);
    }
    mark_surfaces(&mut grid, &segments, params);
    let panes: Vec<[Point2; 2]> = windows.iter().map(|m| [m.start, m.end]).collect();
    mark_surfaces(&mut grid, &panes, params);
    grid
}

/// Zhu et al. Sec. VII, online, over frames `0..frames`: each frame is
/// inserted cut by the mirrors confirmed so far. When a mirror is confirmed
/// (at its `confirmed_frame`), what the earlier frames saw through it is
/// undone: along every earlier beam that crossed it and returned beyond it,
/// the cells from just past the mirror to the phantom end (the phantom
/// obstacle and the free cells the Bresenham line gave it) become unknown.
/// Its cells, and the windows' once confirmed, become occupied.
pub fn map_after_online(
    recording: &Recording,
    geometry: GridGeometry,
    frames: usize,
    mirrors: &[ReportMirror],
    windows: &[ReportMirror],
    params: &GridParams,
) -> OccupancyGrid {
    let mut maps = IncrementalMaps::new(recording, geometry, mirrors, windows, params);
    maps.advance_to(frames);
    maps.after
}

/// The raw and the online-corrected map, grown frame by frame: the maps as
/// they stood at any frame (the GUI steps through them, `run --out` latches
/// them at intervals). The corrected one is Zhu Sec. VII's, see
/// [`map_after_online`].
#[derive(Debug, Clone)]
pub struct IncrementalMaps<'a> {
    recording: &'a Recording,
    mirrors: &'a [ReportMirror],
    windows: &'a [ReportMirror],
    params: &'a GridParams,
    /// Frames inserted so far: `0..frames`.
    pub frames: usize,
    /// The raw laser map so far.
    pub before: OccupancyGrid,
    /// The online-corrected map so far.
    pub after: OccupancyGrid,
    active: Vec<[Point2; 2]>,
}

impl<'a> IncrementalMaps<'a> {
    /// Nothing inserted yet.
    pub fn new(
        recording: &'a Recording,
        geometry: GridGeometry,
        mirrors: &'a [ReportMirror],
        windows: &'a [ReportMirror],
        params: &'a GridParams,
    ) -> Self {
        IncrementalMaps {
            recording,
            mirrors,
            windows,
            params,
            frames: 0,
            before: OccupancyGrid::new(geometry),
            after: OccupancyGrid::new(geometry),
            active: Vec::new(),
        }
    }

    /// Inserts frames up to (not including) `frames` (no-op when already past it).
    pub fn advance_to(&mut self, frames: usize) {
        let (rec, params) = (self.recording, self.params);
        while self.frames < frames.min(rec.len()) {
            let i = self.frames;
            insert_frame(&mut self.before, rec, i, &[], CorrectionMode::Cut, params);
            for m in self.mirrors.iter().filter(|m| m.confirmed_frame == i) {
                let segment = [m.start, m.end];
                forget_phantoms(&mut self.after, rec, i, segment);
                self.active.push(segment);
            }
            insert_frame(
                &mut self.after,
                rec,
                i,
                &self.active,
                CorrectionMode::Cut,
                params,
            );
            mark_surfaces(&mut self.after, &self.active, params);
            let panes: Vec<[Point2; 2]> = self
                .windows
                .iter()
                .filter(|w| w.confirmed_frame <= i)
                .map(|w| [w.start, w.end])
                .collect();
            mark_surfaces(&mut self.after, &panes, params);
            self.frames += 1;
        }
    }
}

/// Sets to unknown the cells past `mirror` (map frame) along every beam of
/// frames `0..upto` that crossed it and returned beyond it.
fn forget_phantoms(
    grid: &mut OccupancyGrid,
    recording: &Recording,
    upto: usize,
    mirror: [Point2; 2],
) {
    for i in 0..upto {
        let Some(laser) = recording.laser_pose(i) else {
            continue;
        };
        let scan = &recording.frames[i].scan;
        let [a, b] = in_laser_frame(&[mirror], &laser)[0];
        let dirs = scan.directions();
        for k in mirror_beams(scan, a, b) {
            let Some(t) = ray_meets_segment([0.0, 0.0], dirs[k], a, b) else {
                continue;
            };
            if !scan.is_return(k) || (scan.ranges[k] as f64) <= t + ON_MIRROR_M {
                continue;
            }
            let d = dirs[k];
            let r = scan.ranges[k] as f64;
            // From one cell past the crossing, so the mirror's own cell stays.
            let past = t + grid.geometry.resolution;
            if past >= r {
                continue;
            }
            let from = grid
                .geometry
                .cell_of(laser.transform_point([d[0] * past, d[1] * past]));
            let to = grid
                .geometry
                .cell_of(laser.transform_point([d[0] * r, d[1] * r]));
            line_cells(from, to, |c| grid.set(c, 0.0));
        }
    }
}

/// The sonar map of frames `0..frames` (Yang & Wang's M^s): every valid
/// reading (within its min and max range) of a sonar whose mount is known.
/// `None` when the recording has no sonar.
pub fn map_sonar(
    recording: &Recording,
    geometry: GridGeometry,
    frames: usize,
    params: &GridParams,
) -> Option<OccupancyGrid> {
    if recording.sonar_mounts.is_empty() || recording.frames.iter().all(|f| f.sonar.is_empty()) {
        return None;
    }
    let mut grid = OccupancyGrid::new(geometry);
    for f in recording.frames.iter().take(frames) {
        let Some(robot) = f.pose else { continue };
        for reading in &f.sonar {
            let Some(mount) = recording
                .sonar_mounts
                .iter()
                .find(|m| m.frame_id == reading.frame_id)
            else {
                continue;
            };
            if !(reading.range >= reading.min_range && reading.range < reading.max_range) {
                continue;
            }
            let sonar = robot.compose(&mount.pose);
            insert_sonar(
                &mut grid,
                &sonar,
                reading.range as f64,
                reading.field_of_view as f64,
                params,
            );
        }
    }
    Some(grid)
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

/// Builds every map of frames `0..frames` with the confirmed `mirrors` and
/// `windows` (a run report's), by `params.correction`.
pub fn recording_maps(
    recording: &Recording,
    geometry: GridGeometry,
    frames: usize,
    mirrors: &[ReportMirror],
    windows: &[ReportMirror],
    params: &super::Params,
) -> RecordingMaps {
    let g = &params.grid;
    let before = map_before(recording, geometry, frames, g);
    let after = match params.correction.after {
        AfterMethod::Online => map_after_online(recording, geometry, frames, mirrors, windows, g),
        AfterMethod::Offline => map_after_offline(
            recording,
            geometry,
            frames,
            mirrors,
            windows,
            params.correction.mode,
            g,
        ),
    };
    let sonar = map_sonar(recording, geometry, frames, g);
    let (kl, ks) = (params.correction.kappa_l, params.correction.kappa_s);
    let fused_before = sonar.as_ref().map(|s| fuse(&before, s, kl, ks));
    let fused_after = sonar.as_ref().map(|s| fuse(&after, s, kl, ks));
    RecordingMaps {
        frames: frames.min(recording.len()),
        before,
        after,
        sonar,
        fused_before,
        fused_after,
    }
}
