//! Everything that touches files: MCAP recordings (read and write), CARMEN
//! logs, world files. Nothing else in the crate opens a file.

mod assemble;
mod atomic;
mod carmen;
mod error;
mod map_file;
mod mcap_read;
mod mcap_write;
mod mounts;
mod overwrite;
mod panic_guard;
pub mod ros;
mod run_mcap;
mod set_aside;
mod sim_encode;
mod streamed;
mod transforms;

pub use assemble::{POSE_TOPICS, TopicChoice, WORLD_TOPIC, assemble, pose_sources, scan_topics};
pub use atomic::{write_atomic, write_new, write_new_or_same};
pub use carmen::{CarmenLog, CarmenScan, parse_carmen, read_carmen_file};
pub use error::IoError;
pub use map_file::{map_pgm, map_yaml, write_map_files, yaml_beside};
pub use mcap_read::{RawRead, read_mcap_bytes, read_mcap_bytes_with};
pub use mcap_write::write_mcap;
pub use overwrite::{refuse_overwriting, same_file};
pub use panic_guard::inside_guard;
pub use run_mcap::{MAP_FRAME, PassThrough, occupancy_grid_msg, scene_update, write_run_mcap};
pub use set_aside::set_aside;
pub use sim_encode::{ReplaySummary, replay_to_store, sim_run_to_store};
pub use streamed::{
    PassError, ScanFile, ScanPass, open_paged, open_paged_with, open_streamed, paged_from_bytes,
};

use std::path::Path;

use crate::record::{RawStore, Recording, World};

/// The kinds of file mirrorscope opens.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// An MCAP recording.
    Mcap,
    /// A CARMEN log (`.log` or `.log.gz`).
    Carmen,
}

impl FileKind {
    /// From the first bytes when the file can be read (MCAP magic; gzip or text
    /// is CARMEN), else from the name (`.log` and `.log.gz` are CARMEN, anything
    /// else MCAP, whose reader then says what is wrong).
    pub fn of(path: &Path) -> FileKind {
        let mut head = [0u8; 8];
        let n = std::fs::File::open(path)
            .and_then(|mut f| std::io::Read::read(&mut f, &mut head))
            .unwrap_or(0);
        if n == head.len() && head == *mcap::MAGIC {
            return FileKind::Mcap;
        }
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().to_lowercase())
            .unwrap_or_default();
        let gzip = n >= 2 && head[..2] == [0x1f, 0x8b];
        let carmen_text = n > 0
            && head[..n]
                .iter()
                .all(|b| b.is_ascii_graphic() || b.is_ascii_whitespace())
            && (head.starts_with(b"#")
                || head.starts_with(b"PARAM")
                || head.starts_with(b"FLASER")
                || head.starts_with(b"ODOM")
                || head.starts_with(b"ROBOTLAS"));
        if gzip || carmen_text || name.ends_with(".log") || name.ends_with(".log.gz") {
            FileKind::Carmen
        } else {
            FileKind::Mcap
        }
    }
}

/// Opens `path` to read it, refusing a directory.
pub(crate) fn open_file(path: &Path) -> Result<std::fs::File, IoError> {
    let file = std::fs::File::open(path).map_err(|e| IoError::os(path, e))?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err(IoError::Directory {
            path: path.to_path_buf(),
        });
    }
    Ok(file)
}

/// Reads the raw messages of a file of either kind (memory-mapped for MCAP).
pub fn read_raw(path: &Path, progress: &dyn Fn(f32)) -> Result<RawRead, IoError> {
    read_raw_with(path, progress, &mut |_| {})
}

fn read_raw_with(
    path: &Path,
    progress: &dyn Fn(f32),
    so_far: &mut dyn FnMut(&RawStore),
) -> Result<RawRead, IoError> {
    match FileKind::of(path) {
        FileKind::Carmen => {
            let log = read_carmen_file(path)?;
            progress(0.5);
            Ok(RawRead {
                store: log.to_raw_store(),
                warnings: log.warnings,
                indexed: false,
            })
        }
        FileKind::Mcap => {
            let file = open_file(path)?;
            // SAFETY: the map is only read; a file changed underneath us by another
            // process could give garbage bytes, which the reader treats as corrupt
            // data (every length is checked), never as memory to trust.
            let map = unsafe { memmap2::Mmap::map(&file) }.map_err(|e| IoError::os(path, e))?;
            read_mcap_bytes_with(&map, path, progress, so_far)
        }
    }
}

/// Reads the messages of `path` again, the way `first` (the first read's
/// [`RawRead::indexed`]) did, into `sink`, holding none of them: an MCAP from
/// its file by positioned reads, a CARMEN log parsed again.
pub(crate) fn stream_raw(
    path: &Path,
    indexed: bool,
    sink: &mut dyn mcap_read::Sink,
) -> Result<(), IoError> {
    match FileKind::of(path) {
        FileKind::Carmen => {
            let store = read_carmen_file(path)?.to_raw_store();
            for c in store.channels {
                sink.channel(c);
            }
            for m in store.messages {
                sink.message(m).map_err(|what| IoError::Mcap {
                    path: path.to_path_buf(),
                    what,
                })?;
            }
            Ok(())
        }
        FileKind::Mcap => {
            let src = mcap_read::FileSource::open(path)?;
            mcap_read::stream_mcap(&src, path, indexed, sink)
        }
    }
}

