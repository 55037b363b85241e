#!/usr/bin/env bash
# Coverage gate: Debug build with gcov instrumentation (-DCORMP_COVERAGE=ON) in
# build-cov, the whole ctest suite (udpm tests in a private network namespace),
# then gcovr's line and branch coverage of src/ per file and in total.
# Fails if the line coverage of src/core is below CORMP_COVERAGE_MIN (default 90).
#   tools/gates/coverage.sh [ctest args...]
set -uo pipefail
source "$(dirname "$0")/lib.sh"
build="${CORMP_COV_BUILD_DIR:-$here/build-cov}"
min="${CORMP_COVERAGE_MIN:-90}"

command -v gcovr >/dev/null || { echo "coverage: gcovr not found (CORMP_SETUP_GATES=1 tools/setup.sh)" >&2; exit 2; }
# Debug: no _FORTIFY_SOURCE (it is added outside Debug only) and no optimisation.
# -fprofile-update=atomic: cormpd and the tests have threads (LCM's receive
# thread); plain counters race and gcov then reports negative branch counts.
cmake -S "$here" -B "$build" -DCORMP_COVERAGE=ON -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_FLAGS="-fprofile-update=atomic" >/dev/null || exit 2
cmake --build "$build" -j 2 >"$build/build.log" 2>&1 || { tail -30 "$build/build.log"; echo "coverage: build failed" >&2; exit 2; }
find "$build" -name '*.gcda' -delete

run() { ctest --test-dir "$build" -j 2 "$@"; }
export -f run; export build
in_netns bash -c 'run "$@"' _ "$@" >"$build/ctest.log" 2>&1
trc=$?
tail -3 "$build/ctest.log"
[ $trc -eq 0 ] || echo "coverage: some tests failed (figures below still count what ran)" >&2

# src/ only: not the tests, not the generated LCM code, not tools/ or fuzz/.
gcovr -r "$here" --object-directory "$build" --filter "$here/src/" --exclude-unreachable-branches --gcov-ignore-parse-errors \
  --print-summary --txt "$build/coverage-src.txt" >"$build/coverage-summary.txt" 2>"$build/gcovr.log"
cat "$build/coverage-src.txt"
echo "src/ total: $(grep -E '^(lines|branches):' "$build/coverage-summary.txt" | tr '\n' ' ')"
core=$(gcovr -r "$here" --object-directory "$build" --filter "$here/src/core/" --exclude-unreachable-branches --gcov-ignore-parse-errors \
  --print-summary 2>/dev/null | sed -n 's/^lines: \([0-9.]*\)%.*/\1/p')
branch=$(gcovr -r "$here" --object-directory "$build" --filter "$here/src/core/" --exclude-unreachable-branches --gcov-ignore-parse-errors \
  --print-summary 2>/dev/null | sed -n 's/^branches: \([0-9.]*\)%.*/\1/p')
echo "coverage: src/core lines ${core:-?} %, branches ${branch:-?} % (goal: lines >= $min %)"
[ -n "$core" ] || exit 2
awk -v c="$core" -v m="$min" 'BEGIN { exit !(c + 0 >= m + 0) }' || { echo "coverage: FAILED src/core below $min %" >&2; exit 1; }
exit 0
