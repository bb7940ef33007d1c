//! Occupancy grids: a grid geometry owning resolution and index conversion,
//! log-odds cells with clamping, beams inserted along Bresenham lines.

mod bresenham;
mod geometry;
mod occupancy;
mod params;
mod sonar_cone;

pub use bresenham::line_cells;
pub use geometry::{Cell, GridGeometry};
pub use occupancy::{Occupancy, OccupancyGrid, classify, probability};
pub use params::GridParams;
pub use sonar_cone::{fuse, insert_sonar};
