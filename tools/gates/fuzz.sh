#!/usr/bin/env bash
# Fuzz gate: build the libFuzzer harnesses with clang in build-fuzz and run
# each for SECONDS (default 60) from its committed seed corpus. Fails on any
# crash, leak, undefined behaviour, broken invariant or timeout.
#   tools/gates/fuzz.sh [SECONDS] [HARNESS...]
# New inputs found during the run go to build-fuzz/corpus/<harness>/ (not
# the committed seeds); crash inputs to build-fuzz/crashes/<harness>/.
# A crash input becomes a regression test by copying it into
# fuzz/regress/<harness>/ (run by ctest: gates_fuzz_regress_<harness>).
set -uo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
secs="${1:-60}"
shift || true
build="${CORMP_FUZZ_BUILD_DIR:-$here/build-fuzz}"
cc="${CORMP_FUZZ_CC:-clang}"

command -v "$cc" >/dev/null || { echo "fuzz: $cc not found (CORMP_SETUP_GATES=1 tools/setup.sh)" >&2; exit 2; }
CC="$cc" cmake -S "$here" -B "$build" -DCORMP_FUZZ=ON -DCORMP_BUILD_TESTS=OFF -DCORMP_HARDEN=OFF \
  -DCMAKE_BUILD_TYPE=Debug >/dev/null || exit 2
cmake --build "$build" -j 2 --target fuzz_all >"$build/fuzz-build.log" 2>&1 ||
  { tail -30 "$build/fuzz-build.log"; echo "fuzz: build failed" >&2; exit 2; }

harnesses=("$@")
[ ${#harnesses[@]} -eq 0 ] && harnesses=($(ls "$here/fuzz/corpus"))
fail=0
printf '%-18s %8s %10s %8s %s\n' harness seconds execs cov result
for h in "${harnesses[@]}"; do
  bin="$build/fuzz/fuzz_$h"
  [ -x "$bin" ] || { echo "fuzz: no harness $bin" >&2; fail=1; continue; }
  work="$build/corpus/$h"; crashes="$build/crashes/$h"
  mkdir -p "$work" "$crashes"
  log="$build/fuzz-$h.log"
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb bounds memory;
  # detect_leaks is on by default with ASan; -error_exitcode for a clear status.
  # CORMP_FUZZ_SEED fixes libFuzzer's random seed (CI: a reproducible run);
  # unset, every run explores from a new seed.
  seed=(); [ -n "${CORMP_FUZZ_SEED:-}" ] && seed=(-seed="$CORMP_FUZZ_SEED")
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$bin" "${seed[@]}" -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -error_exitcode=77 \
    -artifact_prefix="$crashes/" -print_final_stats=1 "$work" "$here/fuzz/corpus/$h" >"$log" 2>&1
  rc=$?
  execs=$(grep -m1 'stat::number_of_executed_units' "$log" | awk '{print $2}')
  cov=$(grep -E '^#[0-9]+' "$log" | tail -1 | sed -n 's/.*cov: \([0-9]*\).*/\1/p')
  if [ $rc -eq 0 ]; then
    printf '%-18s %8s %10s %8s %s\n' "$h" "$secs" "${execs:-?}" "${cov:-?}" ok
  else
    printf '%-18s %8s %10s %8s %s\n' "$h" "$secs" "${execs:-?}" "${cov:-?}" "FAIL (exit $rc, log $log)"
    grep -E 'ERROR:|runtime error|invariant broken|SUMMARY|Test unit written' "$log" | head -8 | sed 's/^/    /'
    fail=1
  fi
done
[ $fail -eq 0 ] && echo "fuzz: all harnesses clean" || echo "fuzz: FAILED" >&2
exit $fail
