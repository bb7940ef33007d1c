//! `mirrorscope snapshot`: one frame of the GUI's main view as a PNG, with a
//! JSON sidecar saying what is in it, and golden-image comparison.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::{Context, bail};

use crate::app::MapShown;
use crate::io::{read_params_file, refuse_overwriting, write_atomic};
use crate::pipeline::Params;
use crate::snapshot::{Renderer, SnapshotRequest, ViewChoice, compare, render};
use crate::view::{Camera, LayerKind};

/// Which occupancy map to draw under the view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MapArg {
    /// No map.
    Off,
    /// The raw laser map.
    Before,
    /// The corrected map.
    After,
    /// Cells cleared (red) and added (green).
    Difference,
}

/// Arguments of `snapshot`.
#[derive(Debug, clap::Args)]
pub struct SnapshotArgs {
    /// The recording.
    pub file: Option<PathBuf>,
    /// The frame to render (0-based).
    #[arg(long, value_name = "N", conflicts_with = "frames")]
    pub frame: Option<usize>,
    /// Where to write the PNG (a JSON sidecar goes beside it: IMG.json).
    #[arg(long, value_name = "IMG.png", conflicts_with = "out_dir")]
    pub out: Option<PathBuf>,
    /// A series of frames, `A..B` (B excluded) or `A..=B`, one PNG + JSON each into --out-dir.
    #[arg(long, value_name = "A..B", requires = "out_dir")]
    pub frames: Option<String>,
    /// Where a series goes: frame_NNNNNN.png and frame_NNNNNN.json.
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// Parameters (TOML, as `run --params` and the GUI's Save write them).
    #[arg(long, value_name = "P.toml")]
    pub params: Option<PathBuf>,
    /// B's parameters (TOML): A (--params, or the defaults) and B side by side
    /// with one camera, each with its own run, as the GUI's "compare with B" shows them.
    #[arg(long, value_name = "B.toml", conflicts_with = "side_by_side")]
    pub params_b: Option<PathBuf>,
    /// Layers to show, comma separated (`--layers help` lists them); the GUI's defaults when omitted.
    #[arg(long, value_name = "L,...")]
    pub layers: Option<String>,
    /// Image size.
    #[arg(long, value_name = "WxH", default_value = "1024x768")]
    pub size: String,
    /// The occupancy map under the view.
    #[arg(long, value_enum, default_value = "off")]
    pub map: MapArg,
    /// The raw and the corrected map side by side with one camera, as the GUI's
    /// "before | after side by side" shows them (--map then chooses nothing).
    #[arg(long)]
    pub side_by_side: bool,
    /// Where the view looks: the map point at the image's centre (metres) and
    /// the zoom (pixels per metre), as the GUI's "Copy snapshot command" writes
    /// them; fitted to the world and trajectory at each frame when omitted.
    #[arg(
        long,
        value_name = "X,Y,PX_PER_M",
        conflicts_with = "region",
        allow_hyphen_values = true
    )]
    pub view: Option<String>,
    /// Where the view looks: this map rectangle (metres), shown whole and centred
    /// with the margin of the GUI's Fit.
    #[arg(long, value_name = "XMIN,YMIN,XMAX,YMAX", allow_hyphen_values = true)]
    pub region: Option<String>,
    /// With --view or --region: move the view with the robot from the first
    /// frame on, as the GUI's "follow robot" does (for a series).
    #[arg(long)]
    pub follow: bool,
    /// Mark line N (its id in `run --tracks` and the GUI's tracks table)
    /// where it stood last, as the GUI marks the line picked.
    #[arg(long, value_name = "N")]
    pub mark: Option<usize>,
    /// With --params-b: mark line N of B's run instead, as the GUI marks a
    /// line picked on B's view (named `B #N` over A's).
    #[arg(long, value_name = "N", requires = "params_b", conflicts_with = "mark")]
    pub mark_b: Option<usize>,
    /// Compare with this golden image: exit 2 on a mismatch, with IMG.diff.png and IMG.new.png beside it.
    #[arg(long, value_name = "GOLDEN.png")]
    pub compare: Option<PathBuf>,
    /// With --compare: a pixel fails when a channel differs by more than this (0-255).
    #[arg(long, value_name = "T", default_value_t = 0)]
    pub threshold: u8,
    /// With --compare: how many failing pixels still pass.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub max_failed_pixels: usize,
    /// With --compare: rewrite the golden with this rendering instead of comparing.
    #[arg(long)]
    pub update: bool,
    #[command(flatten)]
    pub topics: super::TopicArgs,
}

