//! `mirrorscope info`: what a recording holds.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::record::{INTENSITY_SCALE_MAX, Recording};

/// One topic's line.
#[derive(Debug, Serialize)]
pub struct TopicInfo {
    /// Topic.
    pub topic: String,
    /// Schema name.
    #[serde(rename = "type")]
    pub type_name: String,
    /// Message encoding.
    pub encoding: String,
    /// Messages.
    pub messages: usize,
}

/// The laser's mount on the robot (`base_link` -> the scans' frame).
#[derive(Debug, Serialize)]
pub struct MountInfo {
    /// Ahead of the robot's origin, m.
    pub x: f64,
    /// Left of it, m.
    pub y: f64,
    /// The heading of the laser's x axis, degrees anticlockwise.
    pub yaw_deg: f64,
    /// Whether the laser is mounted upside down (it sweeps clockwise as the
    /// robot sees it; its scans are read turned over).
    pub upside_down: bool,
}

/// Everything `info` reports.
#[derive(Debug, Serialize)]
pub struct InfoSummary {
    /// The file.
    pub recording: String,
    /// Topics in file order.
    pub topics: Vec<TopicInfo>,
    /// Seconds from the first to the last scan.
    pub duration_s: f64,
    /// Scans (frames).
    pub frames: usize,
    /// Frames with a pose.
    pub frames_with_pose: usize,
    /// The scan topic.
    pub scan_topic: String,
    /// Every topic the scans may be read from (`--scan-topic`).
    pub scan_topics: Vec<String>,
    /// Every topic the poses may be read from (`--pose-topic`): odometry,
    /// pose estimates, moving transforms.
    pub pose_sources: Vec<String>,
    /// The pose topic, if any.
    pub pose_topic: Option<String>,
    /// The frames the poses place, when the messages say: the fixed frame
    /// (`map`, `odom`) and the robot's (`base_link`).
    pub pose_frames: Option<[String; 2]>,
    /// Beams per scan -> number of scans with that many.
    pub beams_per_scan: BTreeMap<usize, usize>,
    /// Whether the scans carry intensities.
    pub intensities: bool,
    /// The least and greatest finite intensity over all scans (null without).
    pub intensity_range: Option<[f32; 2]>,
    /// The longest time from a sweep's first beam to its last, seconds
    /// (`(beams - 1) * time_increment`; 0 when the scans give no beam times):
    /// how far the robot moves while it sweeps, what `[laser] deskew` undoes.
    pub sweep_duration_s: f64,
    /// The laser's mount on the robot, as `/tf_static` gives it.
    pub laser_mount: MountInfo,
    /// Whether the recording carries a world.
    pub world: bool,
    /// Warnings while reading.
    pub warnings: Vec<String>,
}

/// Builds the summary.
pub fn summary(rec: &Recording) -> InfoSummary {
    let topics = rec
        .raw
        .channels
        .iter()
        .enumerate()
        .map(|(i, c)| TopicInfo {
            topic: c.topic.clone(),
            type_name: c.schema_name.clone(),
            encoding: c.message_encoding.clone(),
            messages: rec.raw.count_of(i),
        })
        .collect();
    let mut beams_per_scan = BTreeMap::new();
    let mut intensity_range: Option<[f32; 2]> = None;
    let mut sweep_duration_s: f64 = 0.0;
    // A paged recording's scans are read from the file here, one at a time.
    for i in 0..rec.len() {
        let scan = rec.scan(i);
        let sweep = scan.beam_time(scan.len().saturating_sub(1)).abs();
        if sweep.is_finite() {
            sweep_duration_s = sweep_duration_s.max(sweep);
        }
        *beams_per_scan.entry(scan.len()).or_insert(0) += 1;
        if let Some([lo, hi]) = scan.intensity_range() {
            let [a, b] = intensity_range.unwrap_or([lo, hi]);
            intensity_range = Some([a.min(lo), b.max(hi)]);
        }
    }
    InfoSummary {
        recording: rec.source.clone(),
        topics,
        duration_s: rec.duration_s(),
        frames: rec.len(),
        frames_with_pose: rec.frames_with_pose(),
        scan_topic: rec.scan_topic.clone(),
        scan_topics: crate::io::scan_topics(&rec.raw),
        pose_sources: crate::io::pose_sources(&rec.raw),
        pose_topic: rec.pose_topic.clone(),
        pose_frames: rec.pose_frames.clone().map(|(a, b)| [a, b]),
        beams_per_scan,
        intensities: rec.has_intensities(),
        intensity_range,
        sweep_duration_s,
        laser_mount: MountInfo {
            x: rec.laser_mount.x,
            y: rec.laser_mount.y,
            yaw_deg: rec.laser_mount.yaw.to_degrees(),
            upside_down: rec.laser_upside_down,
        },
        world: rec.world.is_some(),
        warnings: rec.warnings.clone(),
    }
}

