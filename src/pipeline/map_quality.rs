//! A grid map against the true world: the phantom room behind a mirror, true
//! surfaces the correction wrongly cleared, mirror and window cells marked.

use serde::Serialize;

use crate::geom::{Point2, segment_distance};
use crate::grid::{GridGeometry, GridParams, Occupancy, OccupancyGrid};
use crate::record::{Material, Recording, World};

/// Cells around a true surface that still count as on it (range noise and
/// the 8-connected rasterisation): 2 cells, 10 cm at the default resolution.
pub const SURFACE_TOLERANCE_CELLS: i64 = 2;

/// One map's cells against the world.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MapQuality {
    /// Occupied cells behind a true mirror (its back side, as far from it as
    /// the laser reached) with no true surface within the tolerance: the phantom room.
    pub phantom_cells: usize,
    /// Occupied cells near a true surface.
    pub surface_cells_occupied: usize,
    /// Cells on the true mirrors (rasterised), and how many are occupied.
    pub mirror_cells: usize,
    /// Of which occupied.
    pub mirror_cells_occupied: usize,
    /// Cells on the true glass panes, and how many are occupied.
    pub window_cells: usize,
    /// Of which occupied.
    pub window_cells_occupied: usize,
}

/// Cell masks of a world on a grid.
pub struct WorldMasks {
    /// Within the tolerance of any true surface.
    near_surface: Vec<bool>,
    /// On the back side of a true mirror and within reach of it.
    behind_mirror: Vec<bool>,
    /// Cells of each mirror and each pane (rasterised), each with its ties.
    mirror_cells: Vec<SurfaceCell>,
    window_cells: Vec<SurfaceCell>,
}

/// A cell a true surface passes through, and its ties: the 4-neighbours off
/// the surface's own cells that it passes as near (within half a cell of
/// their centres, as of the cell's own when it runs along the edge between
/// them). A mirror on a cell edge (box4's x = 3.75 on 5 cm cells) is drawn
/// in either column by a line a hundredth of a millimetre to one side, so
/// either is the mirror.
struct SurfaceCell {
    cell: usize,
    ties: Vec<usize>,
}

/// How much of a true mirror or pane a cell must hold to be counted as the
/// surface's, metres: an end cell holding a sliver of it is occupied or not
/// as the estimated end falls a few millimetres either way (box4's face found
/// 4 mm short of its end left a cell holding 3 mm of it empty).
pub const SURFACE_SLIVER_M: f64 = 0.01;

/// The cells `a`-`b` passes through for at least [`SURFACE_SLIVER_M`] (the
/// segment rasterised that far inside its ends; one shorter than four
/// slivers whole), with their ties.
fn surface_cells(geometry: &GridGeometry, a: Point2, b: Point2) -> Vec<SurfaceCell> {
    let near = 0.5 * geometry.resolution + 1e-9;
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    let (inner_a, inner_b) = if len > 4.0 * SURFACE_SLIVER_M {
        let u = [dx / len * SURFACE_SLIVER_M, dy / len * SURFACE_SLIVER_M];
        ([a[0] + u[0], a[1] + u[1]], [b[0] - u[0], b[1] - u[1]])
    } else {
        (a, b)
    };
    let own = raster(geometry, inner_a, inner_b);
    own.iter()
        .map(|&i| {
            let (x, y) = geometry.cell_at(i);
            let ties = [(x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)]
                .into_iter()
                .filter(|&c| segment_distance(a, b, geometry.center(c)) <= near)
                .filter_map(|c| geometry.index(c))
                .filter(|t| !own.contains(t))
                .collect();
            SurfaceCell { cell: i, ties }
        })
        .collect()
}

fn raster(geometry: &GridGeometry, a: Point2, b: Point2) -> Vec<usize> {
    let mut cells = Vec::new();
    geometry.line_cells(a, b, |c| {
        if let Some(i) = geometry.index(c) {
            cells.push(i);
        }
    });
    cells
}

