//! The 2D map view: pan (drag), zoom (wheel or pinch, about the mouse), fit,
//! following the robot, metric grid, scale bar, the beam under the mouse,
//! and the beam pointed at on the intensity plot.

use egui::{Align2, Color32, FontId, Rect, Sense, Stroke, vec2};

use super::paint::{ScreenTransform, TextureCache, paint_layer, paint_list, paint_shapes};
use super::pick::nearest_within;
use crate::pipeline::{Pipeline, TrackState};
use crate::view::{
    Camera, DrawList, FrameExtras, LayerKind, LayerSet, SonarCone, beam_marker, build_frame_view,
    grid_layer, grid_step, scale_bar, selection_marker, sonar_cones,
};

/// Where the selected line's label sits from the line's middle, pixels.
const MARK_LABEL_OFFSET_PX: f32 = 14.0;

/// Names the selected line (`label`: `#id`) beside its middle: below it in
/// the upper half of the view and above it in the lower half, so that the
/// label stays in the view.
fn paint_mark_label(
    painter: &egui::Painter,
    t: &ScreenTransform,
    label: String,
    ends: [[f64; 2]; 2],
) {
    let mid = t.to_screen([
        (ends[0][0] + ends[1][0]) / 2.0,
        (ends[0][1] + ends[1][1]) / 2.0,
    ]);
    let below = mid.y < t.rect.center().y;
    let (at, align) = if below {
        (mid + vec2(0.0, MARK_LABEL_OFFSET_PX), Align2::CENTER_TOP)
    } else {
        (mid - vec2(0.0, MARK_LABEL_OFFSET_PX), Align2::CENTER_BOTTOM)
    };
    painter.text(
        at,
        align,
        label,
        FontId::proportional(13.0),
        super::paint::to_color32(crate::view::Color::SELECTED),
    );
}

/// The map view's background, in either theme.
const CANVAS: Color32 = Color32::from_rgb(10, 10, 10);
/// Text drawn on the canvas.
const CANVAS_TEXT: Color32 = Color32::from_rgb(190, 190, 190);

/// How close (pixels) the mouse must be to a scan point to pick it.
const PICK_RADIUS_PX: f32 = 8.0;

/// The beam under the mouse.
#[derive(Debug, Clone, PartialEq)]
pub struct Hover {
    /// Beam index.
    pub index: usize,
    /// Range, metres.
    pub range: f32,
    /// Intensity, if the scan has intensities.
    pub intensity: Option<f32>,
    /// Beam angle in the laser frame, radians.
    pub angle: f64,
}

/// The map view's state.
pub struct MapView {
    /// The camera.
    pub camera: Camera,
    /// Fit the camera to the content at the next paint.
    pub fit_requested: bool,
    /// The view's width changes at the next paint with the layout (one
    /// view or two): zoom so that it shows the same width of the map
    /// ([`Camera::keep_width_in_view`]).
    pub keep_width: bool,
    /// What a fit shows whole (`[min, max]`, metres): the world and the
    /// trajectory when `None`.
    pub fit_region: Option<[[f64; 2]; 2]>,
    /// Move the camera with the robot from frame to frame, so that it stays
    /// where it is on screen (panning and zooming still work while it does).
    pub follow: bool,
    /// The robot's position at the last paint while following.
    followed: Option<[f64; 2]>,
    /// The beam under the mouse at the last paint.
    pub hover: Option<Hover>,
    /// The track (`tracks` layer) under the mouse at the last paint, when no beam is.
    pub hover_track: Option<TrackState>,
    /// The sonar cone (`sonar` layer) under the mouse at the last paint, when
    /// no beam nor track is: the narrowest of those that hold it.
    pub hover_sonar: Option<SonarCone>,
    /// The draw list of the last paint (what the headless renderer would draw).
    pub last_list: DrawList,
    /// Where the view was on screen at the last paint.
    pub last_rect: Rect,
    /// Where the last paint saw a single click, on screen (the viewer picks a mirror there).
    pub clicked_at: Option<egui::Pos2>,
    /// The line marked as selected (its id, and its ends in the map), drawn
    /// over every layer.
    pub marked: Option<(usize, [[f64; 2]; 2])>,
    /// The beam pointed at on the intensity plot (its index), drawn over
    /// every layer from the laser to its return; none when that beam
    /// returned nothing.
    pub linked_beam: Option<usize>,
    /// Put before the marked line's `#id` (the comparison's B view marks
    /// A's line: "A #3", for B's run numbers its own lines).
    pub mark_label_prefix: &'static str,
    /// Bring this segment (map frame) into view at the next paint
    /// ([`Camera::reveal`]).
    pub reveal_requested: Option<[[f64; 2]; 2]>,
    /// Uploaded grid images.
    textures: TextureCache,
}

