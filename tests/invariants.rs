//! Properties that must hold for any input (proptest): reflecting twice is
//! the identity; a cut scan is never longer than the raw one; grid log-odds
//! stay within their clamps; EKF covariances stay symmetric positive definite;
//! merging segments never shortens a mirror; gaps do not depend on which way
//! round the sweep is written.

use mirrorscope::correct::cut_scan;
use mirrorscope::detect::Line2;
use mirrorscope::detect::yang_wang::find_gaps;
use mirrorscope::detect::zhu::ZhuParams;
use mirrorscope::grid::{GridGeometry, GridParams, OccupancyGrid};
use mirrorscope::record::Scan;
use mirrorscope::track::{MapLine, ZhuMirrorMap};
use nalgebra::Matrix2;
use proptest::prelude::*;

fn point() -> impl Strategy<Value = [f64; 2]> {
    (-20.0f64..20.0, -20.0f64..20.0).prop_map(|(x, y)| [x, y])
}

fn sweep() -> impl Strategy<Value = Scan> {
    (
        prop::collection::vec(
            prop_oneof![6 => 0.1f32..11.0, 1 => Just(f32::INFINITY), 1 => Just(f32::NAN)],
            8..400,
        ),
        -3.2f32..3.2,
        any::<bool>(),
    )
        .prop_map(|(ranges, angle_min, clockwise)| {
            let n = ranges.len() as f32;
            let inc = std::f32::consts::TAU / n * if clockwise { -1.0 } else { 1.0 };
            Scan {
                angle_min,
                angle_increment: inc,
                range_min: 0.05,
                range_max: 12.0,
                ranges,
                ..Default::default()
            }
        })
}

