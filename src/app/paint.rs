//! Painting a draw list with egui's painter.

use egui::{Color32, Pos2, Rect, Stroke};

use std::collections::HashMap;

use crate::view::{Camera, Color, DrawList, GridImage, Layer, Shape};

/// Textures of the images painted, kept by image key while they are painted.
#[derive(Default)]
pub struct TextureCache {
    textures: HashMap<u64, egui::TextureHandle>,
    used: Vec<u64>,
}

impl TextureCache {
    /// The texture of `image`, uploaded the first time its key is seen. An
    /// image larger than the GPU allows is taken every n-th cell.
    fn texture(&mut self, ctx: &egui::Context, image: &GridImage) -> egui::TextureId {
        self.used.push(image.key);
        if let Some(t) = self.textures.get(&image.key) {
            return t.id();
        }
        let max_side = ctx.input(|i| i.max_texture_side).max(1);
        let step = image.width.max(image.height).div_ceil(max_side).max(1);
        let (w, h) = (image.width.div_ceil(step), image.height.div_ceil(step));
        let mut rgba = Vec::with_capacity(w * h * 4);
        // Texture rows run top down; the image's bottom up.
        for row in (0..h).rev() {
            for col in 0..w {
                let c = image.pixels[(row * step) * image.width + col * step];
                rgba.extend_from_slice(&c.0);
            }
        }
        let color_image = egui::ColorImage::from_rgba_unmultiplied([w, h], &rgba);
        let handle = ctx.load_texture(
            format!("grid-{}", image.key),
            color_image,
            egui::TextureOptions::NEAREST,
        );
        let id = handle.id();
        self.textures.insert(image.key, handle);
        id
    }

    /// Forgets the textures not painted since the last call (call once per frame).
    pub fn end_frame(&mut self) {
        let used = std::mem::take(&mut self.used);
        self.textures.retain(|k, _| used.contains(k));
    }
}

fn color32(c: Color) -> Color32 {
    let [r, g, b, a] = c.0;
    Color32::from_rgba_unmultiplied(r, g, b, a)
}

/// Maps map coordinates into a screen rectangle through a camera.
pub struct ScreenTransform {
    /// The camera.
    pub camera: Camera,
    /// The rectangle the view occupies.
    pub rect: Rect,
}

impl ScreenTransform {
    fn size(&self) -> [f64; 2] {
        [self.rect.width() as f64, self.rect.height() as f64]
    }

    /// Screen position of a map point.
    pub fn to_screen(&self, p: [f64; 2]) -> Pos2 {
        let s = self.camera.to_screen(p, self.size());
        self.rect.min + egui::vec2(s[0] as f32, s[1] as f32)
    }

    /// Map point under a screen position.
    pub fn to_map(&self, p: Pos2) -> [f64; 2] {
        let s = p - self.rect.min;
        self.camera.to_map([s.x as f64, s.y as f64], self.size())
    }
}

/// Paints every layer of `list`.
pub fn paint_list(
    painter: &egui::Painter,
    t: &ScreenTransform,
    list: &DrawList,
    textures: &mut TextureCache,
) {
    for layer in &list.layers {
        paint_layer(painter, t, layer, textures);
    }
}

/// Paints one layer.
pub fn paint_layer(
    painter: &egui::Painter,
    t: &ScreenTransform,
    layer: &Layer,
    textures: &mut TextureCache,
) {
    paint_shapes(painter, t, &layer.shapes, textures);
}

/// Paints `shapes`, bottom first.
pub fn paint_shapes(
    painter: &egui::Painter,
    t: &ScreenTransform,
    shapes: &[Shape],
    textures: &mut TextureCache,
) {
    for shape in shapes {
        match shape {
            Shape::Image(image) => {
                let id = textures.texture(painter.ctx(), image);
                let (min, max) = (image.min, image.max());
                let rect = Rect::from_two_pos(
                    t.to_screen([min[0], max[1]]),
                    t.to_screen([max[0], min[1]]),
                );
                let uv = Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
                painter.image(id, rect, uv, Color32::WHITE);
            }
            Shape::Points {
                positions,
                colors,
                radius_px,
            } => {
                for (p, c) in positions.iter().zip(colors) {
                    let pos = t.to_screen(*p);
                    if t.rect.expand(*radius_px).contains(pos) {
                        painter.circle_filled(pos, *radius_px, color32(*c));
                    }
                }
            }
            Shape::Polyline {
                points,
                color,
                width_px,
            } => {
                if points.len() >= 2 {
                    let pts: Vec<Pos2> = points.iter().map(|p| t.to_screen(*p)).collect();
                    painter.add(egui::Shape::line(
                        pts,
                        Stroke::new(*width_px, color32(*color)),
                    ));
                }
            }
            Shape::Segments {
                segments,
                colors,
                width_px,
            } => {
                for (s, c) in segments.iter().zip(colors) {
                    painter.line_segment(
                        [t.to_screen(s[0]), t.to_screen(s[1])],
                        Stroke::new(*width_px, color32(*c)),
                    );
                }
            }
            Shape::Polygon {
                points,
                fill,
                stroke,
                stroke_px,
            } => {
                let pts: Vec<Pos2> = points.iter().map(|p| t.to_screen(*p)).collect();
                painter.add(egui::Shape::convex_polygon(
                    pts,
                    color32(*fill),
                    Stroke::new(*stroke_px, color32(*stroke)),
                ));
            }
        }
    }
}

/// The egui colour of a view colour.
pub fn to_color32(c: Color) -> Color32 {
    color32(c)
}
