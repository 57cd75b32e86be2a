#!/usr/bin/env bash
# The motion model against TOPP-RA and Ruckig on the demo cells (issue: the clock).
#
#   cargo build --release && benches/run_motion.sh [--seconds S] [--python PY]   (TAKT=path/to/takt to use another build)
#
# Solves p1–p4 with their defaults (metric `trapezoid`), runs `takt bench motion` on each
# solution (takt's times, and its own phase-plane reference), then
# benches/motion_reference.py (TOPP-RA for the default metric, Ruckig for `s-curve` on
# the same executed paths). Writes benches/results/motion.md. Needs a Python with
# toppra, ruckig and numpy (default /tmp/venv/bin/python).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_CELL=20
PY=/tmp/venv/bin/python
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) SECONDS_PER_CELL="$2"; shift 2 ;;
    --python) PY="$2"; shift 2 ;;
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
done
TAKT=${TAKT:-target/release/takt}
WORK=$(mktemp -d)
OUT=benches/results/motion.md
{
  echo "# Predicted cycle time against TOPP-RA and Ruckig (\`benches/run_motion.sh\`)"
  echo
  echo "Each demo cell solved with its defaults (\`takt solve CELL --seconds $SECONDS_PER_CELL\`, metric \`trapezoid\`), then"
  echo "\`takt bench motion\` and \`benches/motion_reference.py\` on the executed path (every path point at rest)."
  echo "TOPP-RA: velocity + acceleration limits, 1000 grid points per segment. Ruckig: velocity, acceleration and jerk, phase-synchronised;"
  echo "compared with takt's \`s-curve\` times of the same path (\`takt bench motion --metric s-curve\`). Times in seconds (busy = motion + process)."
  echo
  echo "| cell | segments | cycle in file | takt cycle | takt's phase-plane reference | TOPP-RA cycle | takt / TOPP-RA | worst segment | takt s-curve cycle | Ruckig cycle | s-curve / Ruckig |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
} > "$WORK/table.md"
for c in p1 p2 p3 p4; do
  $TAKT demo "$c" --out "$WORK/$c.cell.json"
  $TAKT solve "$WORK/$c.cell.json" --seconds "$SECONDS_PER_CELL" --out "$WORK/$c.sol.json" > /dev/null
  # The verdict is recorded, not required: the clock is compared on the executed path
  # whatever else check finds (robot–robot conflicts no zone resolves, say).
  if $TAKT check "$WORK/$c.cell.json" "$WORK/$c.sol.json" > "$WORK/$c.check.txt"; then verdict=valid; else verdict="invalid ($(grep -c '^error' "$WORK/$c.check.txt") errors)"; fi
  echo "$c: takt check: $verdict" >> "$WORK/verdicts.txt"
  $TAKT bench motion "$WORK/$c.cell.json" "$WORK/$c.sol.json" > "$WORK/$c.motion.json"
  $TAKT bench motion "$WORK/$c.cell.json" "$WORK/$c.sol.json" --metric s-curve > "$WORK/$c.scurve.json"
  "$PY" benches/motion_reference.py "$WORK/$c.motion.json" --scurve-json "$WORK/$c.scurve.json" --markdown "$c" | tail -1 >> "$WORK/table.md"
done
{
  cat "$WORK/table.md"
  echo
  echo "\`takt check\` of each solution (all rules: obstacles, corridor, robot pairs, zones):"
  echo
  sed 's/^/- /' "$WORK/verdicts.txt"
  echo
  echo "Machine: $(nproc) cores; $(date -u +%Y-%m-%d)."
} > "$OUT"
cat "$OUT"
