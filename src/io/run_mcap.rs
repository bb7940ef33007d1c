//! `run --out`: the input recording with every message byte for byte, plus
//! `/scan_corrected` (`sensor_msgs/msg/LaserScan`), `/map_before` and
//! `/map_after` (`nav_msgs/msg/OccupancyGrid`, latched: transient-local QoS)
//! and `/mirrors` (`foxglove.SceneUpdate`, JSON), so ROS tools and Foxglove
//! open the result.

use std::collections::BTreeMap;
use std::path::Path;

use serde_json::{Value, json};

use super::IoError;
use super::mcap_read::Sink;
use super::mcap_write::{add_raw_channel, write_raw_message};
use super::ros::{
    Header, MapMetaDataMsg, OccupancyGridMsg, PoseMsg, RosType, Time, Vector3, cdr_channel,
    encode_cdr, laser_scan_msg,
};
use crate::grid::{OccupancyGrid, probability};
use crate::pipeline::{ReportMirror, RunOutput, RunOutputs};
use crate::record::{RawChannel, RawMessage};
use mcap::records::MessageHeader;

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

/// The recording `run --out` passes through: its file, read again the way
/// the first read did, and its channels (known from that read).
pub struct PassThrough<'a> {
    /// The input file.
    pub path: &'a Path,
    /// Whether the first read went through the index ([`super::RawRead::indexed`]).
    pub indexed: bool,
    /// The input's channels.
    pub channels: &'a [RawChannel],
    /// Whether the input's laser is mounted upside down
    /// ([`crate::record::Recording::laser_upside_down`]): its corrected scans
    /// are then turned back over, to be in the laser's own frame as its
    /// `/scan` is.
    pub laser_upside_down: bool,
}

/// Writes the input (every message byte for byte, in file order, read again
/// from its file rather than held) plus `outputs` to `path` (atomically),
/// each output encoded as it comes and placed after every input message not
/// later than it. `outputs_failed` is asked once they are written: what cut
/// them short (their scans read from a file that failed), if anything did;
/// then nothing is written.
pub fn write_run_mcap(
    input: &PassThrough<'_>,
    outputs: RunOutputs<'_>,
    scan_frame: &str,
    path: &Path,
    outputs_failed: &dyn Fn() -> Option<IoError>,
) -> Result<(), IoError> {
    for topic in ["/scan_corrected", "/map_before", "/map_after", "/mirrors"] {
        if input.channels.iter().any(|c| c.topic == topic) {
            return Err(IoError::Write {
                path: path.to_path_buf(),
                what: format!("the input already has a {topic} topic (a run's output run again?)"),
            });
        }
    }
    let mut outputs = outputs.peekable();
    let mut failure: Option<IoError> = None;
    super::mcap_write::write_mcap_with(path, &mut |w| {
        let mut sink = RunSink {
            w,
            ids: Vec::new(),
            new: None,
            seq: [0; 4],
            outputs: &mut outputs,
            scan_frame,
            upside_down: input.laser_upside_down,
        };
        if let Err(e) = super::stream_raw(input.path, input.indexed, &mut sink) {
            failure = Some(e);
            return Err(mcap::McapError::UnexpectedEof);
        }
        sink.write_outputs_until(u64::MAX).map_err(|e| {
            failure = Some(IoError::Write {
                path: path.to_path_buf(),
                what: e.clone(),
            });
            mcap::McapError::UnexpectedEof
        })?;
        if let Some(e) = outputs_failed() {
            failure = Some(e);
            return Err(mcap::McapError::UnexpectedEof);
        }
        Ok(())
    })
    .map_err(|e| failure.take().unwrap_or(e))
}

/// Passes the input's messages to the writer, the outputs due before each
/// written ahead of it.
struct RunSink<'w, 'o, 'r, W: std::io::Write + std::io::Seek> {
    w: &'w mut mcap::Writer<W>,
    /// Writer channel ids of the input's channels, by the reader's index.
    ids: Vec<u16>,
    /// Writer channel ids of `/scan_corrected`, `/map_before`, `/map_after`,
    /// `/mirrors`, added before the first output is written.
    new: Option<[u16; 4]>,
    seq: [u32; 4],
    outputs: &'o mut std::iter::Peekable<RunOutputs<'r>>,
    scan_frame: &'o str,
    upside_down: bool,
}

