//! Bad input never panics and is reported with the file, topic and problem;
//! round trips keep every byte; truncated files load their complete prefix.

mod common;

use std::path::{Path, PathBuf};

use mirrorscope::io::ros::{Header, LaserScanMsg, RosType, Time, encode_cdr, schema_text};
use mirrorscope::io::{
    IoError, TopicChoice, assemble, read_mcap_bytes, read_recording, write_mcap,
};
use mirrorscope::record::{RawChannel, RawMessage, RawStore};

fn corridor() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/independent/corridor60.mcap")
}

fn load(path: &Path) -> Result<mirrorscope::record::Recording, IoError> {
    read_recording(path, &TopicChoice::default(), &|_| {})
}

#[test]
fn round_trip_keeps_frames_and_bytes() {
    let rec = load(&corridor()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("copy.mcap");
    write_mcap(&rec.raw, &out).unwrap();
    let back = load(&out).unwrap();
    assert!(back.warnings.is_empty(), "{:?}", back.warnings);
    assert_eq!(back.len(), rec.len());
    assert!(
        back.frames == rec.frames,
        "frames differ after the round trip"
    );
    assert!(back.world == rec.world);
    for (i, c) in rec.raw.channels.iter().enumerate() {
        let j = back.raw.channel_by_topic(&c.topic).expect("channel kept");
        assert!(back.raw.channels[j] == *c, "channel {} changed", c.topic);
        let a = rec
            .raw
            .messages_of(i)
            .map(|m| (m.sequence, m.log_time, m.publish_time, &m.data));
        let b = back
            .raw
            .messages_of(j)
            .map(|m| (m.sequence, m.log_time, m.publish_time, &m.data));
        assert!(a.eq(b), "messages of {} differ", c.topic);
    }
    // Nothing but the output is left in the directory (no temporary file).
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, vec![std::ffi::OsString::from("copy.mcap")]);
}

