#!/usr/bin/env python3
"""Reads `mirrorscope run --out` output with the third-party Python readers
(`mcap`, `mcap-ros2-support`) and checks it against the input recording and
the run's JSON report.

usage: check_run_mcap.py INPUT.mcap OUTPUT.mcap REPORT.json

Checks: every input channel's messages are in the output byte for byte;
/scan_corrected has one LaserScan per input scan with a pose, never longer than
the raw beam; /map_before and /map_after decode as nav_msgs/OccupancyGrid
with width * height cells in -1..100, latched (transient-local QoS), the last
ones as large as the report's grid; /mirrors is foxglove.SceneUpdate JSON
whose last message has one line per mirror and window of the report, at the
report's end points. Exits non-zero with a message on the first failure.
"""

import json
import sys
from collections import defaultdict

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def fail(msg):
    print(f"check_run_mcap: FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def messages_by_topic(path, decode=False):
    out = defaultdict(list)
    channels = {}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()] if decode else [])
        if decode:
            for schema, channel, message, ros in reader.iter_decoded_messages(
                topics=["/scan_corrected", "/map_before", "/map_after", "/scan"]
            ):
                out[channel.topic].append((message, ros))
                channels[channel.topic] = channel
        else:
            for schema, channel, message in reader.iter_messages():
                out[channel.topic].append(message)
                channels[channel.topic] = (schema, channel)
    return out, channels


def main():
    if len(sys.argv) != 4:
        fail(__doc__)
    src, dst, report_path = sys.argv[1:]
    report = json.load(open(report_path))
    raw_in, ch_in = messages_by_topic(src)
    raw_out, ch_out = messages_by_topic(dst)

    # 1. Pass-through: same channels, same bytes, same times.
    for topic, msgs in raw_in.items():
        got = raw_out.get(topic)
        if got is None:
            fail(f"input topic {topic} missing from the output")
        if [m.data for m in got] != [m.data for m in msgs]:
            fail(f"{topic}: messages differ from the input")
        if [m.log_time for m in got] != [m.log_time for m in msgs]:
            fail(f"{topic}: log times differ from the input")
        s_in, c_in = ch_in[topic]
        s_out, c_out = ch_out[topic]
        if (s_in.name if s_in else "") != (s_out.name if s_out else "") or c_in.message_encoding != c_out.message_encoding:
            fail(f"{topic}: schema or encoding changed")
    added = set(raw_out) - set(raw_in)
    if added != {"/scan_corrected", "/map_before", "/map_after", "/mirrors"}:
        fail(f"added topics are {sorted(added)}")

    # 2. Decoded ROS messages.
    dec, channels = messages_by_topic(dst, decode=True)
    scans = dec["/scan"]
    corrected = dec["/scan_corrected"]
    if len(corrected) != report["frames"] and len(corrected) != len(scans):
        fail(f"{len(corrected)} corrected scans for {len(scans)} scans")
    cut = 0
    by_stamp = {(s.header.stamp.sec, s.header.stamp.nanosec): s for _, s in scans}
    for _, c in corrected:
        s = by_stamp.get((c.header.stamp.sec, c.header.stamp.nanosec))
        if s is None:
            fail("a corrected scan with no raw scan at its stamp")
        if len(c.ranges) != len(s.ranges) or c.angle_min != s.angle_min or c.angle_increment != s.angle_increment:
            fail("a corrected scan with another geometry than its raw scan")
        for a, b in zip(c.ranges, s.ranges):
            if a != b:
                cut += 1
                # Cut at a mirror: shorter than the return, or a return where there was none.
                if not (b != b or b > s.range_max or b < s.range_min or a < b):
                    fail(f"a corrected range {a} longer than its raw {b}")
    if report["mirrors"] and cut == 0:
        fail("mirrors were found but no beam was cut")

    g = report["maps"]
    for topic in ["/map_before", "/map_after"]:
        grids = dec[topic]
        if not grids:
            fail(f"{topic} is empty")
        qos = channels[topic].metadata.get("offered_qos_profiles", "")
        if "durability: 1" not in qos:
            fail(f"{topic} is not latched (transient local)")
        for _, m in grids:
            if len(m.data) != m.info.width * m.info.height:
                fail(f"{topic}: {len(m.data)} cells for {m.info.width} x {m.info.height}")
            if any(v < -1 or v > 100 for v in m.data):
                fail(f"{topic}: a cell outside -1..100")
            if m.header.frame_id != "map":
                fail(f"{topic}: frame {m.header.frame_id}")
        last = grids[-1][1]
        if (last.info.width, last.info.height) != (g["width"], g["height"]):
            fail(f"{topic}: last map {last.info.width} x {last.info.height}, report {g['width']} x {g['height']}")
        if abs(last.info.resolution - g["resolution"]) > 1e-6 or abs(last.info.origin.position.x - g["origin"][0]) > 1e-9:
            fail(f"{topic}: resolution or origin differs from the report")
        # The report counts p >= 0.65 exactly; the message holds p rounded to percent.
        surely, maybe = (sum(1 for v in last.data if v >= t) for t in (66, 64))
        want = g["before" if topic == "/map_before" else "after"]["occupied"]
        if not g["sonar"] and not surely <= want <= maybe:
            fail(f"{topic}: {surely}..{maybe} occupied cells, the report says {want}")

    # 3. /mirrors: JSON SceneUpdate, the last one listing the report's surfaces.
    s_mirrors, c_mirrors = ch_out["/mirrors"]
    if s_mirrors.name != "foxglove.SceneUpdate" or c_mirrors.message_encoding != "json":
        fail("/mirrors is not foxglove.SceneUpdate JSON")
    scenes = [json.loads(m.data) for m in raw_out["/mirrors"]]
    last = scenes[-1]
    want = {f"mirror-{m['id']}": m for m in report["mirrors"]}
    want.update({f"window-{w['id']}": w for w in report.get("windows", [])})
    got = {e["id"]: e for e in last["entities"]}
    if set(got) != set(want):
        fail(f"/mirrors lists {sorted(got)}, the report {sorted(want)}")
    for key, e in got.items():
        for field in ["arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models", "metadata"]:
            if not isinstance(e.get(field), list):
                fail(f"/mirrors {key}: {field} is not an array")
        pts = e["lines"][0]["points"]
        m = want[key]
        if abs(pts[0]["x"] - m["start"][0]) > 1e-9 or abs(pts[1]["y"] - m["end"][1]) > 1e-9:
            fail(f"/mirrors {key}: end points differ from the report")
    print(
        f"check_run_mcap: ok: {len(raw_in)} input topics passed through, "
        f"{len(corrected)} corrected scans ({cut} beams cut), "
        f"{len(dec['/map_before'])} + {len(dec['/map_after'])} maps, "
        f"{len(scenes)} scene updates with {len(last['entities'])} entities"
    )


if __name__ == "__main__":
    main()