impl Default for MapView {
    fn default() -> Self {
        Self {
            camera: Camera::default(),
            fit_requested: true,
            keep_width: false,
            fit_region: None,
            follow: false,
            followed: None,
            hover: None,
            hover_track: None,
            hover_sonar: None,
            last_list: DrawList::default(),
            last_rect: Rect::NOTHING,
            clicked_at: None,
            marked: None,
            linked_beam: None,
            mark_label_prefix: "",
            reveal_requested: None,
            textures: TextureCache::default(),
        }
    }
}

impl MapView {
    /// Shows frame `frame` of `pipeline` with `layers`, filling the available space;
    /// `simulated` is the frame's simulated scan when a replay has been run.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        pipeline: &Pipeline,
        frame: usize,
        layers: &LayerSet,
        extras: FrameExtras<'_>,
    ) {
        let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let rect = response.rect;
        let size = [rect.width() as f64, rect.height() as f64];
        // A dark canvas whatever the theme: the layers' colours are chosen for it.
        painter.rect_filled(rect, 0.0, CANVAS);
        let list = build_frame_view(pipeline, frame, layers, extras);

        if std::mem::take(&mut self.keep_width) {
            let before = self.last_rect.width() as f64;
            self.camera.keep_width_in_view(before, size[0]);
        }
        if self.fit_requested {
            if let Some(b) = self.fit_region.or_else(|| fit_bounds(pipeline, &list)) {
                self.camera = Camera::fit(b, size);
            }
            self.fit_requested = false;
        }
        self.follow_robot(pipeline.robot_position(frame));
        if let Some(ends) = self.reveal_requested.take() {
            self.camera.reveal(ends, size);
        }
        if response.dragged() {
            let d = response.drag_delta();
            self.camera.pan([d.x as f64, d.y as f64]);
        }
        if let Some(pointer) = response.hover_pos() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta.y, i.zoom_delta()));
            let factor = zoom as f64 * (scroll as f64 / 200.0).exp();
            if factor != 1.0 {
                let p = pointer - rect.min;
                self.camera
                    .zoom_about([p.x as f64, p.y as f64], size, factor);
            }
        }
        if response.double_clicked() {
            self.fit_requested = true;
        }
        self.clicked_at = response
            .clicked()
            .then(|| response.interact_pointer_pos())
            .flatten();

        let t = ScreenTransform {
            camera: self.camera,
            rect,
        };
        let painter = painter.with_clip_rect(rect);
        if layers.shows(LayerKind::Grid) {
            paint_layer(
                &painter,
                &t,
                &grid_layer(&self.camera, size),
                &mut self.textures,
            );
        }
        paint_list(&painter, &t, &list, &mut self.textures);
        if let Some((id, ends)) = self.marked {
            paint_shapes(&painter, &t, &selection_marker(ends), &mut self.textures);
            let label = format!("{}#{id}", self.mark_label_prefix);
            paint_mark_label(&painter, &t, label, ends);
        }
        if let Some(data) = self.linked_beam.and_then(|_| pipeline.frame(frame)) {
            let beam = data
                .beams
                .iter()
                .find(|b| Some(b.index) == self.linked_beam);
            if let Some(b) = beam {
                let origin = data.laser_pose.map(|p| [p.x, p.y]);
                let marker = beam_marker(origin, b.position);
                paint_shapes(&painter, &t, &marker, &mut self.textures);
            }
        }
        self.textures.end_frame();
        self.paint_scale_bar(&painter, rect, CANVAS_TEXT);

        self.hover = response
            .hover_pos()
            .and_then(|pos| pick_beam(pipeline, frame, &t, pos));
        self.hover_track = response
            .hover_pos()
            .filter(|_| self.hover.is_none() && layers.shows(LayerKind::Tracks))
            .and_then(|pos| pick_track(extras.tracks, &t, pos));
        self.hover_sonar = response
            .hover_pos()
            .filter(|_| self.hover.is_none() && self.hover_track.is_none())
            .filter(|_| layers.shows(LayerKind::Sonar))
            .and_then(|pos| pick_sonar(pipeline, frame, extras, t.to_map(pos)));
        let text = match (&self.hover, &self.hover_track, &self.hover_sonar) {
            (Some(h), _, _) => Some(hover_text(h)),
            (None, Some(track), _) => Some(track_hover_text(track)),
            (None, None, Some(cone)) => Some(cone.words()),
            (None, None, None) => None,
        };
        if let Some(text) = text {
            response.on_hover_ui_at_pointer(|ui| {
                ui.label(text);
            });
        }
        self.last_list = list;
        self.last_rect = rect;
    }

    /// With `follow`, moves the camera by as far as the robot moved since the
    /// last paint (to `robot`; a frame without a pose moves nothing).
    fn follow_robot(&mut self, robot: Option<[f64; 2]>) {
        if !self.follow {
            self.followed = None;
            return;
        }
        if let (Some(now), Some(last)) = (robot, self.followed) {
            self.camera.center[0] += now[0] - last[0];
            self.camera.center[1] += now[1] - last[1];
        }
        if robot.is_some() {
            self.followed = robot;
        }
    }

    /// The mirror or window of `mirrors` (id, ends in the map) within 8 pixels of the last
    /// click, nearest first.
    pub fn clicked_mirror(
        &self,
        mirrors: &[(usize, [[f64; 2]; 2])],
    ) -> Option<(usize, [[f64; 2]; 2])> {
        let at = self.clicked_at?;
        let distances = mirrors.iter().map(|&(id, ends)| {
            let (a, b) = (self.screen_pos(ends[0]), self.screen_pos(ends[1]));
            ((id, ends), to_screen_segment(at, a, b))
        });
        nearest_within(distances, 8.0)
    }

    /// Screen position of a map point at the last paint.
    pub fn screen_pos(&self, p: [f64; 2]) -> egui::Pos2 {
        let t = ScreenTransform {
            camera: self.camera,
            rect: self.last_rect,
        };
        t.to_screen(p)
    }

    fn paint_scale_bar(&self, painter: &egui::Painter, rect: Rect, color: Color32) {
        let bar = scale_bar(&self.camera);
        let start = rect.left_bottom() + vec2(16.0, -16.0);
        let end = start + vec2(bar.length_px as f32, 0.0);
        let stroke = Stroke::new(2.0, color);
        painter.line_segment([start, end], stroke);
        for x in [start, end] {
            painter.line_segment([x, x - vec2(0.0, 6.0)], stroke);
        }
        let grid = format_length(grid_step(self.camera.px_per_m));
        painter.text(
            start - vec2(0.0, 8.0),
            Align2::LEFT_BOTTOM,
            format!("{}   (grid {grid})", bar.label),
            FontId::proportional(12.0),
            color,
        );
    }
}

