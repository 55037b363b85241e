#!/usr/bin/env bash
# Instructions per cormp_step with valgrind's callgrind (deterministic,
# independent of the machine's clock). Usage: bench/callgrind.sh [path/to/cormp-bench] [cycles]
set -euo pipefail
bench=${1:-build/bench/cormp-bench}
cycles=${2:-200}
if ! command -v valgrind >/dev/null 2>&1; then
  echo "callgrind.sh: valgrind is not installed (apt-get install valgrind)" >&2
  exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for scene in treadmill drive; do
  for n in 8 32 64; do
    valgrind --tool=callgrind --toggle-collect=cormp_step --callgrind-out-file="$tmp/cg.$n" \
      "$bench" --scene "$scene" --objects "$n" --cycles "$cycles" --warmup 0 >/dev/null 2>"$tmp/log.$n"
    ir=$(sed -n 's/^summary: *\([0-9]*\).*/\1/p' "$tmp/cg.$n" | head -1)
    [ -n "$ir" ] || ir=$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$tmp/cg.$n" | head -1)
    echo "$scene objects $n  cycles $cycles  instructions per cycle $((ir / cycles))"
  done
done