proptest! {
    #[test]
    fn reflecting_twice_is_the_identity(a in point(), b in point(), p in point()) {
        prop_assume!((a[0] - b[0]).hypot(a[1] - b[1]) > 1e-3);
        let line = Line2::through_points(a, b).unwrap();
        let back = line.reflect(line.reflect(p));
        prop_assert!((back[0] - p[0]).abs() < 1e-9 && (back[1] - p[1]).abs() < 1e-9, "{p:?} -> {back:?}");
        // And a reflection keeps the distance to the line, on the other side.
        let q = line.reflect(p);
        prop_assert!((line.distance(q) + line.distance(p)).abs() < 1e-9);
    }

    #[test]
    fn a_cut_scan_is_never_longer_than_the_raw_one(
        scan in sweep(),
        mirrors in prop::collection::vec((point(), point()), 0..4),
    ) {
        let mirrors: Vec<[[f64; 2]; 2]> = mirrors.into_iter().map(|(a, b)| [a, b]).collect();
        let (cut, n) = cut_scan(&scan, &mirrors);
        prop_assert_eq!(cut.len(), scan.len());
        let mut changed = 0;
        for i in 0..scan.len() {
            let (r, c) = (scan.ranges[i], cut.ranges[i]);
            if scan.is_return(i) {
                // A return may only come nearer (cut at a mirror in front of it;
                // a mirror nearer than range_min leaves a range below it).
                prop_assert!(c.is_finite() && c <= r, "beam {i}: {r} -> {c}");
            }
            if r.to_bits() != c.to_bits() {
                changed += 1;
            }
        }
        prop_assert!(changed <= n, "{changed} beams changed, {n} reported cut");
        if mirrors.is_empty() {
            prop_assert_eq!(n, 0);
        }
    }

    #[test]
    fn grid_log_odds_stay_within_their_clamps(
        beams in prop::collection::vec((point(), point(), any::<bool>()), 1..60),
        hit in 0.05f32..3.0,
        miss in -3.0f32..-0.05,
    ) {
        let params = GridParams { hit_log_odds: hit, miss_log_odds: miss, ..GridParams::default() };
        let geometry = GridGeometry { resolution: 0.5, origin: [-20.0, -20.0], width: 80, height: 80 };
        let mut grid = OccupancyGrid::new(geometry);
        for (a, b, h) in beams {
            grid.insert_beam(a, b, h, &params);
        }
        for y in 0..80 {
            for x in 0..80 {
                let l = grid.at((x, y));
                prop_assert!(l >= params.min_log_odds && l <= params.max_log_odds, "{l}");
            }
        }
    }

    #[test]
    fn ekf_covariances_stay_symmetric_positive_definite(
        start in (-3.1f64..3.1, -5.0f64..5.0, 1e-6f64..1.0, 1e-6f64..1.0, -0.9f64..0.9),
        obs in prop::collection::vec((-0.2f64..0.2, -0.5f64..0.5, 1e-8f64..0.5, 1e-8f64..0.5, -0.99f64..0.99), 1..40),
    ) {
        let cov = |sa: f64, sr: f64, c: f64| {
            let off = c * (sa * sr).sqrt();
            Matrix2::new(sa, off, off, sr)
        };
        let mut x = MapLine { alpha: start.0, rho: start.1, covariance: cov(start.2, start.3, start.4) };
        for (da, dr, sa, sr, c) in obs {
            let z = MapLine { alpha: x.alpha + da, rho: x.rho + dr, covariance: cov(sa, sr, c) };
            let (next, _) = mirrorscope::track::ekf::update(&x, &z);
            let p = next.covariance;
            prop_assert!((p[(0, 1)] - p[(1, 0)]).abs() <= 1e-12 * p.abs().max(), "{p}");
            prop_assert!(p[(0, 0)] > 0.0 && p.determinant() > 0.0, "{p}");
            // An update never makes the estimate less certain than before.
            prop_assert!(p[(0, 0)] <= x.covariance[(0, 0)] * (1.0 + 1e-9));
            x = next;
        }
    }

    #[test]
    fn merging_segments_never_shortens_a_mirror(
        along in prop::collection::vec((0.0f64..3.0, 0.05f64..1.0, -0.005f64..0.005), 1..12),
    ) {
        // Segments on (nearly) one line y = 2: every merge keeps or grows the mirror.
        let params = ZhuParams::default();
        let mut map = ZhuMirrorMap::default();
        for (start, len, wobble) in along {
            let before: Vec<(usize, f64)> = map.mirrors.iter().map(|m| (m.id, m.length())).collect();
            let seg = [[start, 2.0 + wobble], [start + len, 2.0 - wobble]];
            map.add(seg, 0, &params);
            // The merged ends are the farthest ends projected onto the refitted line
            // (Fig. 18): a line turned by at most eps_angle loses at most 1 - cos of it.
            let keep = params.eps_angle_deg.to_radians().cos();
            // A mirror merged into another lives on in it.
            for (id, len_before) in before {
                prop_assert!(
                    map.mirrors.iter().any(|m| m.length() >= len_before * keep - 1e-9),
                    "mirror {id} ({len_before} m) shrank: now {:?}",
                    map.mirrors.iter().map(|m| m.length()).collect::<Vec<_>>()
                );
            }
        }
    }

    #[test]
    fn gaps_do_not_depend_on_which_way_round_the_sweep_is_written(
        levels in prop::collection::vec(prop_oneof![3 => 1.0f32..1.2, 2 => 5.0f32..5.5], 8..300),
        angle_min in -3.2f32..3.2,
    ) {
        // Eq. 4-5 measure the inner beams against the gap's first edge, so which
        // edge comes first matters when ranges differ by nearly d, and (found by
        // this test) a gap from a far edge to a much nearer one is found only
        // from its far side (the walk stops at the first beam within d beyond
        // the first edge, and a nearer beam is within that). With surfaces near
        // (1-1.2 m) and far (5-5.5 m) every difference is clear of d = 1.5 m,
        // and the gaps must be the same either way round.
        let n = levels.len();
        let scan = Scan {
            angle_min,
            angle_increment: std::f32::consts::TAU / n as f32,
            range_min: 0.05,
            range_max: 12.0,
            ranges: levels,
            ..Default::default()
        };
        let reversed = Scan {
            angle_min: scan.angle_min + scan.angle_increment * (n as f32 - 1.0),
            angle_increment: -scan.angle_increment,
            ranges: scan.ranges.iter().rev().copied().collect(),
            ..scan.clone()
        };
        let forward: Vec<(usize, usize)> = find_gaps(&scan, 1.5, 3).iter().map(|g| (g.i, g.j)).collect();
        // Reversed beam k is beam n - 1 - k; a gap through the seam (its j
        // counted on past the last beam) keeps its length.
        let mut backward: Vec<(usize, usize)> = find_gaps(&reversed, 1.5, 3)
            .iter()
            .map(|g| {
                let i = (2 * n - 1 - g.j) % n;
                (i, i + g.j - g.i)
            })
            .collect();
        backward.sort();
        prop_assert_eq!(forward, backward);
    }
}
