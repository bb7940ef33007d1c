//! `run --out`: the input recording with every message byte for byte, plus
//! `/scan_corrected` (`sensor_msgs/msg/LaserScan`), `/map_before` and
//! `/map_after` (`nav_msgs/msg/OccupancyGrid`, latched: transient-local QoS)
//! and `/mirrors` (`foxglove.SceneUpdate`, JSON), so ROS tools and Foxglove
//! open the result.

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::{Value, json};

use super::IoError;
use super::ros::{
    Header, MapMetaDataMsg, OccupancyGridMsg, PoseMsg, RosType, Time, Vector3, cdr_channel,
    encode_cdr, laser_scan_msg,
};
use crate::grid::{OccupancyGrid, probability};
use crate::pipeline::{ReportMirror, RunOutputs};
use crate::record::{RawChannel, RawMessage, RawStore};

/// The frame the maps and mirrors are in.
pub const MAP_FRAME: &str = "map";

/// rosbag2's `offered_qos_profiles` for a latched topic (durability 1:
/// transient local; history keep-last 1; reliable), as `ros2 bag record` writes it.
const LATCHED_QOS: &str = "- history: 1\n  depth: 1\n  reliability: 1\n  durability: 1\n  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n  avoid_ros_namespace_conventions: false\n";

/// A JSON schema for `foxglove.SceneUpdate` with the parts `/mirrors` uses
/// (Foxglove knows the type by name; the schema documents the messages).
const SCENE_UPDATE_SCHEMA: &str = include_str!("schemas/foxglove.SceneUpdate.json");

fn latched(mut channel: RawChannel) -> RawChannel {
    channel.metadata =
        BTreeMap::from([("offered_qos_profiles".to_string(), LATCHED_QOS.to_string())]);
    channel
}

/// The `OccupancyGrid` of `grid` stamped `stamp_ns`: -1 for cells never
/// observed (log-odds exactly 0), else the occupancy probability in percent.
pub fn occupancy_grid_msg(grid: &OccupancyGrid, stamp_ns: i64) -> OccupancyGridMsg {
    let g = &grid.geometry;
    OccupancyGridMsg {
        header: Header {
            stamp: Time::from_ns(stamp_ns),
            frame_id: MAP_FRAME.into(),
        },
        info: MapMetaDataMsg {
            map_load_time: Time::from_ns(stamp_ns),
            resolution: g.resolution as f32,
            width: g.width as u32,
            height: g.height as u32,
            origin: PoseMsg {
                position: Vector3 {
                    x: g.origin[0],
                    y: g.origin[1],
                    z: 0.0,
                },
                ..PoseMsg::default()
            },
        },
        data: grid
            .log_odds
            .iter()
            .map(|&l| {
                if l == 0.0 {
                    -1
                } else {
                    (probability(l) * 100.0).round() as i8
                }
            })
            .collect(),
    }
}

fn time(stamp_ns: i64) -> Value {
    let t = Time::from_ns(stamp_ns);
    json!({"sec": t.sec, "nsec": t.nanosec})
}

