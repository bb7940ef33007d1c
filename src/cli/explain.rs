//! `mirrorscope explain FILE --frame N`: why each detector found, or did not
//! find, a mirror on one frame, in the words of the viewer's side panel
//! (Zhu et al.'s detection points, Yang & Wang's gaps and every jump out
//! over d with what became of it; with `--run`, what the whole-recording
//! run did at that frame). `--track N`: one tracked line's life over the
//! run, as the viewer's mirror history lists it (why it was lost, or not
//! reported). `--frames A..B`: a line per frame of what each detector made
//! of it, and the sum. For a bug report, a CI log, or a terminal without a
//! display.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, bail};
use serde::Serialize;

use super::explain_frames::{explain_frames, frames_text};
use super::frame_range::parse_frames;
use super::{TopicArgs, load_to_show};
use crate::detect::yang_wang::JumpOutFate;
use crate::io::read_params_file;
use crate::pipeline::{
    AtItsPlace, FrameData, LifeKind, LifeLine, MirrorRun, Params, Pipeline, RunReport,
    at_its_place, fate_words, run_mirrors, run_report, run_story, track_fate, track_story,
    tracks_at, yang_wang_story, zhu_story,
};

/// Arguments of `explain`.
#[derive(Debug, clap::Args)]
pub struct ExplainArgs {
    /// The recording (MCAP, or CARMEN .log/.log.gz).
    pub file: PathBuf,
    /// The frame to explain (0-based).
    #[arg(long, value_name = "N", required_unless_present_any = ["track", "frames"])]
    pub frame: Option<usize>,
    /// A run of frames, `A..B` (B excluded) or `A..=B`: a line per frame of
    /// what each detector made of it, and the sum.
    #[arg(long, value_name = "A..B", conflicts_with_all = ["frame", "track"])]
    pub frames: Option<String>,
    /// The tracked line whose life over the run to tell (its id in `run
    /// --tracks`, the report and the GUI's tracks table); runs the whole
    /// recording.
    #[arg(long, value_name = "ID")]
    pub track: Option<usize>,
    /// The detector (default: the parameter file's `detector`, else `fused`),
    /// as `run --detector`: a track id is the one that run's `--tracks` gives.
    #[arg(long, value_enum)]
    pub detector: Option<super::run::Detector>,
    /// Parameters (TOML, as `run --params` and the GUI's Save write them).
    #[arg(long, value_name = "P.toml")]
    pub params: Option<PathBuf>,
    /// Run the whole recording first: Yang & Wang's gaps are then checked
    /// against the map built before the frame too, as the viewer checks them,
    /// and the run's story at the frame is told.
    #[arg(long)]
    pub run: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub topics: TopicArgs,
}

/// What `explain` says, as `--json` writes it.
#[derive(Debug, Serialize)]
pub struct Explanation {
    /// The recording, as given.
    pub file: String,
    /// The frame explained.
    pub frame: usize,
    /// The recording's frames.
    pub frames: usize,
    /// The detector the parameters choose (what `--run` runs).
    pub detector: String,
    /// Zhu et al.'s detection points, a line each (or why there are none).
    pub zhu: Vec<String>,
    /// What Yang & Wang's likelihood was checked against.
    pub yang_wang_checked_against: String,
    /// Yang & Wang's gaps, then the jump outs that opened none, a line each.
    pub yang_wang: Vec<String>,
    /// Every jump out over d, in beam order, with what became of it.
    pub jump_outs: Vec<JumpOutWords>,
    /// With `--run`: what the whole-recording run did at this frame.
    pub run: Option<Vec<String>>,
    /// With `--track`: the line's life.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub track: Option<TrackWords>,
}

/// What `explain --track` alone writes with `--json`.
#[derive(Debug, Serialize)]
pub struct TrackExplanation {
    /// The recording, as given.
    pub file: String,
    /// The recording's frames.
    pub frames: usize,
    /// The detector the run used.
    pub detector: String,
    /// The line's life.
    pub track: TrackWords,
}

/// A tracked line's life over the run.
#[derive(Debug, Serialize)]
pub struct TrackWords {
    /// Its id.
    pub id: usize,
    /// What it was at the end, as the side panel names it.
    pub fate: String,
    /// Its life, a line each, in frame order.
    pub life: Vec<LifeWords>,
}

