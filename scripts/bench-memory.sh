#!/usr/bin/env bash
# Peak memory of `mirrorscope run` and `snapshot` against recording length:
# the lab world driven for 1 to N laps (about 520 sweeps of 720 beams a lap),
# each as `run --report`, `run --report --out --map-before --map-after`, and
# `snapshot` (the viewer's view headless) held whole and paged; peak resident
# set from /usr/bin/time. Writes target/bench-memory.csv; then
# `python3 scripts/scaling-plots.py` draws docs/bench/memory.svg (BENCHMARKS.md).
#
# Usage: scripts/bench-memory.sh [LAPS...]   (default: 1 2 4 8 16 32)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/mirrorscope
dir=target/bench-memory
mkdir -p "$dir"
csv=target/bench-memory.csv
echo "frames,file_mb,command,peak_mb,seconds" > "$csv"
for laps in "${@:-1 2 4 8 16 32}"; do
  for l in $laps; do
    rec="$dir/lab-$l.mcap"
    if [ ! -f "$rec" ]; then
      sed "s/^laps = .*/laps = $l/" assets/trajectories/lab.toml > "$dir/lab-$l.toml"
      "$bin" sim assets/worlds/lab.toml --trajectory "$dir/lab-$l.toml" --out "$rec" >/dev/null
    fi
    frames=$("$bin" info "$rec" --json | python3 -c "import json,sys; print(json.load(sys.stdin)['frames'])")
    mb=$(python3 -c "import os,sys; print(round(os.path.getsize(sys.argv[1]) / 1e6, 1))" "$rec")
    measure() { # label, then the command and its arguments after the recording
      local label=$1; shift
      local cmd=$1; shift
      local out; out=$( { /usr/bin/time -f "%M %e" "$bin" "$cmd" "$rec" "$@" >/dev/null; } 2>&1 | tail -1)
      echo "$frames,$mb,$label,$(echo "$out" | awk '{print $1 / 1024}'),$(echo "$out" | awk '{print $2}')" >> "$csv"
      echo "$frames frames ($mb MB): $label peak $(echo "$out" | awk '{printf "%.0f", $1 / 1024}') MB in $(echo "$out" | awk '{print $2}') s"
    }
    measure "run" run --report "$dir/r.json"
    measure "run --out" run --report "$dir/r.json" --out "$dir/o.mcap" --map-before "$dir/b.pgm" --map-after "$dir/a.pgm"
    # The viewer's main view headless (load, the whole recording's run, one
    # frame drawn): held whole, and paged as the viewer opens large files.
    WGPU_BACKEND=gl MIRRORSCOPE_PAGED_FROM_MB=1000000 measure "snapshot (whole)" snapshot --frame 100 --out "$dir/s.png"
    WGPU_BACKEND=gl MIRRORSCOPE_PAGED_FROM_MB=0 measure "snapshot (paged)" snapshot --frame 100 --out "$dir/s.png"
  done
done
