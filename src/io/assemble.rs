//! Decoding a [`RawStore`] into a [`Recording`]: scans become frames, poses are
//! interpolated at each scan's stamp, mounts come from `/tf_static`, sonar
//! readings are attached to the frame they belong to, the world is parsed.

use std::path::Path;

use super::IoError;
use super::mounts::{BODY_FRAME, decode_mounts};
use super::ros::{
    LaserScanMsg, OdometryMsg, PoseWithCovarianceStampedMsg, RangeMsg, RangeWithVarianceMsg,
    RosType, TfBuffer, decode_cdr, frame_name, range_has_variance,
};
use super::transforms::{TF_STATIC_TOPIC, read_transforms, tf_channel, tf_poses};
use crate::record::{
    Frame, PoseTrack, RawChannel, RawMessage, RawStore, Recording, Scan, SonarReading, World,
};

/// Which topics to use; `None` means the defaults of the spec.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct TopicChoice {
    /// Scan topic (default `/scan`, else the first `LaserScan` channel).
    pub scan: Option<String>,
    /// Pose topic (default: `/ground_truth/odom`, `/pose`, `/odom`, in this
    /// order, else `/tf`); a `tf2_msgs/msg/TFMessage` topic composes the
    /// poses from the transforms.
    pub pose: Option<String>,
}

/// Default pose sources, in the order of the spec.
pub const POSE_TOPICS: [&str; 3] = ["/ground_truth/odom", "/pose", "/odom"];

/// The world channel.
pub const WORLD_TOPIC: &str = "/ground_truth/world";

/// How long a sonar reading stays "of that moment" before a scan (ns).
const SONAR_MAX_AGE_NS: i64 = 500_000_000;

pub(super) fn ros_type(c: &RawChannel) -> Option<RosType> {
    (c.message_encoding == "cdr")
        .then(|| RosType::from_schema_name(&c.schema_name))
        .flatten()
}

/// Builds the recording. Messages that do not decode are skipped with a warning
/// naming the topic and what is wrong (at most a few per topic, then a count).
pub fn assemble(
    raw: RawStore,
    path: &Path,
    topics: &TopicChoice,
    warnings: Vec<String>,
) -> Result<Recording, IoError> {
    let scan_channel = choose_scan_channel(&raw, path, topics)?;
    let mut scans = ScanDecoder::new(path, &raw.channels[scan_channel].topic, false);
    for m in raw.messages_of(scan_channel) {
        scans.push(m);
    }
    assemble_with(raw, path, topics, warnings, scans)
}

/// Decodes a recording's scan messages one at a time, into frames (with
/// their scans, or, `strip`ped, with everything but the ranges and
/// intensities: a recording read again for them as needed) and what was
/// wrong with them.
#[derive(Clone)]
pub(crate) struct ScanDecoder {
    topic: String,
    /// Whether scans are stripped as they are decoded (see [`ScanDecoder::strip_from_now`]).
    strip: bool,
    /// The frames so far, in message order, poses and sonar not yet attached.
    pub frames: Vec<Frame>,
    messages: usize,
    first_problem: Option<String>,
    problems: ProblemLog,
    /// Whether a usable scan carried intensities.
    pub saw_intensities: bool,
    /// Whether each scan is turned over as it is decoded ([`Scan::turn_over`]):
    /// a laser mounted upside down, once the first read has found it so.
    pub upside_down: bool,
}

impl ScanDecoder {
    /// A decoder for the scans of `topic` in the file `path`.
    pub(crate) fn new(path: &Path, topic: &str, strip: bool) -> Self {
        ScanDecoder {
            topic: topic.to_string(),
            strip,
            frames: Vec::new(),
            messages: 0,
            first_problem: None,
            problems: ProblemLog::new(&path.display().to_string()),
            saw_intensities: false,
            upside_down: false,
        }
    }

