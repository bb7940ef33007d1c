//! Range by beam index on the current frame, with Yang & Wang's gaps
//! (Sec. III-A: a jump of more than d between neighbouring beams' ranges
//! opens a gap, the jump back closes it): each gap's beams coloured by its
//! verdict, its two edges marked, and every jump out over d marked, filled
//! where it opened a gap and hollow where it opened none, so that the jump
//! that made a gap, or one that made none, is read off the plot; the beam
//! pointed at that jumps out says which condition it failed. The plot for scans without intensities (every CARMEN
//! log), and for a user after Yang & Wang's gaps.

use egui_plot::{Legend, MarkerShape, Plot, Points};

use super::beam_link::{BeamLink, beam_of, header, say_beside_the_pointer};
use super::paint::to_color32;
use super::plot_grid::NiceGrid;
use crate::detect::yang_wang::YangWangParams;
use crate::pipeline::{FrameData, fate_words, jump_out_at, opened_a_gap};
use crate::view::Color;

/// Draws the plot with `link`'s beams marked and said (`why` first, when
/// the plot stands in for another; `lead` drawn before on the same row), and
/// gives `link` what the pointer does; `params` are those `data` was found
/// with.
pub fn ui(
    ui: &mut egui::Ui,
    data: &FrameData,
    params: &YangWangParams,
    why: &str,
    lead: impl FnOnce(&mut egui::Ui),
    link: &mut BeamLink,
) {
    if data.beams.is_empty() {
        header(ui, lead, "no beam returned on this frame".into());
        link.on_plot = None;
        return;
    }
    let n = data.beam_count;
    let verdict = |beam: usize| {
        data.yang_wang
            .iter()
            .find(|c| c.gap.beams(n).any(|k| k == beam))
            .map(|c| c.is_mirror)
    };
    let (mut plain, mut mirror, mut rejected) = (Vec::new(), Vec::new(), Vec::new());
    for b in &data.beams {
        let p = [b.index as f64, b.range as f64];
        match verdict(b.index) {
            Some(true) => mirror.push(p),
            Some(false) => rejected.push(p),
            None => plain.push(p),
        }
    }
    // Each gap's edges: the beam before the jump out and the one after the jump back.
    let range_of = |beam: usize| beam_of(data, beam).map(|b| [beam as f64, b.range as f64]);
    let edges: Vec<[f64; 2]> = data
        .yang_wang
        .iter()
        .flat_map(|c| [range_of(c.gap.i), range_of(c.gap.end_beam(n))])
        .flatten()
        .collect();
    // Where a gap may open (a jump out over d), found or not.
    let (mut opened, mut none) = (Vec::new(), Vec::new());
    for out in &data.jump_outs {
        let list = if opened_a_gap(out) {
            &mut opened
        } else {
            &mut none
        };
        list.extend(range_of(out.beam));
    }
    let mirrors = data.yang_wang.iter().filter(|c| c.is_mirror).count();
    let text = format!(
        "{why}frame {}: {} jump(s) out over d, {} gap(s), {mirrors} taken for a mirror{}",
        data.frame,
        data.jump_outs.len(),
        data.yang_wang.len(),
        link.words(data)
    );
    header(ui, lead, text);
    let plot = Plot::new("range_by_beam")
        .nice_grid()
        .legend(Legend::default())
        .x_axis_label("beam")
        .y_axis_label("range (m)")
        .include_y(0.0)
        .show(ui, |p| {
            p.points(
                Points::new("returns", plain)
                    .radius(1.5)
                    .color(egui::Color32::from_gray(170)),
            );
            p.points(
                Points::new("in a gap taken for a mirror", mirror)
                    .radius(2.5)
                    .color(to_color32(Color::YW_VERIFIED)),
            );
            p.points(
                Points::new("in a gap rejected", rejected)
                    .radius(2.5)
                    .color(to_color32(Color::YW_REJECTED)),
            );
            p.points(
                Points::new("gap edges", edges)
                    .radius(4.0)
                    .color(to_color32(Color::ROBOT)),
            );
            for (name, at, filled) in [
                ("jumps out over d: a gap", opened, true),
                ("jumps out over d: no gap", none, false),
            ] {
                p.points(
                    Points::new(name, at)
                        .shape(MarkerShape::Up)
                        .radius(5.0)
                        .filled(filled)
                        .color(to_color32(Color::ZHU_BEAM)),
                );
            }
            link.lines(p, data);
        });
    link.point(&plot, "range", data.beams.iter());
    // What became of the jump out pointed at, beside the pointer.
    if let Some(out) = link.on_plot.and_then(|b| jump_out_at(data, b)) {
        let words = format!(
            "beam {} jumps out over d: {}",
            out.beam,
            fate_words(data, out, params)
        );
        say_beside_the_pointer(plot.response, words);
    }
}
