//! Recordings rewritten as real robots write them: poses on `/tf` only,
//! two lasers and no `/scan` (the lab's messages, changed).

use std::path::Path;

use mirrorscope::geom::Pose2;
use mirrorscope::io::read_raw;
use mirrorscope::io::ros::{
    LaserScanMsg, OdometryMsg, Quaternion, RosType, TfMessageMsg, cdr_channel, decode_cdr,
    encode_cdr, tf_msg, transform_msg,
};
use mirrorscope::record::{RawMessage, RawStore};

/// One second, in nanoseconds.
pub const S: i64 = 1_000_000_000;

/// The bundled lab's messages.
pub fn lab_store() -> RawStore {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("recordings/lab.mcap");
    read_raw(&file, &|_| {}).unwrap().store
}

/// The lab's messages with every scan's intensities times `k`, as a driver
/// on another scale reports them (`1.0 / 255.0`: 0-1).
pub fn lab_intensities_times(k: f32) -> RawStore {
    let mut store = lab_store();
    let scans = store.channel_by_topic("/scan").unwrap();
    for m in store.messages.iter_mut().filter(|m| m.channel == scans) {
        let mut msg: LaserScanMsg = decode_cdr(&m.data).unwrap();
        msg.intensities.iter_mut().for_each(|v| *v *= k);
        m.data = encode_cdr(&msg).unwrap();
    }
    store
}

/// `store` without the channels of `topics` (the others renumbered).
pub fn without(store: &RawStore, topics: &[&str]) -> RawStore {
    let mut out = RawStore::default();
    let mut index = vec![None; store.channels.len()];
    for (i, c) in store.channels.iter().enumerate() {
        if !topics.contains(&c.topic.as_str()) {
            index[i] = Some(out.channels.len());
            out.channels.push(c.clone());
        }
    }
    for m in &store.messages {
        if let Some(channel) = index[m.channel] {
            out.messages.push(RawMessage {
                channel,
                ..m.clone()
            });
        }
    }
    out
}

/// `store` with a channel of `ty` on `topic` holding `messages` (stamp,
/// CDR), each logged at its stamp, all messages then in log-time order.
pub fn with_channel(
    mut store: RawStore,
    ty: RosType,
    topic: &str,
    messages: Vec<(i64, Vec<u8>)>,
) -> RawStore {
    let channel = store.add_channel(cdr_channel(ty, topic));
    for (k, (t, data)) in messages.into_iter().enumerate() {
        store.messages.push(RawMessage {
            channel,
            sequence: k as u32,
            log_time: t as u64,
            publish_time: t as u64,
            data,
        });
    }
    store.messages.sort_by_key(|m| m.log_time);
    store
}

/// The lab's true poses of `base_link`, by stamp.
pub fn truth() -> Vec<(i64, Pose2)> {
    let store = lab_store();
    let c = store.channel_by_topic("/ground_truth/odom").unwrap();
    store
        .messages_of(c)
        .map(|m| {
            let o: OdometryMsg = decode_cdr(&m.data).unwrap();
            (o.header.stamp.to_ns(), o.pose.pose.to_pose2())
        })
        .collect()
}

/// Where the odometry's frame is in the map at `t`: it starts 0.3 m ahead
/// and 0.2 m right of the map's origin turned 5 deg left, and drifts
/// 1 cm/s along x and 0.2 deg/s in yaw (linear in time, so tf2's
/// interpolation between any two of its stamps gives it exactly).
pub fn odom_in_map(t: i64, t0: i64) -> Pose2 {
    let s = (t - t0) as f64 / S as f64;
    Pose2::new(0.3 + 0.01 * s, -0.2, (5.0 + 0.2 * s).to_radians())
}

/// The lab as a robot with its poses on `/tf` writes it: no pose topics;
/// `map` -> `odom` every 0.2 s from `map_from_s` seconds after the first
/// true pose to a second after the last; `odom` -> `base_footprint` at
/// every true pose; `base_footprint` -> `base_link` (0.1 m up) added to
/// `/tf_static`. `keep_odom` keeps the lab's wheel odometry beside it.
pub fn lab_on_tf(map_from_s: f64, keep_odom: bool) -> RawStore {
    let truth = truth();
    let (t0, t_end) = (truth[0].0, truth[truth.len() - 1].0);
    let dropped: &[&str] = if keep_odom {
        &["/ground_truth/odom"]
    } else {
        &["/ground_truth/odom", "/odom"]
    };
    let mut store = without(&lab_store(), dropped);
    let c = store.channel_by_topic("/tf_static").unwrap();
    for m in store.messages.iter_mut().filter(|m| m.channel == c) {
        let mut tf: TfMessageMsg = decode_cdr(&m.data).unwrap();
        let up = Quaternion::from_yaw(0.0);
        let lift = transform_msg(0, "base_footprint", "base_link", [0.0, 0.0, 0.1], up);
        tf.transforms.push(lift);
        m.data = encode_cdr(&tf).unwrap();
    }
    let mut messages = Vec::new();
    let mut t = t0 + (map_from_s * S as f64) as i64;
    while t <= t_end + S {
        let odom = odom_in_map(t, t0);
        messages.push((t, tf_msg(t, "map", &[("odom".into(), odom)], 0.0)));
        t += S / 5;
    }
    for &(t, pose) in &truth {
        // base_footprint seen from the odometry's frame: odom^-1 * truth.
        let seen = odom_in_map(t, t0).inverse().compose(&pose);
        messages.push((
            t,
            tf_msg(t, "odom", &[("base_footprint".into(), seen)], 0.0),
        ));
    }
    let encoded = messages
        .into_iter()
        .map(|(t, m)| (t, encode_cdr(&m).unwrap()))
        .collect();
    with_channel(store, RosType::TfMessage, "/tf", encoded)
}

/// The lab with two lasers and no `/scan`: `/rear/scan` (first in the
/// file, blind: every range beyond `range_max`) and `/front/scan` (the lab's).
pub fn two_lasers() -> RawStore {
    let lab = lab_store();
    let c = lab.channel_by_topic("/scan").unwrap();
    let rear = lab
        .messages_of(c)
        .map(|m| {
            let mut s: LaserScanMsg = decode_cdr(&m.data).unwrap();
            s.ranges.iter_mut().for_each(|r| *r = f32::INFINITY);
            (s.header.stamp.to_ns(), encode_cdr(&s).unwrap())
        })
        .collect();
    let mut store = with_channel(RawStore::default(), RosType::LaserScan, "/rear/scan", rear);
    let front = lab
        .channels
        .iter()
        .position(|c| c.topic == "/scan")
        .unwrap();
    for (i, ch) in lab.channels.iter().enumerate() {
        let mut ch = ch.clone();
        if i == front {
            ch.topic = "/front/scan".into();
        }
        let to = store.add_channel(ch);
        for m in lab.messages.iter().filter(|m| m.channel == i) {
            store.messages.push(RawMessage {
                channel: to,
                ..m.clone()
            });
        }
    }
    store.messages.sort_by_key(|m| m.log_time);
    store
}

/// The report of a run of `detector` over `rec` with the papers' parameters.
pub fn report(
    rec: &mirrorscope::record::Recording,
    detector: mirrorscope::pipeline::DetectorKind,
) -> mirrorscope::pipeline::RunReport {
    use mirrorscope::pipeline::{Params, run_mirrors, run_report};
    let params = Params {
        detector,
        ..Params::default()
    };
    run_report("lab", rec, &run_mirrors(rec, &params), &params)
}
