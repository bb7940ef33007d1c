//! Nearest-point queries within a fixed radius, on a uniform bucket grid.
//!
//! The likelihood field and the ICP of Yang & Wang only ask "the nearest real
//! return within r" (beyond r a point scores ~0 or makes no correspondence),
//! so a grid with cells of side r answers each query from 3x3 cells; building
//! it is one pass over the scan. (A k-d tree answers unbounded queries too,
//! which these steps never ask.)

use super::Point2;

/// Points bucketed into square cells of side `radius`.
#[derive(Debug, Clone)]
pub struct PointGrid {
    radius: f64,
    origin: Point2,
    cols: usize,
    rows: usize,
    /// Start of each cell's points in `points` (`cols * rows + 1` entries).
    starts: Vec<u32>,
    points: Vec<Point2>,
    /// Each point's position in the input, for [`PointGrid::nearest_within_excluding`].
    ids: Vec<u32>,
}

/// A grid larger than this many cells falls back to coarser cells (a scan
/// spanning kilometres with a 1 cm radius would otherwise allocate gigabytes).
const MAX_CELLS: usize = 1 << 20;

impl PointGrid {
    /// Buckets the finite points of `points` for queries up to `radius` away.
    pub fn new(points: &[Point2], radius: f64) -> PointGrid {
        let finite: Vec<(u32, Point2)> = points
            .iter()
            .enumerate()
            .filter(|(_, p)| p[0].is_finite() && p[1].is_finite())
            .map(|(i, p)| (i as u32, *p))
            .collect();
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (_, p) in &finite {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if finite.is_empty() {
            lo = [0.0; 2];
            hi = [0.0; 2];
        }
        let mut cell = radius.max(1e-6);
        let dims = |cell: f64| {
            (
                ((hi[0] - lo[0]) / cell) as usize + 1,
                ((hi[1] - lo[1]) / cell) as usize + 1,
            )
        };
        let (mut cols, mut rows) = dims(cell);
        while cols.saturating_mul(rows) > MAX_CELLS {
            cell *= 2.0;
            (cols, rows) = dims(cell);
        }
        let mut grid = PointGrid {
            radius: cell,
            origin: lo,
            cols,
            rows,
            starts: vec![0; cols * rows + 1],
            points: vec![[0.0; 2]; finite.len()],
            ids: vec![0; finite.len()],
        };
        // Counting sort by cell.
        let cells: Vec<usize> = finite.iter().map(|(_, p)| grid.cell_of(*p)).collect();
        for &c in &cells {
            grid.starts[c + 1] += 1;
        }
        for c in 0..cols * rows {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut next: Vec<u32> = grid.starts[..cols * rows].to_vec();
        for ((id, p), &c) in finite.iter().zip(&cells) {
            grid.points[next[c] as usize] = *p;
            grid.ids[next[c] as usize] = *id;
            next[c] += 1;
        }
        grid
    }

    fn cell_of(&self, p: Point2) -> usize {
        let cx = (((p[0] - self.origin[0]) / self.radius) as usize).min(self.cols - 1);
        let cy = (((p[1] - self.origin[1]) / self.radius) as usize).min(self.rows - 1);
        cy * self.cols + cx
    }

    /// The nearest point to `q` no farther than the radius given to [`PointGrid::new`],
    /// with its squared distance.
    pub fn nearest_within(&self, q: Point2, radius: f64) -> Option<(Point2, f64)> {
        self.nearest_within_excluding(q, radius, 0..0)
    }

    /// [`PointGrid::nearest_within`] ignoring the input points whose positions
    /// lie in `exclude` (a scan's returns inside a gap, say).
    pub fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)> {
        if self.points.is_empty() || !(q[0].is_finite() && q[1].is_finite()) {
            return None;
        }
        let r = radius.min(self.radius);
        let fx = (q[0] - self.origin[0]) / self.radius;
        let fy = (q[1] - self.origin[1]) / self.radius;
        // Outside the grid by more than a cell: nothing within reach.
        if fx < -1.0 || fy < -1.0 || fx >= (self.cols + 1) as f64 || fy >= (self.rows + 1) as f64 {
            return None;
        }
        let (cx, cy) = (fx.floor() as isize, fy.floor() as isize);
        let mut best: Option<(Point2, f64)> = None;
        for y in (cy - 1).max(0)..=(cy + 1).min(self.rows as isize - 1) {
            for x in (cx - 1).max(0)..=(cx + 1).min(self.cols as isize - 1) {
                let c = y as usize * self.cols + x as usize;
                let span = self.starts[c] as usize..self.starts[c + 1] as usize;
                for (p, id) in self.points[span.clone()].iter().zip(&self.ids[span]) {
                    if exclude.contains(&(*id as usize)) {
                        continue;
                    }
                    let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
                    if d2 <= r * r && best.is_none_or(|(_, b)| d2 < b) {
                        best = Some((*p, d2));
                    }
                }
            }
        }
        best
    }
}

/// "The nearest point within a radius", whoever answers it.
pub trait NearestPoint {
    /// The nearest point to `q` within `radius`, with its squared distance,
    /// ignoring the input points whose positions lie in `exclude`.
    fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)>;
}

