//! What the colours of the current view mean.

use super::{Color, LayerKind, LayerSet, intensity_color, material_color};
use crate::pipeline::EndOfRunStep;
use crate::pipeline::{Fate, Pipeline};
use crate::record::Material;
use crate::track::{SonarVerdict, SurfaceVote};

/// A swatch and its meaning.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// Colour.
    pub color: Color,
    /// Meaning.
    pub label: String,
}

/// A continuous colour scale.
#[derive(Debug, Clone, PartialEq)]
pub struct ColorBar {
    /// What is scaled, with unit.
    pub label: String,
    /// Value at the left end.
    pub min: f32,
    /// Value at the right end.
    pub max: f32,
    /// Colours from left to right.
    pub stops: Vec<Color>,
}

/// The legend of a view.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Legend {
    /// Swatches.
    pub entries: Vec<LegendEntry>,
    /// The intensity scale, when scan points are coloured by intensity.
    pub color_bar: Option<ColorBar>,
}

/// The legend for what `layers` show of `pipeline`'s recording (`simulated`: a replay is shown).
pub fn legend_for(pipeline: &Pipeline, layers: &LayerSet, simulated: bool) -> Legend {
    let recording = pipeline.recording();
    let mut legend = Legend::default();
    if layers.shows(LayerKind::Scan) {
        if pipeline.has_intensities() {
            legend.color_bar = Some(ColorBar {
                label: "intensity (0-255)".into(),
                min: 0.0,
                max: 255.0,
                stops: (0..=16)
                    .map(|k| intensity_color(k as f32 * 255.0 / 16.0))
                    .collect(),
            });
        } else {
            legend.entries.push(LegendEntry {
                color: Color::SCAN_PLAIN,
                label: "scan return (no intensities)".into(),
            });
        }
    }
    if layers.shows(LayerKind::RecordedScan) && !recording.laser_calibration.is_none() {
        legend.entries.push(LegendEntry {
            color: Color::SCAN_RECORDED,
            label: "scan as the file holds it (before the laser calibration)".into(),
        });
    }
    // As the maps panel asks (a reading is placed only by its sonar's mount).
    if layers.shows(LayerKind::Sonar) && !recording.sonar_mounts.is_empty() {
        for (verdict, label) in [
            (Some(SonarVerdict::Echo), "sonar: echo from a tracked line"),
            (
                Some(SonarVerdict::Through),
                "sonar: answered from beyond one",
            ),
            (None, "sonar reading"),
        ] {
            legend.entries.push(LegendEntry {
                color: super::sonar_color(verdict),
                label: label.into(),
            });
        }
        legend.entries.push(LegendEntry {
            color: Color::SONAR_SILENT,
            label: "sonar: no echo within its max range (outline)".into(),
        });
    }
    let zhu = [
        (
            LayerKind::ZhuBeams,
            Color::ZHU_BEAM,
            "Zhu: beam above the intensity threshold",
        ),
        (
            LayerKind::ZhuLines,
            Color::ZHU_LINE,
            "Zhu: candidate mirror line",
        ),
        (LayerKind::ZhuPairs, Color::ZHU_PAIR, "Zhu: symmetric pair"),
        (
            LayerKind::ZhuIntersections,
            Color::ZHU_IN_CLUSTER,
            "Zhu: reflection point in the cluster",
        ),
        (
            LayerKind::ZhuIntersections,
            Color::ZHU_OUT_OF_CLUSTER,
            "Zhu: reflection point outside",
        ),
        (
            LayerKind::ZhuSegments,
            Color::ZHU_SEGMENT,
            "Zhu: mirror segment of this frame",
        ),
    ];
    if pipeline.has_intensities() {
        for (kind, color, label) in zhu {
            if layers.shows(kind) {
                legend.entries.push(LegendEntry {
                    color,
                    label: label.into(),
                });
            }
        }
    }
    if layers.shows(LayerKind::YwGaps) || layers.shows(LayerKind::YwRestored) {
        legend.entries.push(LegendEntry {
            color: Color::YW_VERIFIED,
            label: "Yang & Wang: gap verified as mirror".into(),
        });
        legend.entries.push(LegendEntry {
            color: Color::YW_REJECTED,
            label: "Yang & Wang: gap rejected".into(),
        });
    }
    if layers.shows(LayerKind::Observations)
        && pipeline.params().detector != crate::pipeline::DetectorKind::Zhu
    {
        for (fate, label) in [
            (Some(Fate::Joined(0)), "observation: updated a track"),
            (Some(Fate::Started(0)), "observation: started a track"),
            (
                Some(Fate::SeenThrough(0)),
                "observation: behind a mirror, left out",
            ),
            (None, "observation: fate unknown (rerunning)"),
        ] {
            legend.entries.push(LegendEntry {
                color: super::fate_color(fate),
                label: label.into(),
            });
        }
    }
    if layers.shows(LayerKind::SurfaceVotes) {
        for (vote, label) in [
            (
                SurfaceVote::Reflected,
                "fused: beam reflected onto a real surface",
            ),
            (
                SurfaceVote::Passed,
                "fused: beam passed through to a surface",
            ),
            (
                SurfaceVote::Opaque,
                "fused: beam returned at a slant (opaque)",
            ),
            (SurfaceVote::Lost, "fused: beam lost at a slant"),
        ] {
            legend.entries.push(LegendEntry {
                color: super::vote_color(vote),
                label: label.into(),
            });
        }
        legend.entries.push(LegendEntry {
            color: Color::VOTE_NONE,
            label: "fused: line this frame cast no vote on".into(),
        });
    }
    if layers.shows(LayerKind::CornerBounces) {
        for (color, label) in [
            (
                super::bounce_color(true),
                "corner: bounce onto a real surface",
            ),
            (super::bounce_color(false), "corner: bounce onto nothing"),
            (Color::CORNER, "corner: where the two mirrors meet"),
        ] {
            legend.entries.push(LegendEntry {
                color,
                label: label.into(),
            });
        }
    }
    if layers.shows(LayerKind::Tracks) {
        for (confirmed, label) in [
            (true, "track as it stood: confirmed"),
            (false, "track as it stood: tentative"),
        ] {
            legend.entries.push(LegendEntry {
                color: super::track_color(confirmed),
                label: label.into(),
            });
        }
    }
    if layers.shows(LayerKind::EndOfRun) {
        for (step, label) in [
            (EndOfRunStep::SightlineCut, "end: cut off, seen through"),
            (
                EndOfRunStep::CutWhereMirrorsCross,
                "end: cut off, a mirror crosses",
            ),
            (
                EndOfRunStep::HiddenDropped,
                "end: dropped, a phantom's line",
            ),
            (
                EndOfRunStep::JoinedAtVertex,
                "end: moved to a shared vertex",
            ),
        ] {
            legend.entries.push(LegendEntry {
                color: super::edit_color(step),
                label: label.into(),
            });
        }
    }
    if layers.shows(LayerKind::MirrorMap) {
        legend.entries.push(LegendEntry {
            color: Color::MIRROR_MAP,
            label: "confirmed mirror (mirror map), 2-sigma band".into(),
        });
        legend.entries.push(LegendEntry {
            color: Color::WINDOW_MAP,
            label: "confirmed window (fused detector)".into(),
        });
    }
    if simulated && layers.shows(LayerKind::ModelGap) {
        for (kind, label) in [
            (
                crate::gap::Disagreement::OnlyMeasured,
                "model gap: measured, not expected",
            ),
            (
                crate::gap::Disagreement::OnlyModel,
                "model gap: expected, not measured",
            ),
            (
                crate::gap::Disagreement::RangeOff,
                "model gap: range over 3 sigma off",
            ),
        ] {
            legend.entries.push(LegendEntry {
                color: super::model_gap_layer::color(kind),
                label: label.into(),
            });
        }
    }
    if simulated && layers.shows(LayerKind::Simulated) {
        legend.entries.push(LegendEntry {
            color: Color::SIMULATED,
            label: "simulated scan (replay)".into(),
        });
    }
    let has_mirror = recording
        .world
        .as_ref()
        .is_some_and(|w| w.segments.iter().any(|s| s.material == Material::Mirror));
    if layers.shows(LayerKind::TrueMirrors) && has_mirror {
        legend.entries.push(LegendEntry {
            color: Color::TRUE_MIRROR,
            label: "true mirror (from the world)".into(),
        });
    }
    if layers.shows(LayerKind::Trajectory) && recording.frames_with_pose() > 0 {
        legend.entries.push(LegendEntry {
            color: Color::TRAJECTORY,
            label: "trajectory".into(),
        });
    }
    if let (true, Some(world)) = (layers.shows(LayerKind::World), &recording.world) {
        for m in Material::ALL {
            if world.segments.iter().any(|s| s.material == m) {
                legend.entries.push(LegendEntry {
                    color: material_color(m),
                    label: m.name().into(),
                });
            }
        }
    }
    legend
}
