//! A clicked mirror's history: its observations, how its uncertainty shrank,
//! and (alpha, rho) with the 2-sigma ellipse.

use egui_plot::{Legend, Line, Plot, Points};

use super::paint::to_color32;
use super::plot_grid::NiceGrid;
use crate::pipeline::{MirrorRun, ReportMirror, RunMap, SurfaceKind};
use crate::track::uncertainty::ellipse;
use crate::view::Color;

/// Draws the history of `mirror` from `run`; `judged` is what the report made of it (a mirror, or a window).
pub fn ui(ui: &mut egui::Ui, mirror: &ReportMirror, judged: SurfaceKind, run: &MirrorRun) {
    let deg = 180.0 / std::f64::consts::PI;
    ui.label(format!(
        "mirror #{}: ({:.2}, {:.2})-({:.2}, {:.2}) m, {} observations, frames {}-{}, \
         alpha {:.2} deg, rho {:.3} m",
        mirror.id,
        mirror.start[0],
        mirror.start[1],
        mirror.end[0],
        mirror.end[1],
        mirror.observations,
        mirror.first_frame,
        mirror.last_frame,
        mirror.alpha * deg,
        mirror.rho
    ));
    // The plots give rho about the mirror's middle, where the tracker fuses
    // (MapLine::about): about the map's origin its sigma is mostly the lever
    // of the angle's, and 5,000 km away (UTM) it reads in kilometres.
    let middle = [
        (mirror.start[0] + mirror.end[0]) / 2.0,
        (mirror.start[1] + mirror.end[1]) / 2.0,
    ];
    let local = mirror.line().about(middle);
    let to_plot = |p: [f64; 2]| [p[0] * deg, p[1]];
    let mut final_ellipse: Vec<[f64; 2]> =
        ellipse([local.alpha, local.rho], &local.covariance, 2.0, 64)
            .into_iter()
            .map(to_plot)
            .collect();
    // Closed by its own first point (on the major axis, not on the alpha axis
    // unless alpha and rho are uncorrelated).
    if let Some(&first) = final_ellipse.first() {
        final_ellipse.push(first);
    }
    let track = match &run.map {
        RunMap::Tracks(map) => map.find(mirror.id),
        RunMap::Zhu(_) => None,
    };
    let Some(track) = track else {
        ui.label("Zhu's map keeps no per-observation history: the fit's 2-sigma ellipse only");
        Plot::new("alpha_rho")
            .nice_grid()
            .x_axis_label("alpha (deg)")
            .y_axis_label("rho about the middle (m)")
            .show(ui, |p| {
                p.line(Line::new("2-sigma", final_ellipse));
            });
        return;
    };
    if let Some(e) = &mirror.evidence {
        ui.label(format!(
            "evidence: {} intensity, {} gap, {} head-on observations; beams through it: {} \
             frames reflected, {} passed; {} frames saw it solid at a slant; sonar: {} echoes, {} through; judged {judged:?}; \
             mean NIS {:.2}",
            e.intensity,
            e.gap,
            e.head_on,
            e.reflected_frames,
            e.see_through_frames,
            e.opaque_frames,
            e.sonar_echoes,
            e.sonar_through,
            track.mean_nis(track.history.len())
        ));
    }
    let states: Vec<_> = track
        .history
        .iter()
        .map(|s| s.state.about(middle))
        .collect();
    let frames = track.history.iter().map(|s| s.frame as f64);
    let sigma_a: Vec<[f64; 2]> = frames
        .clone()
        .zip(&states)
        .map(|(f, s)| [f, s.covariance[(0, 0)].max(0.0).sqrt() * deg])
        .collect();
    let sigma_r: Vec<[f64; 2]> = frames
        .zip(&states)
        .map(|(f, s)| [f, s.covariance[(1, 1)].max(0.0).sqrt() * 100.0])
        .collect();
    let observed: Vec<[f64; 2]> = track
        .history
        .iter()
        .map(|s| {
            let o = s.observed.about(middle);
            to_plot([o.alpha, o.rho])
        })
        .collect();
    ui.columns(2, |cols| {
        Plot::new("mirror_sigma")
            .nice_grid()
            .legend(Legend::default())
            .x_axis_label("frame")
            .include_y(0.0)
            .show(&mut cols[0], |p| {
                p.line(Line::new("sigma alpha (deg)", sigma_a));
                p.line(Line::new("sigma rho about its middle (cm)", sigma_r));
            });
        Plot::new("alpha_rho")
            .nice_grid()
            .legend(Legend::default())
            .x_axis_label("alpha (deg)")
            .y_axis_label("rho about the middle (m)")
            .show(&mut cols[1], |p| {
                p.points(Points::new("observations", observed).radius(2.0));
                p.line(Line::new("2-sigma", final_ellipse).color(to_color32(Color::MIRROR_MAP)));
                p.points(
                    Points::new("estimate", vec![to_plot([local.alpha, local.rho])])
                        .radius(4.0)
                        .color(to_color32(Color::ZHU_SEGMENT)),
                );
            });
    });
}