    /// Decodes the next scan message; its scan when it can be used (a frame).
    pub(crate) fn push(&mut self, m: &RawMessage) -> Option<&Scan> {
        self.messages += 1;
        let topic = &self.topic;
        let msg: LaserScanMsg = match decode_cdr(&m.data) {
            Ok(msg) => msg,
            Err(e) => {
                self.first_problem.get_or_insert_with(|| e.to_string());
                self.problems.push(topic, m.log_time, &e.to_string());
                return None;
            }
        };
        match scan_from_msg(msg) {
            Ok((note, stamp_ns, mut scan)) => {
                if let Some(note) = note {
                    self.problems.repaired(topic, m.log_time, &note);
                }
                self.saw_intensities |= scan.has_intensities();
                if self.upside_down {
                    scan.turn_over();
                }
                if self.strip {
                    scan.ranges = Vec::new();
                    scan.intensities = Vec::new();
                }
                self.frames.push(Frame {
                    stamp_ns,
                    scan,
                    pose: None,
                    sonar: Vec::new(),
                });
                self.frames.last().map(|f| &f.scan)
            }
            Err(why) => {
                self.first_problem.get_or_insert_with(|| why.clone());
                self.problems.push(topic, m.log_time, &why);
                None
            }
        }
    }

    /// Strips the frames decoded so far and every later one.
    pub(crate) fn strip_from_now(&mut self) {
        self.strip = true;
        for f in &mut self.frames {
            f.scan.ranges = Vec::new();
            f.scan.intensities = Vec::new();
        }
    }

    /// Scan messages given so far.
    pub(crate) fn messages(&self) -> usize {
        self.messages
    }

    /// Decodes the next scan message without keeping it: its scan when it can be used.
    pub(crate) fn take(&mut self, m: &RawMessage) -> Option<Scan> {
        self.push(m)?;
        self.frames.pop().map(|f| f.scan)
    }
}

/// [`assemble`] with the scans already decoded (`scans`, of the channel
/// [`choose_scan_channel`] picks); `raw` needs none of the scan messages.
pub(crate) fn assemble_with(
    raw: RawStore,
    path: &Path,
    topics: &TopicChoice,
    mut warnings: Vec<String>,
    scans: ScanDecoder,
) -> Result<Recording, IoError> {
    let name = path.display().to_string();
    let mut problems = ProblemLog::new(&name);
    let pose_source = choose_pose_source(&raw, path, topics)?;
    let moving = match pose_source {
        Some(PoseSource::Tf(c)) => Some(c),
        _ => tf_channel(&raw),
    };
    let transforms = read_transforms(&raw, moving, &mut problems);
    let mut sonar = decode_sonar(&raw, &mut problems);
    sonar.sort_by_key(|r| r.stamp_ns);

    let ScanDecoder {
        topic,
        mut frames,
        messages,
        first_problem,
        problems: scan_problems,
        upside_down: turned_already,
        ..
    } = scans;
    problems.append(scan_problems);
    if frames.is_empty() && messages > 0 {
        return Err(IoError::Topic {
            path: path.to_path_buf(),
            topic,
            problem: format!(
                "none of its {messages} scans can be used (the first: {})",
                first_problem.unwrap_or_default()
            ),
        });
    }
    warnings.extend(stamp_order_warnings(&name, &frames));
    let lasers = scan_topics(&raw);
    if topics.scan.is_none() && topic != "/scan" && lasers.len() > 1 {
        warnings.push(format!(
            "{name}: no /scan, and {} laser topics ({}): {topic} is read; --scan-topic (or the side panel) picks another",
            lasers.len(),
            lasers.join(", ")
        ));
    }
    frames.sort_by_key(|f| f.stamp_ns);
    let laser_frame = frames.first().map_or("laser", |f| f.scan.frame_id.as_str());
    let poses = decode_pose_source(&raw, pose_source, &transforms, laser_frame, &mut problems);
    warnings.extend(poses.warnings(&name, &raw, &transforms, topics));
    let sources = transform_sources(&raw, moving);
    let mounts = decode_mounts(
        &transforms,
        &sources,
        &name,
        laser_frame,
        poses.frames.as_ref().map(|f| f.1.as_str()),
        frames.first().map(|f| f.stamp_ns),
    );
    warnings.extend(mounts.warnings);
    let track = poses.track;
    for f in &mut frames {
        // (The first read decodes before the mounts are known: never turned yet.)
        if mounts.laser_upside_down && !turned_already {
            f.scan.turn_over();
        }
        f.pose = track.at(f.stamp_ns);
        f.sonar = sonar_of_moment(&sonar, f.stamp_ns);
    }
    if poses.topic.is_some() && !frames.is_empty() {
        let without = frames.iter().filter(|f| f.pose.is_none()).count();
        if without > 0 {
            warnings.push(format!(
                "{name}: {without} of {} scans lie outside the pose stream and have no pose",
                frames.len()
            ));
        }
    }

    let world = decode_world(&raw, path)?;
    warnings.extend(problems.finish());
    Ok(Recording {
        source: name,
        frames,
        scan_topic: topic,
        pose_topic: poses.topic,
        pose_frames: poses.frames,
        poses: track,
        laser_mount: mounts.laser,
        laser_upside_down: mounts.laser_upside_down,
        laser_calibration: Default::default(),
        sonar_mounts: mounts.sonars,
        world,
        raw,
        raw_indexed: false,
        warnings,
        scans: None,
    })
}

