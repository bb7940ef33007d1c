//! The draw list: layers of simple shapes in map coordinates.

use super::Color;
use super::layers::LayerKind;

/// A shape in map coordinates (metres); sizes marked `_px` are screen pixels.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Dots, one colour each.
    Points {
        /// Centres.
        positions: Vec<[f64; 2]>,
        /// One colour per position.
        colors: Vec<Color>,
        /// Radius on screen.
        radius_px: f32,
    },
    /// A connected line.
    Polyline {
        /// Vertices.
        points: Vec<[f64; 2]>,
        /// Colour.
        color: Color,
        /// Width on screen.
        width_px: f32,
    },
    /// Independent line segments.
    Segments {
        /// Segment end points.
        segments: Vec<[[f64; 2]; 2]>,
        /// One colour per segment.
        colors: Vec<Color>,
        /// Width on screen.
        width_px: f32,
    },
    /// A filled convex polygon.
    Polygon {
        /// Vertices, counter-clockwise.
        points: Vec<[f64; 2]>,
        /// Fill.
        fill: Color,
        /// Outline colour.
        stroke: Color,
        /// Outline width on screen.
        stroke_px: f32,
    },
    /// Cells (an occupancy grid), painted as one image.
    Image(GridImage),
}

/// An image of cells laid on the map (an occupancy grid).
#[derive(Debug, Clone, PartialEq)]
pub struct GridImage {
    /// Map position of the lower-left corner of the first pixel.
    pub min: [f64; 2],
    /// Side of one pixel, metres.
    pub cell: f32,
    /// Pixels per row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Row-major from the bottom row (smallest y) up.
    pub pixels: std::sync::Arc<Vec<Color>>,
    /// Changes whenever the pixels do (painters cache the uploaded texture by it).
    pub key: u64,
}

impl GridImage {
    /// Map position of the upper-right corner.
    pub fn max(&self) -> [f64; 2] {
        [
            self.min[0] + self.cell as f64 * self.width as f64,
            self.min[1] + self.cell as f64 * self.height as f64,
        ]
    }
}

/// One layer's shapes.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// Which layer.
    pub kind: LayerKind,
    /// Its shapes, painted in order.
    pub shapes: Vec<Shape>,
}

/// Everything one view shows, bottom layer first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DrawList {
    /// Layers, painted in order.
    pub layers: Vec<Layer>,
}

impl DrawList {
    /// The layer of a kind, if present.
    pub fn layer(&self, kind: LayerKind) -> Option<&Layer> {
        self.layers.iter().find(|l| l.kind == kind)
    }

    /// Bounding box `[min, max]` of every vertex, if there is any.
    pub fn bounds(&self) -> Option<[[f64; 2]; 2]> {
        let mut b: Option<[[f64; 2]; 2]> = None;
        let mut add = |p: [f64; 2]| {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return;
            }
            let r = b.get_or_insert([p, p]);
            r[0] = [r[0][0].min(p[0]), r[0][1].min(p[1])];
            r[1] = [r[1][0].max(p[0]), r[1][1].max(p[1])];
        };
        for l in &self.layers {
            for s in &l.shapes {
                match s {
                    Shape::Points { positions, .. } => positions.iter().for_each(|p| add(*p)),
                    Shape::Polyline { points, .. } | Shape::Polygon { points, .. } => {
                        points.iter().for_each(|p| add(*p))
                    }
                    Shape::Segments { segments, .. } => {
                        segments.iter().flatten().for_each(|p| add(*p))
                    }
                    Shape::Image(image) => {
                        add(image.min);
                        add(image.max());
                    }
                }
            }
        }
        b
    }
}