impl NearestPoint for PointGrid {
    fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)> {
        PointGrid::nearest_within_excluding(self, q, radius, exclude)
    }
}

/// Every point looked at, as the plain reference implementations do.
#[derive(Debug, Clone, Copy)]
pub struct EveryPoint<'a>(pub &'a [Point2]);

impl NearestPoint for EveryPoint<'_> {
    fn nearest_within_excluding(
        &self,
        q: Point2,
        radius: f64,
        exclude: std::ops::Range<usize>,
    ) -> Option<(Point2, f64)> {
        let mut best: Option<(Point2, f64)> = None;
        for (i, p) in self.0.iter().enumerate() {
            if exclude.contains(&i) || !(p[0].is_finite() && p[1].is_finite()) {
                continue;
            }
            let d2 = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2);
            if d2 <= radius * radius && best.is_none_or(|(_, b)| d2 < b) {
                best = Some((*p, d2));
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn nearest_by_hand() {
        let g = PointGrid::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.05]], 0.5);
        let (p, d2) = g.nearest_within([0.9, 0.1], 0.5).unwrap();
        assert_eq!(p, [1.0, 0.0]);
        assert!((d2 - 0.02).abs() < 1e-12);
        assert_eq!(g.nearest_within([0.5, 0.6], 0.5), None);
        assert_eq!(
            g.nearest_within([-0.3, 0.0], 0.5).map(|x| x.0),
            Some([0.0, 0.0])
        );
        assert_eq!(g.nearest_within([9.0, 9.0], 0.5), None);
        assert_eq!(
            PointGrid::new(&[], 0.5).nearest_within([0.0, 0.0], 0.5),
            None
        );
        // Non-finite points are left out, non-finite queries find nothing.
        let h = PointGrid::new(&[[f64::NAN, 0.0], [0.0, 0.0]], 0.5);
        assert_eq!(h.nearest_within([f64::INFINITY, 0.0], 0.5), None);
        assert!(h.nearest_within([0.1, 0.0], 0.5).is_some());
        // (1, 0.45) is nearest to (1, 0); excluding input positions 0..2 leaves (1, 1.05).
        let g1 = PointGrid::new(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.05]], 1.0);
        let q = [1.0, 0.45];
        assert_eq!(g1.nearest_within(q, 1.0).map(|x| x.0), Some([1.0, 0.0]));
        assert_eq!(
            g1.nearest_within_excluding(q, 1.0, 0..2).map(|x| x.0),
            Some([1.0, 1.05])
        );
    }

    proptest! {
        /// Agrees with looking at every point.
        #[test]
        fn matches_a_scan_of_every_point(
            pts in prop::collection::vec((-5.0f64..5.0, -5.0f64..5.0), 0..60),
            q in (-6.0f64..6.0, -6.0f64..6.0),
            r in 0.05f64..2.0,
        ) {
            let pts: Vec<Point2> = pts.into_iter().map(|(x, y)| [x, y]).collect();
            let q = [q.0, q.1];
            let expect = pts
                .iter()
                .map(|p| (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2))
                .filter(|d2| *d2 <= r * r)
                .fold(None, |b: Option<f64>, d2| Some(b.map_or(d2, |b| b.min(d2))));
            let got = PointGrid::new(&pts, r).nearest_within(q, r).map(|x| x.1);
            prop_assert_eq!(got, expect);
            prop_assert_eq!(EveryPoint(&pts).nearest_within_excluding(q, r, 0..0).map(|x| x.1), expect);
        }
    }
}
