//! What one frame shows: the returned beams placed in the map frame, and
//! what the per-frame detectors found in it.

use super::Params;
use super::observations::frame_observations;
use crate::detect::LineObservation;
use crate::detect::yang_wang::{
    JumpOut, MapContext, MapField, YangWangCandidate, jump_out_fates, predict_in_map,
};
use crate::detect::zhu::{ZhuDetection, detect};
use crate::geom::{Point2, Pose2};
use crate::record::Recording;

/// One returned beam.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamPoint {
    /// Beam index in the scan.
    pub index: usize,
    /// Measured range, metres.
    pub range: f32,
    /// Intensity, when the scan has intensities.
    pub intensity: Option<f32>,
    /// Beam angle in the laser frame, radians.
    pub angle: f64,
    /// End point: map frame when the frame has a pose, else laser frame.
    pub position: Point2,
}

/// The per-frame answer the views draw from.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameData {
    /// Frame index.
    pub frame: usize,
    /// Stamp, ns.
    pub stamp_ns: i64,
    /// Robot pose in the map, if known.
    pub robot_pose: Option<Pose2>,
    /// Laser pose in the map, if known.
    pub laser_pose: Option<Pose2>,
    /// Returned beams (no-return beams are left out).
    pub beams: Vec<BeamPoint>,
    /// Beams in the scan, returned or not.
    pub beam_count: usize,
    /// Zhu et al.'s per-frame detections (laser frame).
    pub zhu: Vec<ZhuDetection>,
    /// Per Zhu detection, whether the sweep's edge may have cut its run
    /// ([`DetectionPoint::near_sweep_edge`](crate::detect::zhu::DetectionPoint::near_sweep_edge)):
    /// the fused tracker leaves those out.
    pub zhu_near_sweep_edge: Vec<bool>,
    /// Yang & Wang's gaps with their restoration and verdict (laser frame).
    pub yang_wang: Vec<YangWangCandidate>,
    /// The beams that jump out by more than the gap jump d (Eq. 3), in beam
    /// order: where a gap may open, with whether one did or why not.
    pub jump_outs: Vec<JumpOut>,
    /// Whether Yang & Wang's likelihood asked the map built so far (the
    /// whole-recording run's, before this frame) besides the scan.
    pub asked_map: bool,
    /// The observations the tracker gets from this frame (laser frame; see
    /// [`frame_observations`]), in the order the whole-recording run hands
    /// them to it: none for Zhu's own map.
    pub observations: Vec<LineObservation>,
}

impl FrameData {
    /// Places the returns of frame `i` and runs the per-frame detectors;
    /// Yang & Wang's against `map` (the map built so far, as a
    /// whole-recording run fills it) when there is one and the frame has a pose.
    pub fn compute(
        recording: &Recording,
        i: usize,
        params: &Params,
        map: Option<&MapField>,
    ) -> FrameData {
        let frame = &recording.frames[i];
        let laser_pose = recording.laser_pose(i);
        let place = laser_pose.unwrap_or(Pose2::IDENTITY);
        let scan = recording.scan(i);
        let beams = (0..scan.len())
            .filter_map(|b| {
                let p = scan.point(b)?;
                Some(BeamPoint {
                    index: b,
                    range: scan.ranges[b],
                    intensity: scan.intensity(b),
                    angle: scan.beam_angle(b),
                    position: place.transform_point(p),
                })
            })
            .collect();
        let map =
            MapContext::of_frame(map, laser_pose, i).filter(|_| params.yang_wang.map_likelihood);
        let zhu = detect(&scan, &params.zhu);
        let zhu_near_sweep_edge = zhu
            .iter()
            .map(|d| d.detection.near_sweep_edge(&scan))
            .collect();
        let yang_wang = predict_in_map(&scan, &params.yang_wang, map.as_ref());
        let jump_outs = jump_out_fates(&scan, &params.yang_wang);
        let observations = frame_observations(params.detector, &scan, &zhu, &yang_wang, params);
        FrameData {
            frame: i,
            stamp_ns: frame.stamp_ns,
            robot_pose: frame.pose,
            laser_pose,
            beams,
            beam_count: scan.len(),
            zhu,
            zhu_near_sweep_edge,
            yang_wang,
            jump_outs,
            asked_map: map.is_some(),
            observations,
        }
    }

    /// Beam `index`, if it returned.
    pub fn beam(&self, index: usize) -> Option<&BeamPoint> {
        self.beams.iter().find(|b| b.index == index)
    }

    /// Whether positions are in the map frame (else the laser frame).
    pub fn in_map_frame(&self) -> bool {
        self.laser_pose.is_some()
    }
}
