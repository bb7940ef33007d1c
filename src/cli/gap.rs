//! `mirrorscope gap`: the model-gap workflow (../shared/spec/cli.md).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use crate::gap::{GapOptions, GapOutcome, GapReport, detection_calibration, params_lines, run_gap};
use crate::io::{
    read_model_file, read_world_file, refuse_overwriting, write_atomic, write_json_file,
    write_model_file,
};
use crate::sim::SensorModel;

/// Arguments of `gap`.
#[derive(Debug, clap::Args)]
pub struct GapArgs {
    /// The measured recording (with poses).
    pub measured: PathBuf,
    /// The world the recording was made in (TOML).
    #[arg(long, value_name = "WORLD.toml")]
    pub world: PathBuf,
    /// The sensor model to start from; the spec's default model when omitted.
    #[arg(long, value_name = "M.toml")]
    pub model: Option<PathBuf>,
    /// Where to write the model with the effects found (the model given when none is).
    #[arg(long, value_name = "M2.toml")]
    pub out_model: PathBuf,
    /// Where to write the report (JSON).
    #[arg(long, value_name = "G.json")]
    pub report: PathBuf,
    /// A directory for PNG plots: each effect's feature before and after, the gap per iteration.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
    /// Seed of the model's own draws (its expected surprise).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Use at most this many frames, evenly spread (0: all).
    #[arg(long, default_value_t = 0)]
    pub max_frames: usize,
    /// A candidate's held-out gain must reach this many standard errors.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub min_z: f64,
    #[command(flatten)]
    pub topics: super::TopicArgs,
}

/// Runs `gap`.
pub fn run(args: GapArgs) -> anyhow::Result<()> {
    let mut inputs: Vec<&Path> = vec![&args.measured, &args.world];
    inputs.extend(args.model.as_deref());
    refuse_overwriting(&inputs, &[&args.out_model, &args.report])?;
    let rec = super::load_to_show(&args.measured, &args.topics.choice())?;
    if rec.frames_with_pose() == 0 {
        bail!(
            "{}: no frame has a pose: the workflow replays the measured poses",
            args.measured.display()
        );
    }
    let world = read_world_file(&args.world)?;
    let model = match &args.model {
        Some(p) => read_model_file(p)?,
        None => SensorModel::default(),
    };
    let opts = GapOptions {
        seed: args.seed,
        max_frames: args.max_frames,
        min_z: args.min_z,
        ..GapOptions::default()
    };
    let bar = super::progress::bar("fitting the catalog's effects");
    let out = run_gap(&rec, &world, &model, &opts, &|f| {
        bar.set_position((f * 1000.0) as u64)
    })
    .with_context(|| args.measured.display().to_string())?;
    bar.finish_and_clear();
    write_model_file(&out.model, &args.out_model)?;
    write_json_file(&out.report, &args.report)?;
    if let Some(dir) = &args.plots {
        write_plots(&out, dir)?;
    }
    out!("{}", summary(&out.report));
    if let Some(c) = detection_calibration(&out.model) {
        outln!(
            "the laser is {}: to detect with that calibration, give `mirrorscope run --params` (or the GUI's Laser section) this section:\n{}",
            c.describe(),
            params_lines(&c).trim_end()
        );
    }
    let world = args.world.display().to_string();
    if let Some(w) = out
        .report
        .world_fit
        .warning(&world, &args.measured.display().to_string())
    {
        errln!("warning: {w}");
    }
    errln!(
        "wrote {} and {}{}",
        args.out_model.display(),
        args.report.display(),
        args.plots
            .as_ref()
            .map_or(String::new(), |d| format!(", plots in {}", d.display()))
    );
    Ok(())
}

/// The text printed: the verdict, each iteration, the calibrations.
pub fn summary(r: &GapReport) -> String {
    let mut s = format!(
        "gap (excess surprise, nats per beam, on {} held-out frames; {} fitted on): {:.4} -> {:.4}\n",
        r.heldout_frames, r.train_frames, r.gap_initial, r.gap_final
    );
    for (k, it) in r.iterations.iter().enumerate() {
        s += &format!(
            "{}. {} {}: gap {:.4} -> {:.4}\n   where: {}\n",
            k + 1,
            it.effect,
            it.params,
            it.gap_before,
            it.gap_after,
            it.where_
        );
    }
    for c in &r.calibrated {
        s += &format!(
            "calibrated {}: {} -> {} (gap {:.4} -> {:.4})\n",
            c.effect, c.params_before, c.params, c.gap_before, c.gap_after
        );
    }
    if let Some(best) = r.last_candidates.first() {
        s += &format!(
            "nothing else significant (best: {} {} at {:.1} standard errors, {:.5} nats per beam)\n",
            best.effect, best.params, best.z, best.heldout_gain_per_beam
        );
    }
    let fit = &r.world_fit;
    s += &format!(
        "beams the final model disagrees with: {:.1}% of {} held out ({} returns it does not expect, {} missing returns, {} ranges off)\n",
        100.0 * fit.disagreeing_share,
        fit.beams,
        fit.only_measured,
        fit.only_model,
        fit.range_off
    );
    s += &format!("verdict: {}", r.verdict);
    if !r.found.is_empty() {
        s += &format!(" ({})", r.found.join(", "));
    }
    s += &format!(" in {:.1} s\n", r.seconds);
    s
}

/// The plots as PNGs in `dir`: `NN_EFFECT_K.png` per curve,
/// `gap_per_iteration.png`, `gap_per_frame.png`.
fn write_plots(out: &GapOutcome, dir: &Path) -> anyhow::Result<()> {
    let r = &out.report;
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create", dir.display()))?;
    let size = [900, 560];
    let save = |image: image::RgbaImage, name: String| -> anyhow::Result<()> {
        let mut png = Vec::new();
        image
            .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
            .context("encoding a plot")?;
        write_atomic(&dir.join(name), &png)?;
        Ok(())
    };
    for (k, it) in r.iterations.iter().enumerate() {
        for (j, c) in it.curves.iter().enumerate() {
            let image = crate::snapshot::render_ui(size, |ui| {
                crate::app::gap_plots::curve_plot(ui, "curve", c)
            })
            .map_err(|e| anyhow::anyhow!("rendering a plot: {e}"))?;
            save(image, format!("{:02}_{}_{j}.png", k + 1, it.effect))?;
        }
    }
    let image = crate::snapshot::render_ui(size, |ui| {
        crate::app::gap_plots::gap_per_iteration_plot(ui, "gap", r)
    })
    .map_err(|e| anyhow::anyhow!("rendering a plot: {e}"))?;
    save(image, "gap_per_iteration.png".into())?;
    let image = crate::snapshot::render_ui(size, |ui| {
        crate::app::gap_plots::gap_per_frame_plot(ui, "gap", &out.per_frame);
    })
    .map_err(|e| anyhow::anyhow!("rendering a plot: {e}"))?;
    save(image, "gap_per_frame.png".into())
}
