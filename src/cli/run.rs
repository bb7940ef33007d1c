//! `mirrorscope run`: detection and tracking over a whole recording, with the report.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use anyhow::bail;

use crate::io::{
    PassError, PassThrough, ScanFile, TopicChoice, open_streamed, read_params_file,
    refuse_overwriting, write_json_file, write_map_files, write_run_mcap, yaml_beside,
};
use crate::pipeline::{
    DetectorKind, FrameScans, GridBounds, IncrementalMaps, MAP_METHODS, MapInputs, MirrorRunner,
    Params, RecordingMaps, RunReport, TracksReport, is_configured_method, maps_report_with,
    own_scans, run_outputs, run_report, tracks_report,
};
use crate::record::{INTENSITY_SCALE_MAX, Recording, Scan, intensity_scale_for};

/// Which detector `run` uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Detector {
    /// Zhu et al. 2024: intensity + symmetry.
    Zhu,
    /// Yang & Wang 2008: gaps + symmetry + EKF.
    YangWang,
    /// Both combined in one EKF map, windows told apart (the default).
    Fused,
}

impl From<Detector> for DetectorKind {
    fn from(d: Detector) -> Self {
        match d {
            Detector::Zhu => DetectorKind::Zhu,
            Detector::YangWang => DetectorKind::YangWang,
            Detector::Fused => DetectorKind::Fused,
        }
    }
}

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// The recording.
    #[arg(required_unless_present = "print_params")]
    pub file: Option<PathBuf>,
    /// Where to write the JSON report (../shared/spec/cli.md).
    #[arg(long, value_name = "R.json", required_unless_present = "print_params")]
    pub report: Option<PathBuf>,
    /// The detector (default: the parameter file's `detector`, else `fused`).
    #[arg(long, value_enum)]
    pub detector: Option<Detector>,
    /// Parameters (TOML); the papers' values when omitted.
    #[arg(long, value_name = "P.toml")]
    pub params: Option<PathBuf>,
    /// Print the default parameters (TOML) and exit.
    #[arg(long)]
    pub print_params: bool,
    /// Write the raw laser map here (PGM, with its map_server YAML beside it).
    #[arg(long, value_name = "B.pgm")]
    pub map_before: Option<PathBuf>,
    /// Write the corrected map here (PGM + YAML); the fused one when the recording has sonar.
    #[arg(long, value_name = "A.pgm")]
    pub map_after: Option<PathBuf>,
    /// Write every line the run tracked here (JSON): what became of each
    /// (reported, never confirmed, dropped, merged, a phantom's line), its
    /// state on every frame it changed, and the steps after the last frame.
    /// Over many recordings, a directory: RECORDING.tracks.json for each.
    #[arg(long, value_name = "T.json")]
    pub tracks: Option<PathBuf>,
    /// Write the recording here with /scan_corrected, /map_before, /map_after
    /// and /mirrors added (every input message passes through byte for byte).
    #[arg(long, value_name = "OUT.mcap")]
    pub out: Option<PathBuf>,
    /// Seconds of recording between the maps latched on /map_before and /map_after.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 10.0,
        allow_negative_numbers = true
    )]
    pub map_interval: f64,
    /// With a directory or a list file (.txt/.list, one path per line) as FILE:
    /// recordings run at once (each independent; --report is then the summary).
    #[arg(long, value_name = "N", default_value_t = 2)]
    pub jobs: usize,
    /// Hold the whole recording in memory even where it could be read a pass
    /// at a time (an indexed MCAP with its scans in stamp order); the results
    /// are the same.
    #[arg(long)]
    pub in_memory: bool,
    #[command(flatten)]
    pub topics: super::TopicArgs,
}

/// One recording run: the recording, its report (with the maps against the
/// world) and the maps, for the outputs that need them.
struct Analysed {
    rec: Recording,
    /// Where the scans are when `rec` does not hold them.
    scans: Option<ScanFile>,
    report: RunReport,
    maps: crate::pipeline::RecordingMaps,
    /// Every line tracked, when asked for.
    tracks: Option<TracksReport>,
}