fn parse_size(text: &str) -> anyhow::Result<[u32; 2]> {
    let parsed = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some([w.trim().parse().ok()?, h.trim().parse().ok()?]));
    let size =
        parsed.with_context(|| format!("--size {text}: expected WxH in pixels, e.g. 1024x768"))?;
    // Before the recording is read: the flag is what is wrong, not the file.
    crate::snapshot::check_size(size).map_err(|e| anyhow::anyhow!("--{e}"))?;
    Ok(size)
}

/// Refuses a single snapshot whose image, sidecar, diff or new image (or
/// golden, with --update) would replace the recording, a parameter file or
/// the golden it is compared with.
fn refuse_overwriting_inputs(file: &Path, args: &SnapshotArgs) -> anyhow::Result<()> {
    let Some(out) = &args.out else {
        return Ok(());
    };
    let mut inputs: Vec<&Path> = vec![file];
    inputs.extend(args.params.as_deref());
    inputs.extend(args.params_b.as_deref());
    let mut outputs = vec![out.clone(), out.with_extension("json")];
    if let Some(golden) = &args.compare {
        if args.update {
            outputs.push(golden.clone());
        } else {
            inputs.push(golden);
            outputs.extend([beside(golden, "diff"), beside(golden, "new")]);
        }
    }
    let outputs: Vec<&Path> = outputs.iter().map(PathBuf::as_path).collect();
    Ok(refuse_overwriting(&inputs, &outputs)?)
}

fn parse_layers(text: &str) -> anyhow::Result<Vec<LayerKind>> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|name| {
            LayerKind::from_name(name).with_context(|| {
                let names: Vec<_> = LayerKind::ALL.iter().map(|k| k.name()).collect();
                format!(
                    "--layers: no layer named {name:?} (layers: {})",
                    names.join(", ")
                )
            })
        })
        .collect()
}

/// `N` comma-separated finite numbers.
fn parse_numbers<const N: usize>(option: &str, text: &str, form: &str) -> anyhow::Result<[f64; N]> {
    let bad = || anyhow::anyhow!("{option} {text}: expected {form} (finite numbers)");
    let numbers: Vec<f64> = text
        .split(',')
        .map(|s| s.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(bad)?;
    numbers.try_into().map_err(|_| bad())
}

/// `--view X,Y,PX_PER_M` as a camera.
fn parse_view(text: &str) -> anyhow::Result<Camera> {
    let (lo, hi) = Camera::ZOOM_RANGE;
    let [x, y, zoom] = parse_numbers("--view", text, "X,Y,PX_PER_M")?;
    if !(lo..=hi).contains(&zoom) {
        bail!("--view {text}: the zoom must be {lo} to {hi} pixels per metre");
    }
    Ok(Camera {
        center: [x, y],
        px_per_m: zoom,
    })
}

/// `--region XMIN,YMIN,XMAX,YMAX` as `[min, max]`, when an image of `size`
/// can show it whole at a zoom the view allows.
fn parse_region(text: &str, size: [u32; 2]) -> anyhow::Result<[[f64; 2]; 2]> {
    let (lo, hi) = Camera::ZOOM_RANGE;
    let [x0, y0, x1, y1] = parse_numbers("--region", text, "XMIN,YMIN,XMAX,YMAX")?;
    if !(x0 < x1 && y0 < y1) {
        bail!("--region {text}: XMIN must be below XMAX and YMIN below YMAX");
    }
    let zoom = (size[0] as f64 / (x1 - x0)).min(size[1] as f64 / (y1 - y0));
    if !(lo..=hi).contains(&zoom) {
        bail!(
            "--region {text}: at --size {}x{} that is {zoom:.3} pixels per metre, outside {lo} to {hi}",
            size[0],
            size[1]
        );
    }
    Ok([[x0, y0], [x1, y1]])
}

fn png_bytes(image: &image::RgbaImage) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    image.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )?;
    Ok(bytes)
}

/// `name.png` -> `name.<what>.png` beside it.
fn beside(path: &Path, what: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or("snapshot".into(), |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}.{what}.png"))
}

