#!/usr/bin/env bash
# Desktop-app frame times on the 6-robot demo cell p4, side by side: the lean painter
# (the default on CPU renderers) against egui-wgpu's own painter (TAKT_PAINTER=egui),
# idle, while solving, while the camera turns every frame (--orbit), and both; prints a
# Markdown table of the frame interval (mean, p95) and frames per second.
#
#   benches/run_app_frames.sh [--size WxH] [--seconds S] [--runs K] [--baseline BIN]
#
#   --size WxH   window size (default 1600x1000)
#   --seconds S  length of each run (default 14; a run's solve takes 20 s, so every
#                "solving" figure is measured while the optimiser works)
#   --runs K     runs per cell of the table, alternating painters (default 3); the table
#                gives the run with the median mean
#   --baseline BIN  also measure BIN, another build of takt (e.g. an earlier commit),
#                in the same alternation (rows "baseline"; scenes without --orbit only
#                when BIN lacks it)
#
# Needs a display or xvfb-run (package xvfb). Environment: TAKT (the binary, default
# target/release/takt). The app repaints continuously with --frame-stats. Run it on an
# otherwise idle machine: the figures are wall times.
set -uo pipefail
cd "$(dirname "$0")/.."

TAKT=${TAKT:-target/release/takt}
SIZE=1600x1000
SECONDS_PER_RUN=14
RUNS=3
BASELINE=""

while [ $# -gt 0 ]; do
  case "$1" in
    --size) SIZE=$2; shift 2 ;;
    --seconds) SECONDS_PER_RUN=$2; shift 2 ;;
    --runs) RUNS=$2; shift 2 ;;
    --baseline) BASELINE=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
[ -x "$TAKT" ] || { echo "no $TAKT: run cargo build --release first" >&2; exit 1; }
if [ -z "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  command -v xvfb-run >/dev/null || { echo "no display and no xvfb-run (apt install xvfb xauth)" >&2; exit 1; }
  WRAP=(xvfb-run -a -s "-screen 0 ${SIZE}x24")
else
  WRAP=()
fi
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-$(mktemp -d)}
chmod 700 "$XDG_RUNTIME_DIR"

# One run: prints "mean p95" of the frame interval (ms) from the closing statistics line,
# over the frames while solving when the run solves.
measure() {
  local painter=$1; shift
  local line bin=$TAKT
  if [ "$painter" = baseline ]; then
    bin=$BASELINE
    if [[ " $* " == *" --orbit "* ]] && ! "$bin" gui --help | grep -q -- --orbit; then
      return
    fi
  fi
  line=$(TAKT_PAINTER=$painter "${WRAP[@]}" "$bin" gui --size "$SIZE" --frame-stats --quit-after "$SECONDS_PER_RUN" "$@" 2>&1 >/dev/null | grep "frame-stats total")
  if [[ " $* " == *" --run "* ]]; then
    line=${line#*while solving}
  else
    line=${line%%; while solving*}
  fi
  echo "$line" | sed -E 's/.*mean ([0-9.]+) ms.*p95 ([0-9.]+) ms.*/\1 \2/' | head -1
}

probe=$(mktemp -d)
adapter=$("$TAKT" render assets/cells/p4.cell.json --out "$probe/probe.png" --size 64x64 --json 2>/dev/null | sed -nE 's/.*"adapter": *"([^"]*)".*/\1/p')
rm -rf "$probe"
echo "Frame interval of \`takt gui\` on p4, ${SIZE}, ${SECONDS_PER_RUN} s per run, median of ${RUNS} runs, adapter: ${adapter:-unknown}"
echo
echo "| scene | painter | mean ms | p95 ms | fps |"
echo "|---|---|---:|---:|---:|"
for scenario in "idle|" "solving|--run" "orbiting|--orbit" "orbiting while solving|--run --orbit"; do
  name=${scenario%%|*}
  args=${scenario#*|}
  painters=(lean egui)
  [ -n "$BASELINE" ] && painters+=(baseline)
  declare -A runs=()
  # Alternate the painters so that a slow spell of the machine hits both alike.
  for _ in $(seq "$RUNS"); do
    for painter in "${painters[@]}"; do
      # shellcheck disable=SC2086
      runs[$painter]+="$(measure "$painter" $args)"$'\n'
    done
  done
  for painter in "${painters[@]}"; do
    # The run with the median mean.
    read -r mean p95 <<<"$(printf '%s' "${runs[$painter]}" | grep . | sort -n | awk '{ a[NR] = $0 } END { if (NR) print a[int((NR + 1) / 2)] }')"
    if [ -n "${mean:-}" ]; then
      fps=$(awk -v m="$mean" 'BEGIN { printf "%.0f", 1000 / m }')
      echo "| $name | $painter | $mean | $p95 | $fps |"
    else
      echo "| $name | $painter | (not measured) | | |"
    fi
  done
  unset runs
done
