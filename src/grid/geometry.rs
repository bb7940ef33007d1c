//! Where the cells of a grid are: resolution, origin, size, and the
//! conversions between metric points and cell indices (as cartographer's
//! `MapLimits` owns them for its 2D grids).

use crate::geom::Point2;

/// A cell by column `x` and row `y` (row 0 at the origin, rows growing with y).
pub type Cell = (i64, i64);

/// The grid's cells in the map frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridGeometry {
    /// Cell side, metres.
    pub resolution: f64,
    /// Map-frame position of the corner of cell (0, 0) with the smallest x and y.
    pub origin: Point2,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

impl GridGeometry {
    /// A grid of `resolution` covering `lo..hi` (map frame) with `margin`
    /// metres to spare on every side. `None` for a non-positive or non-finite
    /// resolution, a non-finite box, or one that would need more than
    /// `max_cells` cells.
    pub fn covering(
        lo: Point2,
        hi: Point2,
        resolution: f64,
        margin: f64,
        max_cells: usize,
    ) -> Option<GridGeometry> {
        let finite = [lo[0], lo[1], hi[0], hi[1], margin]
            .iter()
            .all(|v| v.is_finite());
        if !(finite
            && resolution.is_finite()
            && resolution > 0.0
            && lo[0] <= hi[0]
            && lo[1] <= hi[1])
        {
            return None;
        }
        let origin = [lo[0] - margin, lo[1] - margin];
        let cells = |extent: f64| (extent / resolution).ceil().max(1.0);
        let (w, h) = (
            cells(hi[0] - lo[0] + 2.0 * margin),
            cells(hi[1] - lo[1] + 2.0 * margin),
        );
        if w * h > max_cells as f64 {
            return None;
        }
        Some(GridGeometry {
            resolution,
            origin,
            width: w as usize,
            height: h as usize,
        })
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.width * self.height
    }

    /// Whether the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell holding `p`, whether or not it lies inside the grid (cells
    /// are half-open: a point on a boundary belongs to the cell above/right).
    pub fn cell_of(&self, p: Point2) -> Cell {
        (
            ((p[0] - self.origin[0]) / self.resolution).floor() as i64,
            ((p[1] - self.origin[1]) / self.resolution).floor() as i64,
        )
    }

    /// Whether `c` lies inside the grid.
    pub fn contains(&self, c: Cell) -> bool {
        c.0 >= 0 && c.1 >= 0 && (c.0 as usize) < self.width && (c.1 as usize) < self.height
    }

    /// The storage index of `c` (row-major from row 0), when inside.
    pub fn index(&self, c: Cell) -> Option<usize> {
        self.contains(c)
            .then(|| c.1 as usize * self.width + c.0 as usize)
    }

    /// The cell at storage index `i`.
    pub fn cell_at(&self, i: usize) -> Cell {
        ((i % self.width) as i64, (i / self.width) as i64)
    }

    /// The centre of `c`, map frame.
    pub fn center(&self, c: Cell) -> Point2 {
        [
            self.origin[0] + (c.0 as f64 + 0.5) * self.resolution,
            self.origin[1] + (c.1 as f64 + 0.5) * self.resolution,
        ]
    }
}

impl GridGeometry {
    /// The part of the segment `a`-`b` (map frame) over the grid and one
    /// cell around it, by Liang and Barsky's clipping; the segment itself,
    /// unchanged to the bit, when both ends lie there. `None` when none of it
    /// does, or an end is not finite.
    pub fn clip(&self, a: Point2, b: Point2) -> Option<(Point2, Point2)> {
        if !(a.iter().chain(&b).all(|v| v.is_finite())) {
            return None;
        }
        let r = self.resolution;
        let lo = [self.origin[0] - r, self.origin[1] - r];
        let hi = [
            self.origin[0] + (self.width + 1) as f64 * r,
            self.origin[1] + (self.height + 1) as f64 * r,
        ];
        let inside = |p: Point2| (0..2).all(|k| p[k] >= lo[k] && p[k] <= hi[k]);
        if inside(a) && inside(b) {
            return Some((a, b));
        }
        let d = [b[0] - a[0], b[1] - a[1]];
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for k in 0..2 {
            // The entering and leaving parameters along axis k: p t <= q.
            for (p, q) in [(-d[k], a[k] - lo[k]), (d[k], hi[k] - a[k])] {
                if p == 0.0 {
                    if q < 0.0 {
                        return None;
                    }
                } else if p < 0.0 {
                    t0 = t0.max(q / p);
                } else {
                    t1 = t1.min(q / p);
                }
            }
        }
        (t0 <= t1).then(|| {
            let at = |t: f64| [a[0] + t * d[0], a[1] + t * d[1]];
            (at(t0), at(t1))
        })
    }

