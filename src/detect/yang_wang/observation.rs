//! Yang & Wang 2008, Sec. III-C: a mirror prediction becomes an observation
//! for the tracker: the line as (alpha, rho) (Eq. 8) with the covariance of
//! registering its restored points against the scan (Eq. 9), and the seen
//! extent kept beside it.

use super::icp::register_line;
use super::restore::returned;
use super::{Gap, GapField, MapContext, YangWangParams, outside_sweep};
use crate::detect::{Evidence, Line2, LineObservation, ObservedEndBeams};
use crate::geom::Point2;
use crate::record::Scan;

/// The covariance of (alpha, rho) of the line through two points `L` apart,
/// each off the line by independent noise of deviation `sigma`. Offsets `e_i`
/// and `e_j` at `t_i` and `t_j` along the line turn it by
/// `d alpha = (e_i - e_j) / (t_j - t_i)` and move its midpoint `t_m` by
/// `(e_i + e_j) / 2`, which is independent of `d alpha`; rho, taken at the
/// origin, is `rho_m + t_m alpha`. So `var(alpha) = 2 sigma^2 / L^2`,
/// `var(rho) = sigma^2 / 2 + t_m^2 var(alpha)` and `cov = t_m var(alpha)`.
pub fn edge_line_covariance(line: &Line2, p_i: Point2, p_j: Point2, sigma: f64) -> [[f64; 2]; 2] {
    let (ti, tj) = (line.along(p_i), line.along(p_j));
    let len = (tj - ti).abs();
    if sigma == 0.0 {
        return [[0.0; 2]; 2];
    }
    if len.is_nan() || len <= 1e-9 {
        return [[f64::INFINITY, 0.0], [0.0, f64::INFINITY]];
    }
    let tm = 0.5 * (ti + tj);
    let var_a = 2.0 * sigma * sigma / (len * len);
    [
        [var_a, tm * var_a],
        [tm * var_a, 0.5 * sigma * sigma + tm * tm * var_a],
    ]
}

