//! The cells a beam passes: Bresenham's line between two cells (the
//! traversal Zhu et al. Sec. VII names for clearing). Integer steps only, so
//! insertion runs at tens of millions of cells a second.

use super::geometry::Cell;

/// Calls `visit` for every cell of Bresenham's line from `from` to `to`, both
/// included, in order from `from`. Each step moves one cell along the major
/// axis and at most one along the minor axis (8-connected).
pub fn line_cells(from: Cell, to: Cell, mut visit: impl FnMut(Cell)) {
    let (dx, dy) = ((to.0 - from.0).abs(), -(to.1 - from.1).abs());
    let (sx, sy) = (
        if from.0 < to.0 { 1 } else { -1 },
        if from.1 < to.1 { 1 } else { -1 },
    );
    let (mut x, mut y) = from;
    let mut err = dx + dy;
    loop {
        visit((x, y));
        if (x, y) == to {
            return;
        }
        let e2 = 2 * err;
        if e2 >= dy {
            err += dy;
            x += sx;
        }
        if e2 <= dx {
            err += dx;
            y += sy;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cells(from: Cell, to: Cell) -> Vec<Cell> {
        let mut v = Vec::new();
        line_cells(from, to, |c| v.push(c));
        v
    }

    #[test]
    fn lines_by_hand() {
        // A point.
        assert_eq!(cells((2, 3), (2, 3)), vec![(2, 3)]);
        // Axis-aligned, either way.
        assert_eq!(cells((0, 0), (3, 0)), vec![(0, 0), (1, 0), (2, 0), (3, 0)]);
        assert_eq!(
            cells((0, 2), (0, -1)),
            vec![(0, 2), (0, 1), (0, 0), (0, -1)]
        );
        // The diagonal.
        assert_eq!(cells((0, 0), (-2, 2)), vec![(0, 0), (-1, 1), (-2, 2)]);
        // Slope 1/2: the line y = x / 2 is at y = 0.5 over x = 1 and 1.5 over
        // x = 3, exact ties, which Bresenham's error term rounds up.
        assert_eq!(
            cells((0, 0), (4, 2)),
            vec![(0, 0), (1, 1), (2, 1), (3, 2), (4, 2)]
        );
        // Steep: one cell per row.
        assert_eq!(cells((0, 0), (1, 3)), vec![(0, 0), (0, 1), (1, 2), (1, 3)]);
    }

    #[test]
    fn every_line_is_eight_connected_and_as_long_as_its_major_axis() {
        for (to_x, to_y) in [(7, 3), (-5, 11), (13, -13), (-9, -2), (0, 6)] {
            let v = cells((1, 1), (1 + to_x, 1 + to_y));
            assert_eq!(v.len() as i64, to_x.abs().max(to_y.abs()) + 1);
            for w in v.windows(2) {
                assert!((w[1].0 - w[0].0).abs() <= 1 && (w[1].1 - w[0].1).abs() <= 1);
            }
        }
    }
}
