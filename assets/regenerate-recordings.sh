#!/usr/bin/env bash
# Regenerates every bundled recording in recordings/ from assets/ (worlds, trajectories)
# with the default sensor model and seed 1. tests/scenes.rs checks the files match.
#   ./assets/regenerate-recordings.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/mirrorscope
for world in assets/worlds/*.toml; do
  name=$(basename "$world" .toml)
  "$bin" sim "$world" --trajectory "assets/trajectories/$name.toml" --seed 1 --out "recordings/$name.mcap"
done
"$bin" import ../shared/data/carmen/intel-corrected.log.gz --out recordings/intel.mcap
du -ch recordings/*.mcap | tail -1
