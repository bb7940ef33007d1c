//! The recording's scan topic and pose source, picked from what its file
//! holds (a robot with a front and a rear laser, or odometry beside a
//! localization's `/tf`): a pick reads the file again with it, as the
//! command line's `--scan-topic` and `--pose-topic` do.

use crate::io::{TopicChoice, pose_sources, scan_topics};
use crate::record::Recording;

/// Draws the two choices for `rec` (read with `chosen`; `None`: not from a
/// file, nothing to pick); returns the topics to read the file with when
/// the user picks another.
pub fn ui(ui: &mut egui::Ui, rec: &Recording, chosen: Option<&TopicChoice>) -> Option<TopicChoice> {
    let mut picked = None;
    let scans = scan_topics(&rec.raw);
    let poses = pose_sources(&rec.raw);
    let pose_label = match rec.pose_topic {
        Some(_) => rec.pose_source_text(),
        None => "none (sensor frame)".into(),
    };
    let Some(chosen) = chosen.filter(|_| scans.len() > 1 || !poses.is_empty()) else {
        ui.label(format!("scan topic {}", rec.scan_topic));
        ui.label(format!("pose source {pose_label}"));
        return None;
    };
    ui.horizontal(|ui| {
        let label = ui.label("scan topic");
        egui::ComboBox::from_id_salt("scan topic")
            // Within the panel: a long name is cut short, not the panel widened.
            .width(ui.available_width())
            .truncate()
            .selected_text(&rec.scan_topic)
            .show_ui(ui, |ui| {
                for t in &scans {
                    if ui.selectable_label(*t == rec.scan_topic, t).clicked()
                        && *t != rec.scan_topic
                    {
                        picked = Some(TopicChoice {
                            scan: Some(t.clone()),
                            ..chosen.clone()
                        });
                    }
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text("the laser's topic: another reads the file again with it");
    });
    ui.horizontal(|ui| {
        let label = ui.label("pose source");
        egui::ComboBox::from_id_salt("pose source")
            .width(ui.available_width())
            .truncate()
            .selected_text(pose_label)
            .show_ui(ui, |ui| {
                let shown = rec.pose_topic.as_deref();
                for t in poses {
                    let this = shown == Some(t.as_str());
                    if ui.selectable_label(this, &t).clicked() && !this {
                        picked = Some(TopicChoice {
                            pose: Some(t),
                            ..chosen.clone()
                        });
                    }
                }
                if chosen.pose.is_some() && ui.button("the default order").clicked() {
                    picked = Some(TopicChoice {
                        pose: None,
                        ..chosen.clone()
                    });
                }
            })
            .response
            .labelled_by(label.id)
            .on_hover_text(
                "where the robot's poses come from: odometry, a pose estimate, or /tf (composed from \
                 the transforms); by default /ground_truth/odom, /pose, /odom, /tf, the first present",
            );
    });
    picked
}
