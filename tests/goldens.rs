//! The project's own golden images: one per important layer on the bundled
//! scenes, rendered by `mirrorscope snapshot`'s renderer (the GUI's main view)
//! and compared with egui's thresholds against tests/snapshots/golden_*.png.
//! After an intended change of a view: `UPDATE_SNAPSHOTS=1 cargo test --test goldens`,
//! then look at the new PNGs before committing them.

mod common;

use std::path::Path;
use std::sync::Arc;

use mirrorscope::app::MapShown;
use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::pipeline::Params;
use mirrorscope::snapshot::{Renderer, SnapshotRequest, ViewChoice};
use mirrorscope::view::LayerKind;

fn renderer(file: &str, layers: &[LayerKind], map: MapShown) -> Renderer {
    renderer_with(file, layers, map, Params::default())
}

fn renderer_with(file: &str, layers: &[LayerKind], map: MapShown, params: Params) -> Renderer {
    let rec = read_recording(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join(file),
        &TopicChoice::default(),
        &|_| {},
    )
    .unwrap();
    renderer_on(rec, layers, map, params)
}

fn renderer_on(
    rec: mirrorscope::record::Recording,
    layers: &[LayerKind],
    map: MapShown,
    params: Params,
) -> Renderer {
    let request = SnapshotRequest {
        frame: 0,
        size: [640, 400],
        layers: Some(layers.to_vec()),
        params,
        map,
        side_by_side: false,
        params_b: None,
        view: ViewChoice::Fitted,
        follow: false,
        mark: None,
        mark_in_b: false,
    };
    Renderer::new(Arc::new(rec), &request).unwrap()
}

fn golden(r: &mut Renderer, frame: usize, name: &str) {
    let shot = r.render(frame).unwrap();
    egui_kittest::image_snapshot(&shot.image, format!("golden_{name}"));
}

#[test]
fn the_raw_scan_and_the_zhu_steps() {
    use LayerKind::*;
    // The Zhu corridor as the robot meets the mirror head on: the raw scan
    // with its phantom room, then Zhu's candidate line, reflection points and segment.
    let mut r = renderer(
        "recordings/zhu_corridor.mcap",
        &[Grid, World, Scan, Robot],
        MapShown::Off,
    );
    golden(&mut r, 105, "zhu_corridor_raw_scan");
    let mut r = renderer(
        "recordings/zhu_corridor.mcap",
        &[
            Grid,
            World,
            Scan,
            ZhuLines,
            ZhuIntersections,
            ZhuSegments,
            ZhuBeams,
            Robot,
        ],
        MapShown::Off,
    );
    golden(&mut r, 105, "zhu_corridor_zhu_steps");
}

#[test]
fn restored_points_and_mirrors_with_their_bands() {
    use LayerKind::*;
    // Yang & Wang: the gap's returns restored across its line, onto the real wall.
    let mut r = renderer(
        "../shared/data/independent/corridor60.mcap",
        &[Grid, World, Scan, YwGaps, YwRestored, Robot],
        MapShown::Off,
    );
    golden(&mut r, 180, "corridor60_restored_points");
    // The classroom's three mirrors confirmed, each with its 2-sigma band, over the truth.
    let mut r = renderer(
        "recordings/zhu_classroom.mcap",
        &[Grid, TrueMirrors, World, Trajectory, MirrorMap, Robot],
        MapShown::Off,
    );
    golden(&mut r, 700, "zhu_classroom_mirrors_with_bands");
}

#[test]
fn grids_before_after_and_their_difference() {
    use LayerKind::*;
    let layers = [Grid, Occupancy, MirrorMap, Robot];
    for (map, name) in [
        (MapShown::Before, "before"),
        (MapShown::After, "after"),
        (MapShown::Difference, "difference"),
    ] {
        let mut r = renderer("recordings/yw_corridor.mcap", &layers, map);
        golden(&mut r, 1346, &format!("yw_corridor_grid_{name}"));
    }
}

#[test]
fn a_turned_laser_mapped_as_it_is_and_calibrated() {
    use LayerKind::*;
    // hidden_mount_yaw's laser is turned 2 deg from its mount: mapped as the
    // file says, the walls smear and the rooms behind the mirrors stay; with the turn
    // the model-gap workflow finds as `[laser]`, the map is the world's.
    let layers = [Grid, Occupancy, MirrorMap, Robot];
    let file = "../shared/data/independent/hidden_mount_yaw.mcap";
    let mut r = renderer(file, &layers, MapShown::After);
    golden(&mut r, 815, "hidden_mount_yaw_after_uncalibrated");
    let mut params = Params::default();
    params.laser.mount_yaw_deg = 2.0;
    let mut r = renderer_with(file, &layers, MapShown::After, params);
    golden(&mut r, 815, "hidden_mount_yaw_after_calibrated");
}

#[test]
fn a_sweeping_laser_mapped_by_its_stamps_and_deskewed() {
    use LayerKind::*;
    // The lab simulated with a laser that sweeps while the robot moves
    // (`motion_distortion`). Placed by the scans' stamps the walls smear and
    // the rooms behind the mirrors stay; deskewed (`[laser] deskew`), the
    // map is the world's. At frame 306, turning, the scan as recorded (grey)
    // lies off the walls and the deskewed one on them.
    let model = common::default_model_with(mirrorscope::sim::Effect::MotionDistortion(
        Default::default(),
    ));
    let rec = common::simulated("lab", &model, 1);
    let last = rec.len() - 1;
    let map = [Grid, Occupancy, MirrorMap, Robot];
    let mut r = renderer_on(rec.clone(), &map, MapShown::After, Params::default());
    golden(&mut r, last, "lab_sweeping_after_by_stamps");
    let mut deskew = Params::default();
    deskew.laser.deskew = true;
    let mut r = renderer_on(rec.clone(), &map, MapShown::After, deskew.clone());
    golden(&mut r, last, "lab_sweeping_after_deskewed");
    let scans = [Grid, World, RecordedScan, Scan, Robot];
    let mut r = renderer_on(rec, &scans, MapShown::Off, deskew);
    golden(&mut r, 306, "lab_sweeping_scan_deskewed");
}

#[test]
fn the_fused_detectors_evidence_on_the_corridors_pane() {
    use LayerKind::*;
    // Yang & Wang's corridor beside its glass: the beams through the pane
    // to the room behind (passed) and the few whose reflection happens to
    // land on a return (reflected), the frame's observations, and the
    // sonar cones echoing from the pane.
    let mut r = renderer(
        "recordings/yw_corridor.mcap",
        &[
            Grid,
            World,
            Sonar,
            Scan,
            Observations,
            SurfaceVotes,
            MirrorMap,
            Robot,
        ],
        MapShown::Off,
    );
    golden(&mut r, 700, "yw_corridor_fused_evidence");
}
