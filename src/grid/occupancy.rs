//! A log-odds occupancy grid and the insertion of beams into it.

use super::geometry::{Cell, GridGeometry};
use super::params::GridParams;
use crate::geom::Point2;

/// What a cell is believed to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Occupancy {
    /// Never seen, or between the thresholds.
    Unknown,
    /// At or below the free threshold.
    Free,
    /// At or above the occupied threshold.
    Occupied,
}

/// Log-odds occupancy over a [`GridGeometry`]; 0 is unknown (p = 0.5).
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    /// Where the cells are.
    pub geometry: GridGeometry,
    /// Log-odds per cell, row-major from row 0.
    pub log_odds: Vec<f32>,
}

/// `p = 1 - 1 / (1 + e^l)`.
pub fn probability(log_odds: f32) -> f64 {
    1.0 - 1.0 / (1.0 + (log_odds as f64).exp())
}

impl OccupancyGrid {
    /// Every cell unknown.
    pub fn new(geometry: GridGeometry) -> Self {
        OccupancyGrid {
            log_odds: vec![0.0; geometry.len()],
            geometry,
        }
    }

    /// The log-odds of `c` (0, unknown, outside the grid).
    pub fn at(&self, c: Cell) -> f32 {
        self.geometry.index(c).map_or(0.0, |i| self.log_odds[i])
    }

    /// The probability that `c` is occupied.
    pub fn probability(&self, c: Cell) -> f64 {
        probability(self.at(c))
    }

    /// What `c` is believed to be under `params`' thresholds.
    pub fn occupancy(&self, c: Cell, params: &GridParams) -> Occupancy {
        classify(self.at(c), params)
    }

    /// Adds `delta` to cell `c` (if inside) within the clamps.
    pub fn update(&mut self, c: Cell, delta: f32, params: &GridParams) {
        if let Some(i) = self.geometry.index(c) {
            let v = &mut self.log_odds[i];
            *v = (*v + delta).clamp(params.min_log_odds, params.max_log_odds);
        }
    }

    /// Sets `c` (if inside) to `value`.
    pub fn set(&mut self, c: Cell, value: f32) {
        if let Some(i) = self.geometry.index(c) {
            self.log_odds[i] = value;
        }
    }

    /// One beam from `origin` to `end` (map frame): every cell of the
    /// Bresenham line before the end cell passes a miss; the end cell a hit
    /// when `hit`, else a miss too (a beam that returned nothing, shortened to
    /// the distance it may clear). Cells outside the grid are skipped. Returns
    /// the number of cells updated.
    pub fn insert_beam(
        &mut self,
        origin: Point2,
        end: Point2,
        hit: bool,
        params: &GridParams,
    ) -> usize {
        let to = self.geometry.cell_of(end);
        let (miss, last) = (
            params.miss_log_odds,
            if hit {
                params.hit_log_odds
            } else {
                params.miss_log_odds
            },
        );
        let (lo, hi) = (params.min_log_odds, params.max_log_odds);
        let (w, h) = (self.geometry.width as i64, self.geometry.height as i64);
        let cells = &mut self.log_odds;
        let mut updated = 0;
        // Clipped to the grid: an end far out (a corrupt range) is not walked to.
        let geometry = self.geometry;
        geometry.line_cells(origin, end, |c| {
            if c.0 >= 0 && c.1 >= 0 && c.0 < w && c.1 < h {
                let v = &mut cells[(c.1 * w + c.0) as usize];
                *v = (*v + if c == to { last } else { miss }).clamp(lo, hi);
                updated += 1;
            }
        });
        updated
    }

    /// Cells whose belief is `occupancy`.
    pub fn count(&self, occupancy: Occupancy, params: &GridParams) -> usize {
        self.log_odds
            .iter()
            .filter(|&&l| classify(l, params) == occupancy)
            .count()
    }
}

/// What a cell of log-odds `l` is believed to be.
pub fn classify(l: f32, params: &GridParams) -> Occupancy {
    let p = probability(l);
    if p >= params.occupied_probability {
        Occupancy::Occupied
    } else if p <= params.free_probability {
        Occupancy::Free
    } else {
        Occupancy::Unknown
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> OccupancyGrid {
        // 10 cm cells over 0..1 x 0..1.
        OccupancyGrid::new(GridGeometry::covering([0.0; 2], [1.0; 2], 0.1, 0.0, 1000).unwrap())
    }

    #[test]
    fn a_ray_into_an_empty_grid_marks_exactly_its_cells() {
        let p = GridParams::default();
        let mut g = grid();
        // From (0.05, 0.05) (cell (0, 0)) to (0.45, 0.25) (cell (4, 2)): Bresenham
        // gives (0,0) (1,1) (2,1) (3,2) (4,2) (see bresenham.rs).
        let n = g.insert_beam([0.05, 0.05], [0.45, 0.25], true, &p);
        assert_eq!(n, 5);
        for c in [(0, 0), (1, 1), (2, 1), (3, 2)] {
            assert_eq!(g.at(c), p.miss_log_odds, "{c:?}");
        }
        assert_eq!(g.at((4, 2)), p.hit_log_odds);
        // Nothing else touched.
        let touched = g.log_odds.iter().filter(|&&l| l != 0.0).count();
        assert_eq!(touched, 5);
        // One hit: p = 0.7, not yet occupied at 0.65? 1 - 1/(1 + e^0.85) = 0.7006.
        assert!((g.probability((4, 2)) - 0.7006).abs() < 1e-4);
        assert_eq!(g.occupancy((4, 2), &p), Occupancy::Occupied);
        // One miss: p = 0.401, unknown; four misses: -1.6, p = 0.168, free.
        assert_eq!(g.occupancy((2, 1), &p), Occupancy::Unknown);
        for _ in 0..3 {
            g.insert_beam([0.05, 0.05], [0.45, 0.25], true, &p);
        }
        assert_eq!(g.occupancy((2, 1), &p), Occupancy::Free);
        assert_eq!(g.count(Occupancy::Free, &p), 4);
        assert_eq!(g.count(Occupancy::Occupied, &p), 1);
    }

    #[test]
    fn clamps_hold_and_beams_leaving_the_grid_stop_at_its_edge() {
        let p = GridParams::default();
        let mut g = grid();
        for _ in 0..20 {
            g.insert_beam([0.05, 0.55], [0.55, 0.55], true, &p);
        }
        assert_eq!(g.at((5, 5)), p.max_log_odds);
        assert_eq!(g.at((2, 5)), p.min_log_odds);
        // A beam from inside to 2 m beyond the edge: only the 10 cells of row 3 inside.
        let mut g = grid();
        assert_eq!(g.insert_beam([0.05, 0.35], [2.05, 0.35], true, &p), 10);
        assert!(g.log_odds.iter().all(|&l| l <= 0.0));
        // No return: the end cell is cleared too.
        let mut g = grid();
        g.insert_beam([0.05, 0.05], [0.35, 0.05], false, &p);
        assert_eq!(g.at((3, 0)), p.miss_log_odds);
    }
}
