//! The layers a frame view is made of, and building them.

use std::collections::BTreeSet;

use super::{
    DrawList, GridImage, corner_layer, corrected_scan_layer, end_of_run_layer, observation_layer,
    occupancy_layer, recorded_scan_layer, robot_layer, scan_layer, simulated_layer, sonar_layer,
    surface_vote_layer, track_layer, trajectory_layer, true_mirror_layer, world_layer,
    yang_wang_layers, zhu_layers,
};
use crate::geom::Point2;
use crate::pipeline::Pipeline;
use crate::record::Scan;

/// What a view shows beyond the pipeline's per-frame answers.
#[derive(Debug, Clone, Copy, Default)]
pub struct FrameExtras<'a> {
    /// The frame's simulated scan, when a replay has been run.
    pub simulated: Option<&'a Scan>,
    /// The model's prediction of each beam of the frame, from the same replay.
    pub predictions: Option<&'a [crate::sim::Prediction]>,
    /// Confirmed mirrors of the whole-recording run known by this frame (map frame).
    pub mirrors: &'a [[Point2; 2]],
    /// Their 2-sigma bands (closed outlines, map frame; see `track::uncertainty`).
    pub bands: &'a [Vec<Point2>],
    /// Confirmed windows of the run known by this frame (map frame).
    pub windows: &'a [[Point2; 2]],
    /// The occupancy grid (or difference) to show under everything.
    pub occupancy: Option<&'a GridImage>,
    /// How the corrected scan layer corrects beams through `mirrors`.
    pub correction: crate::correct::CorrectionMode,
    /// Whether the corrected scan layer ends beams through `windows` at the
    /// pane (`correction.cut_at_windows`).
    pub cut_at_windows: bool,
    /// What the whole-recording run did with this frame's observations, in
    /// the order it was given them ([`crate::pipeline::outcomes_at`]).
    pub outcomes: &'a [crate::pipeline::ObservationOutcome],
    /// The fused run's surface tallies of this frame, beam by beam
    /// ([`crate::pipeline::surface_beams_at`]; empty for the other detectors).
    pub surface_beams: &'a [crate::pipeline::SurfaceBeams],
    /// The fused run's sonar verdicts of this frame ([`crate::pipeline::MirrorRun::sonar_tallies_at`]).
    pub sonar_verdicts: &'a [crate::pipeline::SonarTally],
    /// The fused run's corner passes of this frame, bounce by bounce
    /// ([`crate::pipeline::corner_beams_at`]).
    pub corner_beams: &'a [crate::pipeline::CornerBeams],
    /// What the run did after its last frame to the tracks known by this
    /// frame ([`crate::pipeline::MirrorRun::end_of_run`]).
    pub end_of_run: &'a [crate::pipeline::EndOfRunEdit],
    /// The run's tracks as they stood at the end of this frame
    /// ([`crate::pipeline::tracks_at`]).
    pub tracks: &'a [crate::pipeline::TrackState],
}

