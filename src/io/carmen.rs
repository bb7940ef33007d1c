//! Importing CARMEN logs (`.log`, `.log.gz`) into a recording.
//!
//! Lines: `FLASER n r_1..r_n x y theta odom_x odom_y odom_theta timestamp host logger_timestamp`
//! (180 degrees from -90 unless `PARAM laser_front_laser_fov` says otherwise),
//! `ROBOTLASER1 type start fov resolution max_range accuracy remission_mode n r.. m rem..
//! laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fsd ssd turn_axis timestamp ..`,
//! `ODOM x y theta tv rv accel timestamp ..`, `PARAM name value ..`. Other lines are ignored.
//!
//! The importer encodes what it read as ROS 2 messages (`/scan`, `/pose`, `/odom`,
//! `/tf_static`) and the recording is then built like any MCAP one, so an
//! imported log and the MCAP written from it are the same recording.

use std::io::Read;
use std::path::Path;

use super::IoError;
use super::ros::{
    Header, LaserScanMsg, OdometryMsg, PoseMsg, PoseWithCovariance, PoseWithCovarianceStampedMsg,
    RosType, TfMessageMsg, Time, TransformMsg, TransformStampedMsg, Vector3, cdr_channel,
    encode_cdr,
};
use crate::geom::Pose2;
use crate::record::{RawMessage, RawStore};

/// Readings this close below the log's largest value are its max-range code too (m).
const MAX_CODE_TOLERANCE_M: f64 = 0.06;
/// At most this many line problems are reported one by one.
const SHOWN_LINE_PROBLEMS: usize = 5;

/// One laser line of the log.
#[derive(Debug, Clone, PartialEq)]
pub struct CarmenScan {
    /// 1-based line number.
    pub line: usize,
    /// Seconds (the line's `timestamp`).
    pub timestamp: f64,
    /// First beam angle (rad), `None` for FLASER (taken from the log's field of view).
    pub start_angle: Option<f64>,
    /// Field of view (rad), `None` for FLASER.
    pub fov: Option<f64>,
    /// Ranges, metres, as logged.
    pub ranges: Vec<f64>,
    /// Remissions (ROBOTLASER1 only; empty otherwise).
    pub remissions: Vec<f64>,
    /// Corrected pose of the laser in the map.
    pub laser_pose: Pose2,
    /// Odometry pose of the robot.
    pub odom: Pose2,
    /// Max range given on the line (ROBOTLASER1).
    pub max_range: Option<f64>,
}

/// A parsed CARMEN log.
#[derive(Debug, Clone, Default)]
pub struct CarmenLog {
    /// Laser lines in file order.
    pub scans: Vec<CarmenScan>,
    /// ODOM lines: (timestamp s, pose, tv, rv).
    pub odom: Vec<(f64, Pose2, f64, f64)>,
    /// `PARAM laser_front_laser_fov`, radians.
    pub fov: Option<f64>,
    /// `PARAM robot_front_laser_max`, metres.
    pub front_laser_max: Option<f64>,
    /// `PARAM robot_frontlaser_offset`, metres forward of `base_link`.
    pub laser_offset: f64,
    /// Problems with single lines that were skipped.
    pub warnings: Vec<String>,
}

/// Reads and parses a CARMEN log from disk (gzip when the name ends in `.gz`).
pub fn read_carmen_file(path: &Path) -> Result<CarmenLog, IoError> {
    let bytes = std::fs::read(path).map_err(|e| IoError::os(path, e))?;
    let text = if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut out = Vec::new();
        flate2::read::MultiGzDecoder::new(&bytes[..])
            .read_to_end(&mut out)
            .map_err(|e| IoError::Carmen {
                path: path.to_path_buf(),
                line: 0,
                problem: format!("cannot decompress gzip: {e}"),
            })?;
        out
    } else {
        bytes
    };
    parse_carmen(&String::from_utf8_lossy(&text), path)
}

