//! A frame's detections as tracker observations, per detector.

use super::Params;
use super::detector::DetectorKind;
use crate::detect::yang_wang::YangWangCandidate;
use crate::detect::zhu::ZhuDetection;
use crate::detect::{Evidence, LineObservation};

/// A Zhu detection with a segment as an observation: the candidate line
/// (perpendicular to the head-on beam through its hit) over the segment, with
/// the fused detector's intensity uncertainties (the beam's direction is only
/// known to within the beams that pass the threshold, its range to the range noise).
pub fn zhu_observation(d: &ZhuDetection, params: &Params) -> Option<LineObservation> {
    let ends = d.segment?;
    let sa = params.track.intensity_sigma_alpha_deg.to_radians();
    let sr = params.track.intensity_sigma_rho_m;
    Some(LineObservation::new(
        &d.line,
        ends,
        [[sa * sa, 0.0], [0.0, sr * sr]],
        Evidence::Intensity,
    ))
}

/// A Zhu detection point without a segment (no symmetric pairs) as a
/// head-on observation: the candidate line over the run of beams above the
/// threshold. Only the fused detector uses it, to find windows.
pub fn head_on_observation(
    d: &ZhuDetection,
    scan: &crate::record::Scan,
    params: &Params,
) -> Option<LineObservation> {
    if d.segment.is_some() {
        return None;
    }
    let line = d.line;
    let end = |k: usize| scan.point(k).map(|p| line.point_at(line.along(p)));
    let ends = [end(d.detection.run.0)?, end(d.detection.run.1)?];
    let sa = params.track.intensity_sigma_alpha_deg.to_radians();
    let sr = params.track.intensity_sigma_rho_m;
    Some(LineObservation::new(
        &line,
        ends,
        [[sa * sa, 0.0], [0.0, sr * sr]],
        Evidence::HeadOn,
    ))
}

/// The observations the EKF gets from one frame: Yang & Wang's verified gaps,
/// and for `fused` also Zhu's segments and head-on returns.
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
            .filter_map(|d| {
                zhu_observation(d, params).or_else(|| head_on_observation(d, scan, params))
            })
            .chain(gaps)
            .collect(),
    }
}