/// Runs `snapshot`.
pub fn run(args: SnapshotArgs) -> anyhow::Result<ExitCode> {
    if args.layers.as_deref() == Some("help") {
        for k in LayerKind::ALL {
            outln!("{:<18} {}", k.name(), k.description());
        }
        return Ok(ExitCode::SUCCESS);
    }
    let Some(file) = args.file.clone() else {
        bail!(
            "snapshot needs FILE, and --frame N --out IMG.png or --frames A..B --out-dir DIR (or --layers help)"
        );
    };
    let size = parse_size(&args.size)?;
    refuse_overwriting_inputs(&file, &args)?;
    let layers = args.layers.as_deref().map(parse_layers).transpose()?;
    let view = match (&args.view, &args.region) {
        (Some(text), _) => ViewChoice::Camera(parse_view(text)?),
        (None, Some(text)) => ViewChoice::Region(parse_region(text, size)?),
        (None, None) => ViewChoice::Fitted,
    };
    if args.follow && view == ViewChoice::Fitted {
        bail!("--follow moves a view with the robot: give the view with --view or --region");
    }
    let params = match &args.params {
        Some(p) => read_params_file(p)?,
        None => Params::default(),
    };
    let params_b = args.params_b.as_deref().map(read_params_file).transpose()?;
    let rec = super::load_to_show(&file, &args.topics.choice())?;
    let request = SnapshotRequest {
        frame: args.frame.unwrap_or(0),
        size,
        layers,
        params,
        map: match args.map {
            MapArg::Off => MapShown::Off,
            MapArg::Before => MapShown::Before,
            MapArg::After => MapShown::After,
            MapArg::Difference => MapShown::Difference,
        },
        side_by_side: args.side_by_side,
        params_b,
        view,
        follow: args.follow,
        mark: args.mark.or(args.mark_b),
        mark_in_b: args.mark_b.is_some(),
    };
    let named = |e: String| anyhow::anyhow!("{}: {e}", file.display());
    if let (Some(range), Some(dir)) = (&args.frames, &args.out_dir) {
        let (a, b) = super::frame_range::parse_frames(range, rec.len())?;
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create the directory", dir.display()))?;
        // The series' first frame is where a followed view starts.
        let request = SnapshotRequest {
            frame: a,
            ..request
        };
        let mut renderer = Renderer::new(Arc::new(rec), &request).map_err(named)?;
        for frame in a..b {
            let shot = renderer.render(frame).map_err(named)?;
            let out = dir.join(format!("frame_{frame:06}.png"));
            write_atomic(&out, &png_bytes(&shot.image)?)?;
            write_atomic(
                &out.with_extension("json"),
                serde_json::to_string_pretty(&shot.sidecar)?.as_bytes(),
            )?;
        }
        errln!("wrote frames {a}..{b} to {}", dir.display());
        return Ok(ExitCode::SUCCESS);
    }
    let (Some(frame), Some(out)) = (args.frame, args.out) else {
        bail!("snapshot needs --frame N and --out IMG.png, or --frames A..B and --out-dir DIR");
    };
    let shot = render(Arc::new(rec), &SnapshotRequest { frame, ..request }).map_err(named)?;
    let png = png_bytes(&shot.image)?;
    write_atomic(&out, &png)?;
    let sidecar = out.with_extension("json");
    write_atomic(
        &sidecar,
        serde_json::to_string_pretty(&shot.sidecar)?.as_bytes(),
    )?;
    let Some(golden) = args.compare else {
        errln!("wrote {} and {}", out.display(), sidecar.display());
        return Ok(ExitCode::SUCCESS);
    };
    if args.update {
        write_atomic(&golden, &png)?;
        errln!("wrote {} (golden updated)", golden.display());
        return Ok(ExitCode::SUCCESS);
    }
    let want = image::open(&golden)
        .with_context(|| format!("{}: cannot read the golden image", golden.display()))?
        .to_rgba8();
    let c = compare(&shot.image, &want, args.threshold);
    if c.failed_pixels <= args.max_failed_pixels {
        errln!(
            "{} matches {} ({} pixels differ, {} allowed)",
            out.display(),
            golden.display(),
            c.failed_pixels,
            args.max_failed_pixels
        );
        return Ok(ExitCode::SUCCESS);
    }
    let (diff, new) = (beside(&golden, "diff"), beside(&golden, "new"));
    write_atomic(&new, &png)?;
    // Every pixel "differs" when the sizes do: say why and how to match, with
    // no diff image (it would be all red).
    if shot.image.dimensions() != want.dimensions() {
        let size = |(w, h): (u32, u32)| format!("{w}x{h}");
        errln!(
            "{} is {}, the golden {} is {}: the sizes differ (render it with --size {}); wrote {}",
            out.display(),
            size(shot.image.dimensions()),
            golden.display(),
            size(want.dimensions()),
            size(want.dimensions()),
            new.display()
        );
        return Ok(ExitCode::from(2));
    }
    write_atomic(&diff, &png_bytes(&c.diff)?)?;
    errln!(
        "{}: {} pixels differ from {} (threshold {}, {} allowed); wrote {} and {}",
        out.display(),
        c.failed_pixels,
        golden.display(),
        args.threshold,
        args.max_failed_pixels,
        diff.display(),
        new.display()
    );
    Ok(ExitCode::from(2))
}
