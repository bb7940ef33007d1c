//! Writing simulated runs and replays as ROS 2 messages (../shared/spec/recording.md topics).

use std::collections::{HashMap, VecDeque};

use super::WORLD_TOPIC;
use super::ros::{
    LaserScanMsg, RosType, cdr_channel, decode_cdr, encode_cdr, laser_scan_msg, odometry_msg,
    range_msg, tf_msg, world_channel,
};
use crate::geom::Pose2;
use crate::record::{RawMessage, RawStore, Recording, World};
use crate::sim::sonar::{SONAR_MAX_RANGE_M, SONAR_MIN_RANGE_M};
use crate::sim::{SimRun, SimulatedScan};

/// Height of the laser and sonars above `base_link` in `/tf_static` (m; informative only).
const SENSOR_HEIGHT_M: f64 = 0.2;

fn world_json(world: &World) -> Vec<u8> {
    // A World is plain data: serialising it cannot fail.
    serde_json::to_vec(world).unwrap_or_default()
}

/// Appends one message; encoding plain structs cannot fail, so a failure is skipped.
fn push<T: serde::Serialize>(store: &mut RawStore, channel: usize, stamp_ns: i64, msg: &T) {
    let Ok(data) = encode_cdr(msg) else { return };
    push_bytes(store, channel, stamp_ns, data);
}

fn push_bytes(store: &mut RawStore, channel: usize, stamp_ns: i64, data: Vec<u8>) {
    let sequence = store.count_of(channel) as u32;
    let t = stamp_ns.max(0) as u64;
    store.messages.push(RawMessage {
        channel,
        sequence,
        log_time: t,
        publish_time: t,
        data,
    });
}

/// A simulated run as a recording: `/tf_static`, `/ground_truth/world`, then per
/// sweep `/odom`, `/ground_truth/odom`, `/scan` and `/sonar/<k>`.
pub fn sim_run_to_store(run: &SimRun) -> RawStore {
    let mut store = RawStore::default();
    let tf = store.add_channel(cdr_channel(RosType::TfMessage, "/tf_static"));
    let world = store.add_channel(world_channel(WORLD_TOPIC));
    let odom = store.add_channel(cdr_channel(RosType::Odometry, "/odom"));
    let truth = store.add_channel(cdr_channel(RosType::Odometry, "/ground_truth/odom"));
    let scan = store.add_channel(cdr_channel(RosType::LaserScan, "/scan"));
    let sonar: Vec<usize> = (0..run.sonar_mounts.len())
        .map(|k| store.add_channel(cdr_channel(RosType::Range, &format!("/sonar/{k}"))))
        .collect();
    let t0 = run
        .frames
        .first()
        .map_or(crate::sim::START_NS, |f| f.stamp_ns);
    let mut mounts: Vec<(String, Pose2)> = vec![(run.geometry.frame_id.clone(), run.laser_mount)];
    mounts.extend(
        run.sonar_mounts
            .iter()
            .map(|m| (m.frame_id.clone(), m.pose)),
    );
    push(
        &mut store,
        tf,
        t0,
        &tf_msg(t0, "base_link", &mounts, SENSOR_HEIGHT_M),
    );
    push_bytes(&mut store, world, t0, world_json(&run.world));
    for f in &run.frames {
        let (v, w) = f.twist;
        push(
            &mut store,
            odom,
            f.stamp_ns,
            &odometry_msg(f.stamp_ns, "odom", "base_link", f.odom, v, w),
        );
        push(
            &mut store,
            truth,
            f.stamp_ns,
            &odometry_msg(f.stamp_ns, "map", "base_link", f.truth, v, w),
        );
        push(
            &mut store,
            scan,
            f.stamp_ns,
            &laser_scan_msg(f.stamp_ns, &f.scan),
        );
        for ((k, &ch), &r) in sonar.iter().enumerate().zip(&f.sonar) {
            let frame = &run.sonar_mounts[k].frame_id;
            let msg = range_msg(
                f.stamp_ns,
                frame,
                run.sonar_fov as f32,
                SONAR_MIN_RANGE_M as f32,
                SONAR_MAX_RANGE_M as f32,
                r,
            );
            push(&mut store, ch, f.stamp_ns, &msg);
        }
    }
    store
}

/// What a replay wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReplaySummary {
    /// Scans replaced by simulated ones.
    pub replaced: usize,
    /// Scans dropped because their moment has no pose (nothing to simulate from).
    pub dropped: usize,
}

/// The recording with its scans replaced by `sims` (one per frame, `None` where
/// the frame had no pose: that scan is dropped) and `world` in the world channel.
/// The scans are in the laser's own frame, as the recording's are (turned back
/// over for a laser mounted upside down). Every other channel passes through
/// byte for byte.
pub fn replay_to_store(
    rec: &Recording,
    sims: &[Option<SimulatedScan>],
    world: &World,
) -> (RawStore, ReplaySummary) {
    let mut store = rec.raw.clone();
    let mut summary = ReplaySummary {
        replaced: 0,
        dropped: 0,
    };
    // Frames are sorted by stamp; match each scan message to its frame by stamp, in order.
    let mut by_stamp: HashMap<i64, VecDeque<usize>> = HashMap::new();
    for (i, f) in rec.frames.iter().enumerate() {
        by_stamp.entry(f.stamp_ns).or_default().push_back(i);
    }
    let scan_channel = store.channel_by_topic(&rec.scan_topic);
    store.messages.retain_mut(|m| {
        if Some(m.channel) != scan_channel {
            return true;
        }
        let stamp = decode_cdr::<LaserScanMsg>(&m.data).map(|s| s.header.stamp.to_ns());
        let frame = stamp.ok().and_then(|t| by_stamp.get_mut(&t)?.pop_front());
        match frame.and_then(|i| sims.get(i)?.as_ref().map(|s| (i, s))) {
            Some((i, sim)) => {
                // Simulated as the recording holds its sweeps: back into the laser's own frame.
                let scan = if rec.laser_upside_down {
                    let mut s = sim.scan.clone();
                    s.turn_over();
                    std::borrow::Cow::Owned(s)
                } else {
                    std::borrow::Cow::Borrowed(&sim.scan)
                };
                if let Ok(data) = encode_cdr(&laser_scan_msg(rec.frames[i].stamp_ns, &scan)) {
                    m.data = data;
                }
                summary.replaced += 1;
                true
            }
            None => {
                summary.dropped += 1;
                false
            }
        }
    });
    // Renumber the scan channel's sequence after drops.
    let scans = store
        .messages
        .iter_mut()
        .filter(|m| Some(m.channel) == scan_channel);
    for (seq, m) in scans.enumerate() {
        m.sequence = seq as u32;
    }
    let json = world_json(world);
    match store.channel_by_topic(WORLD_TOPIC) {
        Some(c) => store
            .messages
            .iter_mut()
            .filter(|m| m.channel == c)
            .for_each(|m| m.data = json.clone()),
        None => {
            let c = store.add_channel(world_channel(WORLD_TOPIC));
            let t0 = store.messages.iter().map(|m| m.log_time).min().unwrap_or(0);
            store.messages.insert(
                0,
                RawMessage {
                    channel: c,
                    sequence: 0,
                    log_time: t0,
                    publish_time: t0,
                    data: json,
                },
            );
        }
    }
    (store, summary)
}
