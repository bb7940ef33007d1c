//! The corpus of broken recordings (tests/broken_files.rs runs every command
//! on it, tests/gui.rs opens each in the GUI). Made from the first frames of
//! the independent corridor60 recording, so each file differs from a good one
//! in one way. Set `MIRRORSCOPE_CORPUS_DIR` to keep the files there.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use mirrorscope::io::ros::{LaserScanMsg, decode_cdr, encode_cdr};
use mirrorscope::io::{read_raw, write_mcap};
use mirrorscope::record::RawStore;

/// Scans kept from corridor60 for each file.
const FRAMES: usize = 30;

pub fn shared(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data")
        .join(name)
}

pub fn world() -> PathBuf {
    shared("independent/corridor60.world.toml")
}

/// corridor60 up to its `FRAMES`-th scan: every topic, messages in file order.
fn base() -> RawStore {
    let store = read_raw(&shared("independent/corridor60.mcap"), &|_| {})
        .unwrap()
        .store;
    first_scans(store, FRAMES)
}

/// `store` up to its `n`-th scan.
fn first_scans(mut store: RawStore, n: usize) -> RawStore {
    let scan = store.channel_by_topic("/scan").unwrap();
    let cut = store
        .messages
        .iter()
        .enumerate()
        .filter(|(_, m)| m.channel == scan)
        .nth(n)
        .map_or(store.messages.len(), |(i, _)| i);
    store.messages.truncate(cut);
    store
}

/// `store` with every scan message changed by `change(k, scan)` (k counts scans).
fn with_scans(mut store: RawStore, change: impl Fn(usize, &mut LaserScanMsg)) -> RawStore {
    let scan = store.channel_by_topic("/scan").unwrap();
    for (k, m) in store
        .messages
        .iter_mut()
        .filter(|m| m.channel == scan)
        .enumerate()
    {
        let mut msg: LaserScanMsg = decode_cdr(&m.data).unwrap();
        change(k, &mut msg);
        m.data = encode_cdr(&msg).unwrap();
    }
    store
}

/// One broken file and what is wrong with it.
pub struct Broken {
    /// The file.
    pub path: PathBuf,
    /// What is wrong with it.
    pub what: &'static str,
}

/// Writes the corpus once per test binary.
pub fn corpus() -> &'static [Broken] {
    static CORPUS: OnceLock<(Option<tempfile::TempDir>, Vec<Broken>)> = OnceLock::new();
    &CORPUS
        .get_or_init(|| {
            let (keep, dir) = match std::env::var_os("MIRRORSCOPE_CORPUS_DIR") {
                Some(d) => {
                    std::fs::create_dir_all(&d).unwrap();
                    (None, PathBuf::from(d))
                }
                None => {
                    let t = tempfile::tempdir().unwrap();
                    let p = t.path().to_path_buf();
                    (Some(t), p)
                }
            };
            let mut files = Vec::new();
            let mut add = |name: &str, what: &'static str, store: RawStore| {
                let path = dir.join(name);
                write_mcap(&store, &path).unwrap();
                files.push(Broken { path, what });
            };
            let good = base();
            let first_stamp = {
                let scan = good.channel_by_topic("/scan").unwrap();
                let m = good.messages.iter().find(|m| m.channel == scan).unwrap();
                decode_cdr::<LaserScanMsg>(&m.data).unwrap().header.stamp
            };
            add(
                "nan_inf.mcap",
                "NaN and infinite ranges and intensities",
                with_scans(good.clone(), |_, s| {
                    for (i, r) in s.ranges.iter_mut().enumerate() {
                        *r = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY][i % 3];
                    }
                    s.intensities.iter_mut().for_each(|v| *v = f32::NAN);
                    s.range_max = f32::INFINITY;
                }),
            );
            add(
                "zero_beams.mcap",
                "scans with no beams",
                with_scans(good.clone(), |_, s| {
                    s.ranges.clear();
                    s.intensities.clear();
                }),
            );
            add(
                "beams_100k.mcap",
                "100,000 beams per scan",
                // Three scans: the model-gap workflow traces every beam several times.
                with_scans(first_scans(good.clone(), 3), |_, s| {
                    let n = 100_000;
                    s.angle_increment = std::f32::consts::TAU / n as f32;
                    s.angle_max = s.angle_min + s.angle_increment * (n - 1) as f32;
                    s.ranges = (0..n).map(|i| 2.0 + (i % 7) as f32 * 0.1).collect();
                    s.intensities = vec![100.0; n];
                }),
            );
            add(
                "time_backwards.mcap",
                "scan stamps going backwards",
                with_scans(good.clone(), |k, s| {
                    s.header.stamp.sec = first_stamp.sec - k as i32;
                }),
            );
            add(
                "duplicate_stamps.mcap",
                "every scan with the same stamp",
                with_scans(good.clone(), |_, s| s.header.stamp = first_stamp),
            );
            add(
                "mismatched_lengths.mcap",
                "intensities shorter than ranges",
                with_scans(good.clone(), |_, s| {
                    s.intensities.truncate(s.ranges.len() / 2);
                }),
            );
            add(
                "zero_increment.mcap",
                "angle increment 0 and NaN angles",
                with_scans(good.clone(), |k, s| {
                    s.angle_increment = 0.0;
                    if k % 2 == 1 {
                        s.angle_min = f32::NAN;
                    }
                }),
            );
            let mut no_poses = good.clone();
            let odom = no_poses.channel_by_topic("/odom");
            let truth = no_poses.channel_by_topic("/ground_truth/odom");
            no_poses
                .messages
                .retain(|m| Some(m.channel) != odom && Some(m.channel) != truth);
            add("missing_poses.mcap", "no poses", no_poses);
            let mut wrong = good.clone();
            let scan = wrong.channel_by_topic("/scan").unwrap();
            wrong.channels[scan].schema_name = "sensor_msgs/msg/PointCloud2".into();
            wrong.channels[scan].message_encoding = "json".into();
            add(
                "wrong_schema.mcap",
                "/scan with a PointCloud2 JSON schema",
                wrong,
            );
            // Truncated: the good file cut in the middle.
            let full = dir.join("good.mcap");
            write_mcap(&good, &full).unwrap();
            let bytes = std::fs::read(&full).unwrap();
            let cut = dir.join("truncated.mcap");
            std::fs::write(&cut, &bytes[..bytes.len() * 3 / 5]).unwrap();
            files.push(Broken {
                path: cut,
                what: "cut at 60% of its length",
            });
            let head = dir.join("header_only.mcap");
            std::fs::write(&head, &bytes[..20]).unwrap();
            files.push(Broken {
                path: head,
                what: "only the magic and part of the header",
            });
            // CARMEN: a reading cut short, and NaN readings.
            let line = |r: &str| {
                format!("FLASER 5 {r} {r} {r} {r} {r} 1.0 2.0 0.1 1.0 2.0 0.1 10.0 host 10.0\n")
            };
            let short = dir.join("short_line.log");
            std::fs::write(
                &short,
                format!("{}{}FLASER 5 1.0 1.0\n", line("1.0"), line("1.5")),
            )
            .unwrap();
            files.push(Broken {
                path: short,
                what: "a CARMEN reading cut short",
            });
            let nan = dir.join("nan_readings.log");
            std::fs::write(&nan, format!("{}{}", line("nan"), line("inf"))).unwrap();
            files.push(Broken {
                path: nan,
                what: "CARMEN readings of NaN and inf",
            });
            (keep, files)
        })
        .1
}
