//! A clicked mirror's history: its observations, how its uncertainty shrank,
//! and (alpha, rho) with the 2-sigma ellipse. The plots over frames mark the
//! current frame and go to the frame clicked.

use egui_plot::{HoverPosition, Legend, Line, Plot, Points, VLine};

use super::frame_click::{clicked_frame, clicked_point, frames_plot, hover_label};
use super::paint::to_color32;
use super::plot_grid::NiceGrid;
use super::track_life::LifeAsk;
use crate::geom::Point2;
use crate::pipeline::{MirrorRun, Params, ReportMirror, RunMap, RunReport, SurfaceKind};
use crate::track::uncertainty::ellipse;
use crate::track::{MirrorTrack, SurfaceVote};
use crate::view::{Color, vote_color};

/// Draws the history of `mirror` from `run` with `frame` marked; `judged`
/// is what `report` (the run's, made with `params`) made of it (a mirror,
/// or a window). Returns the frame clicked on a plot over frames or on its
/// life; `explain_asked` is set when its life's "Copy explain command for this
/// line" is clicked.
#[allow(clippy::too_many_arguments)]
pub fn ui(
    ui: &mut egui::Ui,
    mirror: &ReportMirror,
    judged: SurfaceKind,
    run: &MirrorRun,
    report: &RunReport,
    params: &Params,
    frame: usize,
    explain_asked: &mut bool,
) -> Option<usize> {
    let deg = 180.0 / std::f64::consts::PI;
    let what = match judged {
        SurfaceKind::Window => "window",
        SurfaceKind::Mirror => "mirror",
        // Not in the report: a track as it ended (see `PlotsPanel::selected_unreported`).
        SurfaceKind::Unknown => "track",
    };
    ui.label(format!(
        "{what} #{}: ({:.2}, {:.2})-({:.2}, {:.2}) m, {} observation{}, frames {}-{}, \
         alpha {:.2} deg, rho {:.3} m",
        mirror.id,
        mirror.start[0],
        mirror.start[1],
        mirror.end[0],
        mirror.end[1],
        mirror.observations,
        if mirror.observations == 1 { "" } else { "s" },
        mirror.first_frame,
        mirror.last_frame,
        mirror.alpha * deg,
        mirror.rho
    ));
    let life = match super::track_life::ui(ui, run, report, params, mirror.id, frame) {
        Some(LifeAsk::GoTo(f)) => Some(f),
        Some(LifeAsk::CopyExplain) => {
            *explain_asked = true;
            None
        }
        None => None,
    };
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
    let found = match &run.map {
        RunMap::Tracks(map) => map.find(mirror.id).map(|t| (map, t)),
        RunMap::Zhu(_) => None,
    };
    let Some((map, track)) = found else {
        ui.label("Zhu's map keeps no per-observation history: the fit's 2-sigma ellipse only");
        Plot::new("alpha_rho")
            .nice_grid()
            .x_axis_label("alpha (deg)")
            .y_axis_label("rho about the middle (m)")
            .show(ui, |p| {
                p.line(Line::new("2-sigma", final_ellipse));
            });
        return life;
    };
    if let Some(e) = &mirror.evidence {
        // A frame votes once, by most of its beams through the line (the
        // evidence); the tallies below count every frame some beams said
        // each of: a pane whose room behind happens to mirror a few walls has
        // hundreds of frames with some beams reflected and none mostly.
        // Said only where it happened: most mirrors stand in no corner.
        let corner = match e.corner_frames {
            0 => String::new(),
            n => format!("; grown into a corner with another mirror on {n} frames"),
        };
        // Said only where it happened: most mirrors stand clear of other surfaces.
        let cut = match e.sightline_cuts {
            0 => String::new(),
            n => format!("; cut short {n} times by head-on hits seen past it"),
        };
        // Said only where it decides: lost beams say glass only under glass's returns.
        let saturated = match (e.lost_frames, e.head_on_saturated) {
            (0, _) | (_, 0) => String::new(),
            (_, n) => format!(" ({n} saturated)"),
        };
        ui.label(format!(
            "evidence: {} intensity, {} gap, {} head-on observations{saturated}; beams through it: {} \
             frames mostly reflected, {} mostly passed, {} lost; {} frames saw it solid at a slant; sonar: {} echoes, {} through; judged {judged:?}; \
             mean NIS {:.2}{corner}{cut}",
            e.intensity,
            e.gap,
            e.head_on,
            e.reflected_frames,
            e.see_through_frames,
            e.lost_frames,
            e.opaque_frames,
            e.sonar_echoes,
            e.sonar_through,
            track.mean_nis(track.history.len())
        ));
    }
    let edits: Vec<String> = run
        .end_of_run
        .iter()
        .filter(|e| e.track == mirror.id)
        .map(|e| {
            e.words(&|id| {
                report
                    .surface_name(id)
                    .unwrap_or_else(|| format!("track #{id}"))
            })
        })
        .collect();
    if !edits.is_empty() {
        ui.label(format!(
            "after the last frame: {} (the end_of_run layer draws what went)",
            edits.join("; ")
        ));
    }
    let HistorySeries {
        sigma_a,
        sigma_r,
        observed,
    } = history_series(track, middle);
    let votes = vote_series(run, &map.merged_into(mirror.id));
    let voted = votes.iter().any(|(_, v)| !v.is_empty());
    if voted {
        ui.label(format!(
            "frames with some beams {} (plotted right: beams per frame; the surface_votes layer draws one frame's)",
            votes
                .iter()
                .map(|(vote, v)| format!("{}: {}", vote.name(), v.len()))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    let len = run.detections.len();
    // The current frame is marked where it falls within a plot's frames,
    // and only there: a line far outside would stretch the plot to reach it,
    // and the plot would rescale under the pointer at every click.
    let now = frame as f64;
    let sigma_now = spans(&[&sigma_a], now).then_some(now);
    let votes_now =
        spans(&votes.iter().map(|(_, v)| &v[..]).collect::<Vec<_>>(), now).then_some(now);
    // Each observation stands for its frame: named under the pointer, a click away.
    let observed_at: Vec<f64> = sigma_a.iter().map(|p| p[0]).collect();
    let points = observed.clone();
    ui.columns(if voted { 3 } else { 2 }, |cols| {
        let sigma_plot = Plot::new("mirror_sigma")
            .nice_grid()
            .label_formatter(hover_label)
            .legend(Legend::default())
            .x_axis_label("frame")
            .include_y(0.0)
            .show(&mut cols[0], |p| {
                p.line(Line::new("sigma alpha (deg)", sigma_a));
                p.line(Line::new("sigma rho about its middle (cm)", sigma_r));
                if let Some(now) = sigma_now {
                    p.vline(VLine::new("current frame", now));
                }
            });
        let alpha_rho_plot = Plot::new("alpha_rho")
            .nice_grid()
            .label_formatter(|at| observation_label(at, &observed_at))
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
        let votes_plot = voted.then(|| {
            frames_plot("mirror_votes", "beams").show(&mut cols[2], |p| {
                for (vote, series) in votes {
                    p.points(
                        Points::new(format!("beams {}", vote.name()), series)
                            .radius(1.5)
                            .color(to_color32(vote_color(vote))),
                    );
                }
                if let Some(now) = votes_now {
                    p.vline(VLine::new("current frame", now));
                }
            })
        });
        let observation = clicked_point(&alpha_rho_plot, "observations in (alpha, rho)", &points)
            .and_then(|i| observed_at.get(i))
            .map(|f| *f as usize);
        let sigma = clicked_frame(&sigma_plot, "uncertainty per frame", len);
        let votes = votes_plot.and_then(|v| clicked_frame(&v, "beams per frame", len));
        sigma.or(votes).or(observation)
    })
    .or(life)
}

/// The hover label of the (alpha, rho) plot: an observation names its frame
/// (`frames`, by observation) and that a click goes there.
fn observation_label(at: &HoverPosition<'_>, frames: &[f64]) -> Option<String> {
    Some(match at {
        HoverPosition::NearDataPoint {
            plot_name: "observations",
            position,
            index,
        } => {
            let frame = frames.get(*index).copied().unwrap_or(f64::NAN);
            format!(
                "observation at frame {frame:.0}\nalpha {:.2} deg, rho {:.3} m\nclick: go to frame {frame:.0}",
                position.x, position.y
            )
        }
        HoverPosition::NearDataPoint {
            plot_name,
            position,
            ..
        } => format!(
            "{plot_name}\nalpha {:.2} deg, rho {:.3} m",
            position.x, position.y
        ),
        HoverPosition::Elsewhere { position } => {
            format!("alpha {:.2} deg, rho {:.3} m", position.x, position.y)
        }
    })
}

/// Whether frame `x` lies between the first and the last frame of `series`
/// (points of (frame, value)).
fn spans(series: &[&[[f64; 2]]], x: f64) -> bool {
    let frames = || series.iter().flat_map(|s| s.iter().map(|p| p[0]));
    let first = frames().fold(f64::INFINITY, f64::min);
    let last = frames().fold(f64::NEG_INFINITY, f64::max);
    (first..=last).contains(&x)
}

/// Per vote, the frames whose beams said it of the tracks `ids` in `run`, as
/// (frame, beams that said it), summed over `ids` on a frame: what the run's
/// surface tallies hold of a track and of the tracks merged into it (each
/// voted under its own id until it merged: [`crate::track::EkfMirrorMap::merged_into`]).
fn vote_series(run: &MirrorRun, ids: &[usize]) -> Vec<(SurfaceVote, Vec<[f64; 2]>)> {
    SurfaceVote::ALL
        .into_iter()
        .map(|vote| {
            let mut by_frame = std::collections::BTreeMap::<usize, usize>::new();
            for t in run
                .surface_tallies
                .iter()
                .filter(|t| ids.contains(&t.track))
            {
                *by_frame.entry(t.frame).or_default() += t.beams(vote);
            }
            let series = by_frame
                .into_iter()
                .filter(|&(_, n)| n > 0)
                .map(|(frame, n)| [frame as f64, n as f64])
                .collect();
            (vote, series)
        })
        .collect()
}

/// What the history's plots draw of a track, all with rho about `middle`
/// (the mirror's middle; see [`crate::track::MapLine::about`]).
struct HistorySeries {
    /// Per observation: (frame, sigma alpha in degrees).
    sigma_a: Vec<[f64; 2]>,
    /// Per observation: (frame, sigma rho in centimetres).
    sigma_r: Vec<[f64; 2]>,
    /// The observations as (alpha in degrees, rho in metres).
    observed: Vec<[f64; 2]>,
}

fn history_series(track: &MirrorTrack, middle: Point2) -> HistorySeries {
    let deg = 180.0 / std::f64::consts::PI;
    let states: Vec<_> = track
        .history
        .iter()
        .map(|s| s.state.about(middle))
        .collect();
    let frames = track.history.iter().map(|s| s.frame as f64);
    HistorySeries {
        sigma_a: frames
            .clone()
            .zip(&states)
            .map(|(f, s)| [f, s.covariance[(0, 0)].max(0.0).sqrt() * deg])
            .collect(),
        sigma_r: frames
            .zip(&states)
            .map(|(f, s)| [f, s.covariance[(1, 1)].max(0.0).sqrt() * 100.0])
            .collect(),
        observed: track
            .history
            .iter()
            .map(|s| {
                let o = s.observed.about(middle);
                [o.alpha * deg, o.rho]
            })
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::detect::Evidence;
    use crate::track::MapLine;
    use nalgebra::Matrix2;

    #[test]
    fn the_current_frame_is_marked_only_within_a_plots_frames() {
        let life = [[44.0, 3.0], [120.0, 1.0], [288.0, 0.5]];
        let later = [[300.0, 7.0]];
        assert!(spans(&[&life], 44.0) && spans(&[&life], 200.0) && spans(&[&life], 288.0));
        assert!(!spans(&[&life], 43.0) && !spans(&[&life], 594.0));
        // Over several series: from the first of any to the last of any.
        assert!(spans(&[&life, &later], 294.0) && !spans(&[&life, &later], 301.0));
        assert!(!spans(&[], 0.0) && !spans(&[&[]], 0.0));
    }

    #[test]
    fn the_vote_series_are_the_tracks_beams_per_frame_by_vote() {
        use crate::pipeline::{Params, SurfaceTally, run_mirrors};
        use crate::track::CrossingTally;
        let mut run = run_mirrors(&crate::record::Recording::default(), &Params::default());
        let tally = |frame, track, reflected, passed, lost| SurfaceTally {
            frame,
            track,
            ends: [[0.0, 0.0], [1.0, 0.0]],
            surface: [[0.0, 0.0], [1.0, 0.0]],
            crossing: CrossingTally {
                reflected,
                passed,
                mean_crossing: [0.5, 0.0],
                opaque: 0,
            },
            lost,
            vote: None,
            at: [0.5, 0.0],
        };
        run.surface_tallies = vec![
            tally(3, 7, 12, 2, 0),
            tally(3, 8, 0, 9, 0),
            tally(5, 7, 0, 0, 4),
            tally(9, 7, 6, 0, 0),
        ];
        let series = vote_series(&run, &[7]);
        let of = |v: SurfaceVote| series.iter().find(|s| s.0 == v).unwrap().1.clone();
        assert_eq!(of(SurfaceVote::Reflected), [[3.0, 12.0], [9.0, 6.0]]);
        assert_eq!(
            of(SurfaceVote::Passed),
            [[3.0, 2.0]],
            "track 8's are its own"
        );
        assert_eq!(of(SurfaceVote::Lost), [[5.0, 4.0]]);
        assert!(of(SurfaceVote::Opaque).is_empty());
        assert!(vote_series(&run, &[1]).iter().all(|s| s.1.is_empty()));
        // Track 8 merged into 7: its votes are 7's now, summed on a frame both voted.
        let series = vote_series(&run, &[7, 8]);
        let of = |v: SurfaceVote| series.iter().find(|s| s.0 == v).unwrap().1.clone();
        assert_eq!(of(SurfaceVote::Passed), [[3.0, 11.0]]);
        assert_eq!(of(SurfaceVote::Reflected), [[3.0, 12.0], [9.0, 6.0]]);
    }

    #[test]
    fn sigma_rho_is_the_mirrors_own_not_the_levers() {
        // The mirror x = 100 (alpha 0), its middle 50 m along it at (100, 50):
        // sigma alpha 0.5 deg and sigma rho 1 cm about the middle. About the
        // map's origin the same line's rho reads sqrt(1 cm^2 + (50 m 0.5 deg)^2) = 43.6 cm.
        let sa = 0.5f64.to_radians();
        let at_middle = MapLine {
            alpha: 0.0,
            rho: 0.0,
            covariance: Matrix2::new(sa * sa, 0.0, 0.0, 1e-4),
        };
        let in_map = at_middle.about([-100.0, -50.0]);
        assert!((in_map.rho - 100.0).abs() < 1e-12);
        assert!((in_map.covariance[(1, 1)].sqrt() - 0.436).abs() < 1e-3);
        let ends = [[100.0, 49.0], [100.0, 51.0]];
        let track = MirrorTrack::new(3, 17, in_map, ends, Evidence::Gap);
        let s = history_series(&track, [100.0, 50.0]);
        assert_eq!(s.sigma_a.len(), 1);
        assert!((s.sigma_a[0][0] - 17.0).abs() < 1e-12 && (s.sigma_a[0][1] - 0.5).abs() < 1e-9);
        assert!((s.sigma_r[0][1] - 1.0).abs() < 1e-6, "{:?}", s.sigma_r);
        assert!(s.observed[0][0].abs() < 1e-12 && s.observed[0][1].abs() < 1e-9);
    }
}
