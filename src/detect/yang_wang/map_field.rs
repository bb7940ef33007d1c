//! The map built so far, as Sec. III-B's likelihood field sees it.
//!
//! Yang & Wang check the restored points against "the current laser scan and
//! the map built so far": a mirror facing away from what the laser sees now
//! (a 180-degree scanner facing a mirror shows the room behind it) reflects
//! surfaces only earlier sweeps saw. The map is the returns of earlier sweeps
//! placed in the map frame, on cells of `cell_m`, each cell stamped with the
//! first frame that saw it, so one field answers "the map before frame `i`"
//! for every `i`: the sequential run fills it as it goes, and the frame view
//! asks the filled field with `before = i` and gets the same answer.
//!
//! A sweep's beams inside its gaps (Sec. III-A) are left out: they are the
//! phantoms if the gap is a mirror, and a mirror's phantoms must not verify
//! the next mirror.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

use super::find_gaps_both_ways;
use crate::detect::Line2;
use crate::geom::{Point2, Pose2, dist2};
use crate::record::Scan;

/// Cells per chunk side.
const CHUNK: i32 = 16;
/// Marks a cell no sweep has seen.
const UNSEEN: u32 = u32::MAX;

/// A 16 x 16 block of cells.
#[derive(Debug, Clone, PartialEq)]
struct Chunk {
    /// Per cell (row-major, `y * CHUNK + x`), the frame from which it is in
    /// the map: the `min_frames`-th frame that saw it.
    first: Box<[u32; (CHUNK * CHUNK) as usize]>,
    /// Per cell, the last frame that saw it and how many frames have (to `min_frames`).
    seen: Box<[(u32, u16); (CHUNK * CHUNK) as usize]>,
    /// Per row, a bit per cell in the map: a query skips empty rows and cells.
    rows: [u16; CHUNK as usize],
    /// The earliest stamp in the chunk: a query before it skips the chunk.
    earliest: u32,
}

impl Default for Chunk {
    fn default() -> Self {
        Chunk {
            first: Box::new([UNSEEN; (CHUNK * CHUNK) as usize]),
            seen: Box::new([(UNSEEN, 0); (CHUNK * CHUNK) as usize]),
            rows: [0; CHUNK as usize],
            earliest: UNSEEN,
        }
    }
}

/// The returns of earlier sweeps on a sparse grid (map frame), each cell
/// stamped with the frame from which it is in the map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapField {
    cell_m: f64,
    min_frames: u16,
    /// Chunk coordinates -> index into `chunks`.
    index: HashMap<(i32, i32), u32, BuildHasherDefault<ChunkHasher>>,
    chunks: Vec<Chunk>,
    cells: usize,
}

/// Hashes chunk coordinates by one multiply (the std hasher, SipHash, was
/// most of a sweep's insertion time); the keys are small integers, not input
/// an attacker chooses.
#[derive(Default)]
struct ChunkHasher(u64);