fn numbers(words: &[&str]) -> Option<Vec<f64>> {
    words.iter().map(|w| w.parse::<f64>().ok()).collect()
}

/// Parses the text of a log. Lines that cannot be used are skipped with a warning
/// naming the line; a log without any laser line is an error.
pub fn parse_carmen(text: &str, path: &Path) -> Result<CarmenLog, IoError> {
    let mut log = CarmenLog::default();
    let mut problems = 0usize;
    let name = path.display().to_string();
    let mut problem = |log: &mut CarmenLog, line: usize, what: String| {
        problems += 1;
        if problems <= SHOWN_LINE_PROBLEMS {
            log.warnings
                .push(format!("{name}:{line}: {what}; line skipped"));
        }
    };
    for (i, line) in text.lines().enumerate() {
        let n = i + 1;
        let words: Vec<&str> = line.split_whitespace().collect();
        let Some((&kind, rest)) = words.split_first() else {
            continue;
        };
        let parsed = match kind {
            "FLASER" => parse_flaser(rest, n).map(|s| log.scans.push(s)),
            "ROBOTLASER1" => parse_robotlaser(rest, n).map(|s| log.scans.push(s)),
            "ODOM" => parse_odom(rest).map(|o| log.odom.push(o)),
            "PARAM" => {
                parse_param(rest, &mut log);
                Ok(())
            }
            _ => Ok(()),
        };
        if let Err(what) = parsed {
            problem(&mut log, n, format!("{kind}: {what}"));
        }
    }
    if problems > SHOWN_LINE_PROBLEMS {
        log.warnings.push(format!(
            "{}: {problems} lines skipped in all",
            path.display()
        ));
    }
    let times: Vec<f64> = log.scans.iter().map(|s| s.timestamp).collect();
    let spread = spread_repeated_times(&times);
    if spread != times {
        log.warnings.push(format!(
            "{}: laser timestamps repeat (printed with too few digits); \
             scans sharing a stamp were spread evenly up to the next stamp",
            path.display()
        ));
        for (s, t) in log.scans.iter_mut().zip(spread) {
            s.timestamp = t;
        }
        let odom_times: Vec<f64> = log.odom.iter().map(|o| o.0).collect();
        for (o, t) in log.odom.iter_mut().zip(spread_repeated_times(&odom_times)) {
            o.0 = t;
        }
    }
    if log.scans.is_empty() {
        return Err(IoError::Empty {
            path: path.to_path_buf(),
            problem: "no usable FLASER or ROBOTLASER1 line: not a CARMEN laser log".into(),
        });
    }
    Ok(log)
}

/// Makes runs of equal times strictly increasing: the k lines of a run at `t`
/// get `t + j (t_next - t) / k`, `t_next` being the next different time (for the
/// last run, the median step between distinct times). Other times are kept.
fn spread_repeated_times(times: &[f64]) -> Vec<f64> {
    let mut distinct: Vec<f64> = times.to_vec();
    distinct.dedup();
    let mut steps: Vec<f64> = distinct
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    steps.sort_by(f64::total_cmp);
    let median_step = steps.get(steps.len() / 2).copied().unwrap_or(1.0);
    let mut out = Vec::with_capacity(times.len());
    let mut i = 0;
    while i < times.len() {
        let t = times[i];
        let mut k = 1;
        while i + k < times.len() && times[i + k] == t {
            k += 1;
        }
        let next = times
            .get(i + k)
            .copied()
            .filter(|n| *n > t)
            .unwrap_or(t + median_step);
        for j in 0..k {
            out.push(if k == 1 {
                t
            } else {
                t + j as f64 * (next - t) / k as f64
            });
        }
        i += k;
    }
    out
}

