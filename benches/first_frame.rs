//! Time until the first frame of a 1 GB recording is ready to show (the
//! viewer's progressive load), and the time to read all of it.
//!
//! `cargo bench --bench first_frame`. The 1 GB file is made once from
//! corridor60 (its frames repeated with shifted stamps) under
//! `target/bench-data/` and reused.
//!
//! Then the viewer itself (headless, egui_kittest, no GPU) opens the file
//! and is scrubbed to a random frame at every step while it loads and after:
//! the longest step is the longest the window would freeze. Printed, and
//! checked against 100 ms (a stall a user would feel).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group};
use mirrorscope::io::ros::{LaserScanMsg, OdometryMsg, Time, decode_cdr, encode_cdr};
use mirrorscope::io::{TopicChoice, read_raw, read_recording_progressive, write_mcap};
use mirrorscope::record::{RawMessage, RawStore};

/// 1 GB under `cargo bench`; 8 MB when `cargo test --all-targets` runs the
/// benchmark once as a test (cargo passes `--bench` only to real runs).
fn target_bytes() -> u64 {
    if std::env::args().any(|a| a == "--bench") {
        1 << 30
    } else {
        8 << 20
    }
}

fn synthetic_recording() -> PathBuf {
    let target = target_bytes();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bench-data");
    let path = dir.join(format!("synthetic-{}mb.mcap", target >> 20));
    if std::fs::metadata(&path)
        .map(|m| m.len() >= target)
        .unwrap_or(false)
    {
        return path;
    }
    std::fs::create_dir_all(&dir).unwrap();
    let src =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent/corridor60.mcap");
    let base = read_raw(&src, &|_| {}).unwrap().store;
    let src_len = std::fs::metadata(&src).unwrap().len();
    let repeats = target.div_ceil(src_len) + 1;
    let span_ns: u64 = 40_000_000_000; // corridor60 lasts under 40 s
    let mut store = RawStore {
        released_counts: None,
        channels: base.channels.clone(),
        messages: Vec::new(),
    };
    let once: Vec<&RawMessage> = base
        .messages
        .iter()
        .filter(|m| is_static(&base, m))
        .collect();
    store.messages.extend(once.into_iter().cloned());
    for k in 0..repeats {
        let shift = k * span_ns;
        for m in base.messages.iter().filter(|m| !is_static(&base, m)) {
            let mut m = m.clone();
            m.log_time += shift;
            m.publish_time += shift;
            m.data = shifted(&base, &m, shift as i64);
            store.messages.push(m);
        }
    }
    write_mcap(&store, &path).unwrap();
    path
}

fn is_static(store: &RawStore, m: &RawMessage) -> bool {
    let t = &store.channels[m.channel].topic;
    t == "/tf_static" || t == "/ground_truth/world"
}

fn shift_time(t: Time, ns: i64) -> Time {
    Time::from_ns(t.to_ns() + ns)
}

fn shifted(store: &RawStore, m: &RawMessage, ns: i64) -> Vec<u8> {
    match store.channels[m.channel].schema_name.as_str() {
        "sensor_msgs/msg/LaserScan" => {
            let mut s: LaserScanMsg = decode_cdr(&m.data).unwrap();
            s.header.stamp = shift_time(s.header.stamp, ns);
            encode_cdr(&s).unwrap()
        }
        "nav_msgs/msg/Odometry" => {
            let mut o: OdometryMsg = decode_cdr(&m.data).unwrap();
            o.header.stamp = shift_time(o.header.stamp, ns);
            encode_cdr(&o).unwrap()
        }
        _ => m.data.clone(),
    }
}

fn first_frame(c: &mut Criterion) {
    let path = synthetic_recording();
    let mut group = c.benchmark_group("open_1gb");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(30));
    // Time from opening the file until the beginning (with its first frame) is handed over.
    group.bench_function("first_frame", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let start = Instant::now();
                let mut first_at = None;
                read_recording_progressive(&path, &TopicChoice::default(), &|_| {}, &mut |r| {
                    assert!(!r.is_empty());
                    first_at = Some(start.elapsed());
                })
                .unwrap();
                total += first_at.expect("a first frame");
            }
            total
        })
    });
    group.finish();
}

criterion_group!(benches, first_frame);

/// Step times of the viewer scrubbed to a random frame at every step, while
/// the file loads and for as long again after, in ms: (median, p99, max, steps).
fn scrub_steps(path: &Path) -> ([f64; 3], usize, [f64; 3], usize, Duration) {
    use egui_kittest::Harness;
    use mirrorscope::app::Viewer;
    let mut h = Harness::builder()
        .with_size((1280.0, 800.0))
        .with_max_steps(1)
        .build_ui_state(|ui, v: &mut Viewer| v.ui(ui), Viewer::new());
    let ctx = h.ctx.clone();
    let start = Instant::now();
    h.state_mut().open(path.to_path_buf(), &ctx);
    let (mut loading, mut after) = (Vec::new(), Vec::new());
    let mut loaded_at = None;
    let mut rng: u64 = 0x9e37_79b9_7f4a_7c15;
    loop {
        let len = h.state().pipeline().map_or(0, |p| p.len());
        if len > 0 {
            rng = rng
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            h.state_mut().timeline.frame = (rng >> 33) as usize % len;
        }
        let t = Instant::now();
        h.step();
        let ms = t.elapsed().as_secs_f64() * 1e3;
        if h.state().is_loading() {
            loading.push(ms);
        } else {
            let at = *loaded_at.get_or_insert(start.elapsed());
            after.push(ms);
            if start.elapsed() > at * 2 + Duration::from_secs(2) {
                break;
            }
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let stats = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        if v.is_empty() {
            return [0.0; 3];
        }
        [v[v.len() / 2], v[v.len() * 99 / 100], v[v.len() - 1]]
    };
    let (nl, na) = (loading.len(), after.len());
    (
        stats(&mut loading),
        nl,
        stats(&mut after),
        na,
        loaded_at.unwrap_or_default(),
    )
}

fn main() {
    benches();
    let path = synthetic_recording();
    let (loading, nl, after, na, loaded) = scrub_steps(&path);
    eprintln!(
        "viewer scrubbing {}: whole file after {:.1} s; step ms while loading median {:.1} p99 {:.1} max {:.1} ({nl} steps); after median {:.1} p99 {:.1} max {:.1} ({na} steps)",
        path.display(),
        loaded.as_secs_f64(),
        loading[0],
        loading[1],
        loading[2],
        after[0],
        after[1],
        after[2],
    );
    // Debug builds (cargo test runs this once) are slower: the bound is for real runs.
    if std::env::args().any(|a| a == "--bench") {
        assert!(
            loading[2] < 100.0 && after[2] < 100.0,
            "the viewer froze for over 100 ms while scrubbing"
        );
    }
    criterion::Criterion::default()
        .configure_from_args()
        .final_summary();
}
