//! Occupancy maps before and after correction on every bundled scene and the
//! independent recordings, measured against the true world (issue 5's
//! thresholds): phantom cells after <= 5% of before, true surfaces wrongly
//! cleared <= 1%, every mirror's cells occupied.

mod common;

use std::path::{Path, PathBuf};

use mirrorscope::correct::CorrectionMode;
use mirrorscope::grid::{GridParams, Occupancy};
use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::pipeline::{
    AfterMethod, MapInputs, MapsAgainstWorld, Params, map_after, map_before, maps_report,
    recording_geometry, recording_maps, run_mirrors, run_report,
};
use mirrorscope::record::Recording;

fn path(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

const SCENES: [&str; 11] = [
    "recordings/zhu_corridor.mcap",
    "recordings/zhu_classroom.mcap",
    "recordings/zhu_facing.mcap",
    "recordings/zhu_box.mcap",
    "recordings/yw_corridor.mcap",
    "recordings/lab.mcap",
    "../shared/data/independent/corridor60.mcap",
    "../shared/data/independent/box4.mcap",
    "../shared/data/independent/yw_corridor.mcap",
    "../shared/data/independent/hidden_none.mcap",
    // hidden_mount_yaw's laser mount is recorded wrong on purpose: its maps
    // are smeared before and after, so it is printed, not held.
    "../shared/data/independent/hidden_mount_yaw.mcap",
];

fn maps_of(rec: &Recording, file: &str, params: &Params) -> MapsAgainstWorld {
    let rec = &*rec.calibrated(&params.laser);
    let report = run_report(file, rec, &run_mirrors(rec, params), params);
    common::maps_against_world(rec, &report, params)
}

#[test]
fn corrected_maps_lose_the_phantom_rooms_and_keep_the_walls() {
    for file in SCENES {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        // The report measures every method: Zhu online, Yang & Wang offline cut and reflected.
        let w = maps_of(&rec, file, &Params::default());
        assert_eq!(w.methods.len(), 3);
        for q in &w.methods {
            let (after, mode) = (q.after_method, q.correction);
            eprintln!(
                "{file} {after:?}/{mode:?}: phantom {} -> {} ({:.1}%), cleared {:.2}%, mirror cells {}/{}, pane cells {}/{} (before {}/{})",
                w.before.phantom_cells,
                q.after.phantom_cells,
                q.phantom_after_percent_of_before,
                q.surface_cleared_percent,
                q.after.mirror_cells_occupied,
                q.after.mirror_cells,
                q.after.window_cells_occupied,
                q.after.window_cells,
                w.before.window_cells_occupied,
                w.before.window_cells,
            );
            if file.contains("hidden_mount_yaw") {
                continue;
            }
            assert!(
                w.before.phantom_cells > 50,
                "{file}: a phantom room to remove"
            );
            // Reflecting phantoms back puts them where the mirror's line and
            // ends say. On the mirror-clad pillars a beam just past a corner
            // goes by: with the 5 cm margin at their open ends, reflect
            // tripled the phantoms there (box4 116 -> 319); without it, the
            // few beams that graze a corner inside its seen end (overshot by
            // millimetres) still left 22; told apart by their neighbours, 4.
            assert!(
                q.phantom_after_percent_of_before <= 5.0,
                "{file} {after:?}/{mode:?}: {q:?}"
            );
            // Reflected legs end where the mirror's line sends them: on
            // yw_corridor, 6 m on, its line 0.33 deg off (Zhu's runs cut by
            // the sweep's edge) put them 7 cm past the far wall, clearing
            // 1.87% of the wall's cells. With its line right they land on it.
            assert!(
                q.surface_cleared_percent <= 1.0,
                "{file} {after:?}/{mode:?}: {q:?}"
            );
            assert_eq!(
                q.after.mirror_cells_occupied, q.after.mirror_cells,
                "{file} {after:?}/{mode:?}"
            );
            // Every pane the fused detector reported is an obstacle in the map.
            assert_eq!(
                q.after.window_cells_occupied, q.after.window_cells,
                "{file}"
            );
        }
        // The configured method (offline, cut) is the one reported on its own.
        let configured = &w.methods[1];
        assert_eq!(configured.after, w.after);
    }
}

/// The lab simulated with a laser that sweeps while the robot moves
/// (`motion_distortion`). Placed by the scan's stamp, the phantom rooms
/// stay (a third of their cells, seen) and every wall smears; deskewed
/// (`[laser] deskew`), the maps meet the thresholds of the recordings
/// measured at once.
#[test]
fn a_sweep_measured_while_moving_maps_cleanly_once_deskewed() {
    let model = common::default_model_with(mirrorscope::sim::Effect::MotionDistortion(
        Default::default(),
    ));
    let rec = common::simulated("lab", &model, 11);
    let mut params = Params::default();
    let smeared = maps_of(&rec, "lab-sweeping", &params);
    assert!(
        smeared.phantom_after_percent_of_before > 20.0,
        "{smeared:?}"
    );
    params.laser.deskew = true;
    let w = maps_of(&rec, "lab-sweeping", &params);
    eprintln!(
        "lab-sweeping: phantom {} -> {} placed by the stamp, {} -> {} deskewed",
        smeared.before.phantom_cells,
        smeared.after.phantom_cells,
        w.before.phantom_cells,
        w.after.phantom_cells
    );
    for q in &w.methods {
        assert!(q.phantom_after_percent_of_before <= 5.0, "{q:?}");
        assert!(q.surface_cleared_percent <= 1.0, "{q:?}");
        assert_eq!(q.after.mirror_cells_occupied, q.after.mirror_cells, "{q:?}");
        assert_eq!(q.after.window_cells_occupied, q.after.window_cells, "{q:?}");
    }
}

/// Zhu Sec. VII by hand: a mirror confirmed at frame 2 makes what frames 0-1 saw
/// through it unknown (the phantom wall and the free cells before it), and
/// later frames are cut at it.
#[test]
fn an_online_mirror_forgets_its_phantoms() {
    use mirrorscope::geom::Pose2;
    use mirrorscope::pipeline::ReportMirror;
    use mirrorscope::record::{Frame, Scan};
    // One beam per degree from -45 to 45; a mirror at x = 2 over |y| <= 0.5
    // shows the wall x = -2 behind the laser as a phantom wall at x = 6; the
    // real wall x = 2 beside it.
    let angles: Vec<f64> = (-45..=45).map(|d| (d as f64).to_radians()).collect();
    let scan = Scan {
        angle_min: -45f32.to_radians(),
        angle_increment: 1f32.to_radians(),
        range_min: 0.05,
        range_max: 12.0,
        ranges: angles
            .iter()
            .map(|a| {
                (if (2.0 * a.tan()).abs() <= 0.5 {
                    6.0
                } else {
                    2.0
                } / a.cos()) as f32
            })
            .collect(),
        ..Default::default()
    };
    const Y: f64 = 0.05;
    let mut rec = Recording::default();
    for i in 0..5 {
        rec.frames.push(Frame {
            stamp_ns: i,
            scan: scan.clone(),
            // Half a cell up, so the beams near 0 deg end inside a cell, not on a boundary.
            pose: Some(Pose2::new(0.0, Y, 0.0)),
            sonar: Vec::new(),
        });
    }
    let params = GridParams {
        resolution_m: 0.1,
        ..GridParams::default()
    };
    // Cell boundaries at x = -1.05 + 0.1 k and y = -3 + 0.1 k: the points
    // looked at below (x = 1, 2, 4, 6; y = Y, Y + 1) all lie mid-cell.
    let geometry = mirrorscope::grid::GridGeometry {
        resolution: 0.1,
        origin: [-1.05, -3.0],
        width: 100,
        height: 60,
    };
    let mirror = ReportMirror {
        id: 0,
        start: [2.0, Y - 0.5],
        end: [2.0, Y + 0.5],
        alpha: 0.0,
        rho: 2.0,
        covariance: [[1e-4, 0.0], [0.0, 1e-4]],
        observations: 3,
        first_frame: 0,
        last_frame: 4,
        confirmed_frame: 2,
        confidence: 0.5,
        evidence: None,
    };
    let before = map_before(&rec, geometry, 5, &params);
    let online = |mirrors: &[ReportMirror]| {
        let inputs = MapInputs {
            recording: &rec,
            mirrors,
            windows: &[],
            grid: &params,
            after: AfterMethod::Online,
            mode: CorrectionMode::Cut,
        };
        map_after(geometry, 5, &inputs)
    };
    let after = online(std::slice::from_ref(&mirror));
    let cell = |x: f64, y: f64| geometry.cell_of([x, Y + y]);
    let occ =
        |g: &mirrorscope::grid::OccupancyGrid, x: f64, y: f64| g.occupancy(cell(x, y), &params);
    // Before: the phantom wall at x = 6 is occupied, the phantom room free
    // (five misses: -2, p = 0.12).
    assert_eq!(occ(&before, 6.0, 0.0), Occupancy::Occupied);
    assert_eq!(occ(&before, 4.0, 0.0), Occupancy::Free);
    // After: both unknown (frames 0-1 forgotten at frame 2, frames 2-4 cut), the
    // mirror occupied, the room in front free, the real wall beside it occupied.
    assert_eq!(after.at(cell(6.0, 0.0)), 0.0);
    assert_eq!(after.at(cell(4.0, 0.0)), 0.0);
    assert_eq!(occ(&after, 2.0, 0.0), Occupancy::Occupied);
    assert_eq!(occ(&after, 1.0, 0.0), Occupancy::Free);
    assert_eq!(occ(&after, 2.0, 1.0), Occupancy::Occupied);
    // Confirmed only after the last frame: nothing is corrected.
    let late = ReportMirror {
        confirmed_frame: 5,
        ..mirror
    };
    let unchanged = online(&[late]);
    assert_eq!(unchanged, before);
}

/// Yang & Wang's corridor has sonar. While the robot drives along the glass
/// window, the laser sees through the pane ahead of it (only a beam within 3
/// deg of the normal returns from glass, and that beam reaches each part of
/// the pane only when the robot is beside it) and calls those cells free, but
/// the sonar cones reaching ahead echo from them: the fused map (Eq. 1-2)
/// marks them as an obstacle, the laser map alone does not. At the end the
/// laser has passed the whole pane at normal incidence, and under clamping
/// those last hits win: both maps then mark every pane cell.
#[test]
fn the_fused_map_marks_the_window_the_laser_sees_through() {
    use mirrorscope::grid::{fuse, line_cells, probability};
    use mirrorscope::pipeline::IncrementalMaps;
    use mirrorscope::record::Material;
    for file in [
        "recordings/yw_corridor.mcap",
        "../shared/data/independent/yw_corridor.mcap",
    ] {
        let rec = read_recording(&path(file), &TopicChoice::default(), &|_| {}).unwrap();
        let params = Params::default();
        let run = run_mirrors(&rec, &params);
        let report = run_report(file, &rec, &run, &params);
        let geometry = recording_geometry(&rec, &params.grid).unwrap();
        let inputs = MapInputs::new(&rec, &report.mirrors, &report.windows, &params);
        let world = rec.world.as_ref().unwrap();
        let glass: Vec<_> = world
            .segments
            .iter()
            .filter(|s| s.material == Material::Glass)
            .collect();
        let mut pane = Vec::new();
        for s in &glass {
            line_cells(geometry.cell_of(s.from), geometry.cell_of(s.to), |c| {
                pane.push(c)
            });
        }
        // The frame where the robot is beside the middle of the pane.
        let mid_x = glass
            .iter()
            .map(|s| (s.from[0] + s.to[0]) / 2.0)
            .sum::<f64>()
            / glass.len() as f64;
        let mid = (0..rec.len())
            .find(|&i| rec.laser_pose(i).is_some_and(|l| l.x >= mid_x))
            .unwrap();
        let mut maps = IncrementalMaps::new(geometry, &inputs);
        let (kl, ks) = (params.correction.kappa_l, params.correction.kappa_s);
        let occupied = |g: &mirrorscope::grid::OccupancyGrid, c| {
            g.occupancy(c, &params.grid) == Occupancy::Occupied
        };
        for (when, frames) in [("halfway", mid), ("at the end", rec.len())] {
            maps.advance_to(&inputs, frames);
            let sonar = maps.sonar.as_ref().expect("sonar");
            let fused = fuse(&maps.before, sonar, kl, ks);
            let laser_n = pane.iter().filter(|c| occupied(&maps.before, **c)).count();
            let fused_n = pane.iter().filter(|c| occupied(&fused, **c)).count();
            // Cells the fusion marks that the laser calls free (below kappa_l).
            let seen_through = pane
                .iter()
                .filter(|c| occupied(&fused, **c) && probability(maps.before.at(**c)) < kl)
                .count();
            eprintln!(
                "{file} {when} (frame {frames}): pane cells {}, laser marks {laser_n}, fused marks {fused_n}, of which the laser sees through {seen_through}",
                pane.len()
            );
            if when == "halfway" {
                assert!(seen_through >= 5 && fused_n >= laser_n + 5, "{file}");
            } else {
                assert_eq!(fused_n, pane.len(), "{file}");
            }
        }
        // The corrected fused map marks the whole pane too, and the phantom
        // room stays gone.
        let w = maps_of(&rec, file, &params);
        let fa = w.fused_after.unwrap();
        assert_eq!(fa.window_cells_occupied, fa.window_cells, "{file}");
        assert!(fa.phantom_cells <= w.before.phantom_cells / 20, "{file}");
    }
}

/// Maps of the real CARMEN logs (compared by eye with the published PNG
/// beside each: docs/carmen_intel_map.png is one): every log gives a map of
/// walls and free space, and the fused detector's few confirmed mirrors
/// (real glass, perhaps) change only a sliver of it.
#[test]
fn every_carmen_log_maps() {
    for name in ["aces", "csail", "fhw", "freiburg-079", "intel"] {
        let file = format!("../shared/data/carmen/{name}-corrected.log.gz");
        let rec = read_recording(&path(&file), &TopicChoice::default(), &|_| {}).unwrap();
        let params = Params::default();
        let run = run_mirrors(&rec, &params);
        let report = run_report(&file, &rec, &run, &params);
        let geometry = recording_geometry(&rec, &params.grid).unwrap();
        let inputs = MapInputs::new(&rec, &report.mirrors, &report.windows, &params);
        let maps = recording_maps(geometry, rec.len(), &inputs, (0.05, 0.95));
        let m = maps_report(&inputs, &maps, &params);
        eprintln!(
            "{name}: {} x {} cells, occupied {} free {} before; occupied {} after ({} mirrors)",
            m.width,
            m.height,
            m.before.occupied,
            m.before.free,
            m.after.occupied,
            report.mirrors.len()
        );
        assert!(m.before.occupied > 5_000, "{name}");
        assert!(m.before.free > 10 * m.before.occupied, "{name}");
        let changed = m.before.occupied.abs_diff(m.after.occupied);
        assert!(changed * 50 <= m.before.occupied, "{name}: {changed}");
    }
}

/// A laser at the origin reporting `range_max` = inf: three beams at -10, 0
/// and +10 deg, the middle one `middle` metres out, the others on a wall 2 m
/// ahead.
fn far_return(middle: f32) -> Recording {
    use mirrorscope::geom::Pose2;
    use mirrorscope::record::{Frame, Scan};
    let a = 10f32.to_radians();
    let wall = 2.0 / a.cos();
    let scan = Scan {
        angle_min: -a,
        angle_increment: a,
        range_min: 0.05,
        range_max: f32::INFINITY,
        ranges: vec![wall, middle, wall],
        ..Default::default()
    };
    Recording {
        source: "far.mcap".into(),
        frames: vec![Frame {
            stamp_ns: 0,
            scan,
            pose: Some(Pose2::new(0.0, 0.0, 0.0)),
            sonar: vec![],
        }],
        ..Default::default()
    }
}

#[test]
fn a_return_beyond_the_maps_reach_is_mapped_as_no_return() {
    let params = GridParams::default();
    assert_eq!(params.max_range_m, 100.0);
    // One corrupt range (1e30 m from a sensor with range_max = inf) used to
    // span the grid past max_cells: no map at all.
    let rec = far_return(1e30);
    let g = recording_geometry(&rec, &params).expect("a map");
    // The pose and the two wall returns (2 m ahead, +-0.35 m) with 1 m of
    // margin all round: 4 x 2.7 m, 80 x 54 cells at 0.05 m (and one for the edges).
    assert!(
        g.width <= 81 && g.height <= 55,
        "{} x {}",
        g.width,
        g.height
    );
    let map = map_before(&rec, g, 1, &params);
    let wall = g.cell_of([2.0, 2.0 * 10f64.to_radians().tan()]);
    assert_eq!(map.occupancy(wall, &params), Occupancy::Occupied);
    // Within reach, a far return is mapped: 60 m is, with a reach of 100.
    let rec = far_return(60.0);
    let g = recording_geometry(&rec, &params).unwrap();
    let map = map_before(&rec, g, 1, &params);
    assert_eq!(
        map.occupancy(g.cell_of([60.0, 0.0]), &params),
        Occupancy::Occupied
    );
    // And with the reach set below it, it is not (nor is the grid sized for it).
    let near = GridParams {
        max_range_m: 50.0,
        ..GridParams::default()
    };
    let g = recording_geometry(&rec, &near).unwrap();
    assert!(g.width <= 81, "{}", g.width);
}

/// Runs `mirrorscope` with `args`, killed after `limit`: `None` when it did
/// not finish in time (a test of a hang must fail, not hang).
fn mirrorscope_within(args: &[&str], limit: std::time::Duration) -> Option<std::process::Output> {
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = std::time::Instant::now();
    while start.elapsed() < limit {
        if child.try_wait().unwrap().is_some() {
            return Some(child.wait_with_output().unwrap());
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    None
}

#[test]
fn a_far_return_through_a_mirror_is_not_walked_to() {
    // Found by a fuzz of wild recordings: range_max = inf, returns at 1e30 m
    // among 1081-beam sweeps, a mirror Zhu's detector confirms (every 30th
    // beam saturated). The online map forgets what the beams through a
    // pending mirror saw; it walked the cells out to the raw 1e30 m end.
    // Which of the noise's segments merge into a mirror is the noise's
    // doing: two observations confirm one, so that some mirror is confirmed
    // and its beams walked whatever the detector's details.
    let dir = tempfile::tempdir().unwrap();
    let (out, report) = (dir.path().join("o.mcap"), dir.path().join("r.json"));
    let params = dir.path().join("p.toml");
    let mut p = Params::default();
    p.map.min_observations = 2;
    mirrorscope::io::write_params_file(&p, &params).unwrap();
    let args = [
        "run",
        "tests/data/fuzz-finds/far_return_through_a_mirror.mcap",
        "--report",
        report.to_str().unwrap(),
        "--detector",
        "zhu",
        "--params",
        params.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    let o = mirrorscope_within(&args, std::time::Duration::from_secs(120))
        .expect("the run finishes (it took hours)");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    assert_eq!(report["frames"], 52);
    assert!(!report["mirrors"].as_array().unwrap().is_empty());
}

#[test]
fn a_surface_or_beam_ending_far_away_is_drawn_only_over_the_grid() {
    use mirrorscope::grid::{GridGeometry, OccupancyGrid};
    use mirrorscope::pipeline::mark_surfaces;
    // Found by the fuzz: Zhu's detector, fed returns at 1e30 m, confirmed a
    // mirror ending there, and marking it walked Bresenham's line cell by
    // cell toward it (the run did not finish). Run on a thread, so that a
    // return of the walk fails the test instead of hanging it.
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let params = GridParams::default();
        let g = GridGeometry::covering([0.0, 0.0], [1.0, 1.0], 0.05, 0.0, 10_000).unwrap();
        let mut grid = OccupancyGrid::new(g);
        mark_surfaces(&mut grid, &[[[0.5, 0.5], [1e30, 0.5]]], &params);
        let marked = grid.count(Occupancy::Occupied, &params);
        let mut beam = OccupancyGrid::new(g);
        let cells = beam.insert_beam([0.5, 0.5], [0.5, -1e30], true, &params);
        tx.send((g.width, marked, cells)).unwrap();
    });
    let (width, marked, cells) = rx
        .recv_timeout(std::time::Duration::from_secs(60))
        .expect("drawn in time");
    // The row from x = 0.5 to the grid's right edge: 10 of its 20 cells; the
    // beam clears the 11 cells of its column from y = 0.5 down to the edge.
    assert_eq!((width, marked, cells), (20, 10, 11));
}
