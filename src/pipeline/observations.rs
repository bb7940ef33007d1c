//! A frame's detections as tracker observations, per detector.

use super::Params;
use super::detector::DetectorKind;
use crate::detect::yang_wang::YangWangCandidate;
use crate::detect::zhu::{DetectionPoint, ZhuDetection, candidate_line, detection_points};
use crate::detect::{Evidence, Line2, LineObservation, ObservedEndBeams};
use crate::geom::Point2;

/// A Zhu detection with a segment as an observation: the candidate line
/// (perpendicular to the head-on beam through its hit) over the segment, with
/// the fused detector's intensity angle uncertainty (the beam's direction is
/// only known to within the beams that pass the threshold) and its segment
/// offset uncertainty, which weighs the line as a gap's is weighed: both are
/// one sweep's line of a mirror whose gaps also observe it, and one head-on
/// range is no surer than a gap's registration against the wall around it.
/// Its end beams are the rays through the segment's ends, as a gap's are.
pub fn zhu_observation(
    d: &ZhuDetection,
    scan: &crate::record::Scan,
    params: &Params,
) -> Option<LineObservation> {
    let ends = d.segment?;
    let hits = run_hits(&d.detection, scan)?;
    let sr = params.track.segment_sigma_rho_m;
    let mut o = intensity_observation(&d.line, ends, hits, Evidence::Intensity, sr, params);
    // Each end is where the ray from the laser through a phantom crosses Zhu's
    // line; crossed with the track's surer line instead, and kept no farther
    // out than seen, a segment's ends no longer carry this frame's offset
    // error along grazing rays, and Eq. 12's farthest pair approaches the
    // mirror's ends from inside.
    o.end_beams = Some(ObservedEndBeams {
        bearings: ends.map(|p| p[1].atan2(p[0])),
        edges: ends,
    });
    Some(o)
}

/// Where the first and last beam of `detection`'s run hit the surface (laser frame).
fn run_hits(detection: &DetectionPoint, scan: &crate::record::Scan) -> Option<[Point2; 2]> {
    Some([scan.point(detection.run.0)?, scan.point(detection.run.1)?])
}

