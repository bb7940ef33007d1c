#!/usr/bin/env bash
# mirrorscope's reader beside the Python ones on the same file: every LaserScan
# of a 720-beam recording decoded. Installs Python's mcap, mcap-ros2-support and
# rosbags in target/py-venv. Prints seconds, MB/s and the ratios (BENCHMARKS.md).
#
# Usage: scripts/bench-readers.sh [MCAP]   (default: corridor60 repeated to 8 MB, the
#        loading benchmark's file, without its JSON world channel, which rosbags cannot read)
set -euo pipefail
cd "$(dirname "$0")/.."
py=target/py-venv/bin/python
[ -x "$py" ] || python3 -m venv target/py-venv
"$py" -m pip install -q -r tests/python/requirements.txt rosbags==0.11.9
cargo build --release --quiet
src="${1:-target/bench-data/synthetic-8mb.mcap}"
[ -f "$src" ] || cargo bench --bench first_frame -- --test >/dev/null  # makes the 8 MB file
file=target/bench-data/$(basename "$src" .mcap)-cdr-only.mcap
[ -f "$file" ] || "$py" tests/python/bench_readers.py make-cdr-only "$src" "$file"
mb=$(python3 -c "import os,sys; print(os.path.getsize(sys.argv[1]) / 1e6)" "$file")
best() { # the best of three runs of "$@", seconds
  local b=""
  for _ in 1 2 3; do
    local s; s=$("$@")
    b=$(python3 -c "import sys; a=sys.argv[1]; b=sys.argv[2]; print(b if a=='' or float(b)<float(a) else a)" "$b" "$s")
  done
  echo "$b"
}
ours() { /usr/bin/time -f %e target/release/mirrorscope info "$file" 2>&1 >/dev/null | tail -1; }
theirs() { "$py" tests/python/bench_readers.py "$1" "$file" | awk '{print $3}'; }
t_ours=$(best ours)
t_mcap=$(best theirs mcap)
t_rosbags=$(best theirs rosbags)
python3 - "$mb" "$t_ours" "$t_mcap" "$t_rosbags" "$file" <<'PY'
import sys
mb, ours, mcap, rosbags, f = float(sys.argv[1]), *map(float, sys.argv[2:5]), sys.argv[5]
print(f"{f}: {mb:.1f} MB")
for name, t in [("mirrorscope info (whole recording: scans, poses, sonar, raw bytes)", ours),
                ("python mcap + mcap-ros2-support (LaserScan only)", mcap),
                ("python rosbags AnyReader (LaserScan only)", rosbags)]:
    print(f"  {name}: {t:.3f} s, {mb / t:.0f} MB/s, {t / ours:.1f}x mirrorscope's time")
PY
