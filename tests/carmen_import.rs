//! Every CARMEN log in ../shared/data/carmen imports with the published scan counts.

use std::path::{Path, PathBuf};

use mirrorscope::io::{TopicChoice, read_recording, write_mcap};

fn carmen(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/carmen")
        .join(format!("{name}-corrected.log.gz"))
}

#[test]
fn scan_counts_and_beams() {
    // (log, scans, beams per scan) -- counts from the Radish logs' FLASER lines.
    for (name, scans, beams) in [
        ("intel", 910, 180),
        ("aces", 440, 180),
        ("csail", 406, 361),
        ("fhw", 488, 180),
        ("freiburg-079", 4791, 360),
    ] {
        let rec = read_recording(&carmen(name), &TopicChoice::default(), &|_| {}).unwrap();
        assert_eq!(rec.len(), scans, "{name}");
        assert!(rec.frames.iter().all(|f| f.scan.len() == beams), "{name}");
        assert_eq!(
            rec.frames_with_pose(),
            scans,
            "{name}: every FLASER carries a pose"
        );
        assert_eq!(rec.pose_topic.as_deref(), Some("/pose"));
        // Stamps strictly increase (csail prints them with 6 digits; they are spread).
        assert!(
            rec.frames.windows(2).all(|w| w[0].stamp_ns < w[1].stamp_ns),
            "{name}"
        );
        let s = &rec.frames[0].scan;
        // 180 degrees from -90 degrees (csail's PARAM says 3.14159 rad).
        assert!(
            (s.beam_angle(0) + std::f64::consts::FRAC_PI_2).abs() < 1e-5,
            "{name}"
        );
        assert!(
            (s.beam_angle(beams - 1) - std::f64::consts::FRAC_PI_2).abs() < 1e-5,
            "{name}"
        );
        assert!(!s.has_intensities());
    }
}

#[test]
fn max_range_readings_are_no_return() {
    let rec = read_recording(&carmen("intel"), &TopicChoice::default(), &|_| {}).unwrap();
    // The intel log codes "no return" as 81.83; the real returns stay below 26 m.
    let mut coded = 0;
    for f in &rec.frames {
        for (i, &r) in f.scan.ranges.iter().enumerate() {
            if (r - 81.83).abs() < 1e-3 {
                coded += 1;
                assert!(!f.scan.is_return(i));
            } else if r > 0.0 && r < 26.0 {
                assert!(f.scan.is_return(i));
            }
        }
    }
    assert_eq!(
        coded, 4172,
        "count of 81.83 readings in the log (zcat | grep FLASER)"
    );
}

#[test]
fn import_then_read_gives_the_same_frames() {
    let rec = read_recording(&carmen("aces"), &TopicChoice::default(), &|_| {}).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("aces.mcap");
    write_mcap(&rec.raw, &out).unwrap();
    let back = read_recording(&out, &TopicChoice::default(), &|_| {}).unwrap();
    assert!(
        back.frames == rec.frames,
        "frames differ after the round trip"
    );
    for (i, c) in rec.raw.channels.iter().enumerate() {
        let j = back.raw.channel_by_topic(&c.topic).expect("channel kept");
        assert!(back.raw.channels[j] == *c, "channel {} changed", c.topic);
        let a: Vec<_> = rec.raw.messages_of(i).collect();
        let b: Vec<_> = back
            .raw
            .messages_of(j)
            .map(|m| (m.sequence, m.log_time, &m.data))
            .collect();
        assert!(
            a.iter()
                .map(|m| (m.sequence, m.log_time, &m.data))
                .eq(b.into_iter()),
            "{} differs",
            c.topic
        );
    }
}