/// One line of a tracked line's life.
#[derive(Debug, Serialize)]
pub struct LifeWords {
    /// The first frame it tells of.
    pub from: usize,
    /// The last.
    pub to: usize,
    /// `started`, `observed`, `unseen`, `event` or `end`.
    pub kind: &'static str,
    /// The words.
    pub words: String,
    /// For an `unseen` stretch: what the detectors found where the line
    /// lay (as it stood before the stretch) on those frames.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub where_it_lies: Option<AtItsPlace>,
    /// The same in words.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub where_it_lies_words: Option<String>,
}

/// One jump out over d.
#[derive(Debug, Serialize)]
pub struct JumpOutWords {
    /// The beam that jumps out.
    pub beam: usize,
    /// `gap`, `edges_off_the_line` or `no_gap`.
    pub fate: &'static str,
    /// What became of it, in words.
    pub why: String,
}

/// Runs `explain`.
pub fn run(args: ExplainArgs) -> anyhow::Result<()> {
    let rec = Arc::new(load_to_show(&args.file, &args.topics.choice())?);
    let mut params = match &args.params {
        Some(p) => read_params_file(p)?,
        None => Params::default(),
    };
    if let Some(d) = args.detector {
        params.detector = d.into();
    }
    let frames = rec.len();
    if let Some(frame) = args.frame.filter(|&f| f >= frames) {
        bail!(
            "{}: no frame {frame} (the recording has {frames} frames: 0 to {})",
            args.file.display(),
            frames.saturating_sub(1)
        );
    }
    let pipeline = Pipeline::with_params(rec.clone(), params.clone());
    if let Some(range) = &args.frames {
        let range =
            parse_frames(range, frames).with_context(|| format!("{}", args.file.display()))?;
        let run = args.run.then(|| run_mirrors(&rec, &params));
        if let Some(r) = &run {
            pipeline.set_map_field(r.map_field.clone());
        }
        let explained = explain_frames(
            args.file.display().to_string(),
            params.detector.name().to_string(),
            &pipeline,
            run.as_ref(),
            range,
        );
        if args.json {
            outln!("{}", serde_json::to_string_pretty(&explained)?);
        } else {
            let l = params.yang_wang.min_likelihood;
            out!("{}", frames_text(&explained, run.is_some(), l));
        }
        return Ok(());
    }
    let ran = (args.run || args.track.is_some()).then(|| {
        let run = run_mirrors(&rec, &params);
        let report = run_report(&rec.file_name(), &rec, &run, &params);
        (run, report)
    });
    let track = match (args.track, &ran) {
        (Some(id), Some((run, report))) => {
            let Some(life) = track_story(run, report, &params, id) else {
                let ids = run.tracked_ids();
                let tracked = match ids.as_slice() {
                    [] => "none".to_string(),
                    [a] => format!("1 line, #{a}"),
                    [a, .., b] => format!("{} lines, #{a} to #{b}", ids.len()),
                };
                bail!(
                    "{}: the {} run tracked no line #{id} (it tracked {tracked})",
                    args.file.display(),
                    params.detector.name(),
                );
            };
            // Gaps checked as the run checked them, against the map so far.
            pipeline.set_map_field(run.map_field.clone());
            Some(track_words(run, report, &pipeline, id, life))
        }
        _ => None,
    };
    let Some(frame) = args.frame else {
        let Some(track) = track else {
            bail!("{}: give --frame N or --track ID", args.file.display());
        };
        let explained = TrackExplanation {
            file: args.file.display().to_string(),
            frames,
            detector: params.detector.name().to_string(),
            track,
        };
        if args.json {
            outln!("{}", serde_json::to_string_pretty(&explained)?);
        } else {
            out!("{}", track_text(&explained.file, &explained.track));
        }
        return Ok(());
    };
    let story = ran.as_ref().filter(|_| args.run).map(|(run, report)| {
        pipeline.set_map_field(run.map_field.clone());
        run_story(run, report, params.map.min_observations, frame)
    });
    let Some(data) = pipeline.frame(frame) else {
        bail!("{}: frame {frame} could not be read", args.file.display());
    };
    let mut explained = explanation(&args, frame, &data, &pipeline, frames, story);
    explained.track = track;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&explained)?);
    } else {
        out!("{}", text(&explained));
        if let Some(t) = &explained.track {
            out!("{}", track_text(&explained.file, t));
        }
    }
    Ok(())
}

