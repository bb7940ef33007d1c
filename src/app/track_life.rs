//! A tracked line's life in words ([`crate::pipeline::track_story`]), under
//! its history: a line per stretch of frames that observed it or did not,
//! its confirmation and its end. The line of the frame shown is marked; a
//! click goes to the first frame a line tells of (for a stretch that did not
//! observe it, the frame whose side panel says why).

use crate::pipeline::{LifeKind, MirrorRun, Params, RunReport, track_story};

/// The life list is at most this tall, points: the plots below keep their room.
const MAX_HEIGHT: f32 = 160.0;

/// What a click on the life asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LifeAsk {
    /// Go to this frame.
    GoTo(usize),
    /// Copy the `mirrorscope explain --track` command that prints the life.
    CopyExplain,
}

/// Draws the life of line `id` of `run` (whose report is `report`, made
/// with `params`) with `frame` marked, folded away until opened. Returns
/// what a click asked for.
pub fn ui(
    ui: &mut egui::Ui,
    run: &MirrorRun,
    report: &RunReport,
    params: &Params,
    id: usize,
    frame: usize,
) -> Option<LifeAsk> {
    let mut clicked = None;
    egui::CollapsingHeader::new("its life, frame by frame (why it was lost, or not reported)")
        .id_salt("track_life")
        .show(ui, |ui| {
            // Worked out only while open: it walks the run's observations.
            let Some(life) = track_story(run, report, params, id) else {
                ui.label(format!("the run tracked no line #{id}"));
                return;
            };
            if ui
                .button("Copy explain command for this line")
                .on_hover_text(
                    "The command line that prints this life in a terminal \
                     (`mirrorscope explain FILE --track ID`), for a bug report",
                )
                .clicked()
            {
                clicked = Some(LifeAsk::CopyExplain);
            }
            egui::ScrollArea::vertical()
                .max_height(MAX_HEIGHT)
                .auto_shrink([false, true])
                .show(ui, |ui| {
                    for line in &life {
                        let (from, to) = line.frames;
                        let here = (from..=to).contains(&frame);
                        let text = egui::RichText::new(line.to_string());
                        let text = match line.kind {
                            LifeKind::Unseen => text.italics(),
                            LifeKind::End => text.strong(),
                            _ => text,
                        };
                        let hint = if line.kind == LifeKind::Unseen {
                            format!(
                                "go to frame {from}: the side panel says what the detectors made of it \
                                 (the explain command for this line also says what they found \
                                 where the line lay on each of these frames)"
                            )
                        } else {
                            format!("go to frame {from}")
                        };
                        if ui.selectable_label(here, text).on_hover_text(hint).clicked() {
                            clicked = Some(LifeAsk::GoTo(from));
                        }
                    }
                });
        });
    clicked
}