impl<W: std::io::Write + std::io::Seek> RunSink<'_, '_, '_, W> {
    /// Writes every output stamped before `log_time` (ns).
    fn write_outputs_until(&mut self, log_time: u64) -> Result<(), String> {
        while self
            .outputs
            .peek()
            .is_some_and(|o| (output_stamp(o).max(0) as u64) < log_time)
        {
            let o = self.outputs.next().expect("peeked");
            let new = match self.new {
                Some(ids) => ids,
                None => {
                    let w = &mut *self.w;
                    let add = |w: &mut mcap::Writer<W>, c: &RawChannel| {
                        add_raw_channel(w, c).map_err(|e| e.to_string())
                    };
                    let ids = [
                        add(w, &cdr_channel(RosType::LaserScan, "/scan_corrected"))?,
                        add(
                            w,
                            &latched(cdr_channel(RosType::OccupancyGrid, "/map_before")),
                        )?,
                        add(
                            w,
                            &latched(cdr_channel(RosType::OccupancyGrid, "/map_after")),
                        )?,
                        add(w, &mirrors_channel())?,
                    ];
                    self.new = Some(ids);
                    ids
                }
            };
            for (k, stamp, data) in encode_output(o, self.scan_frame, self.upside_down)? {
                let t = stamp.max(0) as u64;
                let header = MessageHeader {
                    channel_id: new[k],
                    sequence: self.seq[k],
                    log_time: t,
                    publish_time: t,
                };
                self.seq[k] += 1;
                self.w
                    .write_to_known_channel(&header, &data)
                    .map_err(|e| e.to_string())?;
            }
        }
        Ok(())
    }
}

impl<W: std::io::Write + std::io::Seek> Sink for RunSink<'_, '_, '_, W> {
    fn channel(&mut self, channel: RawChannel) -> usize {
        // A channel the writer refuses shows at its first message (no id for it).
        if let Ok(id) = add_raw_channel(self.w, &channel) {
            self.ids.push(id);
        } else {
            self.ids.push(u16::MAX);
        }
        self.ids.len() - 1
    }

    fn message(&mut self, m: RawMessage) -> Result<(), String> {
        self.write_outputs_until(m.log_time)?;
        let id = self
            .ids
            .get(m.channel)
            .copied()
            .filter(|&id| id != u16::MAX);
        let id = id.ok_or_else(|| format!("channel {} could not be written", m.channel))?;
        write_raw_message(self.w, id, &m).map_err(|e| e.to_string())
    }
}

/// The `/mirrors` channel (Foxglove scene updates, JSON).
fn mirrors_channel() -> RawChannel {
    RawChannel {
        topic: "/mirrors".into(),
        schema_name: "foxglove.SceneUpdate".into(),
        schema_encoding: "jsonschema".into(),
        schema_data: SCENE_UPDATE_SCHEMA.as_bytes().to_vec(),
        message_encoding: "json".into(),
        metadata: BTreeMap::new(),
    }
}

/// An output's stamp, ns.
fn output_stamp(o: &RunOutput) -> i64 {
    match o {
        RunOutput::Corrected(stamp, _) => *stamp,
        RunOutput::Snapshot(s) => s.stamp_ns,
    }
}

/// An output as messages: (index of its new channel: 0 `/scan_corrected`,
/// 1 `/map_before`, 2 `/map_after`, 3 `/mirrors`; stamp; bytes). A scan
/// from a laser `upside_down` is turned back over into the laser's frame.
fn encode_output(
    o: RunOutput,
    scan_frame: &str,
    upside_down: bool,
) -> Result<Vec<(usize, i64, Vec<u8>)>, String> {
    let cdr = |e: super::ros::CdrError| e.to_string();
    Ok(match o {
        RunOutput::Corrected(stamp, mut s) => {
            if upside_down {
                s.turn_over();
            }
            let mut msg = laser_scan_msg(stamp, &s);
            msg.header.frame_id = if s.frame_id.is_empty() {
                scan_frame.to_string()
            } else {
                s.frame_id.clone()
            };
            vec![(0, stamp, encode_cdr(&msg).map_err(cdr)?)]
        }
        RunOutput::Snapshot(snap) => {
            let t = snap.stamp_ns;
            let scene = scene_update(t, &snap.mirrors, &snap.windows);
            vec![
                (
                    1,
                    t,
                    encode_cdr(&occupancy_grid_msg(&snap.before, t)).map_err(cdr)?,
                ),
                (
                    2,
                    t,
                    encode_cdr(&occupancy_grid_msg(&snap.after, t)).map_err(cdr)?,
                ),
                (3, t, serde_json::to_vec(&scene).map_err(|e| e.to_string())?),
            ]
        }
    })
}