/// Metres with a unit that keeps the number readable.
pub fn format_length(m: f64) -> String {
    if m >= 1.0 {
        format!("{m} m")
    } else {
        format!("{} cm", (m * 100.0).round())
    }
}

/// What the tooltip says about a beam.
pub fn hover_text(h: &Hover) -> String {
    let intensity = h
        .intensity
        .map_or("none".to_string(), |i| format!("{i:.1}"));
    format!(
        "beam {}\nrange {:.3} m\nintensity {intensity}\nangle {:.2} deg",
        h.index,
        h.range,
        h.angle.to_degrees()
    )
}

/// What the tooltip says about a track as it stood: its id (as the side
/// panel's story names it), whether it was confirmed, and its line.
pub fn track_hover_text(t: &TrackState) -> String {
    let status = if t.confirmed {
        "confirmed"
    } else {
        "tentative"
    };
    let length = (t.ends[1][0] - t.ends[0][0]).hypot(t.ends[1][1] - t.ends[0][1]);
    format!(
        "track #{} at the end of this frame\n{status}: {} observations\nalpha {:.2} deg, rho {:.3} m\nseen over {:.2} m",
        t.track,
        t.observations,
        t.line.alpha.to_degrees(),
        t.line.rho,
        length
    )
}

/// The track of `tracks` whose extent passes within [`PICK_RADIUS_PX`] of `pos`, nearest first.
fn pick_track(tracks: &[TrackState], t: &ScreenTransform, pos: egui::Pos2) -> Option<TrackState> {
    let distances = tracks.iter().map(|track| {
        let (a, b) = (t.to_screen(track.ends[0]), t.to_screen(track.ends[1]));
        (*track, to_screen_segment(pos, a, b))
    });
    nearest_within(distances, PICK_RADIUS_PX)
}

