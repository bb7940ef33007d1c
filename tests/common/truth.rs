//! The true mirrors of a simulated scene's world, and the distances the
//! tests measure the tracks against them with.

use mirrorscope::geom::Point2;
use mirrorscope::record::{Material, Recording};

/// The true mirrors of `rec`'s world.
pub fn true_mirrors(rec: &Recording) -> Vec<[Point2; 2]> {
    let world = rec.world.as_ref().expect("a simulated scene has its world");
    world
        .segments
        .iter()
        .filter(|s| s.material == Material::Mirror)
        .map(|s| [s.from, s.to])
        .collect()
}

/// The distance between two points.
pub fn dist(a: Point2, b: Point2) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Where `p` lies along the segment `s` (0 at its start, its length at its
/// end), and how far off its line.
pub fn along_and_off(p: Point2, s: [Point2; 2]) -> (f64, f64) {
    let l = dist(s[0], s[1]);
    let u = [(s[1][0] - s[0][0]) / l, (s[1][1] - s[0][1]) / l];
    let w = [p[0] - s[0][0], p[1] - s[0][1]];
    (w[0] * u[0] + w[1] * u[1], (w[0] * u[1] - w[1] * u[0]).abs())
}

/// The distance from `p` to the segment `s`.
pub fn to_segment(p: Point2, s: [Point2; 2]) -> f64 {
    let l = dist(s[0], s[1]);
    let (t, off) = along_and_off(p, s);
    if t < 0.0 {
        dist(p, s[0])
    } else if t > l {
        dist(p, s[1])
    } else {
        off
    }
}

/// The true mirror nearest the middle of `ends`.
pub fn true_mirror_of(ends: [Point2; 2], truth: &[[Point2; 2]]) -> [Point2; 2] {
    let mid = [
        (ends[0][0] + ends[1][0]) / 2.0,
        (ends[0][1] + ends[1][1]) / 2.0,
    ];
    *truth
        .iter()
        .min_by(|a, b| to_segment(mid, **a).total_cmp(&to_segment(mid, **b)))
        .expect("a mirror")
}
