//! Painting a draw list with egui's painter.

use egui::{Color32, Pos2, Rect, Stroke};

use crate::view::{Camera, Color, DrawList, Layer, Shape};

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
    pub fn to_screen(&self, p: [f32; 2]) -> Pos2 {
        let s = self
            .camera
            .to_screen([p[0] as f64, p[1] as f64], self.size());
        self.rect.min + egui::vec2(s[0] as f32, s[1] as f32)
    }
}

/// Paints every layer of `list`.
pub fn paint_list(painter: &egui::Painter, t: &ScreenTransform, list: &DrawList) {
    for layer in &list.layers {
        paint_layer(painter, t, layer);
    }
}

/// Paints one layer.
pub fn paint_layer(painter: &egui::Painter, t: &ScreenTransform, layer: &Layer) {
    for shape in &layer.shapes {
        match shape {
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