/// What puts intensities whose largest is `hi` on the 8-bit scale, for
/// `info` and `run`'s warnings.
pub(super) fn scale_hint(hi: f32) -> String {
    let k = crate::record::intensity_scale_for(hi).unwrap_or(1.0);
    let k = if k >= 1.0 {
        format!("{k:.2}")
    } else {
        format!("{k:.6}")
    };
    format!(
        "if {hi} is the laser's saturation, `[laser] intensity_scale = {k}` in the parameters puts it at 255"
    )
}

/// The human-readable form.
pub fn text(rec: &Recording) -> String {
    let s = summary(rec);
    let mut out = format!("recording   {}\n", s.recording);
    out += &format!("duration    {:.3} s\n", s.duration_s);
    out += &format!(
        "frames      {} ({} with a pose)\n",
        s.frames, s.frames_with_pose
    );
    // The others a flag may pick, so that a second laser or a /tf is not missed.
    let others = |all: &[String], shown: Option<&str>| {
        let rest: Vec<&str> = all
            .iter()
            .map(String::as_str)
            .filter(|t| Some(*t) != shown)
            .collect();
        if rest.is_empty() {
            String::new()
        } else {
            format!(" (also: {})", rest.join(", "))
        }
    };
    out += &format!(
        "scan topic  {}{}\n",
        s.scan_topic,
        others(&s.scan_topics, Some(&s.scan_topic))
    );
    out += &format!(
        "pose topic  {}{}\n",
        rec.pose_source_text(),
        others(&s.pose_sources, s.pose_topic.as_deref())
    );
    let beams: Vec<String> = s
        .beams_per_scan
        .iter()
        .map(|(b, n)| format!("{b} beams x {n}"))
        .collect();
    out += &format!("beams/scan  {}\n", beams.join(", "));
    out += &format!(
        "intensities {}\n",
        match (s.intensities, s.intensity_range) {
            (false, _) => "no".to_string(),
            (true, None) => "yes (none finite)".to_string(),
            (true, Some([lo, hi])) if hi > INTENSITY_SCALE_MAX => format!(
                "yes, {lo} to {hi}: beyond the 8-bit scale (0-255) Zhu et al.'s threshold is on; {}",
                scale_hint(hi)
            ),
            (true, Some([lo, hi])) if hi > 0.0 && hi <= 1.0 => format!(
                "yes, {lo} to {hi}: a fraction of the 8-bit scale (0-255) Zhu et al.'s threshold is on; {}",
                scale_hint(hi)
            ),
            (true, Some([lo, hi])) => format!("yes, {lo} to {hi}"),
        }
    );
    out += &if s.sweep_duration_s > 0.0 {
        format!(
            "sweep       {:.4} s from first to last beam (placed by the pose at each beam's time with [laser] deskew)\n",
            s.sweep_duration_s
        )
    } else {
        "sweep       no beam times (time_increment 0): placed by the scan's stamp\n".to_string()
    };
    out += &format!("laser mount {}\n", rec.laser_mount_text());
    out += &format!("world       {}\n", if s.world { "yes" } else { "no" });
    out += "topics\n";
    let width = s.topics.iter().map(|t| t.topic.len()).max().unwrap_or(0);
    for t in &s.topics {
        out += &format!(
            "  {:<width$}  {:>7}  {} ({})\n",
            t.topic, t.messages, t.type_name, t.encoding
        );
    }
    out
}
