//! `mirrorscope snapshot`: the GUI's main view of one frame rendered without a
//! window, through the very code the window uses (`Viewer::main_view`, painted
//! by egui and rasterised by wgpu; the GL backend unless `WGPU_BACKEND` says
//! otherwise, so images are byte-stable on one machine), and images compared
//! pixel by pixel for golden-image tests.

use std::sync::Arc;

use egui_kittest::Harness;
use image::RgbaImage;
use serde_json::json;

use crate::app::{MapShown, Viewer, headless_wgpu_setup};
use crate::pipeline::{Params, Pipeline};
use crate::record::Recording;
use crate::view::{Camera, LayerKind, LayerSet};

/// What to render.
#[derive(Debug, Clone)]
pub struct SnapshotRequest {
    /// The frame (ignored by [`Renderer`], which takes one per call).
    pub frame: usize,
    /// Image size, pixels.
    pub size: [u32; 2],
    /// The layers shown (`None`: the GUI's defaults).
    pub layers: Option<Vec<LayerKind>>,
    /// The parameters (detector, thresholds, maps).
    pub params: Params,
    /// The occupancy map under the view.
    pub map: MapShown,
    /// Where the view looks.
    pub view: ViewChoice,
    /// The raw and the corrected map side by side, one camera, as the GUI's
    /// "before | after side by side" shows them (`map` is then not used).
    pub side_by_side: bool,
    /// B's parameters: A (`params`) and B side by side with one camera, each
    /// with its own run, as the GUI's "compare with B" shows them (`side_by_side`
    /// must then be off: both show two maps).
    pub params_b: Option<Params>,
    /// With a camera or a region: each frame's view moved by as far as the
    /// robot moved from `frame` (the first of a series), as the GUI's "follow
    /// robot" does.
    pub follow: bool,
    /// The line to mark, by its id in the run (as `run --tracks` and the
    /// GUI's tracks table number them): drawn where it stood last, as the
    /// GUI marks the line picked.
    pub mark: Option<usize>,
    /// Whether `mark` names a line of B's run (`params_b`), as a line picked
    /// on B's view is; else of A's.
    pub mark_in_b: bool,
}

/// Where a snapshot's view looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewChoice {
    /// Fitted to the world and the trajectory at each frame, as the GUI's Fit does.
    Fitted,
    /// Exactly what the GUI shows with this camera in a view of the request's
    /// size (its "Export view as PNG" passes its own).
    Camera(Camera),
    /// Fitted to this map rectangle (`[min, max]`, metres), shown whole with
    /// the margin of the GUI's Fit.
    Region([[f64; 2]; 2]),
}

/// A rendered frame with what is in it.
pub struct Snapshot {
    /// The image.
    pub image: RgbaImage,
    /// Frame, time, parameters and the mirrors and windows known by the frame
    /// (the JSON written beside the image).
    pub sidecar: serde_json::Value,
}

/// Renders frames of one recording with one request's settings: the whole
/// recording is run once first (as the GUI's background run does), so every
/// view shows the mirrors known by its frame.
pub struct Renderer {
    pipeline: Arc<Pipeline>,
    request: SnapshotRequest,
    harness: Harness<'static, Viewer>,
}

/// The sides an image may have, pixels: large enough for the legend, small
/// enough for the GL backend's textures.
pub const SIDE_PX: std::ops::RangeInclusive<u32> = 16..=8192;

/// Whether `[w, h]` is a size [`Renderer`] and [`render_ui`] can render.
pub fn check_size([w, h]: [u32; 2]) -> Result<(), String> {
    if SIDE_PX.contains(&w) && SIDE_PX.contains(&h) {
        Ok(())
    } else {
        Err(format!(
            "size {w}x{h}: each side must be {} to {} pixels",
            SIDE_PX.start(),
            SIDE_PX.end()
        ))
    }
}

