#!/usr/bin/env bash
# Runs `mirrorscope run` over a fleet of recordings the way a job engine does:
# one independent task per recording (here: xargs with N parallel slots on
# localhost), each writing its own report, then one merge step that writes the
# same summary `mirrorscope run DIR --report S.json` writes (ok, failed,
# mirrors, windows, frames, recordings[{path, report | error}]).
#
# Usage: scripts/fleet-local.sh LIST OUT_DIR [SLOTS] [-- extra run flags]
#   LIST: one recording path per line (# comments, blank lines skipped; relative
#         paths are relative to the list)
#   OUT_DIR: per-recording reports (NNNN.json, NNNN.err) and summary.json
# Needs: a built mirrorscope (MIRRORSCOPE=path, default target/release/mirrorscope), python3.
set -euo pipefail
list="$1"; out="$2"; slots="${3:-2}"
shift $(( $# >= 3 ? 3 : $# ))
[ "${1:-}" = "--" ] && shift
bin="${MIRRORSCOPE:-target/release/mirrorscope}"
mkdir -p "$out"
# The task: what a Kubernetes Indexed Job or a Ray task runs for entry INDEX.
task() {
  local index="$1" path="$2"
  # Relative paths are relative to the list, as `mirrorscope run LIST` reads them.
  case "$path" in /*) ;; *) path="$listdir/$path" ;; esac
  local name; name=$(printf '%04d' "$index")
  # RUN_FLAGS is split into words on purpose (the extra flags of `run`).
  # shellcheck disable=SC2086
  if "$bin" run "$path" --report "$out/$name.json" $RUN_FLAGS > /dev/null 2> "$out/$name.err"; then
    rm -f "$out/$name.err"
  fi
}
export -f task
listdir=$(cd "$(dirname "$list")" && pwd)
export bin out listdir RUN_FLAGS="$*"
# One line per task: its index and its recording. A failed task is the merge's business.
grep -v '^\s*\(#\|$\)' "$list" | nl -v0 -w1 -s' ' \
  | xargs -P "$slots" -L1 bash -c 'task "$0" "$1"' || true
# The merge step (the engine's reduce).
python3 - "$list" "$out" <<'PY'
import json, os, sys
lst, out = sys.argv[1], sys.argv[2]
paths = [l.strip() for l in open(lst) if l.strip() and not l.strip().startswith('#')]
recs = []
for i, p in enumerate(paths):
    rep, err = os.path.join(out, f"{i:04d}.json"), os.path.join(out, f"{i:04d}.err")
    if os.path.exists(rep) and not os.path.exists(err):
        recs.append({"path": p, "report": json.load(open(rep))})
    else:
        msg = open(err).read().strip() if os.path.exists(err) else "no report written"
        recs.append({"path": p, "error": msg})
ok = [r["report"] for r in recs if "report" in r]
summary = {"ok": len(ok), "failed": len(recs) - len(ok),
           "mirrors": sum(len(r["mirrors"]) for r in ok),
           "windows": sum(len(r.get("windows", [])) for r in ok),
           "frames": sum(r["frames"] for r in ok), "recordings": recs}
tmp = os.path.join(out, "summary.json.tmp")
json.dump(summary, open(tmp, "w"), indent=1)
os.replace(tmp, os.path.join(out, "summary.json"))
print(f'{summary["ok"]} ran, {summary["failed"]} failed; {summary["mirrors"]} mirror(s) over {summary["frames"]} frames -> {out}/summary.json')
# As `mirrorscope run DIR|LIST`: a failed recording makes the whole run exit 1.
sys.exit(1 if summary["failed"] else 0)
PY