fn entity(stamp_ns: i64, kind: &str, m: &ReportMirror) -> Value {
    let identity = json!({"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}});
    let color = if kind == "mirror" {
        json!({"r": 1.0, "g": 0.35, "b": 0.85, "a": 1.0})
    } else {
        json!({"r": 0.3, "g": 0.8, "b": 1.0, "a": 1.0})
    };
    let mid = [(m.start[0] + m.end[0]) / 2.0, (m.start[1] + m.end[1]) / 2.0];
    json!({
        "timestamp": time(stamp_ns),
        "frame_id": MAP_FRAME,
        "id": format!("{kind}-{}", m.id),
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": false,
        "metadata": [
            {"key": "kind", "value": kind},
            {"key": "observations", "value": m.observations.to_string()},
            {"key": "confidence", "value": format!("{:.3}", m.confidence)},
        ],
        "arrows": [], "cubes": [], "spheres": [], "cylinders": [],
        "lines": [{
            "type": 0,
            "pose": identity,
            "thickness": 0.06,
            "scale_invariant": false,
            "points": [
                {"x": m.start[0], "y": m.start[1], "z": 0.0},
                {"x": m.end[0], "y": m.end[1], "z": 0.0}
            ],
            "color": color,
            "colors": [],
            "indices": []
        }],
        "triangles": [],
        "texts": [{
            "pose": {"position": {"x": mid[0], "y": mid[1], "z": 0.3}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
            "billboard": true,
            "font_size": 14.0,
            "scale_invariant": true,
            "color": color,
            "text": format!("{kind} #{}", m.id)
        }],
        "models": []
    })
}

/// The `/mirrors` message: one entity per mirror and window.
pub fn scene_update(stamp_ns: i64, mirrors: &[ReportMirror], windows: &[ReportMirror]) -> Value {
    let entities: Vec<Value> = mirrors
        .iter()
        .map(|m| entity(stamp_ns, "mirror", m))
        .chain(windows.iter().map(|w| entity(stamp_ns, "window", w)))
        .collect();
    json!({"deletions": [], "entities": entities})
}

/// `input` with the outputs' topics added, messages merged into time order
/// (the input's own order kept).
pub fn run_store(
    input: &RawStore,
    outputs: &RunOutputs,
    scan_frame: &str,
) -> Result<RawStore, String> {
    let mut store = input.clone();
    for topic in ["/scan_corrected", "/map_before", "/map_after", "/mirrors"] {
        if store.channel_by_topic(topic).is_some() {
            return Err(format!(
                "the input already has a {topic} topic (a run's output run again?)"
            ));
        }
    }
    let scan = store.add_channel(cdr_channel(RosType::LaserScan, "/scan_corrected"));
    let before = store.add_channel(latched(cdr_channel(RosType::OccupancyGrid, "/map_before")));
    let after = store.add_channel(latched(cdr_channel(RosType::OccupancyGrid, "/map_after")));
    let mirrors = store.add_channel(RawChannel {
        topic: "/mirrors".into(),
        schema_name: "foxglove.SceneUpdate".into(),
        schema_encoding: "jsonschema".into(),
        schema_data: SCENE_UPDATE_SCHEMA.as_bytes().to_vec(),
        message_encoding: "json".into(),
        metadata: BTreeMap::new(),
    });
    let mut added: Vec<RawMessage> = Vec::new();
    let mut push = |channel: usize, stamp_ns: i64, data: Vec<u8>, seq: &mut u32| {
        let t = stamp_ns.max(0) as u64;
        added.push(RawMessage {
            channel,
            sequence: *seq,
            log_time: t,
            publish_time: t,
            data,
        });
        *seq += 1;
    };
    let mut seq = [0u32; 4];
    for (stamp, s) in &outputs.corrected {
        let mut msg = laser_scan_msg(*stamp, s);
        msg.header.frame_id = if s.frame_id.is_empty() {
            scan_frame.to_string()
        } else {
            s.frame_id.clone()
        };
        push(
            scan,
            *stamp,
            encode_cdr(&msg).map_err(|e| e.to_string())?,
            &mut seq[0],
        );
    }
    for snap in &outputs.snapshots {
        let b = encode_cdr(&occupancy_grid_msg(&snap.before, snap.stamp_ns))
            .map_err(|e| e.to_string())?;
        push(before, snap.stamp_ns, b, &mut seq[1]);
        let a = encode_cdr(&occupancy_grid_msg(&snap.after, snap.stamp_ns))
            .map_err(|e| e.to_string())?;
        push(after, snap.stamp_ns, a, &mut seq[2]);
        let scene = scene_update(snap.stamp_ns, &snap.mirrors, &snap.windows);
        push(
            mirrors,
            snap.stamp_ns,
            serde_json::to_vec(&scene).map_err(|e| e.to_string())?,
            &mut seq[3],
        );
    }
    // Merge: each added message goes after every input message not later than it.
    added.sort_by_key(|m| m.log_time);
    let input_messages = std::mem::take(&mut store.messages);
    let mut merged = Vec::with_capacity(input_messages.len() + added.len());
    let mut extra = added.into_iter().peekable();
    for m in input_messages {
        while extra.peek().is_some_and(|e| e.log_time < m.log_time) {
            merged.extend(extra.next());
        }
        merged.push(m);
    }
    merged.extend(extra);
    store.messages = merged;
    Ok(store)
}

/// Writes `input` plus `outputs` to `path` (atomically).
pub fn write_run_mcap(
    input: &RawStore,
    outputs: &RunOutputs,
    scan_frame: &str,
    path: &Path,
) -> Result<(), IoError> {
    let store = run_store(input, outputs, scan_frame).map_err(|what| IoError::Write {
        path: path.to_path_buf(),
        what,
    })?;
    super::write_mcap(&store, path)
}
