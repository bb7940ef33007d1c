//! `correction.cut_at_windows` on Yang & Wang's corridor: `run --out`'s
//! corrected scans end the beams through the glass window (true pane y = 0,
//! 9 <= x <= 15) on the pane, once the run has confirmed it, and change
//! nothing else; off (the default), the room behind the glass stays.

mod common;

use std::path::Path;

use mirrorscope::geom::Point2;
use mirrorscope::io::{TopicChoice, read_recording};
use mirrorscope::pipeline::{
    MapInputs, Params, RunOutput, own_scans, recording_geometry, recording_maps, run_mirrors,
    run_outputs, run_report,
};
use mirrorscope::record::{Material, Recording, Scan};

/// Where the ray from `o` along `d` (unit) meets the segment `[a, b]`, ahead.
fn crossing(o: Point2, d: Point2, [a, b]: [Point2; 2]) -> Option<f64> {
    let e = [b[0] - a[0], b[1] - a[1]];
    let den = d[0] * e[1] - d[1] * e[0];
    if den.abs() < 1e-12 {
        return None;
    }
    let w = [a[0] - o[0], a[1] - o[1]];
    let t = (w[0] * e[1] - w[1] * e[0]) / den;
    let u = (w[0] * d[1] - w[1] * d[0]) / den;
    (t > 1e-9 && (0.0..=1.0).contains(&u)).then_some(t)
}

/// The world's segments of `material`.
fn of(rec: &Recording, material: Material) -> Vec<[Point2; 2]> {
    let world = rec.world.as_ref().expect("the corridor has its world");
    world
        .segments
        .iter()
        .filter(|s| s.material == material)
        .map(|s| [s.from, s.to])
        .collect()
}

/// Each frame's corrected scan of `run --out` under `params`.
fn corrected(rec: &Recording, params: &Params) -> (Vec<Scan>, usize) {
    let run = run_mirrors(rec, params);
    let report = run_report("yw_corridor.mcap", rec, &run, params);
    assert_eq!(report.windows.len(), 1, "{:?}", report.windows);
    let inputs = MapInputs::new(rec, &report.mirrors, &report.windows, params);
    let geometry = recording_geometry(rec, &params.grid).unwrap();
    let kappas = (params.correction.kappa_l, params.correction.kappa_s);
    let maps = recording_maps(geometry, rec.len(), &inputs, kappas);
    let scans = run_outputs(
        rec,
        own_scans(rec),
        &report.mirrors,
        &report.windows,
        &maps,
        params,
        i64::MAX,
    )
    .filter_map(|o| match o {
        RunOutput::Corrected(_, s) => Some(s),
        RunOutput::Snapshot(_) => None,
    })
    .collect();
    (scans, report.windows[0].confirmed_frame)
}

#[test]
fn the_corrected_scans_stop_at_the_corridors_window_only_when_asked() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings/yw_corridor.mcap");
    let rec = read_recording(&file, &TopicChoice::default(), &|_| {}).unwrap();
    let (pane, mirror) = (of(&rec, Material::Glass), of(&rec, Material::Mirror));
    assert_eq!((pane.len(), mirror.len()), (1, 1));
    let plain = Params::default();
    assert!(!plain.correction.cut_at_windows);
    let mut asked = Params::default();
    asked.correction.cut_at_windows = true;
    let (kept, _) = corrected(&rec, &plain);
    let (cut, confirmed) = corrected(&rec, &asked);
    assert_eq!((kept.len(), cut.len()), (rec.len(), rec.len()));
    // Beams through the true pane, not on it, met by no mirror before it.
    let (mut through, mut ended_on_pane, mut through_before) = (0, 0, 0);
    for (i, (k, c)) in kept.iter().zip(&cut).enumerate() {
        let laser = rec.laser_pose(i).unwrap();
        let o = [laser.x, laser.y];
        let raw = rec.scan(i);
        assert_eq!(k.ranges.len(), raw.ranges.len());
        for (b, d) in raw.directions().iter().enumerate() {
            let (s, co) = laser.yaw.sin_cos();
            let d = [co * d[0] - s * d[1], s * d[0] + co * d[1]];
            let Some(t) = crossing(o, d, pane[0]) else {
                // Away from the glass the option changes nothing.
                assert!(
                    c.ranges[b] == k.ranges[b] || (c.ranges[b].is_nan() && k.ranges[b].is_nan()),
                    "frame {i} beam {b}: {} vs {}",
                    c.ranges[b],
                    k.ranges[b]
                );
                continue;
            };
            let mirror_first = crossing(o, d, mirror[0]).is_some_and(|m| m < t);
            let beyond = !raw.is_return(b) || raw.ranges[b] as f64 > t + 0.2;
            if mirror_first || !beyond {
                continue;
            }
            if i < confirmed {
                through_before += 1;
                assert_eq!(c.ranges[b].to_bits(), k.ranges[b].to_bits());
                continue;
            }
            through += 1;
            // Off: the room behind the glass (its back wall 3 m behind), as recorded.
            assert_eq!(k.ranges[b].to_bits(), raw.ranges[b].to_bits());
            if (c.ranges[b] as f64 - t).abs() < 0.05 {
                ended_on_pane += 1;
            }
        }
    }
    eprintln!(
        "window confirmed at frame {confirmed}; {through} beams through the pane after, \
         {ended_on_pane} ended on it; {through_before} before"
    );
    assert!(through > 1000, "{through} beams through the glass to check");
    // The pane as confirmed is what was seen head on: beams at its far ends
    // may pass it by.
    assert!(
        ended_on_pane as f64 >= 0.99 * through as f64,
        "{ended_on_pane} of {through} ended on the pane"
    );
}
