//! `mirrorscope sim`: simulate a run through a world, or replay a recording.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

use crate::io::{
    read_model_file, read_trajectory_file, read_world_file, refuse_overwriting, replay_to_store,
    sim_run_to_store, write_mcap,
};
use crate::sim::{SensorModel, Trajectory, agreement, replay, simulate_run};

/// Arguments of `sim`.
#[derive(Debug, clap::Args)]
pub struct SimArgs {
    /// The world (TOML).
    pub world: PathBuf,
    /// Where to write the recording (written to a temporary file, then renamed).
    #[arg(long, value_name = "OUT.mcap")]
    pub out: PathBuf,
    /// Sensor model (TOML); the default model of the spec when omitted.
    #[arg(long, value_name = "M.toml")]
    pub model: Option<PathBuf>,
    /// Random seed (the same seed gives the same recording).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Trajectory (TOML); default: `NAME.trajectory.toml` beside `NAME.world.toml`,
    /// or `assets/trajectories/NAME.toml`.
    #[arg(long, value_name = "T.toml", conflicts_with = "replay")]
    pub trajectory: Option<PathBuf>,
    /// Simulate the scans of this recording at its poses, beam geometry and stamps instead.
    #[arg(long, value_name = "REC.mcap")]
    pub replay: Option<PathBuf>,
    /// With --replay: which of the recording's topics to read (the scans replayed, the poses replayed at).
    #[command(flatten)]
    pub topics: super::TopicArgs,
}

/// The trajectory that goes with a world file when none is named.
pub fn default_trajectory(world: &Path) -> Option<PathBuf> {
    let name = world.file_name()?.to_string_lossy().to_string();
    let stem = name
        .strip_suffix(".world.toml")
        .or_else(|| name.strip_suffix(".toml"))?;
    let beside = world.with_file_name(format!("{stem}.trajectory.toml"));
    if beside.exists() {
        return Some(beside);
    }
    crate::io::scene_trajectory(stem)
}

/// Runs `sim`.
pub fn run(args: SimArgs) -> anyhow::Result<()> {
    let trajectory = args
        .trajectory
        .clone()
        .or_else(|| default_trajectory(&args.world));
    let mut inputs: Vec<&Path> = vec![&args.world];
    inputs.extend(args.model.as_deref());
    inputs.extend(trajectory.as_deref());
    inputs.extend(args.replay.as_deref());
    refuse_overwriting(&inputs, &[&args.out])?;
    let world = read_world_file(&args.world)?;
    let model = match &args.model {
        Some(p) => read_model_file(p)?,
        None => SensorModel::default(),
    };
    if let Some(rec_path) = &args.replay {
        let rec = super::load(rec_path, &args.topics.choice())?;
        if rec.frames_with_pose() == 0 {
            bail!(
                "{}: no frame has a pose: nothing to replay from",
                rec_path.display()
            );
        }
        let sims = replay(&rec, &world, &model, args.seed);
        let a = agreement(
            sims.iter()
                .zip(&rec.frames)
                .filter_map(|(s, f)| s.as_ref().map(|s| (&s.scan, &f.scan))),
        );
        let (store, summary) = replay_to_store(&rec, &sims, &world);
        write_mcap(&store, &args.out)?;
        errln!(
            "wrote {}: {} scans simulated at the recording's poses, {} without a pose dropped",
            args.out.display(),
            summary.replaced,
            summary.dropped
        );
        let ranges = if a.both_return == 0 {
            "no beam returned on both sides".to_string()
        } else {
            format!(
                "median |range difference| {:.4} m, {:.1}% of both-return beams within 5 cm",
                a.median_abs_range_m,
                100.0 * a.within_5cm
            )
        };
        errln!(
            "agreement with the measured scans: {ranges}, {:.2}% of beams return on one side only",
            100.0 * a.mismatch_rate()
        );
        let (world, recording) = (args.world.display(), rec_path.display());
        if let Some(w) = a.warning(&world.to_string(), &recording.to_string()) {
            errln!("warning: {w}");
        }
        return Ok(());
    }
    let trajectory_path = match &args.trajectory {
        Some(p) => p.clone(),
        None => default_trajectory(&args.world).with_context(|| {
            format!(
                "{}: no trajectory beside the world and none in assets/trajectories: give --trajectory T.toml",
                args.world.display()
            )
        })?,
    };
    let trajectory: Trajectory = read_trajectory_file(&trajectory_path)?;
    let run = simulate_run(&world, &model, &trajectory, args.seed);
    write_mcap(&sim_run_to_store(&run), &args.out)?;
    let secs = run
        .frames
        .last()
        .map_or(0.0, |f| (f.stamp_ns - run.frames[0].stamp_ns) as f64 * 1e-9);
    errln!(
        "wrote {}: {} scans over {:.1} s along {}",
        args.out.display(),
        run.frames.len(),
        secs,
        trajectory_path.display()
    );
    if let Some(w) = run.cut_warning() {
        errln!("warning: {w}");
    }
    Ok(())
}