/// Reads `file` for a run: an indexed MCAP whose scans are in stamp order
/// without its scans (each pass reads them again: memory does not grow with
/// the recording), anything else whole. Neither keeps the input's messages:
/// `--out` reads the file again for its pass-through.
fn load_for_run(
    file: &Path,
    topics: &TopicChoice,
    progress: bool,
    in_memory: bool,
) -> anyhow::Result<(Recording, Option<ScanFile>)> {
    let bar = if progress {
        super::progress::bar(&format!("reading {}", file.display()))
    } else {
        indicatif::ProgressBar::hidden()
    };
    let opened = if in_memory {
        None
    } else {
        open_streamed(file, topics, &|f| bar.set_position((f * 1000.0) as u64))?
    };
    bar.finish_and_clear();
    let (mut rec, scans) = match opened {
        Some((rec, scans)) => (rec, Some(scans)),
        None => (super::load(file, topics)?, None),
    };
    if scans.is_some() {
        for w in &rec.warnings {
            errln!("warning: {w}");
        }
    }
    rec.raw.messages = Vec::new();
    Ok((rec, scans))
}

/// A pass over the scans: the recording's own, or read from `scans`' file;
/// `fail` is asked after the pass for what stopped it early.
fn scan_pass<'a>(rec: &'a Recording, scans: Option<&ScanFile>) -> (FrameScans<'a>, ScanPassCheck) {
    match scans {
        None => (own_scans(rec), ScanPassCheck(None)),
        Some(file) => {
            let pass = file.pass();
            let slot = pass.error_slot();
            // As `Recording::scan` gives a held recording's scans: calibrated.
            (
                Box::new(pass.map(move |(i, s)| (i, rec.calibrate_scan(i, Cow::Owned(s))))),
                ScanPassCheck(Some(slot)),
            )
        }
    }
}

/// What ended a pass early, looked at once it is over.
struct ScanPassCheck(Option<PassError>);

impl ScanPassCheck {
    /// What ended the pass early, if anything did (asked once).
    fn take(&self) -> Option<crate::io::IoError> {
        self.0.as_ref().and_then(|s| s.take())
    }

    fn check(&self) -> anyhow::Result<()> {
        match self.take() {
            Some(e) => Err(e.into()),
            None => Ok(()),
        }
    }
}

/// What `analyse` shows and keeps beside the report.
#[derive(Clone, Copy)]
struct AnalyseOptions {
    /// A progress bar on stderr.
    progress: bool,
    /// Hold the whole recording (`--in-memory`).
    in_memory: bool,
    /// Keep every line tracked (`--tracks`).
    tracks: bool,
}