/// Warnings for scans whose stamps go backwards or repeat, in file order
/// (the frames are then sorted by stamp; a repeated stamp keeps file order).
fn stamp_order_warnings(name: &str, frames: &[Frame]) -> Vec<String> {
    let (mut back, mut same, mut first_back) = (0usize, 0usize, None);
    for (k, w) in frames.windows(2).enumerate() {
        if w[1].stamp_ns < w[0].stamp_ns {
            back += 1;
            first_back.get_or_insert(k + 1);
        } else if w[1].stamp_ns == w[0].stamp_ns {
            same += 1;
        }
    }
    let mut out = Vec::new();
    if let Some(k) = first_back {
        out.push(format!(
            "{name}: scan stamps go backwards {back} time(s) in file order (first at scan {k}); frames are sorted by stamp"
        ));
    }
    if same > 0 {
        out.push(format!(
            "{name}: {same} scan(s) repeat the stamp of the scan before them; they keep file order"
        ));
    }
    out
}

fn topic_list(raw: &RawStore) -> String {
    // With their types: "/scan" of the wrong type is the usual surprise.
    let t: Vec<String> = raw
        .channels
        .iter()
        .map(|c| {
            let schema = if c.schema_name.is_empty() {
                "no schema"
            } else {
                c.schema_name.as_str()
            };
            format!("{} ({schema}, {})", c.topic, c.message_encoding)
        })
        .collect();
    if t.is_empty() {
        "none".into()
    } else {
        t.join(", ")
    }
}

pub(crate) fn choose_scan_channel(
    raw: &RawStore,
    path: &Path,
    topics: &TopicChoice,
) -> Result<usize, IoError> {
    let is_scan = |c: &RawChannel| ros_type(c) == Some(RosType::LaserScan);
    if let Some(t) = &topics.scan {
        let i = raw.channel_by_topic(t).ok_or_else(|| IoError::Topic {
            path: path.to_path_buf(),
            topic: t.clone(),
            problem: format!("not in the file (topics: {})", topic_list(raw)),
        })?;
        if !is_scan(&raw.channels[i]) {
            return Err(IoError::Topic {
                path: path.to_path_buf(),
                topic: t.clone(),
                problem: format!(
                    "is {} ({}), not sensor_msgs/msg/LaserScan (cdr)",
                    raw.channels[i].schema_name, raw.channels[i].message_encoding
                ),
            });
        }
        return Ok(i);
    }
    raw.channel_by_topic("/scan")
        .filter(|&i| is_scan(&raw.channels[i]))
        .or_else(|| raw.channels.iter().position(is_scan))
        .ok_or_else(|| IoError::NoScanTopic {
            path: path.to_path_buf(),
            topics: topic_list(raw),
        })
}

/// The topics of `raw` that hold laser scans, in channel order: what a scan
/// topic may be chosen from. (By channel: a recording shown may have let
/// its messages go.)
pub fn scan_topics(raw: &RawStore) -> Vec<String> {
    raw.channels
        .iter()
        .filter(|c| ros_type(c) == Some(RosType::LaserScan))
        .map(|c| c.topic.clone())
        .collect()
}

/// The topics of `raw` poses may be read from, in channel order: odometry,
/// pose estimates, and moving transforms (`/tf`).
pub fn pose_sources(raw: &RawStore) -> Vec<String> {
    raw.channels
        .iter()
        .filter(|c| {
            let tf = ros_type(c) == Some(RosType::TfMessage) && c.topic != TF_STATIC_TOPIC;
            is_pose_type(c) || tf
        })
        .map(|c| c.topic.clone())
        .collect()
}

fn is_pose_type(c: &RawChannel) -> bool {
    matches!(
        ros_type(c),
        Some(RosType::Odometry | RosType::PoseWithCovarianceStamped)
    )
}

/// Where a recording's poses come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PoseSource {
    /// An `Odometry` or `PoseWithCovarianceStamped` channel.
    Topic(usize),
    /// A `TFMessage` channel (`/tf`): the poses composed from the transforms.
    Tf(usize),
}

