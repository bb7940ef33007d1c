//! The current scan as corrected by the mirrors known so far: where each
//! beam really ended (cut at the mirror, or its phantom reflected back), and
//! at the windows' panes when asked (`correction.cut_at_windows`), reflected
//! beams too.

use super::Color;
use super::draw_list::{Layer, Shape};
use super::layers::LayerKind;
use crate::correct::{
    CorrectionMode, MirrorCrossings, cut_at_windows, for_each_leg_crossed, leg_stops_at_window,
};
use crate::geom::{Point2, Pose2};
use crate::record::Scan;

/// The corrected returns of `scan` (laser at `laser`, map frame) with
/// `mirrors` (map frame) corrected by `mode`, its beams through `windows`
/// (map frame; empty unless the cut is asked for) ended at the pane first,
/// as `run --out`'s `/scan_corrected`; the turned legs of reflected beams as
/// thin lines.
pub fn build(
    scan: &Scan,
    laser: Pose2,
    mirrors: &[[Point2; 2]],
    windows: &[[Point2; 2]],
    mode: CorrectionMode,
) -> Layer {
    let inv = laser.inverse();
    let local = |list: &[[Point2; 2]]| -> Vec<[Point2; 2]> {
        list.iter()
            .map(|s| s.map(|p| inv.transform_point(p)))
            .collect()
    };
    let (local_mirrors, local_windows) = (local(mirrors), local(windows));
    // The mirrors' crossings of the scan as recorded, for both cuts.
    let crossed = MirrorCrossings::new(scan, &local_mirrors);
    let cut;
    let scan = if windows.is_empty() {
        scan
    } else {
        cut = cut_at_windows(scan, &local_windows, &crossed).0;
        &cut
    };
    let (mut ends, mut turned) = (Vec::new(), Vec::new());
    let f = |p: Point2| laser.transform_point(p);
    for_each_leg_crossed(
        scan,
        &local_mirrors,
        &crossed,
        mode,
        0.0,
        |from, mut to, hit| {
            let reflected = from != [0.0, 0.0];
            // A beam reflected through a window ends on the pane too.
            if let Some(pane) =
                leg_stops_at_window(from, to, &local_windows).filter(|_| reflected && hit)
            {
                to = pane;
            }
            if hit {
                ends.push(f(to));
            }
            if reflected {
                turned.push([f(from), f(to)]);
            }
        },
    );
    let mut shapes = Vec::new();
    if !turned.is_empty() {
        shapes.push(Shape::Segments {
            colors: vec![Color([80, 200, 255, 60]); turned.len()],
            segments: turned,
            width_px: 1.0,
        });
    }
    shapes.push(Shape::Points {
        colors: vec![Color::SCAN_CORRECTED; ends.len()],
        positions: ends,
        radius_px: 1.8,
    });
    Layer {
        kind: LayerKind::CorrectedScan,
        shapes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One beam along the laser's +x, returned at 5 m.
    fn one_beam_at_5_m() -> Scan {
        Scan {
            angle_min: 0.0,
            angle_increment: 0.01,
            range_min: 0.05,
            range_max: 10.0,
            ranges: vec![5.0],
            ..Default::default()
        }
    }

    #[test]
    fn phantoms_are_cut_at_the_mirror_in_the_map_frame() {
        // The laser at (1, 1) facing +x; one beam along it returned at 5 m
        // through a mirror 2 m ahead (x = 3): cut, its end at (3, 1).
        let scan = one_beam_at_5_m();
        let laser = Pose2::new(1.0, 1.0, 0.0);
        let layer = build(
            &scan,
            laser,
            &[[[3.0, 0.0], [3.0, 2.0]]],
            &[],
            CorrectionMode::Cut,
        );
        let Shape::Points { positions, .. } = &layer.shapes[0] else {
            panic!("{layer:?}")
        };
        assert_eq!(positions, &vec![[3.0, 1.0]]);
        // Reflected: back to x = 3 - 3 = 0, with the turned leg drawn.
        let layer = build(
            &scan,
            laser,
            &[[[3.0, 0.0], [3.0, 2.0]]],
            &[],
            CorrectionMode::Reflect,
        );
        assert_eq!(layer.shapes.len(), 2);
        let Shape::Points { positions, .. } = &layer.shapes[1] else {
            panic!()
        };
        assert!((positions[0][0] - 0.0).abs() < 1e-5 && (positions[0][1] - 1.0).abs() < 1e-5);
    }

    #[test]
    fn a_window_asked_for_ends_its_beams_on_the_pane_in_the_map_frame() {
        // The laser at (1, 1) facing +x, turned a quarter (its +x along the
        // map's +y); the beam returned at 5 m through a pane 2 m ahead (y = 3).
        let scan = one_beam_at_5_m();
        let laser = Pose2::new(1.0, 1.0, std::f64::consts::FRAC_PI_2);
        let pane = [[[0.0, 3.0], [2.0, 3.0]]];
        let end = |windows: &[[Point2; 2]]| {
            let layer = build(&scan, laser, &[], windows, CorrectionMode::Reflect);
            let Shape::Points { positions, .. } = &layer.shapes[0] else {
                panic!("{layer:?}")
            };
            positions[0]
        };
        let p = end(&pane);
        assert!(
            (p[0] - 1.0).abs() < 1e-6 && (p[1] - 3.0).abs() < 1e-6,
            "{p:?}"
        );
        // Not asked for: the room behind the glass, 5 m out.
        let p = end(&[]);
        assert!(
            (p[0] - 1.0).abs() < 1e-6 && (p[1] - 6.0).abs() < 1e-6,
            "{p:?}"
        );
    }

    #[test]
    fn a_beam_reflected_through_a_window_asked_for_ends_on_the_pane() {
        // The laser at (1, 1) facing +x; the beam returned at 5 m through a
        // mirror at 45 deg through (3, 1): turned to +y there, it really
        // ended at (3, 4), through a pane on y = 2.5 (2 <= x <= 4) on the
        // way. Its straight path (to the phantom at (6, 1)) misses the pane.
        let scan = one_beam_at_5_m();
        let laser = Pose2::new(1.0, 1.0, 0.0);
        let mirror = [[[2.5, 0.5], [3.5, 1.5]]];
        let pane = [[[2.0, 2.5], [4.0, 2.5]]];
        let layer = |windows: &[[Point2; 2]]| {
            build(&scan, laser, &mirror, windows, CorrectionMode::Reflect)
        };
        let end = |layer: &Layer| match layer.shapes.last() {
            Some(Shape::Points { positions, .. }) => positions[0],
            other => panic!("{other:?}"),
        };
        let cut = layer(&pane);
        let p = end(&cut);
        assert!(
            (p[0] - 3.0).abs() < 1e-6 && (p[1] - 2.5).abs() < 1e-6,
            "{p:?}"
        );
        // Its turned leg drawn from the mirror to the pane.
        let Shape::Segments { segments, .. } = &cut.shapes[0] else {
            panic!("{cut:?}")
        };
        let [a, b] = segments[0];
        let near = |p: Point2, q: Point2| (p[0] - q[0]).abs() < 1e-6 && (p[1] - q[1]).abs() < 1e-6;
        assert!(near(a, [3.0, 1.0]) && near(b, [3.0, 2.5]), "{a:?} {b:?}");
        // Not asked for: the real surface beyond the pane.
        let p = end(&layer(&[]));
        assert!(
            (p[0] - 3.0).abs() < 1e-6 && (p[1] - 4.0).abs() < 1e-6,
            "{p:?}"
        );
    }
}
