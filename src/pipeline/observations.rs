//! A frame's detections as tracker observations, per detector.

use super::Params;
use super::detector::DetectorKind;
use crate::detect::yang_wang::YangWangCandidate;
use crate::detect::zhu::{DetectionPoint, ZhuDetection, candidate_line, detection_points};
use crate::detect::{Evidence, Line2, LineObservation};
use crate::geom::Point2;

/// A Zhu detection with a segment as an observation: the candidate line
/// (perpendicular to the head-on beam through its hit) over the segment, with
/// the fused detector's intensity uncertainties (the beam's direction is only
/// known to within the beams that pass the threshold, its range to the range noise).
pub fn zhu_observation(
    d: &ZhuDetection,
    scan: &crate::record::Scan,
    params: &Params,
) -> Option<LineObservation> {
    let ends = d.segment?;
    let hits = run_hits(&d.detection, scan)?;
    Some(intensity_observation(
        &d.line,
        ends,
        hits,
        Evidence::Intensity,
        params,
    ))
}

/// Where the first and last beam of `detection`'s run hit the surface (laser frame).
fn run_hits(detection: &DetectionPoint, scan: &crate::record::Scan) -> Option<[Point2; 2]> {
    Some([scan.point(detection.run.0)?, scan.point(detection.run.1)?])
}

/// `line` seen over `ends`, hit head on at `hits`, with the fused detector's
/// intensity uncertainties.
fn intensity_observation(
    line: &Line2,
    ends: [Point2; 2],
    hits: [Point2; 2],
    evidence: Evidence,
    params: &Params,
) -> LineObservation {
    let sa = params.track.intensity_sigma_alpha_deg.to_radians();
    let sr = params.track.intensity_sigma_rho_m;
    LineObservation::new(line, ends, [[sa * sa, 0.0], [0.0, sr * sr]], evidence).hit_at(hits)
}

/// How near a head-on run's candidate line the beam past its end must return
/// for the run to count as cut by a wall in the surface's plane, metres (the
/// sensor model's range noise is 1 cm).
const CUT_TOLERANCE_M: f64 = 0.05;

/// A head-on strong return with no segment (no symmetric pairs) as an
/// observation: the candidate line over the run of beams above the threshold.
/// Only the fused detector uses it, to find windows. A run the sweep's edge
/// or a wall beside the surface may have cut has its middle beam off the
/// normal, so its angle is given `track.cut_run_sigma_alpha_deg`: the
/// surface points it hit still pin the line where they are.
pub fn head_on_observation(
    detection: &DetectionPoint,
    scan: &crate::record::Scan,
    params: &Params,
) -> Option<LineObservation> {
    let line = candidate_line(detection);
    let hits = run_hits(detection, scan)?;
    let ends = hits.map(|p| line.point_at(line.along(p)));
    let mut o = intensity_observation(&line, ends, hits, Evidence::HeadOn, params);
    if detection.near_sweep_edge(scan) || detection.cut_by_surface(scan, &line, CUT_TOLERANCE_M) {
        let sa = params.track.cut_run_sigma_alpha_deg.to_radians();
        o.covariance[0][0] = sa * sa;
    }
    o.saturated = detection.intensity > params.zhu.intensity_threshold;
    Some(o)
}

/// Head-on returns above the window threshold (glass returns strongly only
/// near normal incidence, less than a mirror does) that no Zhu detection
/// already covers.
fn window_seeds(
    scan: &crate::record::Scan,
    zhu: &[ZhuDetection],
    params: &Params,
) -> Vec<DetectionPoint> {
    let threshold = params.track.window_intensity_threshold;
    if threshold >= params.zhu.intensity_threshold {
        return Vec::new();
    }
    detection_points(scan, threshold)
        .into_iter()
        .filter(|w| !zhu.iter().any(|z| z.detection.run_overlaps(w, scan.len())))
        .collect()
}

/// The observations the EKF gets from one frame: Yang & Wang's verified gaps,
/// and for `fused` also Zhu's segments and head-on returns, but not those of
/// runs the sweep's edge may have cut ([`DetectionPoint::near_sweep_edge`]):
/// their lines are tilted, all the same way, and would pull the track off the
/// mirror that the gaps put right. (The window seeds keep theirs: a pane has
/// no gaps to put its line right.)
pub fn frame_observations(
    detector: DetectorKind,
    scan: &crate::record::Scan,
    zhu: &[ZhuDetection],
    yang_wang: &[YangWangCandidate],
    params: &Params,
) -> Vec<LineObservation> {
    let gaps = yang_wang.iter().filter_map(|c| c.observation);
    match detector {
        DetectorKind::Zhu => Vec::new(),
        DetectorKind::YangWang => gaps.collect(),
        DetectorKind::Fused => zhu
            .iter()
            .filter(|d| !d.detection.near_sweep_edge(scan))
            .filter_map(|d| {
                zhu_observation(d, scan, params)
                    .or_else(|| head_on_observation(&d.detection, scan, params))
            })
            .chain(
                window_seeds(scan, zhu, params)
                    .iter()
                    .filter_map(|w| head_on_observation(w, scan, params)),
            )
            .chain(gaps)
            .collect(),
    }
}
