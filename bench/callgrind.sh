#!/usr/bin/env bash
# Instructions per cormp_step (cormp-bench's bench_cycle) with valgrind's
# callgrind (deterministic, independent of the machine's clock and of
# anything else running on it):
# the mean over the cycles, and the distribution of the single cycles
# (median, p99, max: callgrind dumps its counts after every cycle), so
# that the slowest cycle's cost can be told apart from a preempted one.
# Usage: bench/callgrind.sh [path/to/cormp-bench] [cycles] [objects...]
set -euo pipefail
bench=${1:-build/bench/cormp-bench}
cycles=${2:-200}
shift 2 2>/dev/null || shift $#
sizes=${*:-8 32 64}
if ! command -v valgrind >/dev/null 2>&1; then
  echo "callgrind.sh: valgrind is not installed (apt-get install valgrind)" >&2
  exit 1
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for scene in treadmill drive; do
  for n in $sizes; do
    rm -f "$tmp"/cg.*
    valgrind --tool=callgrind --toggle-collect=bench_cycle --dump-after=bench_cycle \
      --callgrind-out-file="$tmp/cg.out" \
      "$bench" --scene "$scene" --objects "$n" --cycles "$cycles" --warmup 0 >/dev/null 2>"$tmp/log"
    # one file per call (cg.out.1 ...): its "summary:" (or "totals:") line
    for f in "$tmp"/cg.out.*; do
      sed -n 's/^summary: *\([0-9]*\).*/\1/p; s/^totals: *\([0-9]*\).*/\1/p' "$f" | head -1
    done | sort -n >"$tmp/ir"
    got=$(wc -l <"$tmp/ir")
    if [ "$got" -ne "$cycles" ]; then
      echo "callgrind.sh: expected $cycles per-cycle counts, got $got (see valgrind's log below)" >&2
      cat "$tmp/log" >&2
      exit 1
    fi
    awk -v scene="$scene" -v n="$n" -v c="$cycles" '
      { v[NR] = $1; s += $1 }
      END {
        p = int(c * 0.99); if (p < 1) p = 1; if (p > c) p = c
        printf "%s objects %d  cycles %d  instructions per cycle %d  (single cycles: median %d  p99 %d  max %d)\n",
               scene, n, c, int(s / c), v[int((c + 1) / 2)], v[p], v[c]
      }' "$tmp/ir"
  done
done