/// Line `id`'s `life` of `run` (whose report is `report`, made with
/// `pipeline`'s parameters) for the output, each unseen stretch with what
/// the detectors found where the line lay.
fn track_words(
    run: &MirrorRun,
    report: &RunReport,
    pipeline: &Pipeline,
    id: usize,
    life: Vec<LifeLine>,
) -> TrackWords {
    let params = pipeline.params();
    let at_place = |line: &LifeLine| {
        let (from, to) = line.frames;
        // Where it lay as it stood before the stretch.
        let before = tracks_at(run, from.saturating_sub(1));
        let ends = before.iter().find(|s| s.track == id)?.ends;
        Some(at_its_place(pipeline, ends, from, to))
    };
    TrackWords {
        id,
        fate: track_fate(run, report, params.map.min_observations, id),
        life: life
            .into_iter()
            .map(|l| {
                let place = (l.kind == LifeKind::Unseen).then(|| at_place(&l)).flatten();
                LifeWords {
                    from: l.frames.0,
                    to: l.frames.1,
                    kind: match l.kind {
                        LifeKind::Started => "started",
                        LifeKind::Observed => "observed",
                        LifeKind::Unseen => "unseen",
                        LifeKind::Event => "event",
                        LifeKind::End => "end",
                    },
                    words: l.words,
                    where_it_lies: place,
                    where_it_lies_words: place.map(|p| p.words(params.yang_wang.min_likelihood)),
                }
            })
            .collect(),
    }
}

/// A line's life as text, with where to look next: the first stretch of
/// frames that did not observe it.
fn track_text(file: &str, t: &TrackWords) -> String {
    let mut s = format!("{file}: {}\n", t.fate);
    for l in &t.life {
        let frames = if l.from == l.to {
            format!("frame {}", l.from)
        } else {
            format!("frames {}-{}", l.from, l.to)
        };
        s.push_str(&format!("  {frames}: {}\n", l.words));
        if let Some(w) = &l.where_it_lies_words {
            s.push_str(&format!("    {w}\n"));
        }
    }
    if let Some(first) = t.life.iter().find(|l| l.kind == "unseen") {
        s.push_str(&format!(
            "What the detectors made of the frames that did not observe it: \
             mirrorscope explain {file} --frames {}..={} --run\n",
            first.from, first.to
        ));
    }
    s
}

/// What `data` (frame `frame` of `pipeline`) says, with the run's `story`.
fn explanation(
    args: &ExplainArgs,
    frame: usize,
    data: &FrameData,
    pipeline: &Pipeline,
    frames: usize,
    story: Option<Vec<String>>,
) -> Explanation {
    let params = pipeline.params();
    let yw = &params.yang_wang;
    let threshold = params.zhu.intensity_threshold;
    let jump_outs = data
        .jump_outs
        .iter()
        .map(|o| JumpOutWords {
            beam: o.beam,
            fate: match o.fate {
                JumpOutFate::Gap { .. } => "gap",
                JumpOutFate::EdgesOffTheLine { .. } => "edges_off_the_line",
                JumpOutFate::NoGap(_) => "no_gap",
            },
            why: fate_words(data, o, yw),
        })
        .collect();
    Explanation {
        file: args.file.display().to_string(),
        frame,
        frames,
        detector: params.detector.name().to_string(),
        zhu: zhu_story(data, threshold, pipeline.has_intensities()),
        yang_wang_checked_against: if data.asked_map {
            "this scan and the map built before this frame"
        } else if args.run {
            "this scan alone: the frame has no pose, or the map is off"
        } else {
            "this scan alone; --run checks them against the map built before this frame too"
        }
        .to_string(),
        yang_wang: yang_wang_story(data, yw),
        jump_outs,
        run: story,
        track: None,
    }
}

/// The explanation as text: a heading per detector, a line each (the jump
/// outs that opened a gap are its gaps' lines; those that opened none are
/// listed after them).
fn text(e: &Explanation) -> String {
    let mut s = format!(
        "{}, frame {} of {} (0 to {}), detector {}\n",
        e.file,
        e.frame,
        e.frames,
        e.frames.saturating_sub(1),
        e.detector
    );
    let mut section = |title: String, lines: &[String]| {
        s.push_str(&format!("{title}\n"));
        for l in lines {
            s.push_str(&format!("  {l}\n"));
        }
    };
    section("Zhu et al. detection points:".into(), &e.zhu);
    section(
        format!(
            "Yang & Wang gaps, checked against {}:",
            e.yang_wang_checked_against
        ),
        &e.yang_wang,
    );
    if let Some(run) = &e.run {
        section("The whole-recording run at this frame:".into(), run);
    }
    s
}
