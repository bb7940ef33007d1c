//! Yang & Wang 2008, Sec. III-C: a mirror prediction becomes an observation
//! for the tracker: the line as (alpha, rho) (Eq. 8), registered against the
//! scan, with covariance (Eq. 9), and the seen extent kept beside it.

use super::icp::register_line;
use super::{Gap, YangWangParams};
use crate::detect::{Evidence, Line2, LineObservation};
use crate::geom::PointGrid;
use crate::record::Scan;

/// The registration may move the gap line this far in angle before it is
/// distrusted (it then matched a different surface), radians (10 deg).
const MAX_REGISTRATION_TURN: f64 = 0.1745;

/// The observation of a predicted mirror.
///
/// The line starts as the gap's edge line and is registered (Eq. 9, see
/// [`register_line`]); a registration that fails, or turns the line more than
/// 10 deg or moves it more than `icp_max_distance_m`, is not used and the edge
/// line stands. Covariance: the registration's (zero when unused) plus
/// `diag(sigma_alpha^2, sigma_rho^2)`, the paper's uncertainty of a gap line.
/// Extent: where the first and last beams inside the gap cross the line (the
/// edges `p_i`, `p_j` themselves lie on the wall beside the mirror).
pub fn gap_observation(
    scan: &Scan,
    gap: &Gap,
    edge_line: &Line2,
    real: &PointGrid,
    params: &YangWangParams,
) -> Option<LineObservation> {
    let phantoms: Vec<_> = gap.inner().filter_map(|k| scan.point(k)).collect();
    let registered = register_line(
        &phantoms,
        edge_line,
        real,
        gap.inner(),
        params.icp_max_distance_m,
        params.icp_iterations,
    )
    .filter(|r| {
        let turn = (r.line.normal[0] * edge_line.normal[1]
            - r.line.normal[1] * edge_line.normal[0])
            .atan2(r.line.normal[0] * edge_line.normal[0] + r.line.normal[1] * edge_line.normal[1]);
        turn.abs() <= MAX_REGISTRATION_TURN
            && (r.line.offset - edge_line.offset).abs() <= params.icp_max_distance_m
            && r.covariance.iter().flatten().all(|v| v.is_finite())
    });
    let (line, icp_cov) = match registered {
        Some(r) => (r.line, r.covariance),
        None => (*edge_line, [[0.0; 2]; 2]),
    };
    // The laser is at the origin: keep the normal pointing away from it.
    if line.offset <= 0.0 {
        return None;
    }
    let cross = |k: usize| {
        let a = scan.beam_angle(k);
        let d = [a.cos(), a.sin()];
        let nd = line.normal[0] * d[0] + line.normal[1] * d[1];
        (nd > 1e-3).then(|| [d[0] * line.offset / nd, d[1] * line.offset / nd])
    };
    let ends = [cross(gap.i + 1)?, cross(gap.j - 1)?];
    let sa = params.sigma_alpha_deg.to_radians();
    let sr = params.sigma_rho_m;
    let covariance = [
        [icp_cov[0][0] + sa * sa, icp_cov[0][1]],
        [icp_cov[1][0], icp_cov[1][1] + sr * sr],
    ];
    Some(LineObservation::new(&line, ends, covariance, Evidence::Gap))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::yang_wang::{find_gaps, gap_line};

    #[test]
    fn a_mirror_in_a_wall_by_hand() {
        // A wall x = 2 seen by beams from -45 to 45 deg in 1 deg steps; the mirror
        // covers y in [-0.5, 0.5] (beams within atan(0.25) = 14.04 deg), and its
        // phantoms are the wall x = -2 behind the laser (2 m from the mirror, 4 m
        // from the laser).
        let angles: Vec<f64> = (-45..=45).map(|d| (d as f64).to_radians()).collect();
        let ranges: Vec<f32> = angles
            .iter()
            .map(|a| {
                let y = 2.0 * a.tan();
                (if y.abs() <= 0.5 {
                    6.0 / a.cos()
                } else {
                    2.0 / a.cos()
                }) as f32
            })
            .collect();
        let scan = Scan {
            angle_min: angles[0] as f32,
            angle_increment: 1f32.to_radians(),
            range_min: 0.05,
            range_max: 12.0,
            ranges,
            ..Default::default()
        };
        let gaps = find_gaps(&scan, 1.5, 3);
        assert_eq!(gaps.len(), 1);
        // Beams at -14 .. 14 deg are inside: i is at -15 deg, j at +15 deg.
        assert_eq!((gaps[0].i, gaps[0].j), (30, 60));
        let line = gap_line(&gaps[0]).unwrap();
        // Real returns: a wall 4 m behind that the laser never sees directly, so
        // the phantoms (x = 6 restored to x = -2) match nothing; the edge line stands.
        let pts: Vec<_> = (0..scan.len())
            .map(|k| scan.point(k).unwrap_or([f64::NAN; 2]))
            .collect();
        let grid = PointGrid::new(&pts, 0.4);
        let o = gap_observation(&scan, &gaps[0], &line, &grid, &YangWangParams::default()).unwrap();
        assert!(o.alpha.abs() < 1e-6 && (o.rho - 2.0).abs() < 1e-6, "{o:?}");
        // The extent is where the -14 and 14 deg beams meet x = 2.
        let y14 = 2.0 * 14f64.to_radians().tan();
        assert!(
            (o.ends[0][1] + y14).abs() < 1e-5 && (o.ends[1][1] - y14).abs() < 1e-5,
            "{o:?}"
        );
        // Covariance: the paper's (3 deg)^2 and (0.2 m)^2.
        assert!((o.covariance[0][0] - 3f64.to_radians().powi(2)).abs() < 1e-12);
        assert!((o.covariance[1][1] - 0.04).abs() < 1e-12);
        assert_eq!(o.evidence, Evidence::Gap);
    }
}
