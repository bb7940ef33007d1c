//! The occupancy maps in the viewer: which map the view shows (before or
//! after correction, or their difference; laser, sonar or fused), side by
//! side or not, and the maps as they stood at the current frame, grown
//! frame by frame as the user steps or plays (checkpoints make stepping back cheap).

use std::sync::Arc;

use super::params_panel::RecordingRun;
use crate::grid::{OccupancyGrid, fuse};
use crate::pipeline::{IncrementalMaps, MapInputs, Params, recording_geometry};
use crate::record::Recording;
use crate::view::{GridImage, difference_image, occupancy_image};

/// Frames between the checkpoints kept of the growing maps.
const CHECKPOINT_FRAMES: usize = 100;

/// Which map the view shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapShown {
    /// No map.
    Off,
    /// The raw map.
    Before,
    /// The corrected map.
    After,
    /// What the correction cleared (red) and added (green).
    Difference,
}

/// Which sensor's map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapSource {
    /// The laser map.
    Laser,
    /// The sonar map (recordings with sonar).
    Sonar,
    /// Yang & Wang's fusion of both (Eq. 1-2).
    Fused,
}

/// The maps of one run, grown to some frame.
struct Grown {
    /// The recording they were grown over. Held, not remembered by address:
    /// a recording opened after this one was dropped could be given its
    /// address.
    recording: Arc<Recording>,
    /// The run they were built with, `None` before any run (held likewise).
    run: Option<Arc<RecordingRun>>,
    /// Which maps these are, counted over the program's life: the painters
    /// cache a texture by the image's key, so no two maps may share one.
    generation: u64,
    maps: IncrementalMaps,
    checkpoints: Vec<IncrementalMaps>,
}

/// The panel's state.
pub struct MapsPanel {
    /// Which map the view shows.
    pub shown: MapShown,
    /// From which sensor.
    pub source: MapSource,
    /// Before and after in two views with one camera.
    pub side_by_side: bool,
    grown: Option<Grown>,
}

/// Maps built so far, by every panel (see [`Grown::generation`]).
static BUILT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

impl Default for MapsPanel {
    fn default() -> Self {
        Self {
            shown: MapShown::Off,
            source: MapSource::Laser,
            side_by_side: false,
            grown: None,
        }
    }
}

impl MapsPanel {
    /// The controls; true when something changed. While `comparing` (A | B
    /// already shows two views) "side by side" cannot be switched on.
    pub fn ui(&mut self, ui: &mut egui::Ui, has_sonar: bool, comparing: bool) -> bool {
        let mut changed = false;
        ui.horizontal_wrapped(|ui| {
            ui.label("map");
            for (v, name, tip) in [
                (MapShown::Off, "off", "no occupancy map"),
                (MapShown::Before, "before", "the map from the raw scans"),
                (
                    MapShown::After,
                    "after",
                    "the map after correction (parameters: correction)",
                ),
                (
                    MapShown::Difference,
                    "difference",
                    "red: cells the correction cleared; green: cells it added",
                ),
            ] {
                changed |= ui
                    .radio_value(&mut self.shown, v, name)
                    .on_hover_text(tip)
                    .changed();
            }
        });
        ui.horizontal(|ui| {
            ui.label("from");
            changed |= ui.radio_value(&mut self.source, MapSource::Laser, "laser").changed();
            ui.add_enabled_ui(has_sonar, |ui| {
                changed |= ui
                    .radio_value(&mut self.source, MapSource::Sonar, "sonar")
                    .on_disabled_hover_text("the recording has no sonar")
                    .changed();
                changed |= ui
                    .radio_value(&mut self.source, MapSource::Fused, "laser + sonar")
                    .on_hover_text("Yang & Wang Eq. 1-2: the sonar where the laser sees through (kappa_l, kappa_s)")
                    .changed();
            });
        });
        ui.add_enabled_ui(!comparing, |ui| {
            changed |= ui
                .checkbox(&mut self.side_by_side, "before | after side by side")
                .on_hover_text("two views with one camera and one time cursor")
                .on_disabled_hover_text(
                    "the A | B comparison shows two views: switch it off to see before | after",
                )
                .changed();
        });
        changed
    }