/// Reads `file` and runs detection, tracking, correction and mapping with `params`.
fn analyse(
    file: &Path,
    topics: &TopicChoice,
    params: &Params,
    options: AnalyseOptions,
) -> anyhow::Result<Analysed> {
    let AnalyseOptions {
        progress,
        in_memory,
        ..
    } = options;
    let (mut rec, scans) = load_for_run(file, topics, progress, in_memory)?;
    rec.laser_calibration = params.laser;
    if params.laser.deskew && !rec.has_beam_times() {
        errln!(
            "warning: {}: [laser] deskew, but no scan gives its beams' times (time_increment 0): each sweep is placed by its stamp",
            file.display()
        );
    }
    if rec.frames_with_pose() == 0 {
        errln!(
            "warning: {}: no frame has a pose; mirrors cannot be placed in a map",
            file.display()
        );
    }
    let bar = if progress {
        super::progress::bar(&format!("{} on {}", params.detector.name(), file.display()))
    } else {
        indicatif::ProgressBar::hidden()
    };
    let frames = rec.len().max(1);
    // Pass 1: detection and tracking, and what the grid must cover.
    let mut runner = MirrorRunner::new(params, rec.len());
    let mut bounds = GridBounds::default();
    let (pass, check) = scan_pass(&rec, scans.as_ref());
    let (mut intensities, mut brightest) = (false, f32::NEG_INFINITY);
    for (i, scan) in pass {
        if i.is_multiple_of(64) {
            bar.set_position((i * 1000 / frames) as u64);
        }
        intensities |= scan.has_intensities();
        if let Some([_, hi]) = scan.intensity_range() {
            brightest = brightest.max(hi);
        }
        runner.step(&rec, i, &scan);
        bounds.add(rec.laser_pose(i), &scan, &params.grid);
    }
    check.check()?;
    if !intensities && params.detector == DetectorKind::Zhu {
        errln!(
            "warning: {}: no scan carries intensities, and Zhu et al.'s detector starts from them: it can find nothing here (yang-wang and fused use the range gaps)",
            file.display()
        );
    }
    // Intensities off the 8-bit scale: past 255 every beam looks like a
    // head-on mirror hit; a driver reporting 0-1 lets none through.
    if intensity_scale_for(brightest).is_some() && params.detector != DetectorKind::YangWang {
        let what = if brightest > INTENSITY_SCALE_MAX {
            format!(
                "reach {brightest}, beyond the 8-bit scale (0-255) Zhu et al.'s threshold ({}) is on: most returns will look like head-on mirror hits",
                params.zhu.intensity_threshold
            )
        } else {
            format!(
                "reach only {brightest}, a fraction of the 8-bit scale (0-255) Zhu et al.'s threshold ({}) is on: no beam will look like a head-on mirror hit",
                params.zhu.intensity_threshold
            )
        };
        errln!(
            "warning: {}: intensities {what}; {}",
            file.display(),
            super::info::scale_hint(brightest)
        );
    }
    let result = runner.finish(&rec);
    bar.finish_and_clear();
    let mut report = run_report(&rec.file_name(), &rec, &result, params);
    let tracks = options
        .tracks
        .then(|| tracks_report(&result, &report, params.map.min_observations));
    // The run is not needed past here: free it before the maps' pass.
    drop(result);
    let Some(geometry) = bounds.geometry(&params.grid) else {
        if rec.frames_with_pose() == 0 {
            bail!(
                "{}: no frame has a pose ({}): mirrors cannot be placed and there is no map to build",
                file.display(),
                match &rec.pose_topic {
                    Some(t) => format!("no pose on {t} at any scan's stamp"),
                    None => "no pose topic such as /odom".into(),
                }
            );
        }
        bail!(
            "{}: no map: the poses and the returns within grid.max_range_m = {} m span more than grid.max_cells = {} cells at {} m (a pose far away?)",
            file.display(),
            params.grid.max_range_m,
            params.grid.max_cells,
            params.grid.resolution_m
        );
    };
    // Pass 2: the maps, and with a world every other method's corrected map
    // beside them (the report measures them all).
    let inputs = MapInputs::new(&rec, &report.mirrors, &report.windows, params);
    let mut maps = IncrementalMaps::new(geometry, &inputs);
    let mut others: Vec<(MapInputs, IncrementalMaps)> = MAP_METHODS
        .iter()
        .filter(|&&m| rec.world.is_some() && !is_configured_method(&inputs, m))
        .map(|&(after, mode)| {
            let variant = MapInputs {
                after,
                mode,
                ..inputs
            };
            let mut m = IncrementalMaps::new(geometry, &variant);
            m.sonar = None;
            (variant, m)
        })
        .collect();
    let (pass, check) = scan_pass(&rec, scans.as_ref());
    let mut batch = Vec::with_capacity(MAP_BATCH);
    let mut insert = |batch: &mut Vec<(usize, Cow<'_, Scan>)>| {
        let refs: Vec<(usize, &Scan)> = batch.iter().map(|(i, s)| (*i, s.as_ref())).collect();
        maps.advance_with(&inputs, &refs);
        for (variant, m) in &mut others {
            m.advance_with(variant, &refs);
        }
        batch.clear();
    };
    for item in pass {
        batch.push(item);
        if batch.len() == MAP_BATCH {
            insert(&mut batch);
        }
    }
    insert(&mut batch);
    check.check()?;
    let kappas = (params.correction.kappa_l, params.correction.kappa_s);
    let maps = RecordingMaps::from_incremental(maps, kappas);
    // The report asks only for the variants built above.
    let other = |v: &MapInputs<'_>| {
        others
            .iter()
            .find(|(w, _)| (w.after, w.mode) == (v.after, v.mode))
            .map_or_else(
                || crate::grid::OccupancyGrid::new(geometry),
                |(_, m)| m.after.clone(),
            )
    };
    report.maps = Some(maps_report_with(
        &inputs,
        &maps,
        params,
        bounds.longest_range_m,
        &other,
    ));
    Ok(Analysed {
        rec,
        scans,
        report,
        maps,
        tracks,
    })
}

/// Frames whose maps are built side by side on the cores at once.
const MAP_BATCH: usize = 64;

