//! Occupancy grids as ROS map_server files: a PGM image and the YAML beside
//! it (image, resolution, origin, negate, occupied_thresh, free_thresh, mode),
//! written as `map_saver` writes them in trinary mode: occupied 0, free 254,
//! unknown 205.

use std::path::{Path, PathBuf};

use super::IoError;
use super::atomic::write_atomic;
use crate::grid::{GridParams, Occupancy, OccupancyGrid, classify};

/// The grey level `map_saver` gives each belief.
fn grey(occupancy: Occupancy) -> u8 {
    match occupancy {
        Occupancy::Occupied => 0,
        Occupancy::Free => 254,
        Occupancy::Unknown => 205,
    }
}

/// The PGM (binary P5) of `grid`: one byte per cell, the top row first (the
/// image's first row is the grid's largest y, as map_server expects).
pub fn map_pgm(grid: &OccupancyGrid, params: &GridParams) -> Vec<u8> {
    let g = &grid.geometry;
    let mut out = format!(
        "P5\n# mirrorscope occupancy grid, {} m/cell\n{} {}\n255\n",
        g.resolution, g.width, g.height
    )
    .into_bytes();
    out.reserve(g.len());
    for row in (0..g.height).rev() {
        let cells = &grid.log_odds[row * g.width..(row + 1) * g.width];
        out.extend(cells.iter().map(|&l| grey(classify(l, params))));
    }
    out
}

/// The map_server YAML for `image` (a file name beside it).
pub fn map_yaml(grid: &OccupancyGrid, params: &GridParams, image: &str) -> String {
    let g = &grid.geometry;
    format!(
        "image: {image}\nmode: trinary\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\noccupied_thresh: {}\nfree_thresh: {}\n",
        g.resolution,
        g.origin[0],
        g.origin[1],
        params.occupied_probability,
        params.free_probability
    )
}

/// The YAML path beside a PGM path: `map.pgm` -> `map.yaml`.
pub fn yaml_beside(pgm: &Path) -> PathBuf {
    pgm.with_extension("yaml")
}

/// Writes `grid` to `pgm` and its YAML beside it, each atomically.
pub fn write_map_files(
    grid: &OccupancyGrid,
    params: &GridParams,
    pgm: &Path,
) -> Result<PathBuf, IoError> {
    let image = pgm
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "map.pgm".into());
    let yaml = yaml_beside(pgm);
    write_atomic(pgm, &map_pgm(grid, params))?;
    write_atomic(&yaml, map_yaml(grid, params, &image).as_bytes())?;
    Ok(yaml)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridGeometry;

    #[test]
    fn a_small_map_by_hand() {
        // 3 x 2 cells of 0.5 m from (-1, 2): row 0 is y in [2, 2.5).
        let geometry = GridGeometry {
            resolution: 0.5,
            origin: [-1.0, 2.0],
            width: 3,
            height: 2,
        };
        let mut grid = OccupancyGrid::new(geometry);
        grid.set((0, 0), 4.0); // occupied, bottom left
        grid.set((2, 1), -4.0); // free, top right
        let p = GridParams::default();
        let pgm = map_pgm(&grid, &p);
        let header = "P5\n# mirrorscope occupancy grid, 0.5 m/cell\n3 2\n255\n";
        assert_eq!(&pgm[..header.len()], header.as_bytes());
        // Top row first: (0,1) (1,1) (2,1), then (0,0) (1,0) (2,0).
        assert_eq!(&pgm[header.len()..], &[205, 205, 254, 0, 205, 205]);
        let yaml = map_yaml(&grid, &p, "before.pgm");
        assert_eq!(
            yaml,
            "image: before.pgm\nmode: trinary\nresolution: 0.5\norigin: [-1, 2, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
        );
        assert_eq!(
            yaml_beside(Path::new("/tmp/a/before.pgm")),
            Path::new("/tmp/a/before.yaml")
        );
    }
}