#[test]
fn truncated_copies_load_their_complete_prefix_with_a_warning() {
    let full_bytes = std::fs::read(corridor()).unwrap();
    let full = load(&corridor()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut previous = 0;
    for fraction in [0.45, 0.6, 0.75, 0.9, 0.99] {
        let cut = (full_bytes.len() as f64 * fraction) as usize;
        let path = dir.path().join(format!("cut{cut}.mcap"));
        std::fs::write(&path, &full_bytes[..cut]).unwrap();
        let rec = load(&path).unwrap_or_else(|e| panic!("cut at {cut}: {e}"));
        assert!(!rec.warnings.is_empty(), "cut at {cut}: no warning");
        assert!(
            rec.warnings
                .iter()
                .any(|w| w.contains(&path.display().to_string()))
        );
        assert!(
            rec.len() < full.len() && rec.len() >= previous,
            "cut at {cut}: {} frames",
            rec.len()
        );
        // The frames kept are exactly the first ones of the complete file.
        assert!(
            rec.frames[..] == full.frames[..rec.len()],
            "cut at {cut}: not a prefix"
        );
        previous = rec.len();
    }
    assert!(
        previous > 200,
        "a cut at 99% keeps most frames, kept {previous}"
    );
}

#[test]
fn not_mcap_and_missing_files_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let junk = dir.path().join("junk.mcap");
    std::fs::write(&junk, b"this is not an mcap file at all").unwrap();
    let e = load(&junk).unwrap_err().to_string();
    assert!(e.contains("junk.mcap") && e.contains("not an MCAP"), "{e}");
    let e = load(&dir.path().join("missing.mcap"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.mcap"), "{e}");
    let empty_log = dir.path().join("empty.log");
    std::fs::write(&empty_log, b"ODOM 1 2\n").unwrap();
    let e = load(&empty_log).unwrap_err().to_string();
    assert!(e.contains("empty.log") && e.contains("FLASER"), "{e}");
}

fn scan_channel(topic: &str) -> RawChannel {
    RawChannel {
        topic: topic.into(),
        schema_name: RosType::LaserScan.schema_name().into(),
        schema_encoding: "ros2msg".into(),
        schema_data: schema_text(RosType::LaserScan).as_bytes().to_vec(),
        message_encoding: "cdr".into(),
        metadata: Default::default(),
    }
}

fn scan_msg(sec: i32) -> LaserScanMsg {
    LaserScanMsg {
        header: Header {
            stamp: Time { sec, nanosec: 0 },
            frame_id: "laser".into(),
        },
        angle_min: -1.0,
        angle_max: 1.0,
        angle_increment: 1.0,
        range_min: 0.1,
        range_max: 10.0,
        ranges: vec![1.0, f32::NAN, f32::INFINITY],
        intensities: vec![],
        ..Default::default()
    }
}

fn store_of(messages: Vec<Vec<u8>>) -> RawStore {
    let mut store = RawStore::default();
    store.channels.push(scan_channel("/scan"));
    for (i, data) in messages.into_iter().enumerate() {
        store.messages.push(RawMessage {
            channel: 0,
            sequence: i as u32,
            log_time: i as u64,
            publish_time: 0,
            data,
        });
    }
    store
}

#[test]
fn bad_scans_are_skipped_with_a_warning_naming_the_topic() {
    let good = scan_msg(1);
    let mut mismatched = scan_msg(2);
    mismatched.intensities = vec![1.0, 2.0];
    let mut zero_step = scan_msg(3);
    zero_step.angle_increment = 0.0;
    let mut nan_step = scan_msg(4);
    nan_step.angle_increment = f32::NAN;
    let mut corrupt = encode_cdr(&scan_msg(5)).unwrap();
    corrupt.truncate(30);
    let store = store_of(vec![
        encode_cdr(&good).unwrap(),
        encode_cdr(&mismatched).unwrap(),
        encode_cdr(&zero_step).unwrap(),
        encode_cdr(&nan_step).unwrap(),
        corrupt,
    ]);
    let rec = assemble(
        store,
        Path::new("bad.mcap"),
        &TopicChoice::default(),
        vec![],
    )
    .unwrap();
    // The mismatched scan keeps its ranges (its intensities dropped); the rest go.
    assert_eq!(rec.len(), 2, "the good scan and the mismatched one stay");
    assert!(rec.frames[1].scan.intensities.is_empty());
    assert_eq!(rec.frames[1].scan.ranges.len(), 3);
    // NaN and inf ranges are kept and read as no return.
    assert!(
        rec.frames[0].scan.is_return(0)
            && !rec.frames[0].scan.is_return(1)
            && !rec.frames[0].scan.is_return(2)
    );
    let all = rec.warnings.join("\n");
    assert!(
        all.contains("bad.mcap") && all.contains("topic /scan"),
        "{all}"
    );
    assert!(
        all.contains("2 intensities for 3 ranges: intensities dropped, ranges kept"),
        "{all}"
    );
    assert!(all.contains("angle_increment is 0"), "{all}");
    assert!(all.contains("repaired: 2 intensities"), "{all}");
    assert!(!all.contains("messages skipped in all"), "{all}");
}

#[test]
fn no_scan_topic_and_wrong_topics_are_errors() {
    let mut store = store_of(vec![]);
    store.channels[0].schema_name = "std_msgs/msg/String".into();
    store.channels[0].topic = "/chatter".into();
    let e = assemble(
        store.clone(),
        Path::new("x.mcap"),
        &TopicChoice::default(),
        vec![],
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("x.mcap") && e.contains("no scan topic") && e.contains("/chatter"),
        "{e}"
    );
    let topics = TopicChoice {
        scan: Some("/laser".into()),
        pose: None,
    };
    let e = assemble(store_of(vec![]), Path::new("x.mcap"), &topics, vec![])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("topic /laser") && e.contains("not in the file"),
        "{e}"
    );
}

/// A small recording (the first frames of corridor60) to corrupt.
fn small_mcap() -> Vec<u8> {
    let rec = load(&corridor()).unwrap();
    let limit = rec.raw.messages.iter().map(|m| m.log_time).min().unwrap() + 800_000_000;
    let mut store = rec.raw.clone();
    store.messages.retain(|m| m.log_time <= limit);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("small.mcap");
    write_mcap(&store, &path).unwrap();
    std::fs::read(&path).unwrap()
}

/// xorshift64*: deterministic and dependency-free.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

#[test]
fn thousands_of_corrupted_files_never_panic() {
    let original = small_mcap();
    let path = Path::new("corrupt.mcap");
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut ok, mut failed) = (0, 0);
    for round in 0..3000 {
        let mut bytes = original.clone();
        match round % 4 {
            // flip a few random bytes
            0 => {
                for _ in 0..1 + rng.below(8) {
                    let i = rng.below(bytes.len());
                    bytes[i] ^= 1 << rng.below(8);
                }
            }
            // write a huge length somewhere (8 bytes of 0xff or a random u64)
            1 => {
                let i = rng.below(bytes.len() - 8);
                let v = if rng.below(2) == 0 {
                    u64::MAX
                } else {
                    rng.next()
                };
                bytes[i..i + 8].copy_from_slice(&v.to_le_bytes());
            }
            // cut anywhere
            2 => bytes.truncate(rng.below(bytes.len())),
            // overwrite a run with random bytes
            _ => {
                let start = rng.below(bytes.len());
                let end = (start + 1 + rng.below(64)).min(bytes.len());
                for b in &mut bytes[start..end] {
                    *b = rng.next() as u8;
                }
            }
        }
        let result = read_mcap_bytes(&bytes, path, &|_| {})
            .and_then(|raw| assemble(raw.store, path, &TopicChoice::default(), raw.warnings));
        match result {
            Ok(_) => ok += 1,
            Err(e) => {
                assert!(
                    e.to_string().contains("corrupt.mcap"),
                    "error does not name the file: {e}"
                );
                failed += 1;
            }
        }
    }
    // Both outcomes occur: the corruption is real and the reader recovers from much of it.
    assert!(ok > 100 && failed > 100, "ok {ok}, failed {failed}");
}