/// Reads a recording (MCAP or CARMEN) and builds its frames.
pub fn read_recording(
    path: &Path,
    topics: &TopicChoice,
    progress: &dyn Fn(f32),
) -> Result<Recording, IoError> {
    let raw = read_raw(path, progress)?;
    let mut recording = assemble(raw.store, path, topics, raw.warnings)?;
    recording.raw_indexed = raw.indexed;
    progress(1.0);
    Ok(recording)
}

/// Like [`read_recording`], and hands `first` a recording of the beginning of
/// the file as soon as that holds a scan (at most once, before the whole file is
/// read), so a viewer can show the first frames of a large file at once.
pub fn read_recording_progressive(
    path: &Path,
    topics: &TopicChoice,
    progress: &dyn Fn(f32),
    first: &mut dyn FnMut(Recording),
) -> Result<Recording, IoError> {
    let mut delivered = false;
    let mut so_far = |store: &RawStore| {
        if delivered {
            return;
        }
        // Errors here (e.g. no scan yet) just mean "not yet": the full read reports them.
        if let Ok(partial) = assemble(store.clone(), path, topics, Vec::new())
            && !partial.is_empty()
        {
            delivered = true;
            first(partial);
        }
    };
    let raw = read_raw_with(path, progress, &mut so_far)?;
    let mut recording = assemble(raw.store, path, topics, raw.warnings)?;
    recording.raw_indexed = raw.indexed;
    progress(1.0);
    Ok(recording)
}

/// Loads a sensor model file (TOML).
pub fn read_model_file(path: &Path) -> Result<crate::sim::SensorModel, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::os(path, e))?;
    crate::sim::SensorModel::from_toml_str(&text).map_err(|problem| IoError::Invalid {
        path: path.to_path_buf(),
        problem,
    })
}

/// Writes a sensor model file (TOML), to a temporary file renamed when complete;
/// refuses to replace a file that is not TOML (a mistyped path).
pub fn write_model_file(model: &crate::sim::SensorModel, path: &Path) -> Result<(), IoError> {
    overwrite::refuse_replacing_non_toml(path)?;
    atomic::write_atomic(path, model.to_toml_string().as_bytes())
}

/// Writes a value as pretty JSON (a report), atomically.
pub fn write_json_file(value: &impl serde::Serialize, path: &Path) -> Result<(), IoError> {
    let text = serde_json::to_vec_pretty(value).map_err(|e| IoError::Write {
        path: path.to_path_buf(),
        what: e.to_string(),
    })?;
    atomic::write_atomic(path, &text)
}

/// Writes a parameter file (TOML), atomically; refuses to replace a file that
/// is not TOML (a mistyped path).
pub fn write_params_file(params: &crate::pipeline::Params, path: &Path) -> Result<(), IoError> {
    overwrite::refuse_replacing_non_toml(path)?;
    atomic::write_atomic(path, params.to_toml_string().as_bytes())
}

/// Writes any serde value as TOML to `path`, atomically (the GUI's session).
pub fn write_toml_file<T: serde::Serialize>(value: &T, path: &Path) -> Result<(), IoError> {
    let text = toml::to_string(value).map_err(|e| IoError::Write {
        path: path.to_path_buf(),
        what: e.to_string(),
    })?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| IoError::os(dir, e))?;
    }
    atomic::write_atomic(path, text.as_bytes())
}

/// Reads a TOML file into any serde value.
pub fn read_toml_file<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::os(path, e))?;
    toml::from_str(&text).map_err(|e| IoError::Invalid {
        path: path.to_path_buf(),
        problem: e.to_string(),
    })
}

/// Loads a parameter file (TOML).
pub fn read_params_file(path: &Path) -> Result<crate::pipeline::Params, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::os(path, e))?;
    crate::pipeline::Params::from_toml_str(&text).map_err(|problem| IoError::Invalid {
        path: path.to_path_buf(),
        problem,
    })
}

/// The bundled trajectory of the scene named `name` (`assets/trajectories/NAME.toml`), if there is one.
pub fn scene_trajectory(name: &str) -> Option<std::path::PathBuf> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/trajectories")
        .join(format!("{name}.toml"));
    path.exists().then_some(path)
}

/// Loads a trajectory file (TOML).
pub fn read_trajectory_file(path: &Path) -> Result<crate::sim::Trajectory, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::os(path, e))?;
    crate::sim::Trajectory::from_toml_str(&text).map_err(|problem| IoError::Invalid {
        path: path.to_path_buf(),
        problem,
    })
}

/// Loads a world file (TOML).
pub fn read_world_file(path: &Path) -> Result<World, IoError> {
    let text = std::fs::read_to_string(path).map_err(|e| IoError::os(path, e))?;
    World::from_toml_str(&text).map_err(|problem| IoError::World {
        path: path.to_path_buf(),
        problem,
    })
}