    /// Calls `visit` for the cells of Bresenham's line from the cell of `a`
    /// to that of `b` ([`line_cells`](super::line_cells)), over the grid and
    /// one cell around it only: a segment ending far away (a corrupt range, a
    /// mirror estimated from one) is walked only where it can touch the grid.
    pub fn line_cells(&self, a: Point2, b: Point2, visit: impl FnMut(Cell)) {
        if let Some((a, b)) = self.clip(a, b) {
            super::line_cells(self.cell_of(a), self.cell_of(b), visit);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_are_clipped_to_the_grid_and_one_cell_around_it_by_hand() {
        // 1 m cells over 0..4 x 0..2: the clip box is -1..5 x -1..3.
        let g = GridGeometry {
            resolution: 1.0,
            origin: [0.0, 0.0],
            width: 4,
            height: 2,
        };
        // Inside: returned as given, to the bit.
        let (a, b) = ([0.3, 0.1], [3.7, 1.9]);
        assert_eq!(g.clip(a, b), Some((a, b)));
        // Out to the right along y = 1: cut at x = 5.
        assert_eq!(
            g.clip([1.0, 1.0], [1e30, 1.0]),
            Some(([1.0, 1.0], [5.0, 1.0]))
        );
        // Through the box from far left to far right, diagonally: y = x / 2
        // enters at x = -1 (y = -0.5) and leaves at x = 5 (y = 2.5).
        let (p, q) = g.clip([-9.0, -4.5], [11.0, 5.5]).unwrap();
        assert!(
            (p[0] + 1.0).abs() < 1e-12 && (p[1] + 0.5).abs() < 1e-12,
            "{p:?}"
        );
        assert!(
            (q[0] - 5.0).abs() < 1e-12 && (q[1] - 2.5).abs() < 1e-12,
            "{q:?}"
        );
        // Missing it, and not finite.
        assert_eq!(g.clip([-9.0, 8.0], [11.0, 9.0]), None);
        assert_eq!(g.clip([0.0, 0.0], [f64::NAN, 1.0]), None);
        assert_eq!(g.clip([0.0, 0.0], [f64::INFINITY, 1.0]), None);
        // The cells of a line to 1e30 m: the grid's row and the cell around it.
        let mut cells = Vec::new();
        g.line_cells([0.5, 1.5], [1e30, 1.5], |c| cells.push(c));
        assert_eq!(cells, vec![(0, 1), (1, 1), (2, 1), (3, 1), (4, 1), (5, 1)]);
    }

    #[test]
    fn cells_and_points_by_hand() {
        // 12.5 cm cells (exact in binary, so boundaries are exact) over
        // -1..1 x 0..0.5 with no margin: 16 x 4 cells.
        let g = GridGeometry::covering([-1.0, 0.0], [1.0, 0.5], 0.125, 0.0, 1000).unwrap();
        assert_eq!((g.width, g.height, g.origin), (16, 4, [-1.0, 0.0]));
        assert_eq!(g.cell_of([-1.0, 0.0]), (0, 0));
        assert_eq!(g.cell_of([-0.95, 0.05]), (0, 0));
        // On a boundary: the cell above and to the right.
        assert_eq!(g.cell_of([-0.875, 0.125]), (1, 1));
        assert_eq!(g.cell_of([0.99, 0.49]), (15, 3));
        // Outside: a cell, but not one of the grid's.
        assert_eq!(g.cell_of([1.0, 0.0]), (16, 0));
        assert_eq!(g.index((16, 0)), None);
        assert_eq!(g.index((-1, 0)), None);
        assert_eq!(g.index((3, 2)), Some(2 * 16 + 3));
        assert_eq!(g.cell_at(35), (3, 2));
        // Centre of (3, 2): -1 + 3.5 * 0.125, 2.5 * 0.125.
        assert_eq!(g.center((3, 2)), [-0.5625, 0.3125]);
        assert_eq!(g.cell_of(g.center((3, 2))), (3, 2));
    }

    #[test]
    fn bad_boxes_and_resolutions_give_no_grid() {
        assert!(GridGeometry::covering([0.0; 2], [1.0; 2], 0.0, 0.0, 100).is_none());
        assert!(GridGeometry::covering([0.0; 2], [1.0; 2], f64::NAN, 0.0, 100).is_none());
        assert!(GridGeometry::covering([0.0; 2], [f64::INFINITY, 1.0], 0.1, 0.0, 100).is_none());
        assert!(GridGeometry::covering([1.0; 2], [0.0; 2], 0.1, 0.0, 100).is_none());
        // 1 km square at 5 cm: 4e8 cells, over the limit.
        assert!(GridGeometry::covering([0.0; 2], [1000.0; 2], 0.05, 0.0, 1 << 26).is_none());
        // A single point still gets one cell (with the margin, more).
        let g = GridGeometry::covering([2.0; 2], [2.0; 2], 0.1, 0.0, 100).unwrap();
        assert_eq!((g.width, g.height), (1, 1));
        let g = GridGeometry::covering([2.0; 2], [2.0; 2], 0.1, 0.25, 100).unwrap();
        assert_eq!((g.width, g.height), (5, 5));
    }
}
