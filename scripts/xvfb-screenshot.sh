#!/usr/bin/env bash
# A screenshot of the real mirrorscope window, as a user sees it, without a
# display: the release binary under Xvfb, a few clicks by xdotool, the root
# window captured with ImageMagick. Writes docs/window.png (the README's).
#
# Needs: xvfb, xauth, imagemagick, xdotool (Debian: apt-get install xvfb xauth imagemagick xdotool).
# Usage: scripts/xvfb-screenshot.sh [RECORDING] [OUT.png]
set -euo pipefail
cd "$(dirname "$0")/.."
rec="${1:-recordings/yw_corridor.mcap}"
out="${2:-docs/window.png}"
for tool in xvfb-run import xdotool; do
  command -v "$tool" >/dev/null || { echo "needs $tool (apt-get install xvfb xauth imagemagick xdotool)" >&2; exit 1; }
done
cargo build --release --quiet
# A fresh session (no saved layout, comparison or parameters of whoever runs it).
export MIRRORSCOPE_SESSION="$(mktemp -d)/session.toml"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
chmod 700 "$XDG_RUNTIME_DIR"
xvfb-run -a -s "-screen 0 1400x860x24" bash -c '
  set -e
  target/release/mirrorscope view "$0" &
  app=$!
  sleep 6                                    # load, first frame, the background run
  win=$(xdotool search --sync --name mirrorscope | head -1)
  xdotool windowsize "$win" 1400 860 windowmove "$win" 0 0
  sleep 1
  # Clicks at the 1400 x 860 layout: the map "after", then the last frame (">|").
  xdotool mousemove 176 60 click 1
  sleep 1
  xdotool mousemove 265 818 click 1
  sleep 3
  import -window root "$1"
  kill "$app"
' "$rec" "$out"
echo "wrote $out"