/// The observation of a predicted mirror.
///
/// The line is the gap's edge line `p_i p_j` (Eq. 8). Its covariance (Eq. 9)
/// is the registration's (see [`register_line`]: the restored points
/// registered against the scan by moving the line; zero when they cannot be
/// registered, as when only the map built so far holds their surface) plus `diag(sigma_alpha^2, sigma_rho^2)`, the paper's
/// uncertainty of a gap line, plus what the edge points' own noise leaves
/// (see [`edge_line_covariance`]). The registered line itself is not used: at
/// grazing angles a few restored points can pull it off the wall, while the
/// edges lie on it. Extent: where the outermost beams of the gap whose
/// restored points land on a real surface (within 2 sigma of the likelihood
/// field of the scan or, when none does and there is a `map`, of the map
/// built so far) cross the line, kept between the edges (which lie on the wall
/// beside the mirror).
pub fn gap_observation(
    scan: &Scan,
    points: &[Point2],
    gap: &Gap,
    line: &Line2,
    real: &GapField,
    map: Option<&MapContext>,
    params: &YangWangParams,
) -> Option<LineObservation> {
    // The laser is at the origin: the normal points away from it.
    if line.offset <= 0.0 {
        return None;
    }
    let phantoms: Vec<_> = gap
        .beams(points.len())
        .filter_map(|k| returned(points, k).map(|p| (k, p)))
        .collect();
    let icp_cov = register_line(
        &phantoms,
        line,
        real,
        params.icp_max_distance_m,
        params.icp_iterations,
    )
    .map(|r| r.covariance)
    .filter(|c| c.iter().flatten().all(|v| v.is_finite()))
    .unwrap_or([[0.0; 2]; 2]);
    let (lo, hi) = {
        let (a, b) = (line.along(gap.p_i), line.along(gap.p_j));
        (a.min(b), a.max(b))
    };
    let cross = |k: usize| {
        let a = scan.beam_angle(k);
        let d = [a.cos(), a.sin()];
        let nd = line.normal[0] * d[0] + line.normal[1] * d[1];
        (nd > 1e-3).then(|| {
            let s = line.along([d[0] * line.offset / nd, d[1] * line.offset / nd]);
            line.point_at(s.clamp(lo, hi))
        })
    };
    // The outermost beams whose restored points land within 2 sigma of a real
    // return: those certainly met the mirror (a beam by the edge may have
    // slipped past it, and over many frames the farthest pair fills in the rest).
    let reach = 2.0 * params.likelihood_sigma_m;
    let on_scan = |k: usize, q: Point2| real.nearest(k, q, reach).is_some();
    // Only when the scan holds none of the surfaces, the map built so far: it
    // holds every surface seen, and a beam that slipped past the mirror's end
    // finds one there by chance far more often than in one sweep.
    let side = map.map(|m| (m, m.line_in_map(line)));
    let on_map = |_: usize, q: Point2| {
        outside_sweep(scan, q)
            && side.as_ref().is_some_and(|(m, side)| {
                let at = m.laser.transform_point(q);
                m.field.nearest2(at, reach, m.before, side).is_some()
            })
    };
    let outermost = |on_surface: &dyn Fn(usize, Point2) -> bool| {
        let mut matched = gap
            .beams(points.len())
            .filter(|&k| returned(points, k).is_some_and(|p| on_surface(k, line.reflect(p))));
        let first = matched.next()?;
        Some((first, matched.next_back().unwrap_or(first)))
    };
    let (first, last) = outermost(&on_scan).or_else(|| outermost(&on_map))?;
    let ends = [cross(first)?, cross(last)?];
    let sa = params.sigma_alpha_deg.to_radians();
    let sr = params.sigma_rho_m;
    let edge_cov = edge_line_covariance(line, gap.p_i, gap.p_j, params.edge_sigma_m);
    let covariance = [
        [
            icp_cov[0][0] + edge_cov[0][0] + sa * sa,
            icp_cov[0][1] + edge_cov[0][1],
        ],
        [
            icp_cov[1][0] + edge_cov[1][0],
            icp_cov[1][1] + edge_cov[1][1] + sr * sr,
        ],
    ];
    Some(LineObservation {
        end_beams: Some(ObservedEndBeams {
            bearings: [scan.beam_angle(first), scan.beam_angle(last)],
            edges: [gap.p_i, gap.p_j],
        }),
        ..LineObservation::new(line, ends, covariance, Evidence::Gap)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edge_line_covariance_by_hand() {
        // The line y = 1 (normal (0, 1), tangent (-1, 0)) through edges at x = 2
        // and x = 2.1: t = -2 and -2.1, L = 0.1, t_m = -2.05. With sigma = 0.01:
        // var(alpha) = 2e-4 / 0.01 = 0.02 (8.1 deg), cov = -2.05 * 0.02 = -0.041,
        // var(rho) = 5e-5 + 2.05^2 * 0.02 = 0.08410.
        let line = Line2 {
            normal: [0.0, 1.0],
            offset: 1.0,
        };
        let c = edge_line_covariance(&line, [2.0, 1.0], [2.1, 1.0], 0.01);
        assert!((c[0][0] - 0.02).abs() < 1e-12, "{c:?}");
        assert!((c[0][1] + 0.041).abs() < 1e-12 && c[0][1] == c[1][0]);
        assert!((c[1][1] - 0.08410).abs() < 1e-12);
        // No noise: the paper's covariance alone; coincident edges: no line.
        assert_eq!(
            edge_line_covariance(&line, [2.0, 1.0], [2.1, 1.0], 0.0),
            [[0.0; 2]; 2]
        );
        assert!(edge_line_covariance(&line, [2.0, 1.0], [2.0, 1.0], 0.01)[0][0].is_infinite());
    }
    use crate::detect::yang_wang::{find_gaps, gap_line};
    use crate::geom::EveryPoint;

    #[test]
    fn a_mirror_in_a_wall_by_hand() {
        // A wall x = 2 seen by beams from -45 to 45 deg in 1 deg steps; the mirror
        // covers y in [-0.5, 0.5] (beams within atan(0.25) = 14.04 deg), and its
        // phantoms are the wall x = -2 behind the laser (4 m from the mirror).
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
        // With only the scan as the real surfaces, the phantoms (x = 6, restored
        // to x = -2) land on nothing the laser saw: no beam verifies, no extent.
        let mut pts: Vec<_> = (0..scan.len())
            .map(|k| scan.point(k).unwrap_or([f64::NAN; 2]))
            .collect();
        let p = YangWangParams::default();
        let alone = EveryPoint(&pts);
        let inner = gaps[0].inner();
        let field = GapField::plain(&alone, inner.clone());
        let by_beam = scan.points_by_beam();
        assert!(gap_observation(&scan, &by_beam, &gaps[0], &line, &field, None, &p).is_none());
        // Add the real wall x = -2 (as if seen, every 1 cm) behind the scan's beams.
        pts.extend((-200..=200).map(|i| [-2.0, i as f64 * 0.01]));
        let grid = EveryPoint(&pts);
        let field = GapField::plain(&grid, inner);
        let o = gap_observation(&scan, &by_beam, &gaps[0], &line, &field, None, &p).unwrap();
        assert!(o.alpha.abs() < 1e-6 && (o.rho - 2.0).abs() < 1e-6, "{o:?}");
        // The extent is where the -14 and 14 deg beams meet x = 2, and the tracker
        // is told those beams.
        let y14 = 2.0 * 14f64.to_radians().tan();
        assert!(
            (o.ends[0][1] + y14).abs() < 1e-5 && (o.ends[1][1] - y14).abs() < 1e-5,
            "{o:?}"
        );
        let b = o.end_beams.unwrap().bearings;
        assert!(
            (b[0] + 14f64.to_radians()).abs() < 1e-6 && (b[1] - 14f64.to_radians()).abs() < 1e-6
        );
        // Covariance: the paper's (3 deg)^2 and (0.2 m)^2, plus the edges' own
        // (2 cm each, 2 * 2 tan 15 deg = 1.072 m apart, centred on the laser's
        // foot: 2 s^2 / L^2 and s^2 / 2), plus the registration's, which is small
        // here (restored points within half a centimetre of the wall).
        let (va, vr) = (o.covariance[0][0], o.covariance[1][1]);
        let l = 4.0 * 15f64.to_radians().tan();
        let (pa, pr) = (
            3f64.to_radians().powi(2) + 2.0 * 0.02f64.powi(2) / (l * l),
            0.04 + 0.02f64.powi(2) / 2.0,
        );
        assert!(va >= pa && va < pa * 1.01, "{va} {pa}");
        assert!(vr >= pr && vr < pr * 1.01, "{vr}");
        assert_eq!(o.evidence, Evidence::Gap);
    }
}