impl Renderer {
    /// Sets up the run and the headless viewer. Errors name the problem.
    pub fn new(recording: Arc<Recording>, request: &SnapshotRequest) -> Result<Renderer, String> {
        check_size(request.size)?;
        let [w, h] = request.size;
        if recording.is_empty() {
            return Err("the recording has no frames".into());
        }
        if request.side_by_side && request.params_b.is_some() {
            return Err(
                "before | after side by side and A | B each show two maps: choose one".into(),
            );
        }
        let pipeline = Arc::new(Pipeline::with_params(
            recording.clone(),
            request.params.clone(),
        ));
        let mut viewer = Viewer::with_finished_run(pipeline.clone());
        if let Some(layers) = &request.layers {
            viewer.layers = LayerSet(layers.iter().copied().collect());
        }
        viewer.maps.shown = request.map;
        viewer.maps.side_by_side = request.side_by_side;
        if let Some(b) = &request.params_b {
            viewer.compare.show_finished(&recording, b.clone());
        }
        if let Some(id) = request.mark {
            let (run, flag) = match request.mark_in_b {
                true => (&viewer.compare.b.last_run, "--mark-b"),
                false => (&viewer.params.last_run, "--mark"),
            };
            let run = run.as_ref().ok_or("no run")?;
            let line = marked_line(&run.tracks, id, flag)?;
            let ends = [line.start, line.end];
            viewer.plots.mark(id, ends);
            viewer.plots.selected_in_b = request.mark_in_b;
        }
        let shown = pipeline.clone();
        let harness = Harness::builder()
            .with_size((w as f32, h as f32))
            .wgpu_setup(headless_wgpu_setup())
            .build_ui_state(move |ui, v: &mut Viewer| v.main_view(ui, &shown), viewer);
        Ok(Renderer {
            pipeline,
            request: request.clone(),
            harness,
        })
    }

    /// Frame `frame`, as the GUI's main view shows it with the request's
    /// camera, or fitted to it (each frame afresh, so an image does not depend
    /// on the ones before).
    pub fn render(&mut self, frame: usize) -> Result<Snapshot, String> {
        let n = self.pipeline.len();
        if frame >= n {
            return Err(format!(
                "frame {frame} is past the end: the recording has {n} frames (0..{})",
                n - 1
            ));
        }
        let moved = match (
            self.request.follow,
            self.pipeline.robot_position(frame),
            self.pipeline.robot_position(self.request.frame),
        ) {
            (true, Some(now), Some(then)) => [now[0] - then[0], now[1] - then[1]],
            _ => [0.0, 0.0],
        };
        let v = self.harness.state_mut();
        v.timeline.frame = frame;
        let shift = |p: [f64; 2]| [p[0] + moved[0], p[1] + moved[1]];
        v.map.fit_region = None;
        v.map.fit_requested = true;
        match self.request.view {
            ViewChoice::Fitted => {}
            ViewChoice::Camera(camera) => {
                v.map.camera = Camera {
                    center: shift(camera.center),
                    ..camera
                };
                v.map.fit_requested = false;
                // Side by side, the right map shares the camera (the GUI keeps them in step).
                v.map_right.camera = v.map.camera;
            }
            ViewChoice::Region([lo, hi]) => {
                let (lo, hi) = (shift(lo), shift(hi));
                v.map.fit_region = Some([lo, hi]);
            }
        }
        self.harness.run();
        let image = self.harness.render()?;
        // What the (left, side by side) map shows: its own rect, not the image's.
        let (camera, rect) = {
            let map = &self.harness.state().map;
            (map.camera, map.last_rect)
        };
        let size = [rect.width() as f64, rect.height() as f64];
        // The runs the viewer shows (A's always, B's when comparing): what is known by the frame.
        let viewer = self.harness.state();
        let known = |list: &[crate::pipeline::ReportMirror]| -> Vec<serde_json::Value> {
            list.iter()
                .filter(|m| m.first_frame <= frame)
                .map(|m| json!({"id": m.id, "start": m.start, "end": m.end}))
                .collect()
        };
        let a = &viewer.params.last_run.as_ref().ok_or("no run")?.report;
        let p = &self.request.params;
        let mut sidecar = json!({
            "recording": self.pipeline.recording().file_name(),
            "frame": frame,
            "time_s": self.pipeline.recording().seconds_since_start(frame),
            "size": self.request.size,
            "layers": viewer.layers.0.iter().map(|k| k.name()).collect::<Vec<_>>(),
            "map": format!("{:?}", self.request.map).to_lowercase(),
            "side_by_side": self.request.side_by_side,
            "view": {
                "center": camera.center,
                "px_per_m": camera.px_per_m,
                "visible": camera.visible(size),
                "follows_robot": self.request.follow && self.request.view != ViewChoice::Fitted,
            },
            "detector": p.detector.name(),
            "params": serde_json::to_value(p).unwrap_or_default(),
            "mirrors": known(&a.mirrors),
            "windows": known(&a.windows),
        });
        let marked_run = match self.request.mark_in_b {
            true => &viewer.compare.b.last_run,
            false => &viewer.params.last_run,
        };
        if let Some(line) = self
            .request
            .mark
            .and_then(|id| marked_run.as_ref()?.tracks.find(id))
        {
            sidecar["marked"] = json!({
                "run": if self.request.mark_in_b { "b" } else { "a" },
                "id": line.id,
                "start": line.start,
                "end": line.end,
                "fate": line.fate.name(),
                "words": line.words,
            });
        }
        // B beside A: what B's view shows, as the top-level keys say A's.
        if let (Some(b), Some(run)) = (&self.request.params_b, &viewer.compare.b.last_run) {
            sidecar["b"] = json!({
                "detector": b.detector.name(),
                "params": serde_json::to_value(b).unwrap_or_default(),
                "mirrors": known(&run.report.mirrors),
                "windows": known(&run.report.windows),
            });
        }
        Ok(Snapshot { image, sidecar })
    }
}

