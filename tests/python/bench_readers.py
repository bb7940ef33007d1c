"""Times reading every LaserScan of an MCAP recording with the Python readers
(mcap + mcap-ros2-support, and rosbags), for scripts/bench-readers.sh.

Usage: bench_readers.py make-cdr-only SRC DST   (copy without non-CDR channels: rosbags
                                                 reads only ROS 2 message definitions)
       bench_readers.py mcap FILE | rosbags FILE (prints: messages beams seconds)
"""
import sys
import time
from pathlib import Path


def make_cdr_only(src, dst):
    from mcap.reader import make_reader
    from mcap.writer import Writer, CompressionType
    with open(src, "rb") as f, open(dst, "wb") as out:
        reader = make_reader(f)
        writer = Writer(out, compression=CompressionType.ZSTD)
        writer.start(profile="ros2", library="bench_readers")
        schemas, channels = {}, {}
        for schema, channel, message in reader.iter_messages():
            if channel.message_encoding != "cdr":
                continue
            if schema.id not in schemas:
                schemas[schema.id] = writer.register_schema(schema.name, schema.encoding, schema.data)
            if channel.id not in channels:
                channels[channel.id] = writer.register_channel(
                    channel.topic, channel.message_encoding, schemas[schema.id], channel.metadata)
            writer.add_message(channels[channel.id], message.log_time, message.data,
                               message.publish_time, message.sequence)
        writer.finish()


def read_mcap(path):
    from mcap_ros2.reader import read_ros2_messages
    n = beams = 0
    t = time.perf_counter()
    for m in read_ros2_messages(path, topics=["/scan"]):
        n += 1
        beams += len(m.ros_msg.ranges)
    return n, beams, time.perf_counter() - t


def read_rosbags(path):
    from rosbags.highlevel import AnyReader
    n = beams = 0
    t = time.perf_counter()
    with AnyReader([Path(path)]) as reader:
        conns = [c for c in reader.connections if c.msgtype == "sensor_msgs/msg/LaserScan"]
        for conn, _, raw in reader.messages(connections=conns):
            msg = reader.deserialize(raw, conn.msgtype)
            n += 1
            beams += len(msg.ranges)
    return n, beams, time.perf_counter() - t


if __name__ == "__main__":
    what = sys.argv[1]
    if what == "make-cdr-only":
        make_cdr_only(sys.argv[2], sys.argv[3])
    else:
        n, beams, s = (read_mcap if what == "mcap" else read_rosbags)(sys.argv[2])
        print(n, beams, f"{s:.3f}")