fn parse_param(rest: &[&str], log: &mut CarmenLog) {
    let (Some(&name), Some(value)) = (
        rest.first(),
        rest.get(1).and_then(|v| v.parse::<f64>().ok()),
    ) else {
        return;
    };
    if !value.is_finite() {
        return;
    }
    match name {
        // Given in radians in the logs seen; a value above 2 pi can only be degrees.
        "laser_front_laser_fov" if value > 0.0 => {
            log.fov = Some(if value > std::f64::consts::TAU {
                value.to_radians()
            } else {
                value
            })
        }
        "robot_front_laser_max" if value > 0.0 => log.front_laser_max = Some(value),
        "robot_frontlaser_offset" => log.laser_offset = value,
        _ => {}
    }
}

fn parse_flaser(rest: &[&str], line: usize) -> Result<CarmenScan, String> {
    let n: usize = rest
        .first()
        .and_then(|w| w.parse().ok())
        .ok_or("the beam count is not a number")?;
    // n ranges, then 7 numbers (pose, odometry, timestamp).
    let need = 1 + n + 7;
    if rest.len() < need {
        return Err(format!(
            "too few numbers: {} beams need {need} fields after FLASER, found {}",
            n,
            rest.len()
        ));
    }
    let v = numbers(&rest[1..need]).ok_or("a field that should be a number is not")?;
    let tail = &v[n..];
    Ok(CarmenScan {
        line,
        timestamp: tail[6],
        start_angle: None,
        fov: None,
        ranges: v[..n].to_vec(),
        remissions: Vec::new(),
        laser_pose: Pose2::new(tail[0], tail[1], tail[2]),
        odom: Pose2::new(tail[3], tail[4], tail[5]),
        max_range: None,
    })
}

fn parse_robotlaser(rest: &[&str], line: usize) -> Result<CarmenScan, String> {
    let count_at = |i: usize| -> Result<usize, String> {
        rest.get(i)
            .and_then(|w| w.parse::<usize>().ok())
            .ok_or_else(|| format!("field {} should be a count", i + 1))
    };
    // type start fov res max_range accuracy remission_mode n
    let n = count_at(7)?;
    let m = count_at(8 + n)?;
    let need = 8 + n + 1 + m + 12;
    if rest.len() < need {
        return Err(format!(
            "too few numbers: {n} ranges and {m} remissions need {need} fields after ROBOTLASER1, found {}",
            rest.len()
        ));
    }
    let head = numbers(&rest[..7]).ok_or("a header field is not a number")?;
    let ranges = numbers(&rest[8..8 + n]).ok_or("a range is not a number")?;
    let remissions = numbers(&rest[9 + n..9 + n + m]).ok_or("a remission is not a number")?;
    let t = numbers(&rest[9 + n + m..need]).ok_or("a pose field is not a number")?;
    Ok(CarmenScan {
        line,
        timestamp: t[11],
        start_angle: Some(head[1]),
        fov: Some(head[2]),
        ranges,
        remissions: if m == n { remissions } else { Vec::new() },
        laser_pose: Pose2::new(t[0], t[1], t[2]),
        odom: Pose2::new(t[3], t[4], t[5]),
        max_range: Some(head[4]),
    })
}

fn parse_odom(rest: &[&str]) -> Result<(f64, Pose2, f64, f64), String> {
    if rest.len() < 7 {
        return Err(format!("too few numbers: need 7, found {}", rest.len()));
    }
    let v = numbers(&rest[..7]).ok_or("a field that should be a number is not")?;
    Ok((v[6], Pose2::new(v[0], v[1], v[2]), v[3], v[4]))
}

fn stamp(seconds: f64) -> Time {
    Time::from_ns((seconds * 1e9).round() as i64)
}

impl CarmenLog {
    /// The range at or above which a reading is "no return": the largest value in
    /// the log (the max-range code) less a tolerance, or `robot_front_laser_max`
    /// when that is smaller.
    pub fn no_return_limit(&self) -> f64 {
        let max_seen = self
            .scans
            .iter()
            .flat_map(|s| s.ranges.iter().copied())
            .filter(|r| r.is_finite())
            .fold(0.0f64, f64::max);
        let code = max_seen - MAX_CODE_TOLERANCE_M;
        match self.front_laser_max {
            Some(m) => m.min(code),
            None => code,
        }
    }