/// The pose source: the topic named, else the first of [`POSE_TOPICS`]
/// with messages, else `/tf` (poses composed from the transforms).
fn choose_pose_source(
    raw: &RawStore,
    path: &Path,
    topics: &TopicChoice,
) -> Result<Option<PoseSource>, IoError> {
    if let Some(t) = &topics.pose {
        let i = raw.channel_by_topic(t).ok_or_else(|| IoError::Topic {
            path: path.to_path_buf(),
            topic: t.clone(),
            problem: format!("not in the file (topics: {})", topic_list(raw)),
        })?;
        let c = &raw.channels[i];
        if is_pose_type(c) {
            return Ok(Some(PoseSource::Topic(i)));
        }
        if ros_type(c) == Some(RosType::TfMessage) {
            if c.topic == TF_STATIC_TOPIC {
                return Err(IoError::Topic {
                    path: path.to_path_buf(),
                    topic: t.clone(),
                    problem: "holds the static transforms (the mounts), which place no robot: --pose-topic /tf reads the moving ones".into(),
                });
            }
            return Ok(Some(PoseSource::Tf(i)));
        }
        return Err(IoError::Topic {
            path: path.to_path_buf(),
            topic: t.clone(),
            problem: format!(
                "is {}, not nav_msgs/msg/Odometry, geometry_msgs/msg/PoseWithCovarianceStamped or tf2_msgs/msg/TFMessage",
                c.schema_name
            ),
        });
    }
    let topic = POSE_TOPICS.iter().find_map(|t| {
        raw.channel_by_topic(t)
            .filter(|&i| is_pose_type(&raw.channels[i]) && raw.count_of(i) > 0)
    });
    Ok(topic
        .map(PoseSource::Topic)
        .or_else(|| tf_channel(raw).map(PoseSource::Tf)))
}

/// What the transforms were read from, for the mounts' warnings.
fn transform_sources(raw: &RawStore, moving: Option<usize>) -> String {
    let statics = raw
        .channel_by_topic(TF_STATIC_TOPIC)
        .filter(|&c| ros_type(&raw.channels[c]) == Some(RosType::TfMessage))
        .map(|_| TF_STATIC_TOPIC.to_string());
    let moving = moving.map(|c| raw.channels[c].topic.clone());
    let both: Vec<String> = statics.into_iter().chain(moving).collect();
    both.join(" and ")
}

/// The poses read, and where from.
struct Poses {
    track: PoseTrack,
    /// The pose source's topic.
    topic: Option<String>,
    /// (fixed frame, robot frame), when the messages say.
    frames: Option<(String, String)>,
    /// The source was a transforms topic (named) that placed no frame of the robot.
    tf_placed_nothing: Option<String>,
    /// The source is wheel odometry (`/odom`).
    odometry: bool,
}

fn decode_pose_source(
    raw: &RawStore,
    source: Option<PoseSource>,
    transforms: &TfBuffer,
    laser_frame: &str,
    problems: &mut ProblemLog,
) -> Poses {
    let mut poses = Poses {
        track: PoseTrack::default(),
        topic: None,
        frames: None,
        tf_placed_nothing: None,
        odometry: false,
    };
    match source {
        None => {}
        Some(PoseSource::Topic(c)) => {
            let (track, frames) = decode_poses(raw, c, problems);
            poses.track = track;
            poses.topic = Some(raw.channels[c].topic.clone());
            poses.odometry = raw.channels[c].topic == "/odom";
            poses.frames = frames;
        }
        Some(PoseSource::Tf(c)) => match tf_poses(transforms, laser_frame) {
            Some((track, root, body)) => {
                poses.track = track;
                poses.topic = Some(raw.channels[c].topic.clone());
                poses.frames = Some((root, body));
            }
            None => poses.tf_placed_nothing = Some(raw.channels[c].topic.clone()),
        },
    }
    poses
}