/// Line `id` of `tracks`, or why there is none (named by the `flag` that asked).
fn marked_line<'t>(
    tracks: &'t crate::pipeline::TracksReport,
    id: usize,
    flag: &str,
) -> Result<&'t crate::pipeline::TrackLife, String> {
    tracks.find(id).ok_or_else(|| {
        let ids: Vec<String> = tracks.tracks.iter().map(|t| t.id.to_string()).collect();
        match ids.len() {
            0 => format!("{flag} {id}: the run tracked no line"),
            _ => format!(
                "{flag} {id}: the run tracked no line #{id} (its lines: {})",
                ids.join(", ")
            ),
        }
    })
}

/// Renders whatever `draw` puts in a `size` (w, h) panel headless, with the
/// GUI's renderer (GL pinned, as for the views): the plots of `mirrorscope gap --plots`.
pub fn render_ui(size: [u32; 2], mut draw: impl FnMut(&mut egui::Ui)) -> Result<RgbaImage, String> {
    check_size(size)?;
    let [w, h] = size;
    let mut harness = Harness::builder()
        .with_size((w as f32, h as f32))
        .wgpu_setup(headless_wgpu_setup())
        .build_ui(move |ui| {
            egui::Frame::central_panel(ui.style()).show(ui, |ui| {
                ui.set_min_size(ui.available_size());
                draw(ui)
            });
        });
    harness.run();
    harness.render()
}

/// Renders `request.frame` of `recording` (see [`Renderer`]).
pub fn render(recording: Arc<Recording>, request: &SnapshotRequest) -> Result<Snapshot, String> {
    Renderer::new(recording, request)?.render(request.frame)
}

/// How two images differ.
#[derive(Debug)]
pub struct Comparison {
    /// Pixels whose channels differ by more than the threshold (all of them
    /// when the sizes differ).
    pub failed_pixels: usize,
    /// The differing pixels in red over a faded copy of the golden image.
    pub diff: RgbaImage,
}

/// Compares `new` with `golden`: a pixel fails when any channel differs by
/// more than `threshold` (0-255).
pub fn compare(new: &RgbaImage, golden: &RgbaImage, threshold: u8) -> Comparison {
    if new.dimensions() != golden.dimensions() {
        let (w, h) = new.dimensions();
        return Comparison {
            failed_pixels: (w * h) as usize,
            diff: RgbaImage::from_pixel(w, h, image::Rgba([255, 0, 0, 255])),
        };
    }
    let mut diff = RgbaImage::new(new.width(), new.height());
    let mut failed = 0;
    for ((a, b), d) in new.pixels().zip(golden.pixels()).zip(diff.pixels_mut()) {
        let off =
            a.0.iter()
                .zip(b.0.iter())
                .any(|(x, y)| x.abs_diff(*y) > threshold);
        *d = if off {
            failed += 1;
            image::Rgba([255, 0, 0, 255])
        } else {
            let g = b.0;
            image::Rgba([g[0] / 4, g[1] / 4, g[2] / 4, 255])
        };
    }
    Comparison {
        failed_pixels: failed,
        diff,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comparisons_by_hand() {
        let golden = RgbaImage::from_pixel(3, 2, image::Rgba([10, 20, 30, 255]));
        let mut new = golden.clone();
        assert_eq!(compare(&new, &golden, 0).failed_pixels, 0);
        new.put_pixel(1, 1, image::Rgba([12, 20, 30, 255]));
        let c = compare(&new, &golden, 0);
        assert_eq!(c.failed_pixels, 1);
        assert_eq!(c.diff.get_pixel(1, 1).0, [255, 0, 0, 255]);
        assert_eq!(c.diff.get_pixel(0, 0).0, [2, 5, 7, 255]);
        // Within the threshold.
        assert_eq!(compare(&new, &golden, 2).failed_pixels, 0);
        // Another size: every pixel fails.
        assert_eq!(
            compare(&RgbaImage::new(2, 2), &golden, 255).failed_pixels,
            4
        );
    }
}
