//! The maps' part of the run report: the grid, what each map holds, and,
//! when the world is known, each map against it.

use serde::Serialize;

use super::Params;
use super::grids::{AfterMethod, MapInputs, RecordingMaps, map_after};
use super::map_quality::{MapQuality, WorldMasks};
use crate::correct::CorrectionMode;
use crate::grid::{GridParams, Occupancy, OccupancyGrid};
use crate::record::Recording;

/// Cells of one map by belief.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CellCounts {
    /// Occupied cells.
    pub occupied: usize,
    /// Free cells.
    pub free: usize,
}

fn counts(grid: &OccupancyGrid, params: &GridParams) -> CellCounts {
    CellCounts {
        occupied: grid.count(Occupancy::Occupied, params),
        free: grid.count(Occupancy::Free, params),
    }
}

/// Before against after, against the world.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapsAgainstWorld {
    /// The raw laser map.
    pub before: MapQuality,
    /// The corrected laser map.
    pub after: MapQuality,
    /// Phantom cells left after, in percent of those before (issue target: <= 5).
    pub phantom_after_percent_of_before: f64,
    /// Cells near a true surface occupied before and not after.
    pub surface_cells_cleared: usize,
    /// The same in percent of the surface cells occupied before (issue target: <= 1).
    pub surface_cleared_percent: f64,
    /// The fused maps, where the recording has sonar.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fused_before: Option<MapQuality>,
    /// The fusion of the corrected map.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fused_after: Option<MapQuality>,
    /// The corrected laser map by each method (Zhu online; Yang & Wang
    /// offline, cut and reflected), the configured one included.
    pub methods: Vec<MethodQuality>,
}

/// One correction method's map against the world.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MethodQuality {
    /// `online` or `offline`.
    pub after_method: AfterMethod,
    /// `cut` or `reflect`.
    pub correction: CorrectionMode,
    /// Its corrected map.
    pub after: MapQuality,
    /// Phantom cells left, in percent of those before.
    pub phantom_after_percent_of_before: f64,
    /// True surface cells it wrongly cleared.
    pub surface_cells_cleared: usize,
    /// The same in percent of the surface cells occupied before.
    pub surface_cleared_percent: f64,
}

/// The methods every report compares.
pub const MAP_METHODS: [(AfterMethod, CorrectionMode); 3] = [
    (AfterMethod::Online, CorrectionMode::Cut),
    (AfterMethod::Offline, CorrectionMode::Cut),
    (AfterMethod::Offline, CorrectionMode::Reflect),
];

/// The maps of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MapsReport {
    /// Cell side, metres.
    pub resolution: f64,
    /// Map-frame corner of cell (0, 0).
    pub origin: [f64; 2],
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// How "after" was made: `online` or `offline`.
    pub after_method: AfterMethod,
    /// How beams through mirrors were corrected: `cut` or `reflect`.
    pub correction: CorrectionMode,
    /// Cells of the raw laser map.
    pub before: CellCounts,
    /// Cells of the corrected laser map.
    pub after: CellCounts,
    /// Whether a sonar map was built and fused.
    pub sonar: bool,
    /// Against the world, when the recording carries one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub against_world: Option<MapsAgainstWorld>,
}

/// Percent of `part` in `whole` (0 when `whole` is 0).
fn percent(part: usize, whole: usize) -> f64 {
    if whole == 0 {
        0.0
    } else {
        100.0 * part as f64 / whole as f64
    }
}

/// How far behind a mirror its phantom room can lie: the longest range the
/// laser reported (a phantom is never farther from the mirror than that).
fn reach(recording: &Recording) -> f64 {
    (0..recording.len())
        .map(|i| recording.scan(i).longest_return())
        .fold(0.0, f64::max)
}

/// The report of `maps`, built from `inputs`. With a world, every method's
/// corrected map is built too and measured beside the configured one.
pub fn maps_report(inputs: &MapInputs<'_>, maps: &RecordingMaps, params: &Params) -> MapsReport {
    let geometry = maps.before.geometry;
    maps_report_with(inputs, maps, params, reach(inputs.recording), &|variant| {
        map_after(geometry, maps.frames, variant)
    })
}

/// Whether `(method, mode)` of [`MAP_METHODS`] is how `inputs` make the corrected map.
pub fn is_configured_method(
    inputs: &MapInputs<'_>,
    (method, mode): (AfterMethod, CorrectionMode),
) -> bool {
    method == inputs.after && (method == AfterMethod::Online || mode == inputs.mode)
}

/// [`maps_report`] for a caller that read the scans itself: `reach` is the
/// longest range any return reported, and `other` gives the corrected map of
/// `maps.frames` frames by each [`MAP_METHODS`] variant of `inputs` that is not
/// the configured one (asked only when the recording has a world).
pub fn maps_report_with(
    inputs: &MapInputs<'_>,
    maps: &RecordingMaps,
    params: &Params,
    reach: f64,
    other: &dyn Fn(&MapInputs<'_>) -> OccupancyGrid,
) -> MapsReport {
    let recording = inputs.recording;
    let g = &params.grid;
    let geometry = maps.before.geometry;
    let against_world = recording.world.as_ref().map(|world| {
        let masks = WorldMasks::new(world, &geometry, recording, reach);
        let (before, after) = (
            masks.measure(&maps.before, g),
            masks.measure(&maps.after, g),
        );
        let cleared = masks.cleared_surface_cells(&maps.before, &maps.after, g);
        let methods = MAP_METHODS
            .iter()
            .map(|&(method, mode)| {
                let built;
                let corrected = if is_configured_method(inputs, (method, mode)) {
                    &maps.after
                } else {
                    let variant = MapInputs {
                        after: method,
                        mode,
                        ..*inputs
                    };
                    built = other(&variant);
                    &built
                };
                let q = masks.measure(corrected, g);
                let cleared = masks.cleared_surface_cells(&maps.before, corrected, g);
                MethodQuality {
                    after_method: method,
                    correction: mode,
                    phantom_after_percent_of_before: percent(q.phantom_cells, before.phantom_cells),
                    surface_cells_cleared: cleared,
                    surface_cleared_percent: percent(cleared, before.surface_cells_occupied),
                    after: q,
                }
            })
            .collect();
        MapsAgainstWorld {
            methods,
            phantom_after_percent_of_before: percent(after.phantom_cells, before.phantom_cells),
            surface_cells_cleared: cleared,
            surface_cleared_percent: percent(cleared, before.surface_cells_occupied),
            fused_before: maps.fused_before.as_ref().map(|m| masks.measure(m, g)),
            fused_after: maps.fused_after.as_ref().map(|m| masks.measure(m, g)),
            before,
            after,
        }
    });
    MapsReport {
        resolution: geometry.resolution,
        origin: geometry.origin,
        width: geometry.width,
        height: geometry.height,
        after_method: params.correction.after,
        correction: params.correction.mode,
        before: counts(&maps.before, g),
        after: counts(&maps.after, g),
        sonar: maps.sonar.is_some(),
        against_world,
    }
}