impl Poses {
    /// What a user should know about the poses: a `/tf` that placed no
    /// frame of the robot; wheel odometry chosen (as the spec orders) where
    /// `/tf` places the robot in another frame (a localization's `map`).
    fn warnings(
        &self,
        name: &str,
        raw: &RawStore,
        transforms: &TfBuffer,
        topics: &TopicChoice,
    ) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(tf) = &self.tf_placed_nothing {
            out.push(format!(
                "{name}: no poses: {tf} moves no frame of the robot (`{BODY_FRAME}`, `base_footprint`, the scans' frame), so scans are shown in the laser's frame"
            ));
        }
        // Only where the spec's order chose it: a user who named /odom knows.
        if topics.pose.is_none()
            && self.odometry
            && let Some((odom_frame, body)) = &self.frames
            && let Some(tf) = tf_channel(raw)
            && let Some((root, _, _)) = transforms.moving_span(body)
            && root != frame_name(odom_frame)
        {
            out.push(format!(
                "{name}: the poses are wheel odometry (/odom, `{odom_frame}` -> `{body}`, it drifts); {} places `{body}` in `{root}`: --pose-topic {} uses that",
                raw.channels[tf].topic,
                raw.channels[tf].topic
            ));
        }
        out
    }
}

/// The poses of `channel`, and the frames they are of: the header's frame,
/// and an `Odometry`'s `child_frame_id` (e.g. `base_footprint`) or else
/// [`BODY_FRAME`].
fn decode_poses(
    raw: &RawStore,
    channel: usize,
    problems: &mut ProblemLog,
) -> (PoseTrack, Option<(String, String)>) {
    let c = &raw.channels[channel];
    let ty = ros_type(c);
    let mut samples = Vec::new();
    let mut fixed: Option<String> = None;
    let mut body: Option<String> = None;
    for m in raw.messages_of(channel) {
        let decoded = match ty {
            Some(RosType::Odometry) => decode_cdr::<OdometryMsg>(&m.data).map(|o| {
                if body.is_none() && !o.child_frame_id.is_empty() {
                    body = Some(o.child_frame_id);
                }
                if fixed.is_none() && !o.header.frame_id.is_empty() {
                    fixed = Some(o.header.frame_id);
                }
                (o.header.stamp.to_ns(), o.pose.pose.to_pose2())
            }),
            _ => decode_cdr::<PoseWithCovarianceStampedMsg>(&m.data).map(|o| {
                if fixed.is_none() && !o.header.frame_id.is_empty() {
                    fixed = Some(o.header.frame_id);
                }
                (o.header.stamp.to_ns(), o.pose.pose.to_pose2())
            }),
        };
        match decoded {
            Ok((t, p)) if p.is_finite() => samples.push((t, p)),
            Ok(_) => problems.push(&c.topic, m.log_time, "non-finite pose"),
            Err(e) => problems.push(&c.topic, m.log_time, &e.to_string()),
        }
    }
    let frames = match (fixed, body) {
        (None, None) => None,
        (fixed, body) => Some((
            frame_name(fixed.as_deref().unwrap_or("")).to_string(),
            frame_name(body.as_deref().unwrap_or(BODY_FRAME)).to_string(),
        )),
    };
    (PoseTrack::new(samples), frames)
}

fn decode_sonar(raw: &RawStore, problems: &mut ProblemLog) -> Vec<SonarReading> {
    let mut out = Vec::new();
    for (ci, c) in raw.channels.iter().enumerate() {
        if ros_type(c) != Some(RosType::Range) {
            continue;
        }
        let with_variance = range_has_variance(&c.schema_data);
        for m in raw.messages_of(ci) {
            let decoded = if with_variance {
                decode_cdr::<RangeWithVarianceMsg>(&m.data).map(|r| RangeMsg {
                    header: r.header,
                    radiation_type: r.radiation_type,
                    field_of_view: r.field_of_view,
                    min_range: r.min_range,
                    max_range: r.max_range,
                    range: r.range,
                })
            } else {
                decode_cdr::<RangeMsg>(&m.data)
            };
            match decoded {
                Ok(r) => out.push(SonarReading {
                    topic: c.topic.clone(),
                    stamp_ns: r.header.stamp.to_ns(),
                    frame_id: frame_name(&r.header.frame_id).to_string(),
                    field_of_view: r.field_of_view,
                    min_range: r.min_range,
                    max_range: r.max_range,
                    range: r.range,
                }),
                Err(e) => problems.push(&c.topic, m.log_time, &e.to_string()),
            }
        }
    }
    out
}