impl Hasher for ChunkHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u8(*b);
        }
    }
    fn write_u8(&mut self, b: u8) {
        self.0 = (self.0.rotate_left(8) ^ b as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
    fn write_i32(&mut self, v: i32) {
        self.0 = (self.0.rotate_left(32) ^ v as u32 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

impl MapField {
    /// An empty field of cells `cell_m` wide (must be > 0) in which a cell
    /// counts once `min_frames` sweeps (at least 1) have returned from it: a
    /// person walking by, or a stray return, leaves no surface behind.
    pub fn new(cell_m: f64, min_frames: usize) -> Self {
        MapField {
            cell_m,
            min_frames: min_frames.clamp(1, u16::MAX as usize) as u16,
            index: HashMap::default(),
            chunks: Vec::new(),
            cells: 0,
        }
    }

    /// The cell size, metres.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// Cells in the map (seen by `min_frames` sweeps).
    pub fn len(&self) -> usize {
        self.cells
    }

    /// Whether no sweep has been added.
    pub fn is_empty(&self) -> bool {
        self.cells == 0
    }

    /// The cell holding `p` (map frame); `None` for non-finite or far-off points.
    fn cell_of(&self, p: Point2) -> Option<(i32, i32)> {
        let (x, y) = (p[0] / self.cell_m, p[1] / self.cell_m);
        // Cells beyond a million metres at 5 cm would overflow the chunk arithmetic.
        let ok = |v: f64| v.is_finite() && v.abs() < 1e9;
        // Truncation, one down for negative fractions: `floor` without the libm call.
        let floor = |v: f64| {
            let t = v as i32;
            t - ((t as f64) > v) as i32
        };
        (ok(x) && ok(y)).then(|| (floor(x), floor(y)))
    }

    /// The centre of cell `(x, y)`.
    fn centre(&self, x: i32, y: i32) -> Point2 {
        [
            (x as f64 + 0.5) * self.cell_m,
            (y as f64 + 0.5) * self.cell_m,
        ]
    }

    /// Counts `frame` as a sweep that saw the cell of `p` (map frame); the
    /// cell is in the map from the `min_frames`-th such frame on. Frames must
    /// come in order (as a run adds them); a frame counts once per cell.
    pub fn insert(&mut self, p: Point2, frame: u32) {
        let mut last = None;
        self.insert_near(p, frame, &mut last);
    }

    /// [`MapField::insert`] remembering the last chunk used: a sweep's
    /// consecutive returns mostly fall in one chunk.
    fn insert_near(&mut self, p: Point2, frame: u32, last: &mut Option<((i32, i32), usize)>) {
        let Some((x, y)) = self.cell_of(p) else {
            return;
        };
        let key = (x.div_euclid(CHUNK), y.div_euclid(CHUNK));
        let at = match *last {
            Some((k, at)) if k == key => at,
            _ => {
                let next = self.chunks.len() as u32;
                let at = *self.index.entry(key).or_insert(next) as usize;
                if at == self.chunks.len() {
                    self.chunks.push(Chunk::default());
                }
                *last = Some((key, at));
                at
            }
        };
        let chunk = &mut self.chunks[at];
        let (cx, cy) = (x.rem_euclid(CHUNK), y.rem_euclid(CHUNK));
        // Most of a sweep lands on cells already in the map: the row bits say so.
        if chunk.rows[cy as usize] & (1 << cx) != 0 {
            return;
        }
        let slot = (cy * CHUNK + cx) as usize;
        let (seen_last, count) = &mut chunk.seen[slot];
        if *seen_last == frame || *count >= self.min_frames {
            return;
        }
        *seen_last = frame;
        *count += 1;
        if *count == self.min_frames {
            chunk.first[slot] = frame;
            chunk.rows[cy as usize] |= 1 << cx;
            chunk.earliest = chunk.earliest.min(frame);
            self.cells += 1;
        }
    }

    /// Adds sweep `frame` seen from `laser` (the laser's pose in the map):
    /// every return except the beams inside its gaps (gaps as
    /// [`find_gaps_both_ways`] finds them with `gap_jump_m` and `min_gap_beams`).
    pub fn add_sweep(
        &mut self,
        scan: &Scan,
        laser: &Pose2,
        frame: u32,
        gap_jump_m: f64,
        min_gap_beams: usize,
    ) {
        let points = scan.points_by_beam();
        let mut skip = vec![false; points.len()];
        for gap in find_gaps_both_ways(scan, gap_jump_m, min_gap_beams) {
            gap.beams(skip.len()).for_each(|k| skip[k] = true);
        }
        let mut last = None;
        // `transform_point` would take the sine and cosine once per beam.
        let (s, c) = laser.yaw.sin_cos();
        for (p, skip) in points.iter().zip(skip) {
            if !skip && p[0].is_finite() {
                let at = [c * p[0] - s * p[1] + laser.x, s * p[0] + c * p[1] + laser.y];
                self.insert_near(at, frame, &mut last);
            }
        }
    }

    /// The squared distance from `q` (map frame) to the nearest centre of a
    /// cell in the map before frame `before`, within `radius`, among the cells
    /// on the negative side of `side` (map frame; the laser's side of a
    /// potential mirror: what lies beyond it is what the gap may be showing).
    pub fn nearest2(&self, q: Point2, radius: f64, before: u32, side: &Line2) -> Option<f64> {
        if radius.is_nan() || radius <= 0.0 || self.chunks.is_empty() {
            return None;
        }
        let (Some(lo), Some(hi)) = (
            self.cell_of([q[0] - radius, q[1] - radius]),
            self.cell_of([q[0] + radius, q[1] + radius]),
        ) else {
            return None;
        };
        let mut best = radius * radius;
        let mut found = false;
        for ky in lo.1.div_euclid(CHUNK)..=hi.1.div_euclid(CHUNK) {
            for kx in lo.0.div_euclid(CHUNK)..=hi.0.div_euclid(CHUNK) {
                let Some(&at) = self.index.get(&(kx, ky)) else {
                    continue;
                };
                let chunk = &self.chunks[at as usize];
                if chunk.earliest >= before {
                    continue;
                }
                // The chunk's cells that lie in the query's box.
                let x0 = (lo.0 - kx * CHUNK).max(0);
                let x1 = (hi.0 - kx * CHUNK).min(CHUNK - 1);
                let y0 = (lo.1 - ky * CHUNK).max(0);
                let y1 = (hi.1 - ky * CHUNK).min(CHUNK - 1);
                let in_box = ((1u32 << (x1 + 1)) - 1) as u16 & !(((1u32 << x0) - 1) as u16);
                for cy in y0..=y1 {
                    let mut bits = chunk.rows[cy as usize] & in_box;
                    while bits != 0 {
                        let cx = bits.trailing_zeros() as i32;
                        bits &= bits - 1;
                        if chunk.first[(cy * CHUNK + cx) as usize] >= before {
                            continue;
                        }
                        let c = self.centre(kx * CHUNK + cx, ky * CHUNK + cy);
                        let d2 = dist2(c, q);
                        if d2 <= best && side.distance(c) < 0.0 {
                            best = d2;
                            found = true;
                        }
                    }
                }
            }
        }
        found.then_some(best)
    }
}

/// A sweep's question to the map: the field, the laser's pose in the map, and
/// the frame (only earlier frames' cells count).
#[derive(Debug, Clone, Copy)]
pub struct MapContext<'a> {
    /// The map built so far.
    pub field: &'a MapField,
    /// The laser's pose in the map frame for this sweep.
    pub laser: Pose2,
    /// This sweep's frame: cells that joined the map at this frame or later are not yet in it.
    pub before: u32,
}

impl<'a> MapContext<'a> {
    /// Frame `frame`'s question to `field`, when there is a field and the
    /// frame has a laser pose.
    pub fn of_frame(
        field: Option<&'a MapField>,
        laser: Option<Pose2>,
        frame: usize,
    ) -> Option<MapContext<'a>> {
        Some(MapContext {
            field: field?,
            laser: laser?,
            before: frame as u32,
        })
    }

    /// `line` (laser frame) in the map frame.
    pub fn line_in_map(&self, line: &Line2) -> Line2 {
        let (s, c) = self.laser.yaw.sin_cos();
        let n = [
            c * line.normal[0] - s * line.normal[1],
            s * line.normal[0] + c * line.normal[1],
        ];
        Line2 {
            normal: n,
            offset: line.offset + n[0] * self.laser.x + n[1] * self.laser.y,
        }
    }
}

/// Whether `q` (laser frame) lies outside what `scan` sweeps: no beam lies
/// within half a beam of its bearing (a 180-degree scanner facing a mirror
/// sees the room behind itself in it). Only then may the map built so far
/// vouch for a restored point. Where the sweep covers `q`'s bearing, what it
/// sees there is the answer: asking the map (which holds every surface ever
/// seen) for points the sweep sees or that something in front of them hides
/// verified borderline gaps the sweep itself rejects, measured: zhu_corridor's
/// mirror grew from 100% to 110% of its length through a grazing gap whose
/// track the map kept alive, and freiburg-079 gained 2 more confirmed mirrors.
pub fn outside_sweep(scan: &Scan, q: Point2) -> bool {
    let inc = scan.angle_increment as f64;
    let n = scan.len() as f64;
    if n == 0.0 || inc == 0.0 || !inc.is_finite() {
        return true;
    }
    let from_first = (q[1].atan2(q[0]) - scan.angle_min as f64) / inc;
    let turn = std::f64::consts::TAU / inc.abs();
    // The bearing, a turn either way, as a beam index within half a beam of the sweep.
    ![0.0, turn, -turn]
        .into_iter()
        .map(|t| (from_first + t).round())
        .any(|k| k >= 0.0 && k < n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The half plane x < 10: no side restriction for points left of it.
    fn anywhere() -> Line2 {
        Line2 {
            normal: [1.0, 0.0],
            offset: 10.0,
        }
    }

    #[test]
    fn a_point_is_outside_a_sweep_only_off_its_bearings() {
        // Beams -90..90 deg, 1 deg apart.
        let scan = Scan {
            angle_min: -90f32.to_radians(),
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 30.0,
            ranges: vec![2.0; 181],
            ..Default::default()
        };
        // Ahead, at any range, and half a beam past the last beam: inside.
        assert!(!outside_sweep(&scan, [1.0, 0.3]));
        assert!(!outside_sweep(&scan, [20.0, -3.0]));
        let at = |deg: f64| [deg.to_radians().cos(), deg.to_radians().sin()];
        assert!(!outside_sweep(&scan, at(90.4)));
        // Behind the laser and a beam past either end: outside.
        assert!(outside_sweep(&scan, [-1.0, 0.1]));
        assert!(outside_sweep(&scan, at(91.0)));
        assert!(outside_sweep(&scan, at(-91.0)));
        // A full turn has no outside; a clockwise sweep is the same sweep.
        let full = Scan {
            angle_min: -std::f32::consts::PI,
            ranges: vec![2.0; 360],
            ..scan.clone()
        };
        assert!(!outside_sweep(&full, [-1.0, 0.1]));
        let clockwise = Scan {
            angle_min: 90f32.to_radians(),
            angle_increment: -1f32.to_radians(),
            ..scan
        };
        assert!(!outside_sweep(&clockwise, [1.0, 0.3]));
        assert!(outside_sweep(&clockwise, [-1.0, 0.1]));
    }

    #[test]
    fn a_cell_counts_only_for_later_frames_and_within_the_radius() {
        let mut f = MapField::new(0.1, 1);
        // (0.23, 0.41) lies in cell (2, 4), centre (0.25, 0.45).
        f.insert([0.23, 0.41], 7);
        f.insert([0.21, 0.48], 9);
        assert_eq!(f.len(), 1);
        let q = [0.25, 0.15];
        // 0.3 from the centre: squared 0.09.
        let d2 = f.nearest2(q, 0.35, 8, &anywhere()).unwrap();
        assert!((d2 - 0.09).abs() < 1e-12, "{d2}");
        // Frame 7 asks the map before itself: not yet there.
        assert_eq!(f.nearest2(q, 0.35, 7, &anywhere()), None);
        // Out of reach.
        assert_eq!(f.nearest2(q, 0.29, 8, &anywhere()), None);
    }

    #[test]
    fn a_cell_joins_the_map_once_enough_sweeps_have_seen_it() {
        let mut f = MapField::new(0.1, 3);
        let q = [0.25, 0.15];
        // Three returns of one sweep are one sweep.
        for _ in 0..3 {
            f.insert([0.23, 0.41], 2);
        }
        f.insert([0.23, 0.41], 5);
        assert!(f.is_empty());
        // The third sweep puts it in the map, from that frame on.
        f.insert([0.27, 0.44], 8);
        assert_eq!(f.len(), 1);
        assert_eq!(f.nearest2(q, 0.35, 8, &anywhere()), None);
        assert!(f.nearest2(q, 0.35, 9, &anywhere()).is_some());
        // More sweeps change nothing.
        f.insert([0.27, 0.44], 12);
        assert_eq!(f.len(), 1);
        assert_eq!(f.nearest2(q, 0.35, 8, &anywhere()), None);
    }

    #[test]
    fn the_nearest_of_several_cells_across_chunks_and_negative_coordinates() {
        let mut f = MapField::new(0.05, 1);
        // Cells either side of the chunk boundary at x = 0 and y = -0.8.
        for p in [[-0.02, -0.81], [0.02, -0.79], [0.6, 0.6], [-3.0, 2.0]] {
            f.insert(p, 0);
        }
        // From (0.0, -0.8): centres (-0.025, -0.825) and (0.025, -0.775),
        // both 0.025 * sqrt(2) away.
        let d2 = f.nearest2([0.0, -0.8], 0.4, 1, &anywhere()).unwrap();
        assert!((d2 - 2.0 * 0.025f64.powi(2)).abs() < 1e-12, "{d2}");
        let d2 = f.nearest2([-2.9, 2.0], 0.4, 1, &anywhere()).unwrap();
        // Centre (-2.975, 2.025).
        assert!((d2 - (0.075f64.powi(2) + 0.025f64.powi(2))).abs() < 1e-12);
    }

    #[test]
    fn cells_beyond_the_potential_mirror_do_not_count() {
        let mut f = MapField::new(0.1, 1);
        f.insert([1.05, 0.05], 0); // beyond x = 1
        f.insert([0.75, 0.05], 0); // in front of it
        let mirror = Line2 {
            normal: [1.0, 0.0],
            offset: 1.0,
        };
        // From (0.95, 0.05) the nearer cell is beyond the line.
        let d2 = f.nearest2([0.95, 0.05], 0.4, 1, &mirror).unwrap();
        assert!((d2 - 0.04).abs() < 1e-12, "{d2}");
    }

    #[test]
    fn a_sweep_adds_its_returns_but_not_those_inside_its_gaps() {
        // Beams -45..45 deg; a wall at x = 2 except a mirror over |y| <= 0.5,
        // whose phantoms return from x = 6.
        let scan = crate::detect::yang_wang::tests::scan(|_| 2.0);
        let mut f = MapField::new(0.05, 1);
        // The laser at (1, 1) facing +y: laser x is map +y.
        let laser = Pose2::new(1.0, 1.0, std::f64::consts::FRAC_PI_2);
        f.add_sweep(&scan, &laser, 4, 1.5, 3);
        assert!(!f.is_empty());
        // The wall (map y = 3) is there, the phantoms (map y = 7) are not.
        assert!(f.nearest2([2.0, 3.0], 0.05, 5, &anywhere()).is_some());
        assert_eq!(f.nearest2([1.0, 7.0], 0.5, 5, &anywhere()), None);
    }

    #[test]
    fn a_sweep_leaves_out_a_gap_through_the_seam_of_its_full_turn() {
        // The mirror's phantoms at x = -9 lie in the gap 350..370 (beams
        // 351..359 and 0..9); the walls around are in the map.
        let scan = crate::detect::yang_wang::tests::room_with_a_mirror_at_180_deg(-180.0);
        let mut f = MapField::new(0.05, 1);
        f.add_sweep(&scan, &Pose2::default(), 0, 1.5, 3);
        assert_eq!(f.nearest2([-9.0, 0.0], 1.0, 1, &anywhere()), None);
        assert_eq!(f.nearest2([-9.0, -1.4], 1.0, 1, &anywhere()), None);
        for p in [[-3.0, 0.6], [-3.0, -0.6], [3.0, 0.0], [0.0, 3.0]] {
            assert!(f.nearest2(p, 0.05, 1, &anywhere()).is_some(), "{p:?}");
        }
    }

    #[test]
    fn a_line_moves_into_the_map_frame() {
        let field = MapField::new(0.1, 1);
        let ctx = MapContext {
            field: &field,
            laser: Pose2::new(1.0, 1.0, std::f64::consts::FRAC_PI_2),
            before: 0,
        };
        // Laser-frame x = 2 is map-frame y = 3.
        let l = ctx.line_in_map(&Line2 {
            normal: [1.0, 0.0],
            offset: 2.0,
        });
        assert!((l.normal[0]).abs() < 1e-12 && (l.normal[1] - 1.0).abs() < 1e-12);
        assert!((l.offset - 3.0).abs() < 1e-12);
    }
}
