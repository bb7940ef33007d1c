//! The sonar's inverse sensor model: a cone of the Range message's field of
//! view; the arc at the measured range holds the echo, the cone before it is
//! free (Moravec & Elfes 1985, in its simplest two-region form).

use super::geometry::GridGeometry;
use super::occupancy::OccupancyGrid;
use super::params::GridParams;
use crate::geom::{Pose2, normalize_angle};

/// Inserts one sonar reading: the sonar at `sonar` (map frame, x along its
/// axis) measured `range` with a cone of `fov` radians. Every cell whose
/// centre lies in the cone gets `sonar_miss_log_odds` when nearer than
/// `range - sonar_arc_m / 2`, `sonar_hit_log_odds` when within `sonar_arc_m / 2`
/// of the range, nothing beyond. Each cell is updated once per reading.
/// Returns the cells updated.
pub fn insert_sonar(
    grid: &mut OccupancyGrid,
    sonar: &Pose2,
    range: f64,
    fov: f64,
    params: &GridParams,
) -> usize {
    if !(range.is_finite() && range > 0.0 && fov.is_finite() && fov > 0.0) {
        return 0;
    }
    // At least half a cell, so the arc always holds the cells the range falls in.
    let half_arc = (0.5 * params.sonar_arc_m).max(0.5 * grid.geometry.resolution);
    let reach = range + half_arc;
    let half = 0.5 * fov.min(std::f64::consts::PI);
    let g: GridGeometry = grid.geometry;
    // The cone's bounding box: the apex and the arc's extreme points.
    let mut lo = [sonar.x, sonar.y];
    let mut hi = lo;
    for k in 0..=8 {
        let a = sonar.yaw - half + fov.min(std::f64::consts::PI) * k as f64 / 8.0;
        let p = [sonar.x + reach * a.cos(), sonar.y + reach * a.sin()];
        lo = [lo[0].min(p[0]), lo[1].min(p[1])];
        hi = [hi[0].max(p[0]), hi[1].max(p[1])];
    }
    let (c0, c1) = (g.cell_of(lo), g.cell_of(hi));
    let mut updated = 0;
    for y in c0.1.max(0)..=c1.1.min(g.height as i64 - 1) {
        for x in c0.0.max(0)..=c1.0.min(g.width as i64 - 1) {
            let c = g.center((x, y));
            let (dx, dy) = (c[0] - sonar.x, c[1] - sonar.y);
            let d = dx.hypot(dy);
            if d > reach || normalize_angle(dy.atan2(dx) - sonar.yaw).abs() > half {
                continue;
            }
            let delta = if d >= range - half_arc {
                params.sonar_hit_log_odds
            } else {
                params.sonar_miss_log_odds
            };
            grid.update((x, y), delta, params);
            updated += 1;
        }
    }
    updated
}

/// Yang & Wang 2008, Sec. II (Eq. 1-2): a cell is a potential obstacle the
/// laser cannot see (glass) when the laser map calls it free with
/// probability below `kappa_l` and the sonar map calls it occupied with
/// probability above `kappa_s`; the fused cell takes the sonar map's value
/// there and the laser map's everywhere else. Both grids share one geometry.
pub fn fuse(
    laser: &OccupancyGrid,
    sonar: &OccupancyGrid,
    kappa_l: f64,
    kappa_s: f64,
) -> OccupancyGrid {
    // Compare in log-odds: p < k  <=>  l < ln(k / (1 - k)).
    let (ll, ls) = (
        (kappa_l / (1.0 - kappa_l)).ln() as f32,
        (kappa_s / (1.0 - kappa_s)).ln() as f32,
    );
    let log_odds = laser
        .log_odds
        .iter()
        .zip(&sonar.log_odds)
        .map(|(&l, &s)| if l < ll && s > ls { s } else { l })
        .collect();
    OccupancyGrid {
        geometry: laser.geometry,
        log_odds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> OccupancyGrid {
        // 12.5 cm cells over -1..3 x -1..1.
        OccupancyGrid::new(
            GridGeometry::covering([-1.0, -1.0], [3.0, 1.0], 0.125, 0.0, 10_000).unwrap(),
        )
    }

    #[test]
    fn a_cone_clears_before_the_arc_and_marks_the_arc() {
        let p = GridParams::default();
        let mut g = grid();
        // A sonar looking along +x on the row of cell centres y = 0.0625, 0.4
        // rad cone, echo at 2 m; `at(x, dy)` reads the cell dy off that row.
        let y0 = 0.0625;
        let n = insert_sonar(&mut g, &Pose2::new(0.0, y0, 0.0), 2.0, 0.4, &p);
        assert!(n > 0);
        let at = |x: f64, dy: f64| g.at(g.geometry.cell_of([x, y0 + dy]));
        // On the axis: free at 1 m, the echo at 2 m, nothing at 2.5 m.
        assert_eq!(at(1.0, 0.0), p.sonar_miss_log_odds);
        assert_eq!(at(2.0, 0.0), p.sonar_hit_log_odds);
        assert_eq!(at(2.5, 0.0), 0.0);
        // Off the cone (20 deg half-angle is 0.2 rad = 11.5 deg): at 1 m, y = 0.4 is 21.8 deg off.
        assert_eq!(at(1.0, 0.4), 0.0);
        assert_eq!(at(1.0, 0.15), p.sonar_miss_log_odds);
        // Behind the sonar: nothing.
        assert_eq!(at(-0.5, 0.0), 0.0);
        // Bad readings change nothing.
        let before = g.clone();
        assert_eq!(
            insert_sonar(&mut g, &Pose2::new(0.0, 0.0, 0.0), f64::NAN, 0.4, &p),
            0
        );
        assert_eq!(
            insert_sonar(&mut g, &Pose2::new(0.0, 0.0, 0.0), 2.0, 0.0, &p),
            0
        );
        assert_eq!(g, before);
    }

    #[test]
    fn fusion_takes_the_sonar_only_where_the_laser_sees_through() {
        let mut laser = grid();
        let mut sonar = grid();
        // Cell A: laser very free (p 0.018), sonar very occupied (p 0.98): glass.
        // Cell B: laser free but not below kappa_l (p 0.12): stays laser.
        // Cell C: laser occupied, sonar free: stays laser.
        let (a, b, c) = ((2, 2), (3, 3), (4, 4));
        laser.set(a, -4.0);
        sonar.set(a, 4.0);
        laser.set(b, -2.0);
        sonar.set(b, 4.0);
        laser.set(c, 3.0);
        sonar.set(c, -3.0);
        let f = fuse(&laser, &sonar, 0.05, 0.95);
        assert_eq!((f.at(a), f.at(b), f.at(c)), (4.0, -2.0, 3.0));
        // Elsewhere the laser's (unknown) value.
        assert_eq!(f.at((7, 7)), 0.0);
    }
}