/// A layer of the main view. Names are stable (the snapshot command's `--layers` uses them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum LayerKind {
    /// Metric grid lines.
    Grid,
    /// An occupancy grid map (before, after, or their difference), as it stood at this frame.
    Occupancy,
    /// The true mirror segments of the world (simulated or surveyed recordings).
    TrueMirrors,
    /// The world's segments, coloured by material.
    World,
    /// The robot's path up to the current frame.
    Trajectory,
    /// The current scan as the file holds it, placed by the file's mount
    /// and the scan's stamp (shown while a laser calibration changes it).
    RecordedScan,
    /// The frame's sonar readings, each its cone, coloured by what the
    /// fused run made of it against the tracked lines.
    Sonar,
    /// The current scan's returns, coloured by intensity.
    Scan,
    /// The current scan corrected by the mirrors known so far.
    CorrectedScan,
    /// The tracker's observations of this frame (gaps; fused: also segments
    /// and head-on returns), coloured by what the run did with them.
    Observations,
    /// Zhu: symmetric point pairs, joined.
    ZhuPairs,
    /// Zhu: candidate mirror lines (perpendicular to a strong beam).
    ZhuLines,
    /// Zhu: reflection points, in the mirror cluster or not.
    ZhuIntersections,
    /// Zhu: the per-frame mirror segments.
    ZhuSegments,
    /// Zhu: beams above the intensity threshold.
    ZhuBeams,
    /// Yang & Wang: gaps, as the line through their edges (verified or rejected).
    YwGaps,
    /// Yang & Wang: the gap's returns restored by mirror symmetry.
    YwRestored,
    /// Fused: what this frame's beams said of each tracked line (reflected,
    /// passed, opaque or lost), the votes that make it a mirror or a window.
    SurfaceVotes,
    /// Fused: beams that bounced off both mirrors of a corner, restored
    /// through both (verified or not), and how far the mirrors grew.
    CornerBounces,
    /// The tracker's lines (Zhu: the map's mirrors) as they stood at the
    /// end of this frame, with their 2-sigma bands, tentative ones too.
    Tracks,
    /// What the whole-recording run did after its last frame to the lines
    /// it tracked: pieces cut off, lines dropped, ends joined at a vertex.
    EndOfRun,
    /// Confirmed mirrors of the mirror map (whole-recording run).
    MirrorMap,
    /// The simulated scan of the current frame (after a replay through the model).
    Simulated,
    /// Beams where measurement and model disagree, by kind (after a replay).
    ModelGap,
    /// The robot at the current frame.
    Robot,
}

impl LayerKind {
    /// All layers, bottom first.
    pub const ALL: [LayerKind; 25] = [
        LayerKind::Grid,
        LayerKind::Occupancy,
        LayerKind::TrueMirrors,
        LayerKind::World,
        LayerKind::Trajectory,
        LayerKind::RecordedScan,
        LayerKind::Sonar,
        LayerKind::Scan,
        LayerKind::CorrectedScan,
        LayerKind::Observations,
        LayerKind::ZhuPairs,
        LayerKind::ZhuLines,
        LayerKind::ZhuIntersections,
        LayerKind::ZhuSegments,
        LayerKind::ZhuBeams,
        LayerKind::YwGaps,
        LayerKind::YwRestored,
        LayerKind::SurfaceVotes,
        LayerKind::CornerBounces,
        LayerKind::Tracks,
        LayerKind::EndOfRun,
        LayerKind::MirrorMap,
        LayerKind::Simulated,
        LayerKind::ModelGap,
        LayerKind::Robot,
    ];

