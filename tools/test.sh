#!/usr/bin/env bash
# The whole test suite: install what is missing, build, run every test.
# Tests that use LCM's udpm run inside a private network namespace with a
# multicast route on loopback, so test traffic never leaves the machine.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build="${CORMP_BUILD_DIR:-$here/build}"

"$here/tools/setup.sh"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)"

export CORMP_SRC_DIR="$here"
[ -x "$here/.venv/bin/python" ] && export CORMP_PYTHON="$here/.venv/bin/python"
run_ctest() { ctest --test-dir "$build" --output-on-failure -j "$(nproc)" "$@"; }
if [ "${CORMP_NO_NETNS:-0}" != 1 ] && unshare -n true 2>/dev/null; then
  export -f run_ctest; export build
  unshare -n bash -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && run_ctest "$@"' _ "$@"
else
  echo "test: no private network namespace (unshare -n); udpm tests use the host's routes" >&2
  run_ctest "$@"
fi
