//! `mirrorscope run DIR|LIST --report SUMMARY.json [--jobs N]`: the same run
//! over many recordings, each independent (a plain map step), with one
//! summary report. A recording that cannot be read or run is listed with its
//! error; the others still run.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use rayon::prelude::*;
use serde::Serialize;

use crate::io::{refuse_overwriting, write_json_file};
use crate::pipeline::{Params, RunReport};

/// One recording's line of the summary.
#[derive(Debug, Serialize)]
pub struct SummaryEntry {
    /// The recording's path as listed.
    pub path: String,
    /// Its report, when it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub report: Option<RunReport>,
    /// Why it did not, when it did not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Its tracks file (`--tracks DIR`), when it ran and one was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tracks: Option<String>,
}

/// Where the run over many recordings writes recording `p`'s tracks file in
/// `dir`: its file name and `.tracks.json` (`lab.mcap.tracks.json`), so a
/// log and a recording of one stem stay apart.
pub fn tracks_path(dir: &Path, p: &Path) -> PathBuf {
    let name = p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    dir.join(format!("{name}.tracks.json"))
}

/// The summary report.
#[derive(Debug, Serialize)]
pub struct Summary {
    /// Recordings that ran.
    pub ok: usize,
    /// Recordings that failed.
    pub failed: usize,
    /// Confirmed mirrors over all of them.
    pub mirrors: usize,
    /// Confirmed windows over all of them.
    pub windows: usize,
    /// Frames over all of them.
    pub frames: usize,
    /// One entry per recording, in the order listed.
    pub recordings: Vec<SummaryEntry>,
}

/// Whether `file` names many recordings: a directory, or a list file (`.txt`, `.list`).
pub fn is_many(file: &Path) -> bool {
    file.is_dir()
        || file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("txt") || e.eq_ignore_ascii_case("list"))
}

/// Whether a directory entry looks like a recording: `.mcap`, `.log`, `.log.gz`.
fn is_recording_name(p: &Path) -> bool {
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    name.ends_with(".mcap") || name.ends_with(".log") || name.ends_with(".log.gz")
}

/// The recordings `file` names: a directory's MCAP files and CARMEN logs
/// (sorted, not recursive), or a list file's lines (blank lines and `#`
/// comments skipped; relative paths are relative to the list).
pub fn recordings_of(file: &Path) -> anyhow::Result<Vec<PathBuf>> {
    if file.is_dir() {
        let mut out: Vec<PathBuf> = std::fs::read_dir(file)
            .with_context(|| format!("{}: cannot list", file.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.is_file() && is_recording_name(p))
            .collect();
        out.sort();
        return Ok(out);
    }
    let text = std::fs::read_to_string(file)
        .with_context(|| format!("{}: cannot read", file.display()))?;
    let base = file.parent().unwrap_or(Path::new(""));
    Ok(text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| {
            let p = PathBuf::from(l);
            if p.is_absolute() { p } else { base.join(p) }
        })
        .collect())
}

/// One recording's run: its path, the parameters and where its tracks file
/// goes (when one is asked for); gives its report.
pub type RunOne<'a> =
    dyn Fn(&Path, &Params, Option<&Path>) -> anyhow::Result<RunReport> + Sync + 'a;

/// Runs every recording of `file` with `params` on `jobs` threads and writes
/// the summary; with `tracks_dir`, `run_one` also writes each recording's
/// tracks file where it is given ([`tracks_path`]).
pub fn run_many(
    file: &Path,
    params: &Params,
    jobs: usize,
    report_path: &Path,
    tracks_dir: Option<&Path>,
    run_one: &RunOne<'_>,
) -> anyhow::Result<Summary> {
    let files = recordings_of(file)?;
    if files.is_empty() {
        bail!(
            "{}: names no recordings (MCAP files or CARMEN logs)",
            file.display()
        );
    }
    let tracks: Vec<Option<PathBuf>> = files
        .iter()
        .map(|p| tracks_dir.map(|d| tracks_path(d, p)))
        .collect();
    // A list may name two recordings of one file name in two folders.
    for (i, t) in tracks.iter().enumerate() {
        if let Some(j) = t
            .as_ref()
            .and_then(|t| tracks[..i].iter().position(|u| u.as_ref() == Some(t)))
        {
            bail!(
                "{}: {} and {} would write one tracks file, {}: rename one, or run them apart",
                file.display(),
                files[j].display(),
                files[i].display(),
                t.as_ref()
                    .map_or(String::new(), |t| t.display().to_string())
            );
        }
    }
    // The summary and the tracks files over a recording, or over the list that names them.
    let mut inputs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    inputs.push(file);
    let mut outputs: Vec<&Path> = vec![report_path];
    outputs.extend(tracks.iter().flatten().map(PathBuf::as_path));
    refuse_overwriting(&inputs, &outputs)?;
    if let Some(dir) = tracks_dir {
        std::fs::create_dir_all(dir).with_context(|| {
            format!("{}: cannot create the directory (--tracks)", dir.display())
        })?;
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .context("starting the worker threads")?;
    let entries: Vec<SummaryEntry> = pool.install(|| {
        files
            .par_iter()
            .zip(&tracks)
            .map(|(p, t)| match run_one(p, params, t.as_deref()) {
                Ok(report) => SummaryEntry {
                    path: p.display().to_string(),
                    report: Some(report),
                    error: None,
                    tracks: t.as_ref().map(|t| t.display().to_string()),
                },
                Err(e) => SummaryEntry {
                    path: p.display().to_string(),
                    report: None,
                    error: Some(format!("{e:#}")),
                    tracks: None,
                },
            })
            .collect()
    });
    let ran = entries.iter().filter_map(|e| e.report.as_ref());
    let summary = Summary {
        ok: entries.iter().filter(|e| e.report.is_some()).count(),
        failed: entries.iter().filter(|e| e.error.is_some()).count(),
        mirrors: ran.clone().map(|r| r.mirrors.len()).sum(),
        windows: ran.clone().map(|r| r.windows.len()).sum(),
        frames: ran.map(|r| r.frames).sum(),
        recordings: entries,
    };
    write_json_file(&summary, report_path)?;
    Ok(summary)
}