/// The latest reading per sonar topic at or before `t`, not older than half a second.
fn sonar_of_moment(sorted: &[SonarReading], t: i64) -> Vec<SonarReading> {
    let end = sorted.partition_point(|r| r.stamp_ns <= t);
    let start = sorted[..end].partition_point(|r| r.stamp_ns < t - SONAR_MAX_AGE_NS);
    let mut latest: Vec<SonarReading> = Vec::new();
    for r in sorted[start..end].iter().rev() {
        if !latest.iter().any(|l| l.topic == r.topic) {
            latest.push(r.clone());
        }
    }
    latest.sort_by(|a, b| a.topic.cmp(&b.topic));
    latest
}

fn decode_world(raw: &RawStore, path: &Path) -> Result<Option<World>, IoError> {
    let Some(c) = raw.channel_by_topic(WORLD_TOPIC) else {
        return Ok(None);
    };
    let Some(m) = raw.messages_of(c).last() else {
        return Ok(None);
    };
    World::from_json_slice(&m.data)
        .map(Some)
        .map_err(|problem| IoError::World {
            path: path.join(WORLD_TOPIC.trim_start_matches('/')),
            problem,
        })
}

/// Turns a decoded message into a scan (with what was repaired, if anything),
/// or says why it cannot be used.
fn scan_from_msg(msg: LaserScanMsg) -> Result<(Option<String>, i64, Scan), String> {
    if !msg.angle_increment.is_finite() || msg.angle_increment == 0.0 {
        return Err(format!(
            "angle_increment is {} (must be finite and non-zero)",
            msg.angle_increment
        ));
    }
    if !msg.angle_min.is_finite() {
        return Err(format!("angle_min is {}", msg.angle_min));
    }
    // The ranges stand without intensities: keep them, say what was dropped.
    let mut msg = msg;
    let mut note = None;
    if !msg.intensities.is_empty() && msg.intensities.len() != msg.ranges.len() {
        note = Some(format!(
            "{} intensities for {} ranges: intensities dropped, ranges kept",
            msg.intensities.len(),
            msg.ranges.len()
        ));
        msg.intensities.clear();
    }
    Ok((
        note,
        msg.header.stamp.to_ns(),
        Scan {
            frame_id: msg.header.frame_id,
            angle_min: msg.angle_min,
            angle_increment: msg.angle_increment,
            time_increment: if msg.time_increment.is_finite() {
                msg.time_increment
            } else {
                0.0
            },
            scan_time: msg.scan_time,
            range_min: msg.range_min,
            range_max: msg.range_max,
            ranges: msg.ranges,
            intensities: msg.intensities,
            // LaserScan has none: each return along its bearing.
            headings: Vec::new(),
        },
    ))
}

/// Collects per-message problems; reports the first few per topic in full, then counts.
#[derive(Clone)]
pub(super) struct ProblemLog {
    file: String,
    lines: Vec<String>,
    counts: Vec<(String, &'static str, usize)>,
}

impl ProblemLog {
    const SHOWN_PER_TOPIC: usize = 3;

    fn new(file: &str) -> Self {
        Self {
            file: file.to_string(),
            lines: Vec::new(),
            counts: Vec::new(),
        }
    }

    /// A message skipped, and why.
    pub(super) fn push(&mut self, topic: &str, log_time: u64, what: &str) {
        self.note(topic, log_time, "skipped", what);
    }

    /// A message kept after dropping what was wrong with it.
    pub(super) fn repaired(&mut self, topic: &str, log_time: u64, what: &str) {
        self.note(topic, log_time, "repaired", what);
    }

    fn note(&mut self, topic: &str, log_time: u64, done: &'static str, what: &str) {
        let n = match self
            .counts
            .iter_mut()
            .find(|(t, d, _)| t == topic && *d == done)
        {
            Some((_, _, n)) => {
                *n += 1;
                *n
            }
            None => {
                self.counts.push((topic.to_string(), done, 1));
                1
            }
        };
        if n <= Self::SHOWN_PER_TOPIC {
            self.lines.push(format!(
                "{}: topic {topic}: message at log time {:.3} s {done}: {what}",
                self.file,
                log_time as f64 * 1e-9
            ));
        }
    }

    /// Adds `other`'s problems after this log's (of other topics).
    fn append(&mut self, other: ProblemLog) {
        self.lines.extend(other.lines);
        self.counts.extend(other.counts);
    }

    fn finish(mut self) -> Vec<String> {
        for (topic, done, n) in &self.counts {
            if *n > Self::SHOWN_PER_TOPIC {
                self.lines.push(format!(
                    "{}: topic {topic}: {n} messages {done} in all",
                    self.file
                ));
            }
        }
        self.lines
    }
}
