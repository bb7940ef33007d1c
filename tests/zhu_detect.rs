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

/// The Sec. V map over whole recordings, evaluated like the paper's tables:
/// length accuracy (detected length / true length) within 2% of 100% and no
/// false mirrors. The scenes where a mirror is never met head on, or is seen
/// only briefly (facing mirrors, the mirror box, the lab), are reported, not
/// yet held (see the closing note of issue 4).
#[test]
fn the_mirror_map_recovers_the_true_mirrors() {
    use mirrorscope::pipeline::{DetectorKind, Params, run_mirrors, run_report};
    let params = Params {
        detector: DetectorKind::Zhu,
        ..Params::default()
    };
    for (file, hold) in [
        ("../shared/data/independent/corridor60.mcap", true),
        ("../shared/data/independent/box4.mcap", true),
        ("../shared/data/independent/yw_corridor.mcap", true),
        ("recordings/zhu_corridor.mcap", true),
        ("recordings/zhu_classroom.mcap", true),
        ("recordings/yw_corridor.mcap", true),
        ("recordings/zhu_facing.mcap", false),
        ("recordings/zhu_box.mcap", false),
    ] {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        let report = run_report(file, &rec, &run_mirrors(&rec, &params), &params);
        let e = report.evaluation.expect("the recording has a world");
        for r in &e.true_mirrors {
            eprintln!(
                "{file}: mirror {:?}-{:?}: length accuracy {:.1}%",
                r.from,
                r.to,
                100.0 * r.length_accuracy
            );
            if hold {
                assert!(
                    (r.length_accuracy - 1.0).abs() <= 0.02,
                    "{file}: mirror {:?}-{:?}: {r:?}",
                    r.from,
                    r.to
                );
            }
        }
        eprintln!(
            "{file}: {} false mirrors, {} panes taken for mirrors",
            e.false_mirrors, e.glass_as_mirror
        );
        assert_eq!(e.glass_as_mirror, 0, "{file}");
        if hold {
            assert_eq!(e.false_mirrors, 0, "{file}");
        }
    }
}