/// The name serde gives a unit variant (`online`, `cut`, ...), as the report writes it.
fn serde_name(value: &impl serde::Serialize) -> String {
    serde_json::to_value(value)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

fn print_table(report: &RunReport) {
    outln!(
        "{}: {} mirror(s) and {} window(s) confirmed over {} frames",
        report.detector,
        report.mirrors.len(),
        report.windows.len(),
        report.frames
    );
    if let Some(laser) = &report.laser {
        outln!(
            "  the laser taken as {} ([laser] of --params)",
            laser.describe()
        );
    }
    for (what, m) in report
        .mirrors
        .iter()
        .map(|m| ("mirror", m))
        .chain(report.windows.iter().map(|w| ("window", w)))
    {
        outln!(
            "  {what} #{:<3} ({:.3}, {:.3}) - ({:.3}, {:.3}) m, {} observations, frames {}-{}",
            m.id,
            m.start[0],
            m.start[1],
            m.end[0],
            m.end[1],
            m.observations,
            m.first_frame,
            m.last_frame
        );
    }
    if let Some(e) = &report.evaluation {
        outln!(
            "true mirror                         found as  length acc.  coverage  end err.  angle err.  offset err."
        );
        let opt =
            |v: Option<f64>, unit: &str| v.map_or("-".to_string(), |x| format!("{x:.3} {unit}"));
        for r in &e.true_mirrors {
            outln!(
                "  ({:6.2}, {:6.2})-({:6.2}, {:6.2})  {:>9}  {:9.1}%  {:7.1}%  {:>9}  {:>10}  {:>10}",
                r.from[0],
                r.from[1],
                r.to[0],
                r.to[1],
                r.detected_id
                    .map_or("not found".into(), |id| format!("#{id}")),
                100.0 * r.length_accuracy,
                100.0 * r.coverage,
                opt(r.endpoint_error_m, "m"),
                opt(r.angle_error_deg, "deg"),
                opt(r.offset_error_m, "m")
            );
        }
        outln!(
            "false mirrors: {}   glass reported as mirror: {}",
            e.false_mirrors,
            e.glass_as_mirror
        );
        if let Some(w) = &e.windows {
            for r in &w.true_windows {
                outln!(
                    "  pane ({:6.2}, {:6.2})-({:6.2}, {:6.2}) found as window: {}  length acc. {:.1}%  coverage {:.1}%  end err. {}  angle err. {}",
                    r.from[0],
                    r.from[1],
                    r.to[0],
                    r.to[1],
                    r.detected_id.map_or("no".into(), |id| format!("#{id}")),
                    100.0 * r.length_accuracy,
                    100.0 * r.coverage,
                    opt(r.endpoint_error_m, "m"),
                    opt(r.angle_error_deg, "deg")
                );
            }
            outln!("false windows: {}", w.false_windows);
        }
    }
    if let Some(m) = &report.maps {
        outln!(
            "maps: {} x {} cells of {} m; occupied before {}, after {} ({} correction, {} map{})",
            m.width,
            m.height,
            m.resolution,
            m.before.occupied,
            m.after.occupied,
            serde_name(&m.correction),
            serde_name(&m.after_method),
            if m.sonar { ", sonar fused" } else { "" }
        );
        if let Some(w) = &m.against_world {
            for q in &w.methods {
                outln!(
                    "  {:>7} {:<7}: phantom cells {} -> {} ({:.1}% left), surface cells wrongly cleared {:.2}%, mirror cells {}/{}",
                    serde_name(&q.after_method),
                    serde_name(&q.correction),
                    w.before.phantom_cells,
                    q.after.phantom_cells,
                    q.phantom_after_percent_of_before,
                    q.surface_cleared_percent,
                    q.after.mirror_cells_occupied,
                    q.after.mirror_cells
                );
            }
            outln!(
                "  phantom cells {} -> {} ({:.1}% left); true surface cells wrongly cleared {} ({:.2}%); mirror cells occupied {}/{}; pane cells occupied {}/{}",
                w.before.phantom_cells,
                w.after.phantom_cells,
                w.phantom_after_percent_of_before,
                w.surface_cells_cleared,
                w.surface_cleared_percent,
                w.after.mirror_cells_occupied,
                w.after.mirror_cells,
                w.after.window_cells_occupied,
                w.after.window_cells
            );
        }
    }
    let t = &report.timing_us;
    outln!(
        "timing per frame: detect mean {:.1} us, p99 {:.1} us, max {:.1} us; detect + track mean {:.1} us",
        t.detect_mean,
        t.detect_p99,
        t.detect_max,
        t.frame_mean
    );
}

/// Runs `run`.
pub fn run(args: RunArgs) -> anyhow::Result<()> {
    if args.print_params {
        out!("{}", Params::default().to_toml_string());
        return Ok(());
    }
    let (Some(file), Some(report_path)) = (args.file, args.report) else {
        bail!("run needs FILE and --report R.json");
    };
    let topics = args.topics.choice();
    let mut params = match &args.params {
        Some(p) => read_params_file(p)?,
        None => Params::default(),
    };
    if let Some(d) = args.detector {
        params.detector = d.into();
    }
    if !(args.map_interval.is_finite() && args.map_interval > 0.0) {
        bail!("--map-interval must be a positive number of seconds");
    }
    if super::run_many::is_many(&file) {
        if args.out.is_some() || args.map_before.is_some() || args.map_after.is_some() {
            bail!(
                "{}: over many recordings run writes the summary report only, and with --tracks DIR a tracks file per recording (no --out, --map-before, --map-after)",
                file.display()
            );
        }
        let one = |p: &Path, params: &Params, tracks_path: Option<&Path>| {
            let options = AnalyseOptions {
                progress: false,
                in_memory: args.in_memory,
                tracks: tracks_path.is_some(),
            };
            let analysed = analyse(p, &topics, params, options)?;
            if let (Some(path), Some(tracks)) = (tracks_path, &analysed.tracks) {
                write_json_file(tracks, path)?;
            }
            Ok(analysed.report)
        };
        let tracks_dir = args.tracks.as_deref();
        let summary =
            super::run_many::run_many(&file, &params, args.jobs, &report_path, tracks_dir, &one)?;
        for e in &summary.recordings {
            match (&e.report, &e.error) {
                (Some(r), _) => outln!(
                    "{}: {} mirror(s), {} window(s) over {} frames",
                    e.path,
                    r.mirrors.len(),
                    r.windows.len(),
                    r.frames
                ),
                (None, Some(err)) => errln!("{}: failed: {err}", e.path),
                _ => {}
            }
        }
        outln!(
            "{} recording(s) ran, {} failed; {} mirror(s), {} window(s) over {} frames",
            summary.ok,
            summary.failed,
            summary.mirrors,
            summary.windows,
            summary.frames
        );
        if let Some(dir) = tracks_dir {
            outln!(
                "{}: a tracks file for each of the {} that ran (RECORDING.tracks.json)",
                dir.display(),
                summary.ok
            );
        }
        // The others ran and the summary holds them all, but a script must not
        // read a damaged fleet as a clean one: a user error, after the fact.
        if summary.failed > 0 {
            bail!(
                "{}: {} of {} recording(s) failed (each with its error in {})",
                file.display(),
                summary.failed,
                summary.recordings.len(),
                report_path.display()
            );
        }
        return Ok(());
    }
    // The report and the maps (each with its YAML) must replace neither the
    // recording nor the parameters; `--out` may replace the recording (it
    // passes every message through), nothing else.
    let mut outputs: Vec<PathBuf> = vec![report_path.clone()];
    outputs.extend(args.tracks.clone());
    for map in [&args.map_before, &args.map_after].into_iter().flatten() {
        outputs.extend([map.clone(), yaml_beside(map)]);
    }
    let outputs: Vec<&Path> = outputs.iter().map(PathBuf::as_path).collect();
    let params_file: Vec<&Path> = args.params.as_deref().into_iter().collect();
    refuse_overwriting(
        &[&[file.as_path()], params_file.as_slice()].concat(),
        &outputs,
    )?;
    if let Some(out) = &args.out {
        refuse_overwriting(
            &params_file,
            &[outputs.as_slice(), &[out.as_path()]].concat(),
        )?;
    }
    let options = AnalyseOptions {
        progress: true,
        in_memory: args.in_memory,
        tracks: args.tracks.is_some(),
    };
    let Analysed {
        rec,
        scans,
        report,
        maps,
        tracks,
    } = analyse(&file, &topics, &params, options)?;
    if let Some(path) = &args.map_before {
        write_map_files(
            maps.fused_before.as_ref().unwrap_or(&maps.before),
            &params.grid,
            path,
        )?;
    }
    if let Some(path) = &args.map_after {
        write_map_files(
            maps.fused_after.as_ref().unwrap_or(&maps.after),
            &params.grid,
            path,
        )?;
    }
    if let Some(path) = &args.out {
        let interval_ns = (args.map_interval * 1e9) as i64;
        // Pass 3: the corrected scans and the maps as they grew, merged with
        // the input's messages read once more.
        let (pass, check) = scan_pass(&rec, scans.as_ref());
        let outputs = run_outputs(
            &rec,
            pass,
            &report.mirrors,
            &report.windows,
            &maps,
            &params,
            interval_ns,
        );
        let frame = rec
            .frames
            .first()
            .map_or("laser", |f| f.scan.frame_id.as_str());
        let input = PassThrough {
            path: &file,
            indexed: rec.raw_indexed,
            channels: &rec.raw.channels,
            laser_upside_down: rec.laser_upside_down,
        };
        write_run_mcap(&input, outputs, frame, path, &|| {
            check.0.as_ref().and_then(|s| s.take())
        })?;
    }
    if let (Some(path), Some(tracks)) = (&args.tracks, &tracks) {
        write_json_file(tracks, path)?;
        outln!("{}: {}", path.display(), tracks.summary());
    }
    write_json_file(&report, &report_path)?;
    print_table(&report);
    Ok(())
}