impl WorldMasks {
    /// The masks of `world` on `geometry`. A mirror's front is the side most
    /// of `recording`'s laser poses within `reach` of it lie on; "behind" is
    /// the other side, within `reach` of the segment.
    pub fn new(world: &World, geometry: &GridGeometry, recording: &Recording, reach: f64) -> Self {
        let n = geometry.len();
        let mut near_surface = vec![false; n];
        let (mut mirror_cells, mut window_cells) = (Vec::new(), Vec::new());
        let t = SURFACE_TOLERANCE_CELLS;
        for s in &world.segments {
            let cells = raster(geometry, s.from, s.to);
            for &i in &cells {
                let (x, y) = geometry.cell_at(i);
                for dy in -t..=t {
                    for dx in -t..=t {
                        if let Some(j) = geometry.index((x + dx, y + dy)) {
                            near_surface[j] = true;
                        }
                    }
                }
            }
            match s.material {
                Material::Mirror => mirror_cells.extend(surface_cells(geometry, s.from, s.to)),
                Material::Glass => window_cells.extend(surface_cells(geometry, s.from, s.to)),
                _ => {}
            }
        }
        let poses: Vec<Point2> = (0..recording.len())
            .filter_map(|i| recording.laser_pose(i).map(|p| [p.x, p.y]))
            .collect();
        let mut behind_mirror = vec![false; n];
        for s in world
            .segments
            .iter()
            .filter(|s| s.material == Material::Mirror)
        {
            let (a, b) = (s.from, s.to);
            let d = [b[0] - a[0], b[1] - a[1]];
            let len = d[0].hypot(d[1]);
            if len < 1e-9 {
                continue;
            }
            let side = |p: Point2| (d[0] * (p[1] - a[1]) - d[1] * (p[0] - a[0])).signum();
            let dist = |p: Point2| segment_distance(a, b, p);
            let front: f64 = poses
                .iter()
                .filter(|p| dist(**p) <= reach)
                .map(|p| side(*p))
                .sum();
            if front == 0.0 {
                continue;
            }
            for (i, cell) in behind_mirror.iter_mut().enumerate() {
                let c = geometry.center(geometry.cell_at(i));
                if side(c) == -front.signum() && dist(c) <= reach {
                    *cell = true;
                }
            }
        }
        WorldMasks {
            near_surface,
            behind_mirror,
            mirror_cells,
            window_cells,
        }
    }

    /// `grid` (on the masks' geometry) measured.
    pub fn measure(&self, grid: &OccupancyGrid, params: &GridParams) -> MapQuality {
        let occupied =
            |i: usize| crate::grid::classify(grid.log_odds[i], params) == Occupancy::Occupied;
        let (mut phantom_cells, mut surface_cells_occupied) = (0, 0);
        for i in 0..grid.log_odds.len() {
            if !occupied(i) {
                continue;
            }
            if self.near_surface[i] {
                surface_cells_occupied += 1;
            } else if self.behind_mirror[i] {
                phantom_cells += 1;
            }
        }
        // A surface cell counts when it or one of its ties is occupied.
        let count = |cells: &[SurfaceCell]| {
            cells
                .iter()
                .filter(|c| occupied(c.cell) || c.ties.iter().any(|&t| occupied(t)))
                .count()
        };
        MapQuality {
            phantom_cells,
            surface_cells_occupied,
            mirror_cells: self.mirror_cells.len(),
            mirror_cells_occupied: count(&self.mirror_cells),
            window_cells: self.window_cells.len(),
            window_cells_occupied: count(&self.window_cells),
        }
    }

    /// Cells near a true surface occupied in `before` and no longer in
    /// `after`: what the correction wrongly cleared.
    pub fn cleared_surface_cells(
        &self,
        before: &OccupancyGrid,
        after: &OccupancyGrid,
        params: &GridParams,
    ) -> usize {
        let occupied = |g: &OccupancyGrid, i: usize| {
            crate::grid::classify(g.log_odds[i], params) == Occupancy::Occupied
        };
        (0..before.log_odds.len())
            .filter(|&i| self.near_surface[i] && occupied(before, i) && !occupied(after, i))
            .count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 10 x 10 cells of 5 cm from the origin.
    fn grid() -> GridGeometry {
        GridGeometry {
            resolution: 0.05,
            origin: [0.0, 0.0],
            width: 10,
            height: 10,
        }
    }

    #[test]
    fn a_surface_on_a_cell_edge_ties_the_cells_on_both_sides() {
        let g = grid();
        let at = |x: i64, y: i64| g.index((x, y)).unwrap();
        // x = 0.15 is the edge between columns 2 and 3: every cell on it is
        // tied to its neighbour across the edge, and to nothing else (the
        // cells above and below are the surface's own, not ties).
        let on_edge = surface_cells(&g, [0.15, 0.125], [0.15, 0.325]);
        assert_eq!(on_edge.len(), 5);
        for c in &on_edge {
            let (x, y) = g.cell_at(c.cell);
            let across = if x == 3 { at(2, y) } else { at(3, y) };
            assert_eq!(c.ties, vec![across], "cell ({x}, {y})");
        }
        // Through the cells' centres (x = 0.125, column 2): no ties, a line
        // in column 1 or 3 is a cell off.
        let through = surface_cells(&g, [0.125, 0.125], [0.125, 0.325]);
        assert_eq!(through.len(), 5);
        assert!(through.iter().all(|c| c.ties.is_empty()));
        // A surface from y = 0.105 to 0.305 holds 0.5 cm of row 6 and 4.5 cm
        // of row 2: row 6 is a sliver, not counted; row 2 is.
        let rows: Vec<i64> = surface_cells(&g, [0.125, 0.105], [0.125, 0.305])
            .iter()
            .map(|c| g.cell_at(c.cell).1)
            .collect();
        assert_eq!(rows, vec![2, 3, 4, 5]);
    }
}
