//! `mirrorscope explain FILE --frame N`: why each detector found, or did not
//! find, a mirror on one frame, in the words of the viewer's side panel
//! (Zhu et al.'s detection points, Yang & Wang's gaps and every jump out
//! over d with what became of it; with `--run`, what the whole-recording
//! run did at that frame): for a bug report, a CI log, or a terminal
//! without a display.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::bail;
use serde::Serialize;

use super::{TopicArgs, load_to_show};
use crate::detect::yang_wang::JumpOutFate;
use crate::io::read_params_file;
use crate::pipeline::{
    FrameData, Params, Pipeline, fate_words, run_mirrors, run_report, run_story, yang_wang_story,
    zhu_story,
};

/// Arguments of `explain`.
#[derive(Debug, clap::Args)]
pub struct ExplainArgs {
    /// The recording (MCAP, or CARMEN .log/.log.gz).
    pub file: PathBuf,
    /// The frame to explain (0-based).
    #[arg(long, value_name = "N")]
    pub frame: usize,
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
    let params = match &args.params {
        Some(p) => read_params_file(p)?,
        None => Params::default(),
    };
    let frames = rec.len();
    if args.frame >= frames {
        bail!(
            "{}: no frame {} (the recording has {frames} frames: 0 to {})",
            args.file.display(),
            args.frame,
            frames.saturating_sub(1)
        );
    }
    let pipeline = Pipeline::with_params(rec.clone(), params.clone());
    let story = if args.run {
        let run = run_mirrors(&rec, &params);
        pipeline.set_map_field(run.map_field.clone());
        let report = run_report(&rec.file_name(), &rec, &run, &params);
        Some(run_story(
            &run,
            &report,
            params.map.min_observations,
            args.frame,
        ))
    } else {
        None
    };
    let Some(data) = pipeline.frame(args.frame) else {
        bail!(
            "{}: frame {} could not be read",
            args.file.display(),
            args.frame
        );
    };
    let explained = explanation(&args, &data, &pipeline, frames, story);
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&explained)?);
    } else {
        out!("{}", text(&explained));
    }
    Ok(())
}

/// What `data` (frame of `pipeline`) says, with the run's `story`.
fn explanation(
    args: &ExplainArgs,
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
        frame: args.frame,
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
