#!/usr/bin/env bash
# `takt record` throughput on the README's p4 solution (26.3 s cycle): frames rendered
# and encoded per wall-clock second, × real time (frames/s ÷ fps) and CPU seconds
# (user + system), optionally side by side with another build in alternation, as a
# Markdown table.
#
#   benches/run_record.sh [--size WxH] [--fps N] [--runs K] [--baseline BIN]
#
#   --size WxH      frame size (default 1280x720)
#   --fps N         frames per second of the film (default 30)
#   --runs K        runs per build (default 3), builds alternating run by run
#   --baseline BIN  also measure BIN, another build of takt (e.g. an earlier commit)
#
# Environment: TAKT (the binary, default target/release/takt), WGPU_BACKEND (e.g. gl).
# Needs GNU time (/usr/bin/time). The figures are wall times: run it on an otherwise idle
# machine; the alternation spreads the VM's drift over both builds.
set -uo pipefail
cd "$(dirname "$0")/.."

TAKT=${TAKT:-target/release/takt}
SIZE=1280x720
FPS=30
RUNS=3
BASELINE=""
while [ $# -gt 0 ]; do
  case "$1" in
    --size) SIZE=$2; shift 2 ;;
    --fps) FPS=$2; shift 2 ;;
    --runs) RUNS=$2; shift 2 ;;
    --baseline) BASELINE=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done

builds=("this:$TAKT")
[ -n "$BASELINE" ] && builds=("baseline:$BASELINE" "${builds[@]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A rows
for r in $(seq 1 "$RUNS"); do
  for b in "${builds[@]}"; do
    name=${b%%:*} bin=${b#*:}
    /usr/bin/time -f "%U %S" -o "$work/time" "$bin" record assets/cells/p4.cell.json assets/readme/p4.solution.json \
      --out "$work/$name.mp4" --size "$SIZE" --fps "$FPS" --json > "$work/json" 2>/dev/null || { echo "$bin failed" >&2; exit 1; }
    cell=$(python3 - "$work/json" "$work/time" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
u, s = map(float, open(sys.argv[2]).read().split())
print(f"{d['frames_per_second']:.1f} fps ({d['frames_per_second'] / d['fps']:.2f}×, {u + s:.0f} s CPU)")
PY
)
    rows[$name]="${rows[$name]:-} | $cell"
  done
done
adapter=$(python3 -c "import json; d=json.load(open('$work/json')); print(d['adapter'], '·', d['backend'])")
echo "p4 film, $SIZE at $FPS fps, $adapter, $(nproc) cores"
echo
printf '| build |'; for r in $(seq 1 "$RUNS"); do printf ' run %s |' "$r"; done; echo
printf '|---|'; for r in $(seq 1 "$RUNS"); do printf -- '---:|'; done; echo
for b in "${builds[@]}"; do name=${b%%:*}; echo "| $name${rows[$name]} |"; done
