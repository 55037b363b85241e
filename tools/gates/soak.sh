#!/usr/bin/env bash
# Soak gate: the real cormpd (RelWithDebInfo build in build-soak) at 50 Hz with
# valid input at 50 Hz for MINUTES (default 10), inside a private network
# namespace. Samples RSS (/proc/PID/status) and STATUS every 5 s; fails on RSS
# growth after the warm-up (> 256 kB), any rejected message, any fallback
# after the warm-up, overruns above 0.5 % of cycles + 5, a MANEUVER on stale
# data without saying so, or an unclean exit (tests/gates/soak.c).
#   tools/gates/soak.sh [MINUTES]
set -uo pipefail
source "$(dirname "$0")/lib.sh"
minutes="${1:-10}"
build="${CORMP_SOAK_BUILD_DIR:-$here/build-soak}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null || exit 2
cmake --build "$build" -j 2 --target cormpd cormp-gates-soak >"$build/build.log" 2>&1 ||
  { tail -20 "$build/build.log"; echo "soak: build failed" >&2; exit 2; }
in_netns "$build/tests/gates/cormp-gates-soak" "$build/src/daemon/cormpd" "$minutes" "${CORMP_SOAK_PORT:-7875}"