    /// Encodes the log as ROS 2 messages: `/tf_static` (laser mount), `/scan`,
    /// `/pose` (the corrected robot pose) and `/odom`.
    pub fn to_raw_store(&self) -> RawStore {
        let mut store = RawStore::default();
        let tf = store.add_channel(cdr_channel(RosType::TfMessage, "/tf_static"));
        let scan = store.add_channel(cdr_channel(RosType::LaserScan, "/scan"));
        let pose = store.add_channel(cdr_channel(RosType::PoseWithCovarianceStamped, "/pose"));
        let odom = store.add_channel(cdr_channel(RosType::Odometry, "/odom"));
        let limit = self.no_return_limit();
        let mount = Pose2::new(self.laser_offset, 0.0, 0.0);
        let first_t = self.scans.first().map(|s| s.timestamp).unwrap_or(0.0);
        let mut messages: Vec<(f64, usize, Vec<u8>)> = Vec::new();
        let tf_msg = TfMessageMsg {
            transforms: vec![TransformStampedMsg {
                header: Header {
                    stamp: stamp(first_t),
                    frame_id: "base_link".into(),
                },
                child_frame_id: "laser".into(),
                transform: TransformMsg {
                    translation: Vector3 {
                        x: mount.x,
                        y: 0.0,
                        z: 0.0,
                    },
                    rotation: Default::default(),
                },
            }],
        };
        let mut push = |t: f64, ch: usize, bytes: Result<Vec<u8>, super::ros::CdrError>| {
            // Encoding plain structs cannot fail; a failure would be a bug, not bad input.
            if let Ok(b) = bytes {
                messages.push((t, ch, b));
            }
        };
        push(first_t, tf, encode_cdr(&tf_msg));
        for s in &self.scans {
            let n = s.ranges.len();
            let fov = s.fov.or(self.fov).unwrap_or(std::f64::consts::PI);
            let start = s.start_angle.unwrap_or(-fov / 2.0);
            let increment = if n > 1 { fov / (n - 1) as f64 } else { fov };
            let scan_limit = s
                .max_range
                .filter(|m| *m > 0.0)
                .map_or(limit, |m| m.min(limit));
            let header = Header {
                stamp: stamp(s.timestamp),
                frame_id: "laser".into(),
            };
            let msg = LaserScanMsg {
                header: header.clone(),
                angle_min: start as f32,
                angle_max: (start + increment * n.saturating_sub(1) as f64) as f32,
                angle_increment: increment as f32,
                time_increment: 0.0,
                scan_time: 0.0,
                range_min: 0.0,
                // Just below the limit, so the max-range code reads as no return
                // while the logged value itself is kept.
                range_max: (scan_limit - 1e-3) as f32,
                ranges: s.ranges.iter().map(|&r| r as f32).collect(),
                intensities: s.remissions.iter().map(|&r| r as f32).collect(),
            };
            push(s.timestamp, scan, encode_cdr(&msg));
            // FLASER gives the laser's pose; base_link is the mount offset behind it.
            let robot = s.laser_pose.compose(&Pose2::new(-mount.x, 0.0, 0.0));
            let pose_msg = PoseWithCovarianceStampedMsg {
                header: Header {
                    stamp: header.stamp,
                    frame_id: "map".into(),
                },
                pose: PoseWithCovariance {
                    pose: PoseMsg::from_pose2(robot),
                    covariance: [0.0; 36],
                },
            };
            push(s.timestamp, pose, encode_cdr(&pose_msg));
        }
        let odom_samples: Vec<(f64, Pose2, f64, f64)> = if self.odom.is_empty() {
            self.scans
                .iter()
                .map(|s| (s.timestamp, s.odom, 0.0, 0.0))
                .collect()
        } else {
            self.odom.clone()
        };
        for (t, p, tv, rv) in odom_samples {
            let mut msg = OdometryMsg {
                header: Header {
                    stamp: stamp(t),
                    frame_id: "odom".into(),
                },
                child_frame_id: "base_link".into(),
                ..Default::default()
            };
            msg.pose.pose = PoseMsg::from_pose2(p);
            msg.twist.twist.linear.x = tv;
            msg.twist.twist.angular.z = rv;
            push(t, odom, encode_cdr(&msg));
        }
        // Log time is the message time; file order is time order (stable for ties).
        messages.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut seq = vec![0u32; store.channels.len()];
        for (t, ch, data) in messages {
            let ns = (t * 1e9).round().max(0.0) as u64;
            store.messages.push(RawMessage {
                channel: ch,
                sequence: seq[ch],
                log_time: ns,
                publish_time: ns,
                data,
            });
            seq[ch] += 1;
        }
        store
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flaser_fields_by_position() {
        let text = "PARAM robot_frontlaser_offset 0.5 nohost 0\n\
                    FLASER 3 1.0 2.0 81.91 10 20 0.5 11 21 0.6 3.25 host 3.25\n";
        let log = parse_carmen(text, Path::new("t.log")).unwrap();
        let s = &log.scans[0];
        assert_eq!(s.ranges, vec![1.0, 2.0, 81.91]);
        assert_eq!(s.laser_pose, Pose2::new(10.0, 20.0, 0.5));
        assert_eq!(s.odom, Pose2::new(11.0, 21.0, 0.6));
        assert_eq!(s.timestamp, 3.25);
        assert_eq!(log.laser_offset, 0.5);
        assert!((log.no_return_limit() - (81.91 - MAX_CODE_TOLERANCE_M)).abs() < 1e-9);
    }

    #[test]
    fn short_lines_are_named_and_skipped() {
        let text = "FLASER 3 1.0 2.0\nFLASER 1 1.0 0 0 0 0 0 0 1.0 h 1.0\n";
        let log = parse_carmen(text, Path::new("t.log")).unwrap();
        assert_eq!(log.scans.len(), 1);
        assert!(
            log.warnings[0].starts_with("t.log:1: FLASER: too few numbers"),
            "{:?}",
            log.warnings
        );
        let err = parse_carmen("FLASER 9 1\n", Path::new("bad.log")).unwrap_err();
        assert!(err.to_string().contains("bad.log"));
    }

    #[test]
    fn repeated_stamps_are_spread_to_the_next() {
        assert_eq!(spread_repeated_times(&[1.0, 2.0, 3.0]), vec![1.0, 2.0, 3.0]);
        assert_eq!(
            spread_repeated_times(&[10.0, 10.0, 20.0, 20.0, 20.0, 20.0, 30.0]),
            vec![10.0, 15.0, 20.0, 22.5, 25.0, 27.5, 30.0]
        );
        // The last run uses the median step (10).
        assert_eq!(
            spread_repeated_times(&[0.0, 10.0, 10.0]),
            vec![0.0, 10.0, 15.0]
        );
    }

    #[test]
    fn robotlaser_with_remissions() {
        // type start fov res max acc mode n r.. m rem.. lx ly lt rx ry rt tv rv fsd ssd ta ts host lts
        let text = "ROBOTLASER1 0 -1.5 3.0 1.5 30 0.01 0 3 1 2 3 3 10 20 30 \
                    1 2 0.1 0.9 1.9 0.1 0 0 0 0 0 7.5 h 7.5\n";
        let log = parse_carmen(text, Path::new("r.log")).unwrap();
        let s = &log.scans[0];
        assert_eq!(s.ranges, vec![1.0, 2.0, 3.0]);
        assert_eq!(s.remissions, vec![10.0, 20.0, 30.0]);
        assert_eq!(s.start_angle, Some(-1.5));
        assert_eq!(s.fov, Some(3.0));
        assert_eq!(s.laser_pose, Pose2::new(1.0, 2.0, 0.1));
        assert_eq!(s.timestamp, 7.5);
    }
}