/// The narrowest of frame `frame`'s sonar cones that holds map point `p`
/// (the one drawn on top where cones overlap reads best: a short echo).
fn pick_sonar(
    pipeline: &Pipeline,
    frame: usize,
    extras: FrameExtras<'_>,
    p: [f64; 2],
) -> Option<SonarCone> {
    sonar_cones(pipeline.recording(), frame, extras.sonar_verdicts)
        .into_iter()
        .filter(|c| c.contains(p))
        .min_by(|a, b| a.reach.total_cmp(&b.reach))
}

/// How far `p` lies from the segment `a`-`b`, all on screen, pixels.
fn to_screen_segment(p: egui::Pos2, a: egui::Pos2, b: egui::Pos2) -> f32 {
    let ab = b - a;
    let u = ((p - a).dot(ab) / ab.length_sq().max(1e-6)).clamp(0.0, 1.0);
    (a + ab * u).distance(p)
}

/// What the current frame draws (every layer shown, the sonar cones
/// too), grown by the world and the whole trajectory when there are any.
fn fit_bounds(pipeline: &Pipeline, list: &DrawList) -> Option<[[f64; 2]; 2]> {
    let mut b = list.bounds();
    let mut grow = |p: [f64; 2]| {
        let r = b.get_or_insert([p, p]);
        r[0] = [r[0][0].min(p[0]), r[0][1].min(p[1])];
        r[1] = [r[1][0].max(p[0]), r[1][1].max(p[1])];
    };
    if let Some(w) = &pipeline.recording().world {
        for s in &w.segments {
            grow(s.from);
            grow(s.to);
        }
    }
    for p in pipeline.trajectory_until(usize::MAX) {
        grow(p);
    }
    b
}

fn pick_beam(
    pipeline: &Pipeline,
    frame: usize,
    t: &ScreenTransform,
    pos: egui::Pos2,
) -> Option<Hover> {
    let data = pipeline.frame(frame)?;
    let mut best: Option<(f32, &crate::pipeline::BeamPoint)> = None;
    for b in &data.beams {
        let s = t.to_screen(b.position);
        let d = s.distance(pos);
        if d <= PICK_RADIUS_PX && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, b));
        }
    }
    best.map(|(_, b)| Hover {
        index: b.index,
        range: b.range,
        intensity: b.intensity,
        angle: b.angle,
    })
}