    /// Grows (or rebuilds) the maps of `run` (none yet: no mirrors) over
    /// `recording` to include frame `frame`.
    fn grow(
        &mut self,
        recording: &Arc<Recording>,
        run: Option<&Arc<RecordingRun>>,
        params: &Params,
        frame: usize,
    ) -> Option<&Grown> {
        let (mirrors, windows, params) = match run {
            Some(r) => (&r.report.mirrors[..], &r.report.windows[..], &r.params),
            None => (&[][..], &[][..], params),
        };
        let inputs = MapInputs::new(recording, mirrors, windows, params);
        let same = |g: &Grown| {
            Arc::ptr_eq(&g.recording, recording)
                && match (&g.run, run) {
                    (Some(a), Some(b)) => Arc::ptr_eq(a, b),
                    (None, None) => true,
                    _ => false,
                }
        };
        if !self.grown.as_ref().is_some_and(same) {
            let geometry = recording_geometry(recording, &params.grid)?;
            let maps = IncrementalMaps::new(geometry, &inputs);
            self.grown = Some(Grown {
                recording: recording.clone(),
                run: run.cloned(),
                generation: BUILT.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
                checkpoints: vec![maps.clone()],
                maps,
            });
        }
        let g = self.grown.as_mut()?;
        let want = (frame + 1).min(recording.len());
        if want < g.maps.frames {
            // Back from the nearest checkpoint at or before the frame.
            let k = (want / CHECKPOINT_FRAMES).min(g.checkpoints.len() - 1);
            g.maps = g.checkpoints[k].clone();
        }
        while g.maps.frames < want {
            let next = ((g.maps.frames / CHECKPOINT_FRAMES) + 1) * CHECKPOINT_FRAMES;
            g.maps.advance_to(&inputs, next.min(want));
            if g.maps.frames.is_multiple_of(CHECKPOINT_FRAMES)
                && g.maps.frames / CHECKPOINT_FRAMES == g.checkpoints.len()
            {
                g.checkpoints.push(g.maps.clone());
            }
        }
        Some(g)
    }

    /// The image of `shown` at `frame` (the maps as they stood after it).
    pub fn image(
        &mut self,
        recording: &Arc<Recording>,
        run: Option<&Arc<RecordingRun>>,
        params: &Params,
        frame: usize,
        shown: MapShown,
    ) -> Option<GridImage> {
        if shown == MapShown::Off {
            return None;
        }
        let source = self.source;
        let grid_params = run.map_or(&params.grid, |r| &r.params.grid).clone();
        let (kl, ks) = run.map_or(
            (params.correction.kappa_l, params.correction.kappa_s),
            |r| (r.params.correction.kappa_l, r.params.correction.kappa_s),
        );
        let g = self.grow(recording, run, params, frame)?;
        let pick = |laser: &OccupancyGrid| -> Option<OccupancyGrid> {
            match (source, &g.maps.sonar) {
                (MapSource::Laser, _) => Some(laser.clone()),
                (MapSource::Sonar, Some(s)) => Some(s.clone()),
                (MapSource::Fused, Some(s)) => Some(fuse(laser, s, kl, ks)),
                (_, None) => Some(laser.clone()),
            }
        };
        let key = {
            use std::hash::{Hash, Hasher};
            let mut h = std::collections::hash_map::DefaultHasher::new();
            (g.generation, g.maps.frames, shown as u8, source as u8).hash(&mut h);
            h.finish()
        };
        let (before, after) = (pick(&g.maps.before)?, pick(&g.maps.after)?);
        Some(match shown {
            MapShown::Before => occupancy_image(&before, &grid_params, key),
            MapShown::After => occupancy_image(&after, &grid_params, key),
            MapShown::Difference => difference_image(&before, &after, &grid_params, key),
            MapShown::Off => return None,
        })
    }
}