/// `sensor_msgs/msg/Range` gained `variance` in ROS 2 Jazzy: the schema text decides the layout.
#[test]
fn range_layout_follows_the_schema_text() {
    use mirrorscope::io::ros::{RangeMsg, RangeWithVarianceMsg};
    let header = Header {
        stamp: Time { sec: 1, nanosec: 0 },
        frame_id: "sonar_0".into(),
    };
    let old = RangeMsg {
        header: header.clone(),
        field_of_view: 0.4,
        min_range: 0.1,
        max_range: 5.0,
        range: 2.5,
        ..Default::default()
    };
    let jazzy = RangeWithVarianceMsg {
        header,
        field_of_view: 0.4,
        min_range: 0.1,
        max_range: 5.0,
        range: 3.5,
        variance: 0.01,
        ..Default::default()
    };
    let old_schema = schema_text(RosType::Range).to_string();
    let jazzy_schema =
        old_schema.replacen("float32 range\n", "float32 range\nfloat32 variance\n", 1);
    assert_ne!(old_schema, jazzy_schema);
    for (schema, data, expected) in [
        (old_schema, encode_cdr(&old).unwrap(), 2.5f32),
        (jazzy_schema, encode_cdr(&jazzy).unwrap(), 3.5f32),
    ] {
        let mut store = store_of(vec![encode_cdr(&scan_msg(1)).unwrap()]);
        store.channels.push(RawChannel {
            topic: "/sonar/0".into(),
            schema_name: RosType::Range.schema_name().into(),
            schema_encoding: "ros2msg".into(),
            schema_data: schema.into_bytes(),
            message_encoding: "cdr".into(),
            metadata: Default::default(),
        });
        store.messages.insert(
            0,
            RawMessage {
                channel: 1,
                sequence: 0,
                log_time: 0,
                publish_time: 0,
                data,
            },
        );
        let rec = assemble(store, Path::new("s.mcap"), &TopicChoice::default(), vec![]).unwrap();
        assert!(rec.warnings.is_empty(), "{:?}", rec.warnings);
        assert_eq!(rec.frames[0].sonar.len(), 1);
        assert_eq!(rec.frames[0].sonar[0].range, expected);
    }
}

#[test]
fn progressive_read_shows_a_prefix_first() {
    use mirrorscope::io::read_recording_progressive;
    let mut firsts = Vec::new();
    let full =
        read_recording_progressive(&corridor(), &TopicChoice::default(), &|_| {}, &mut |r| {
            firsts.push(r)
        })
        .unwrap();
    // corridor60 has three chunks: the beginning is the first one's frames.
    let first = common::the_one_beginning(&firsts, full.len());
    assert!(
        first.frames[..first.len() - 1] == full.frames[..first.len() - 1],
        "not a prefix"
    );
    assert!(first.world == full.world && first.laser_mount == full.laser_mount);
}

#[test]
fn file_kind_follows_the_content_not_only_the_name() {
    let dir = tempfile::tempdir().unwrap();
    let log =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/carmen/aces-corrected.log.gz");
    let renamed = dir.path().join("aces.dat");
    std::fs::copy(&log, &renamed).unwrap();
    assert_eq!(load(&renamed).unwrap().len(), 440);
    let mcap_as_log = dir.path().join("corridor.log");
    std::fs::copy(corridor(), &mcap_as_log).unwrap();
    assert_eq!(load(&mcap_as_log).unwrap().len(), 399);
    let text = dir.path().join("notes.mcap");
    std::fs::write(&text, "FLASER 2 1.0\n").unwrap();
    let e = load(&text).unwrap_err().to_string();
    assert!(e.contains("notes.mcap") && e.contains("FLASER"), "{e}");
}

/// Inputs the fuzzer (`fuzz/`, docs/fuzzing.md) crashed the reader with, kept
/// as regressions: each is a clear error naming the file, in the library and
/// from the command line (exit 1, no panic message).
#[test]
fn fuzzer_finds_stay_errors() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz-crashes");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let err = load(&path).expect_err(&name).to_string();
        assert!(err.contains(&name), "{err}");
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_mirrorscope"))
            .args(["info", &path.display().to_string()])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name}: {stderr}");
        assert!(
            stderr.contains(&name) && !stderr.contains("panicked"),
            "{stderr}"
        );
        seen += 1;
    }
    assert!(seen >= 1);
}
