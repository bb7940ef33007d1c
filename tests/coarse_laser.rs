//! A laser whose beams lie 1 degree apart, as on small robots (the
//! simulator's `rplidar` preset: 360 beams a turn at 5.5 Hz), driven through
//! the lab. Zhu's reflection points are the beams' crossings with the mirror
//! line, so they lie at least one beam spacing apart: 3.35 m * pi / 180 =
//! 5.8 cm where the laser meets the lab's second mirror head on, wider than
//! the paper's d_limit of 3 cm. Zhu's cluster then joins points within
//! `d_limit_beams` (1.5) beam spacings.

mod common;

use std::path::Path;

use mirrorscope::io::{TopicChoice, assemble, read_world_file, sim_run_to_store};
use mirrorscope::pipeline::{DetectorKind, Params, RunReport};
use mirrorscope::record::Recording;
use mirrorscope::sim::{LaserPreset, SensorModel, Trajectory, simulate_run};

fn lab_with_a_coarse_laser() -> Recording {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let world = read_world_file(&root.join("assets/worlds/lab.toml")).unwrap();
    // The lab's drive with the laser a trajectory file names.
    let lab = std::fs::read_to_string(root.join("assets/trajectories/lab.toml")).unwrap();
    let trajectory = Trajectory::from_toml_str(&format!("{lab}laser = \"rplidar\"\n")).unwrap();
    assert_eq!(trajectory.laser, LaserPreset::Rplidar);
    let run = simulate_run(&world, &SensorModel::default(), &trajectory, 1);
    let store = sim_run_to_store(&run);
    assemble(
        store,
        Path::new("lab_rplidar.mcap"),
        &TopicChoice::default(),
        vec![],
    )
    .unwrap()
}

fn report(rec: &Recording, params: &Params) -> RunReport {
    common::printed_report(params.detector.name(), "lab_rplidar", rec, params)
}

#[test]
fn every_detector_finds_the_labs_mirrors_with_beams_a_degree_apart() {
    let rec = lab_with_a_coarse_laser();
    assert_eq!(rec.frames[0].scan.len(), 360);
    for detector in DetectorKind::ALL {
        let params = Params {
            detector,
            ..Params::default()
        };
        let e = report(&rec, &params).evaluation.unwrap();
        assert_eq!(
            (e.false_mirrors, e.glass_as_mirror),
            (0, 0),
            "{}",
            detector.name()
        );
        for r in &e.true_mirrors {
            // Zhu's segment ends at the last beam crossing with a pair: up to
            // a beam spacing (5.8 cm of the 60 cm mirror) short of the true
            // ends, so at least 90%. The gap detectors register whole sweeps.
            let least = if detector == DetectorKind::Zhu {
                0.90
            } else {
                0.98
            };
            assert!(
                r.detected_id.is_some() && r.length_accuracy >= least && r.length_accuracy <= 1.03,
                "{}: {r:?}",
                detector.name()
            );
            assert!(
                r.angle_error_deg.is_some_and(|a| a <= 0.35),
                "{}: {r:?}",
                detector.name()
            );
        }
    }
}

#[test]
fn the_papers_d_limit_alone_loses_the_mirror_seen_from_afar() {
    let rec = lab_with_a_coarse_laser();
    let mut params = Params {
        detector: DetectorKind::Zhu,
        ..Params::default()
    };
    params.zhu.d_limit_beams = 0.0;
    let e = report(&rec, &params).evaluation.unwrap();
    // The first mirror is met head on from 1 m (1.7 cm between crossings);
    // the second only from 3.35 m.
    assert!(
        e.true_mirrors[0].detected_id.is_some(),
        "{:?}",
        e.true_mirrors[0]
    );
    assert_eq!(
        e.true_mirrors[1].detected_id, None,
        "{:?}",
        e.true_mirrors[1]
    );
}

/// The tracker's walk and the plain pair list give the same segments with
/// the reach in beam spacings too.
#[test]
fn the_cluster_walk_gives_the_references_segments_with_beams_a_degree_apart() {
    use mirrorscope::detect::zhu::{ZhuParams, detect_segments, reference::detect_reference};
    let rec = lab_with_a_coarse_laser();
    let params = ZhuParams::default();
    let mut segments = 0;
    for (i, f) in rec.frames.iter().enumerate() {
        let walk = detect_segments(&f.scan, &params);
        let reference = detect_reference(&f.scan, &params);
        assert_eq!(walk.len(), reference.len(), "frame {i}");
        for (w, r) in walk.iter().zip(&reference) {
            assert_eq!(w.segment, r.segment, "frame {i}");
            segments += w.segment.is_some() as usize;
        }
    }
    // Both mirrors, met head on on 30 frames.
    assert!(segments >= 30, "{segments}");
}
