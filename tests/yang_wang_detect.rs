//! Yang & Wang's mirror prediction (Sec. III-A/B) on recordings whose mirrors and panes are known.

use std::path::{Path, PathBuf};

use mirrorscope::detect::yang_wang::{YangWangParams, predict};
use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::record::Material;

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Predictions whose two edge points lie on a segment of `material` (map frame, within 10 cm).
fn on_material(file: &str) -> (usize, usize, usize) {
    let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
    let world = rec.world.clone().unwrap();
    let params = YangWangParams::default();
    let near = |p: [f64; 2], m: Material| {
        world.segments.iter().filter(|s| s.material == m).any(|s| {
            let d = [s.to[0] - s.from[0], s.to[1] - s.from[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let u = (((p[0] - s.from[0]) * d[0] + (p[1] - s.from[1]) * d[1]) / l2).clamp(0.0, 1.0);
            (p[0] - s.from[0] - u * d[0]).hypot(p[1] - s.from[1] - u * d[1]) < 0.1
        })
    };
    let (mut mirror, mut glass, mut other) = (0, 0, 0);
    for (i, f) in rec.frames.iter().enumerate() {
        let laser = rec.laser_pose(i).unwrap();
        for c in predict(&f.scan, &params)
            .into_iter()
            .filter(|c| c.is_mirror)
        {
            let (a, b) = (
                laser.transform_point(c.gap.p_i),
                laser.transform_point(c.gap.p_j),
            );
            // The gap's edges are the frame or wall around the mirror: look at the midpoint.
            let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
            if near(mid, Material::Mirror) {
                mirror += 1;
            } else if near(mid, Material::Glass) {
                glass += 1;
            } else {
                other += 1;
            }
        }
    }
    eprintln!(
        "{file}: mirror predictions on the mirror {mirror}, on glass {glass}, elsewhere {other}"
    );
    (mirror, glass, other)
}

#[test]
fn gaps_over_the_mirror_verify_and_gaps_over_the_glass_do_not() {
    for file in [
        "../shared/data/independent/yw_corridor.mcap",
        "../shared/data/independent/corridor60.mcap",
        "recordings/yw_corridor.mcap",
        "recordings/zhu_corridor.mcap",
    ] {
        let (mirror, glass, other) = on_material(file);
        assert!(
            mirror > 20,
            "{file}: the mirror is predicted in many frames: {mirror}"
        );
        assert!(
            glass * 10 <= mirror,
            "{file}: the window is rarely taken for a mirror: {glass} vs {mirror}"
        );
        assert!(
            other * 5 <= mirror,
            "{file}: few predictions elsewhere: {other} vs {mirror}"
        );
    }
}

/// The grid-backed step gives the plain reference's predictions and
/// observations on every frame of recordings with mirrors, glass and pillars.
#[test]
fn the_grid_gives_the_references_predictions() {
    use mirrorscope::detect::yang_wang::reference::predict_reference;
    let params = YangWangParams::default();
    let mut verified = 0;
    for file in [
        "../shared/data/independent/yw_corridor.mcap",
        "../shared/data/independent/box4.mcap",
        "recordings/zhu_corridor.mcap",
        "recordings/lab.mcap",
    ] {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        for (i, f) in rec.frames.iter().enumerate() {
            let fast = predict(&f.scan, &params);
            let plain = predict_reference(&f.scan, &params);
            assert_eq!(fast.len(), plain.len(), "{file} frame {i}");
            for (a, b) in fast.iter().zip(&plain) {
                assert_eq!(
                    (&a.gap, &a.restored, a.is_mirror),
                    (&b.gap, &b.restored, b.is_mirror),
                    "{file} frame {i}"
                );
                assert!(
                    (a.likelihood - b.likelihood).abs() < 1e-12,
                    "{file} frame {i}"
                );
                match (&a.observation, &b.observation) {
                    (Some(x), Some(y)) => {
                        verified += 1;
                        assert_eq!(x.ends, y.ends, "{file} frame {i}");
                        for (u, v) in x
                            .covariance
                            .iter()
                            .flatten()
                            .zip(y.covariance.iter().flatten())
                        {
                            assert!(
                                (u - v).abs() <= 1e-9 * v.abs().max(1e-12),
                                "{file} frame {i}: {u} {v}"
                            );
                        }
                    }
                    (None, None) => {}
                    other => panic!("{file} frame {i}: {other:?}"),
                }
            }
        }
    }
    assert!(verified > 200, "{verified}");
}
