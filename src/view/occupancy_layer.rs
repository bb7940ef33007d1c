//! An occupancy grid as an image layer: one map, or the difference of two
//! (what a correction cleared and what it added).

use std::sync::Arc;

use super::Color;
use super::draw_list::{GridImage, Layer, Shape};
use super::layers::LayerKind;
use crate::grid::{GridParams, Occupancy, OccupancyGrid, classify};

fn image(grid: &OccupancyGrid, pixels: Vec<Color>, key: u64) -> GridImage {
    let g = &grid.geometry;
    GridImage {
        min: g.origin,
        cell: g.resolution as f32,
        width: g.width,
        height: g.height,
        pixels: Arc::new(pixels),
        key,
    }
}

/// The colour of a cell: nothing where never seen, else by belief.
fn cell_color(l: f32, params: &GridParams) -> Color {
    if l == 0.0 {
        return Color([0, 0, 0, 0]);
    }
    match classify(l, params) {
        Occupancy::Free => Color::CELL_FREE,
        Occupancy::Occupied => Color::CELL_OCCUPIED,
        Occupancy::Unknown => Color::CELL_UNSURE,
    }
}

/// `grid` as an image (`key` names its content for the painter's cache).
pub fn occupancy_image(grid: &OccupancyGrid, params: &GridParams, key: u64) -> GridImage {
    let pixels = grid
        .log_odds
        .iter()
        .map(|&l| cell_color(l, params))
        .collect();
    image(grid, pixels, key)
}

/// What changed from `before` to `after` (one geometry): cells occupied
/// before and not after in [`Color::CELL_CLEARED`], occupied after and not
/// before in [`Color::CELL_ADDED`], occupied in both in [`Color::CELL_KEPT`].
pub fn difference_image(
    before: &OccupancyGrid,
    after: &OccupancyGrid,
    params: &GridParams,
    key: u64,
) -> GridImage {
    let occupied = |l: f32| classify(l, params) == Occupancy::Occupied;
    let pixels = before
        .log_odds
        .iter()
        .zip(&after.log_odds)
        .map(|(&b, &a)| match (occupied(b), occupied(a)) {
            (true, false) => Color::CELL_CLEARED,
            (false, true) => Color::CELL_ADDED,
            (true, true) => Color::CELL_KEPT,
            (false, false) => Color([0, 0, 0, 0]),
        })
        .collect();
    image(after, pixels, key)
}

/// The occupancy layer showing `image`.
pub fn build(image: GridImage) -> Layer {
    Layer {
        kind: LayerKind::Occupancy,
        shapes: vec![Shape::Image(image)],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridGeometry;

    #[test]
    fn cells_by_hand() {
        let geometry = GridGeometry {
            resolution: 0.5,
            origin: [1.0, -1.0],
            width: 2,
            height: 2,
        };
        let p = GridParams::default();
        let mut before = OccupancyGrid::new(geometry);
        let mut after = OccupancyGrid::new(geometry);
        before.set((0, 0), 4.0); // a phantom, cleared
        after.set((1, 0), 4.0); // a mirror, added
        before.set((0, 1), 4.0); // a wall, kept
        after.set((0, 1), 4.0);
        after.set((1, 1), -4.0); // free after
        let img = occupancy_image(&after, &p, 7);
        assert_eq!(
            (img.min, img.cell, img.width, img.height, img.key),
            ([1.0, -1.0], 0.5, 2, 2, 7)
        );
        assert_eq!(img.max(), [2.0, 0.0]);
        assert_eq!(
            *img.pixels,
            vec![
                Color([0, 0, 0, 0]),
                Color::CELL_OCCUPIED,
                Color::CELL_OCCUPIED,
                Color::CELL_FREE
            ]
        );
        let diff = difference_image(&before, &after, &p, 8);
        assert_eq!(
            *diff.pixels,
            vec![
                Color::CELL_CLEARED,
                Color::CELL_ADDED,
                Color::CELL_KEPT,
                Color([0, 0, 0, 0])
            ]
        );
    }
}