/// `line` seen over `ends`, hit head on at `hits`, with the fused detector's
/// intensity angle uncertainty and offset uncertainty `sr`, metres.
fn intensity_observation(
    line: &Line2,
    ends: [Point2; 2],
    hits: [Point2; 2],
    evidence: Evidence,
    sr: f64,
    params: &Params,
) -> LineObservation {
    let sa = params.track.intensity_sigma_alpha_deg.to_radians();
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
    let sr = params.track.intensity_sigma_rho_m;
    let mut o = intensity_observation(&line, ends, hits, Evidence::HeadOn, sr, params);
    if detection.near_sweep_edge(scan) || detection.cut_by_surface(scan, &line, CUT_TOLERANCE_M) {
        let sa = params.track.cut_run_sigma_alpha_deg.to_radians();
        o.covariance[0][0] = sa * sa;
        o.cut_run = true;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Scan;

    /// 181 beams of 1 deg from -90 deg (beam k at k - 90 deg) onto the plane
    /// x = 2: beam k returns from it where `solid(k)` (intensity `strong` on
    /// `run`, 100 elsewhere) and is lost beyond it otherwise.
    fn sweep(
        run: std::ops::RangeInclusive<usize>,
        solid: impl Fn(usize) -> bool,
        strong: f32,
    ) -> Scan {
        let a = |k: usize| (k as f64 - 90.0).to_radians();
        Scan {
            angle_min: (-90f32).to_radians(),
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 30.0,
            ranges: (0..181)
                .map(|k| {
                    if solid(k) && a(k).cos() > 0.1 {
                        (2.0 / a(k).cos()) as f32
                    } else {
                        f32::INFINITY
                    }
                })
                .collect(),
            intensities: (0..181)
                .map(|k| if run.contains(&k) { strong } else { 100.0 })
                .collect(),
            ..Default::default()
        }
    }

    #[test]
    fn a_zhu_segment_is_weighed_by_its_own_offset_uncertainty_and_a_bare_head_on_run_by_one_range()
    {
        // The story scene's mirror on x = 2 (|y| <= 0.5), met head on over
        // -1.5..1.5 deg: Zhu finds its segment. The same run observed as the
        // fused detector observes a run with no segment is a bare head-on return.
        let mut params = Params::default();
        params.track.segment_sigma_rho_m = 0.3;
        params.track.intensity_sigma_rho_m = 0.01;
        let sa = params.track.intensity_sigma_alpha_deg.to_radians();
        let scan = super::super::story_scene::mirror_room_scan();
        let zhu = crate::detect::zhu::detect(&scan, &params.zhu);
        let o = zhu_observation(&zhu[0], &scan, &params).expect("a segment");
        assert_eq!(o.evidence, Evidence::Intensity);
        assert!((o.rho - 2.0).abs() < 1e-3 && o.alpha.abs() < 1e-6, "{o:?}");
        assert!((o.covariance[1][1] - 0.09).abs() < 1e-15, "{o:?}");
        assert!((o.covariance[0][0] - sa * sa).abs() < 1e-15, "{o:?}");
        // Its end beams: the rays through its ends, which lie on the mirror's
        // edge beams (|y| <= 0.5 at x = 2: within 14.04 deg, and within a beam
        // of 0.5 deg of it), bounded by the ends themselves.
        let eb = o.end_beams.expect("end beams");
        let edge = 0.25f64.atan();
        for k in 0..2 {
            assert_eq!(eb.edges[k], o.ends[k]);
            assert!((eb.bearings[k] - o.ends[k][1].atan2(o.ends[k][0])).abs() < 1e-12);
            let b = eb.bearings[k].abs();
            assert!(b <= edge + 1e-9 && b > edge - 0.5f64.to_radians(), "{eb:?}");
        }
        assert!(eb.bearings[0] * eb.bearings[1] < 0.0, "{eb:?}");
        let bare = head_on_observation(&zhu[0].detection, &scan, &params).expect("a run");
        assert_eq!(bare.evidence, Evidence::HeadOn);
        assert!((bare.covariance[1][1] - 1e-4).abs() < 1e-15, "{bare:?}");
        assert!((bare.covariance[0][0] - sa * sa).abs() < 1e-15, "{bare:?}");
    }

    #[test]
    fn a_head_on_run_cut_by_the_wall_beside_it_gets_the_cut_runs_angle_uncertainty() {
        let params = Params::default();
        let (whole_sa, cut_sa) = (
            params.track.intensity_sigma_alpha_deg.to_radians(),
            params.track.cut_run_sigma_alpha_deg.to_radians(),
        );
        let observe = |scan: &Scan| {
            let d = detection_points(scan, params.track.window_intensity_threshold).remove(0);
            head_on_observation(&d, scan, &params).expect("an observation")
        };
        // Glass (230: above the window threshold, below Zhu's 250) on x = 2
        // met over -3..3 deg with open space round it: a whole run, its
        // line x = 2 from y = -0.105 to 0.105 (2 tan 3 deg).
        let pane = sweep(87..=93, |k| (87..=93).contains(&k), 230.0);
        let o = observe(&pane);
        assert!(!o.cut_run && !o.saturated);
        assert_eq!(o.evidence, Evidence::HeadOn);
        assert!((o.covariance[0][0] - whole_sa * whole_sa).abs() < 1e-15);
        assert!(o.alpha.abs() < 1e-6 && (o.rho - 2.0).abs() < 1e-6, "{o:?}");
        let tan3 = 3f64.to_radians().tan();
        for (end, y) in o.ends.iter().zip([-2.0 * tan3, 2.0 * tan3]) {
            assert!(
                (end[0] - 2.0).abs() < 1e-5 && (end[1] - y).abs() < 1e-5,
                "{end:?}"
            );
        }
        // The wall it is set in runs on below 0 deg (returns of 100 from x = 2):
        // the run is 0..3 deg, and beam -1 deg, past its end, returns from its
        // line. Cut: its angle gets the cut runs' 3 deg.
        let framed = sweep(90..=93, |k| k <= 93, 230.0);
        let o = observe(&framed);
        assert!(o.cut_run);
        assert!((o.covariance[0][0] - cut_sa * cut_sa).abs() < 1e-15);
        // A mirror's run saturates (255).
        assert!(observe(&sweep(87..=93, |k| (87..=93).contains(&k), 255.0)).saturated);
    }
}
