//! The command line (../shared/spec/cli.md). The only module that prints.

/// `println!` to stdout that does not panic when nobody reads it any more
/// (`mirrorscope run ... | head -1`): the command goes on and writes its
/// files; only what it would have printed is lost.
macro_rules! outln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

/// `print!` as `outln!` does `println!`.
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = write!(std::io::stdout(), $($arg)*);
    }};
}

/// `eprintln!` that does not panic when stderr is a pipe nobody reads any
/// more (`mirrorscope sim ... 2>&1 | head -1`): warnings and "wrote" lines
/// are lost, the command still finishes, writes its files and exits as it
/// would.
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

mod explain;
mod explain_frames;
mod frame_range;
mod gap;
mod info;
mod progress;
mod run;
mod run_many;
mod sim;
mod snapshot;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::{Parser, Subcommand};

use crate::io::{FileKind, TopicChoice, read_recording, refuse_overwriting, write_mcap};

/// See and fix what mirrors and windows do to a 2D LiDAR.
///
/// Without a command, opens the GUI on the bundled default recording.
#[derive(Debug, Parser)]
#[command(name = "mirrorscope", version, about, long_about = None)]
pub struct Cli {
    /// What to do (default: open the GUI on the bundled recording).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Topic choices shared by the commands that read recordings.
#[derive(Debug, Clone, clap::Args, Default)]
pub struct TopicArgs {
    /// Scan topic (default `/scan`, else the first sensor_msgs/msg/LaserScan channel).
    #[arg(long, value_name = "TOPIC")]
    pub scan_topic: Option<String>,
    /// Pose topic (default: /ground_truth/odom, /pose, /odom, the first present).
    #[arg(long, value_name = "TOPIC")]
    pub pose_topic: Option<String>,
}

impl TopicArgs {
    /// The choice the reading functions take.
    pub(crate) fn choice(&self) -> TopicChoice {
        TopicChoice {
            scan: self.scan_topic.clone(),
            pose: self.pose_topic.clone(),
        }
    }
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Open the GUI on FILE (MCAP, or CARMEN .log/.log.gz); the bundled recording without FILE.
    View {
        /// The recording.
        file: Option<PathBuf>,
        /// Without FILE: reopen the last file of the session (the bundled recording when there is none).
        #[arg(long, conflicts_with = "file")]
        last: bool,
        #[command(flatten)]
        topics: TopicArgs,
    },
    /// Topics, message counts, duration, frames with a pose, beams per scan, intensities.
    Info {
        /// The recording (MCAP, or CARMEN .log/.log.gz).
        file: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        topics: TopicArgs,
    },
    /// Convert a CARMEN log (.log or .log.gz) to an MCAP recording.
    Import {
        /// The CARMEN log.
        file: PathBuf,
        /// Where to write the recording (written to a temporary file, then renamed).
        #[arg(long, value_name = "OUT.mcap")]
        out: PathBuf,
    },
    /// Simulate a recording in a world, or replay a recording's poses through the sensor model.
    Sim(sim::SimArgs),
    /// Detect and track mirrors over a whole recording and write the report.
    Run(run::RunArgs),
    /// Render one frame of the GUI's main view headless to a PNG (and compare with a golden)
    Snapshot(snapshot::SnapshotArgs),
    /// The model-gap workflow: name the effects the sensor model lacks against a measured recording.
    Gap(gap::GapArgs),
    /// Why each detector found, or did not find, a mirror on one frame (the side panel's words).
    Explain(explain::ExplainArgs),
}

/// The bundled recording the GUI opens when none is given (Zhu et al.'s corridor).
pub const DEFAULT_RECORDING: &str = "recordings/zhu_corridor.mcap";

/// Where the bundled default recording is.
pub fn bundled_recording() -> PathBuf {
    let built_in = Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_RECORDING);
    if built_in.exists() {
        return built_in;
    }
    // A relocated binary: look next to it and in the working directory.
    let beside_exe = std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(|d| d.join(DEFAULT_RECORDING)));
    beside_exe
        .filter(|p| p.exists())
        .unwrap_or_else(|| PathBuf::from(DEFAULT_RECORDING))
}

