//! Zhu et al.'s per-frame detector on recordings whose mirrors are known.

use std::path::{Path, PathBuf};

use mirrorscope::detect::zhu::{ZhuParams, detect, reference::detect_reference};
use mirrorscope::io::{TopicChoice, read_recording};

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

#[test]
fn corridor_segments_lie_on_the_true_mirror_and_match_the_reference() {
    for (file, mirror) in [
        (
            "../shared/data/independent/corridor60.mcap",
            ([6.0, 0.0], [6.6, 0.0]),
        ),
        ("recordings/zhu_corridor.mcap", ([6.05, 0.03], [6.65, 0.03])),
    ] {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        let params = ZhuParams::default();
        let (mut frames_with_segment, mut longest) = (0, 0.0f64);
        for (i, f) in rec.frames.iter().enumerate() {
            let fast = detect(&f.scan, &params);
            assert!(
                fast == detect_reference(&f.scan, &params),
                "{file} frame {i}: fast and reference differ"
            );
            let laser = rec.laser_pose(i).unwrap();
            for d in &fast {
                let Some([a, b]) = d.segment_in_map(&laser) else {
                    continue;
                };
                frames_with_segment += 1;
                // On the mirror's line (1 cm noise) and within its extent (plus d_limit).
                for p in [a, b] {
                    assert!((p[1] - mirror.0[1]).abs() < 0.03, "{file} frame {i}: {p:?}");
                    assert!(
                        p[0] > mirror.0[0] - 0.05 && p[0] < mirror.1[0] + 0.05,
                        "{file} frame {i}: {p:?}"
                    );
                }
                longest = longest.max((b[0] - a[0]).hypot(b[1] - a[1]));
            }
        }
        eprintln!(
            "{file}: {frames_with_segment} frames with a segment, longest {longest:.3} m of {:.3}",
            mirror.1[0] - mirror.0[0]
        );
        assert!(frames_with_segment > 5, "{file}");
        assert!(
            longest > 0.5 * (mirror.1[0] - mirror.0[0]),
            "{file}: longest {longest}"
        );
    }
}

/// Zhu's per-frame detector feeding the Sec. V map, over a whole recording.
fn zhu_map(rec: &mirrorscope::record::Recording) -> mirrorscope::track::ZhuMirrorMap {
    let params = ZhuParams::default();
    let mut map = mirrorscope::track::ZhuMirrorMap::default();
    for (i, f) in rec.frames.iter().enumerate() {
        let Some(laser) = rec.laser_pose(i) else {
            continue;
        };
        for d in detect(&f.scan, &params) {
            if let Some(seg) = d.segment_in_map(&laser) {
                map.add(seg, i, &params);
            }
        }
    }
    map
}

/// Length accuracy (the paper's metric: detected length on the true mirror over
/// its length) of the Sec. V map. The scenes with facing mirrors and the mirror
/// box are reported, not yet held to the 98% (see the closing note of issue 4).
#[test]
fn the_mirror_map_recovers_the_true_mirrors() {
    for (file, hold) in [
        ("../shared/data/independent/corridor60.mcap", true),
        ("../shared/data/independent/box4.mcap", true),
        ("recordings/zhu_corridor.mcap", true),
        ("recordings/zhu_classroom.mcap", true),
        ("recordings/zhu_facing.mcap", false),
        ("recordings/zhu_box.mcap", false),
    ] {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        let world = rec.world.clone().unwrap();
        let map = zhu_map(&rec);
        let truth: Vec<_> = world
            .segments
            .iter()
            .filter(|s| s.material == mirrorscope::record::Material::Mirror)
            .collect();
        for t in &truth {
            let line = mirrorscope::detect::Line2::through(t.from, {
                let d = [t.to[0] - t.from[0], t.to[1] - t.from[1]];
                let l = d[0].hypot(d[1]);
                [-d[1] / l, d[0] / l]
            });
            let best = map
                .mirrors
                .iter()
                .filter(|m| m.ends.iter().all(|p| line.distance(*p).abs() < 0.05))
                .map(|m| {
                    let (a, b) = (line.along(m.ends[0]), line.along(m.ends[1]));
                    let (ta, tb) = (line.along(t.from), line.along(t.to));
                    // Length of the part of the detection on the true mirror, over its length.
                    let overlap = (a.max(b).min(ta.max(tb)) - a.min(b).max(ta.min(tb))).max(0.0);
                    overlap / t.length()
                })
                .fold(0.0f64, f64::max);
            eprintln!(
                "{file}: mirror {:?}-{:?}: {:.1}% found",
                t.from,
                t.to,
                100.0 * best
            );
            if hold {
                assert!(
                    best >= 0.98,
                    "{file}: mirror {:?}-{:?}: only {:.1}% found",
                    t.from,
                    t.to,
                    100.0 * best
                );
            }
        }
        eprintln!("{file}: {} map mirrors", map.mirrors.len());
    }
}