    /// Stable name.
    pub fn name(self) -> &'static str {
        match self {
            LayerKind::Grid => "grid",
            LayerKind::Occupancy => "occupancy",
            LayerKind::CorrectedScan => "scan_corrected",
            LayerKind::TrueMirrors => "true_mirrors",
            LayerKind::World => "world",
            LayerKind::Trajectory => "trajectory",
            LayerKind::Scan => "scan",
            LayerKind::Sonar => "sonar",
            LayerKind::RecordedScan => "scan_recorded",
            LayerKind::Observations => "observations",
            LayerKind::ZhuPairs => "zhu_pairs",
            LayerKind::ZhuLines => "zhu_lines",
            LayerKind::ZhuIntersections => "zhu_intersections",
            LayerKind::ZhuSegments => "zhu_segments",
            LayerKind::ZhuBeams => "zhu_beams",
            LayerKind::YwGaps => "yw_gaps",
            LayerKind::YwRestored => "yw_restored",
            LayerKind::SurfaceVotes => "surface_votes",
            LayerKind::CornerBounces => "corner_bounces",
            LayerKind::Tracks => "tracks",
            LayerKind::EndOfRun => "end_of_run",
            LayerKind::MirrorMap => "mirror_map",
            LayerKind::Simulated => "simulated",
            LayerKind::ModelGap => "model_gap",
            LayerKind::Robot => "robot",
        }
    }

    /// What the layer shows, for tooltips and `--layers help`.
    pub fn description(self) -> &'static str {
        match self {
            LayerKind::Grid => "metric grid (1-2-5 steps)",
            LayerKind::Occupancy => {
                "occupancy grid as it stood at this frame: before or after correction, or what the correction cleared (red) and added (green)"
            }
            LayerKind::CorrectedScan => {
                "this scan corrected by the mirrors known so far: cut at the mirror (Zhu Sec. VI) or reflected back (Yang & Wang Sec. V-B)"
            }
            LayerKind::TrueMirrors => {
                "the true mirror segments of the world (the answer a detector should find)"
            }
            LayerKind::World => "world segments coloured by material",
            LayerKind::Trajectory => "robot path up to the current frame",
            LayerKind::Scan => "current scan returns, coloured by intensity",
            LayerKind::Sonar => {
                "this frame's sonar readings, each its cone out to its range: green where it echoed from a tracked line (a surface: glass, a mirror), orange where it was answered from beyond one (an opening), pale where it met none; a sonar that heard no echo is its cone out to its max range, in blue-grey outline"
            }
            LayerKind::RecordedScan => {
                "while a [laser] calibration changes the scan: the scan as the file holds it, placed by the file's mount and the scan's stamp (grey)"
            }
            LayerKind::Observations => {
                "the tracker's observations of this frame (Yang & Wang's gaps; fused: also Zhu's segments and head-on returns), coloured by what the run did: orange updated a track, cream started one, crimson left out as seen through a confirmed mirror; thin where a wall or the sweep's edge cut a head-on run; dots where it hit the surface"
            }
            LayerKind::ZhuPairs => {
                "Zhu: symmetric point pairs about a candidate line (Eq. 6-8), joined"
            }
            LayerKind::ZhuLines => {
                "Zhu: candidate mirror lines, perpendicular to a beam above the intensity threshold (Eq. 1-5)"
            }
            LayerKind::ZhuIntersections => {
                "Zhu: reflection points on the line; green in the mirror's cluster (d_limit, or d_limit_beams beam spacings where beams are sparser), orange outside"
            }
            LayerKind::ZhuSegments => {
                "Zhu: the mirror segment found in this frame; dimmed where the sweep's edge may have cut its run of strong beams (the fused tracker leaves those out)"
            }
            LayerKind::ZhuBeams => "Zhu: beams above the intensity threshold (detection points)",
            LayerKind::YwGaps => {
                "Yang & Wang: gaps from range jumps (Eq. 3-5), the line through their edges; blue verified, red rejected"
            }
            LayerKind::YwRestored => {
                "Yang & Wang: returns in a gap reflected across its line (Eq. 6-7); blue verified, red rejected"
            }
            LayerKind::SurfaceVotes => {
                "fused: each beam this frame that said something of a tracked line, from the laser to the line (and on to its return): magenta reflected (a mirror's phantom), cyan passed through to a real surface, tan returned at a slant (opaque), lavender lost at a slant; the line in the colour of the frame's vote"
            }
            LayerKind::CornerBounces => {
                "fused: beams that bounced off both mirrors of a concave corner, from the laser to the first mirror, the second, and the return restored through both: magenta where a real return lies there, red where none does; the corner (yellow) and where each mirror grew toward it (white)"
            }
            LayerKind::Tracks => {
                "the tracker's lines (zhu: the map's mirrors) as they stood at the end of this frame (Yang & Wang Sec. IV, Fig. 6; Zhu Sec. V), each with its 2-sigma band: amber once confirmed, dim violet while tentative (fewer observations than min observations); the mirror map shows what they became by the end"
            }
            LayerKind::EndOfRun => {
                "what the whole-recording run did after its last frame to the lines it tracked (known by this frame): orange, the piece cut off by head-on hits seen through it; red, the piece cut off where another mirror crosses it; dark red, a line dropped as a phantom's (seen mostly through a mirror); yellow, an end moved to the vertex it shares with another mirror"
            }
            LayerKind::MirrorMap => {
                "confirmed mirrors of the mirror map, from the whole-recording run, known by this frame, with their 2-sigma bands"
            }
            LayerKind::Simulated => {
                "the simulated scan of this frame, after a replay through the sensor model"
            }
            LayerKind::ModelGap => {
                "after a replay: beams the model does not expect as measured (yellow: only measured, violet: only the model, orange: range over 3 sigma off)"
            }
            LayerKind::Robot => "robot pose and laser position",
        }
    }

    /// The layer with this name.
    pub fn from_name(name: &str) -> Option<LayerKind> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