/// Runs the command line; errors are user errors (exit 1).
pub fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        None => view(None, TopicChoice::default()),
        Some(Command::View { file, last, topics }) => view(
            file.or_else(|| last.then(last_or_say).flatten()),
            topics.choice(),
        ),
        Some(Command::Info { file, json, topics }) => {
            let rec = load_to_show(&file, &topics.choice())?;
            if json {
                outln!("{}", serde_json::to_string_pretty(&info::summary(&rec))?);
            } else {
                out!("{}", info::text(&rec));
            }
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Run(args)) => {
            run::run(args)?;
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Snapshot(args)) => snapshot::run(args),
        Some(Command::Gap(args)) => {
            gap::run(args)?;
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Explain(args)) => {
            explain::run(args)?;
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Sim(args)) => {
            sim::run(args)?;
            Ok(ExitCode::SUCCESS)
        }
        Some(Command::Import { file, out }) => {
            if FileKind::of(&file) != FileKind::Carmen {
                bail!(
                    "{}: import takes a CARMEN log (.log or .log.gz)",
                    file.display()
                );
            }
            refuse_overwriting(&[&file], &[&out])?;
            let rec = load(&file, &TopicChoice::default())?;
            write_mcap(&rec.raw, &out)?;
            errln!(
                "wrote {}: {} scans, {} with a pose, {} messages",
                out.display(),
                rec.len(),
                rec.frames_with_pose(),
                rec.raw.messages.len()
            );
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// Reads `file` whole.
fn load(file: &Path, topics: &TopicChoice) -> anyhow::Result<crate::record::Recording> {
    load_as(file, topics, false)
}

/// Reads `file` for commands that show or replay it (not write it back):
/// paged when it is large (see [`crate::io::paged_from_bytes`]), else whole.
fn load_to_show(file: &Path, topics: &TopicChoice) -> anyhow::Result<crate::record::Recording> {
    load_as(file, topics, true)
}

fn load_as(
    file: &Path,
    topics: &TopicChoice,
    may_page: bool,
) -> anyhow::Result<crate::record::Recording> {
    let bar = progress::bar(&format!("reading {}", file.display()));
    let progress = |f: f32| bar.set_position((f * 1000.0) as u64);
    let large =
        may_page && std::fs::metadata(file).is_ok_and(|m| m.len() >= crate::io::paged_from_bytes());
    let paged = if large {
        crate::io::open_paged(file, topics, &progress)?
    } else {
        None
    };
    let rec = match paged {
        Some(rec) => rec,
        None => read_recording(file, topics, &progress)?,
    };
    bar.finish_and_clear();
    for w in &rec.warnings {
        errln!("warning: {w}");
    }
    Ok(rec)
}

/// `view --last`'s file: the session's last file, or none (the bundled
/// recording opens) with a line saying why, since the user asked for another.
fn last_or_say() -> Option<PathBuf> {
    last_file()
        .map_err(|why| errln!("mirrorscope: --last: {why}; opening the bundled recording"))
        .ok()
}

/// The session's last file, when it still exists; else why not.
fn last_file() -> Result<PathBuf, String> {
    let path = crate::app::session_path()
        .ok_or("no session file (none of $MIRRORSCOPE_SESSION, $XDG_CONFIG_HOME, $HOME is set)")?;
    let session = crate::app::read_session(&path)
        .map_err(|e| format!("the session cannot be read: {e}"))?
        .ok_or_else(|| format!("no session yet ({} does not exist)", path.display()))?;
    match session.last_file {
        None => Err(format!("{}: no file opened yet", path.display())),
        Some(p) if !p.exists() => Err(format!("the last file, {}, is gone", p.display())),
        Some(p) => Ok(p),
    }
}

fn view(file: Option<PathBuf>, topics: TopicChoice) -> anyhow::Result<ExitCode> {
    let path = file.unwrap_or_else(bundled_recording);
    crate::app::run_gui(path, topics).context("the GUI could not start (is there a display?)")?;
    Ok(ExitCode::SUCCESS)
}
