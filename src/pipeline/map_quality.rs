//! A grid map against the true world: the phantom room behind a mirror, true
//! surfaces the correction wrongly cleared, mirror and window cells marked.

use serde::Serialize;

use crate::geom::Point2;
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
    /// Cells of each mirror and each pane (rasterised).
    mirror_cells: Vec<usize>,
    window_cells: Vec<usize>,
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
                Material::Mirror => mirror_cells.extend(cells),
                Material::Glass => window_cells.extend(cells),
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
            let dist = |p: Point2| {
                let u =
                    (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / (len * len)).clamp(0.0, 1.0);
                (p[0] - a[0] - u * d[0]).hypot(p[1] - a[1] - u * d[1])
            };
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
        let count = |cells: &[usize]| cells.iter().filter(|&&i| occupied(i)).count();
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