/// Which layers are shown.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LayerSet(pub BTreeSet<LayerKind>);

impl Default for LayerSet {
    /// Every layer but the symmetric pairs, the surface votes, the corner
    /// bounces, the sonar (thousands of lines on a mirror frame, a ray per
    /// beam by each tracked line or corner, a cone per sonar), the tracks as
    /// they stood and the end of the run (lines drawn beside or over the
    /// mirror map's, read as mirrors by whoever does not know the layers):
    /// switched on when needed.
    fn default() -> Self {
        LayerSet(
            LayerKind::ALL
                .into_iter()
                .filter(|k| {
                    !matches!(
                        k,
                        LayerKind::ZhuPairs
                            | LayerKind::SurfaceVotes
                            | LayerKind::CornerBounces
                            | LayerKind::Sonar
                            | LayerKind::EndOfRun
                            | LayerKind::Tracks
                    )
                })
                .collect(),
        )
    }
}

impl LayerSet {
    /// Whether a layer is shown.
    pub fn shows(&self, kind: LayerKind) -> bool {
        self.0.contains(&kind)
    }

    /// Shows or hides a layer.
    pub fn set(&mut self, kind: LayerKind, on: bool) {
        if on {
            self.0.insert(kind);
        } else {
            self.0.remove(&kind);
        }
    }
}

