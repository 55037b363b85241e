#!/usr/bin/env bash
# The main job: build cormp, replay a recorded drive through the planner open-loop, print the
# summary (the driver's lane changes against cormp's and the baselines' proposals, efficiency)
# and draw the pictures.
#
#   tools/demo.sh [LOG]        LOG defaults to logs/highway.lcmlog; results go to out/<name>/
#
# Environment: CORMP_BUILD_DIR (default build/, the same as tools/test.sh), CORMP_REPLAY_ARGS
# (extra cormp-replay options, e.g. "--profile aggressive").
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="${CORMP_BUILD_DIR:-$here/build}"
log="${1:-$here/logs/highway.lcmlog}"

if [ ! -f "$log" ]; then
  echo "demo: no such log: $log" >&2
  exit 2
fi
log=$(cd "$(dirname "$log")" && pwd)/$(basename "$log")
name=$(basename "$log"); name=${name%.lcmlog}; name=${name%.log}
out="$here/out/$name"

"$here/tools/setup.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)" --target cormp-replay >/dev/null

replay="$build/tools/replay/cormp-replay"
py="$here/.venv/bin/python"
[ -x "$py" ] || py=python3

mkdir -p "$out"
# shellcheck disable=SC2086 # CORMP_REPLAY_ARGS is a list of options
"$replay" --quiet --out "$out" ${CORMP_REPLAY_ARGS:-} "$log"
cat "$out/summary.txt"
"$py" "$here/tools/plot/plot_replay.py" "$out"
echo "demo: outputs in $out (out.lcmlog, cycles.jsonl, cycles.csv, summary.json, summary.txt, *.png)"