/// The draw list of frame `frame`, with the layers in `layers` (the grid is
/// camera-dependent and made by [`super::grid_layer`]); `simulated` is the
/// frame's simulated scan when a replay has been run.
pub fn build_frame_view(
    pipeline: &Pipeline,
    frame: usize,
    layers: &LayerSet,
    extras: FrameExtras<'_>,
) -> DrawList {
    let mut list = DrawList::default();
    let Some(data) = pipeline.frame(frame) else {
        return list;
    };
    let rec = pipeline.recording();
    if let (true, Some(image), true) = (
        layers.shows(LayerKind::Occupancy),
        extras.occupancy,
        data.in_map_frame(),
    ) {
        list.layers.push(occupancy_layer::build(image.clone()));
    }
    if let (true, Some(world), true) = (
        layers.shows(LayerKind::TrueMirrors),
        &rec.world,
        data.in_map_frame(),
    ) {
        list.layers.push(true_mirror_layer::build(world));
    }
    if layers.shows(LayerKind::World) {
        // The world is in the map frame: meaningless over a scan shown in the laser frame.
        if let (Some(world), true) = (&rec.world, data.in_map_frame()) {
            list.layers.push(world_layer::build(world));
        }
    }
    if layers.shows(LayerKind::Trajectory) && data.in_map_frame() {
        list.layers
            .push(trajectory_layer::build(pipeline.trajectory_until(frame)));
    }
    if let (true, false, Some(robot)) = (
        layers.shows(LayerKind::RecordedScan),
        rec.laser_calibration.is_none(),
        rec.frames.get(frame).and_then(|f| f.pose),
    ) {
        let laser = robot.compose(&rec.laser_mount);
        list.layers
            .push(recorded_scan_layer::build(&rec.file_scan(frame), laser));
    }
    if layers.shows(LayerKind::Sonar) && data.in_map_frame() {
        list.layers
            .push(sonar_layer::build(rec, frame, extras.sonar_verdicts));
    }
    if layers.shows(LayerKind::Scan) {
        list.layers.push(scan_layer::build(&data));
    }
    if let (true, Some(laser), Some(f)) = (
        layers.shows(LayerKind::CorrectedScan)
            && !(extras.mirrors.is_empty()
                && (extras.windows.is_empty() || !extras.cut_at_windows)),
        data.laser_pose,
        (frame < rec.len()).then(|| rec.scan(frame)),
    ) {
        let windows: &[[Point2; 2]] = if extras.cut_at_windows {
            extras.windows
        } else {
            &[]
        };
        list.layers.push(corrected_scan_layer::build(
            &f,
            laser,
            extras.mirrors,
            windows,
            extras.correction,
        ));
    }
    if layers.shows(LayerKind::Observations) && data.in_map_frame() && !data.observations.is_empty()
    {
        let laser = data.laser_pose.unwrap_or(crate::geom::Pose2::IDENTITY);
        list.layers.push(observation_layer::build(
            &data.observations,
            extras.outcomes,
            laser,
        ));
    }
    list.layers.extend(zhu_layers::build(&data, layers));
    list.layers.extend(yang_wang_layers::build(&data, layers));
    if layers.shows(LayerKind::SurfaceVotes) && data.in_map_frame() {
        list.layers
            .push(surface_vote_layer::build(extras.surface_beams));
    }
    if layers.shows(LayerKind::CornerBounces) && data.in_map_frame() {
        list.layers.push(corner_layer::build(extras.corner_beams));
    }
    if layers.shows(LayerKind::Tracks) && data.in_map_frame() && !extras.tracks.is_empty() {
        list.layers.push(track_layer::build(extras.tracks));
    }
    if layers.shows(LayerKind::EndOfRun) && data.in_map_frame() && !extras.end_of_run.is_empty() {
        list.layers.push(end_of_run_layer::build(extras.end_of_run));
    }
    if layers.shows(LayerKind::MirrorMap) && data.in_map_frame() {
        let mut segments: Vec<[[f64; 2]; 2]> = extras.mirrors.to_vec();
        let mut colors = vec![super::Color::MIRROR_MAP; segments.len()];
        for &ends in extras.windows {
            segments.push(ends);
            colors.push(super::Color::WINDOW_MAP);
        }
        let mut shapes: Vec<super::Shape> = extras
            .bands
            .iter()
            .filter(|b| !b.is_empty())
            .map(|b| super::Shape::Polyline {
                points: b.iter().chain(b.first()).copied().collect(),
                color: super::Color::MIRROR_MAP,
                width_px: 1.0,
            })
            .collect();
        shapes.push(super::Shape::Segments {
            segments,
            colors,
            width_px: 3.0,
        });
        list.layers.push(super::Layer {
            kind: LayerKind::MirrorMap,
            shapes,
        });
    }
    if let (true, Some(scan), Some(laser)) = (
        layers.shows(LayerKind::Simulated),
        extras.simulated,
        data.laser_pose,
    ) {
        list.layers.push(simulated_layer::build(scan, laser));
    }
    if let (true, Some(predictions), Some(laser), Some(f)) = (
        layers.shows(LayerKind::ModelGap),
        extras.predictions,
        data.laser_pose,
        (frame < pipeline.recording().len()).then(|| pipeline.recording().file_scan(frame)),
    ) {
        list.layers
            .push(super::model_gap_layer::build(&f, predictions, laser));
    }
    if layers.shows(LayerKind::Robot)
        && let Some(l) = robot_layer::build(&data)
    {
        list.layers.push(l);
    }
    list
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::geom::Pose2;
    use crate::pipeline::Params;
    use crate::record::{Frame, Recording};

    fn points(list: &DrawList, kind: LayerKind) -> Option<Vec<[f64; 2]>> {
        match &list.layer(kind)?.shapes[0] {
            super::super::Shape::Points { positions, .. } => Some(positions.clone()),
            _ => None,
        }
    }

    /// One frame of one beam straight ahead returning at `range`, the robot
    /// (the laser at its origin) at `(x, y)` facing +x.
    fn one_beam_ahead(range: f32, x: f64, y: f64) -> Arc<Recording> {
        Arc::new(Recording {
            frames: vec![Frame {
                stamp_ns: 0,
                scan: Scan {
                    angle_increment: 0.01,
                    range_max: 10.0,
                    ranges: vec![range],
                    ..Default::default()
                },
                pose: Some(Pose2::new(x, y, 0.0)),
                sonar: Vec::new(),
            }],
            ..Default::default()
        })
    }

    #[test]
    fn a_recording_in_utm_coordinates_is_drawn_where_it_is() {
        // The robot 5,000 km from the map's origin (a UTM northing), one beam
        // ahead at 3.25 m. In f32 such a coordinate is known to half a metre
        // only: the scan and the robot were drawn on a 0.5 m lattice.
        let (x, y) = (500_123.4, 5_000_321.7);
        let p = Pipeline::with_params(one_beam_ahead(3.25, x, y), Params::default());
        let list = build_frame_view(&p, 0, &LayerSet::default(), FrameExtras::default());
        let [[px, py]] = points(&list, LayerKind::Scan).unwrap()[..] else {
            panic!("one return")
        };
        assert!(
            (px - (x + 3.25)).abs() < 1e-6 && (py - y).abs() < 1e-6,
            "{px} {py}"
        );
        let [lo, hi] = list.bounds().unwrap();
        assert!(
            (lo[0] - x).abs() < 0.5 && (hi[0] - (x + 3.25)).abs() < 1e-6,
            "{lo:?} {hi:?}"
        );
    }

    #[test]
    fn the_recorded_scan_shows_where_the_file_puts_it_while_a_calibration_moves_it() {
        // By hand: the robot at (1, 2) facing +x, the laser on it at the
        // origin; one beam straight ahead returns at 3 m: (4, 2) as the file
        // has it. Turned 45 deg by the calibration (the most it holds), the
        // same return lies at (1 + 3 cos 45, 2 + 3 sin 45).
        let rec = one_beam_ahead(3.0, 1.0, 2.0);
        let view = |params: Params| {
            let p = Pipeline::with_params(rec.clone(), params);
            build_frame_view(&p, 0, &LayerSet::default(), FrameExtras::default())
        };
        let plain = view(Params::default());
        assert_eq!(points(&plain, LayerKind::Scan), Some(vec![[4.0, 2.0]]));
        assert_eq!(
            points(&plain, LayerKind::RecordedScan),
            None,
            "nothing to compare"
        );
        let mut turned = Params::default();
        turned.laser.mount_yaw_deg = 45.0;
        let list = view(turned.clone());
        assert_eq!(
            points(&list, LayerKind::RecordedScan),
            Some(vec![[4.0, 2.0]])
        );
        let [[x, y]] = points(&list, LayerKind::Scan).unwrap()[..] else {
            panic!("one return")
        };
        let d = 3.0 * std::f64::consts::FRAC_1_SQRT_2;
        assert!((x - (1.0 + d)).abs() < 1e-9 && (y - (2.0 + d)).abs() < 1e-9);
        // Hidden with its layer.
        let mut layers = LayerSet::default();
        layers.set(LayerKind::RecordedScan, false);
        let p = Pipeline::with_params(rec.clone(), turned);
        let hidden = build_frame_view(&p, 0, &layers, FrameExtras::default());
        assert_eq!(points(&hidden, LayerKind::RecordedScan), None);
    }
}
