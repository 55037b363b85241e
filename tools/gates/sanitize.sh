#!/usr/bin/env bash
# Sanitizer gate: ASan + UBSan build of everything (-DCORMP_SANITIZE=ON, which
# also makes UBSan findings fatal) in build-asan, then the whole ctest suite
# (udpm tests inside a private network namespace). Any sanitizer report fails
# the test it happens in.
#   tools/gates/sanitize.sh [ctest args...]
set -uo pipefail
source "$(dirname "$0")/lib.sh"
build="${CORMP_ASAN_BUILD_DIR:-$here/build-asan}"

cmake -S "$here" -B "$build" -DCORMP_SANITIZE=ON -DCMAKE_BUILD_TYPE=Debug >/dev/null || exit 2
cmake --build "$build" -j 2 >"$build/build.log" 2>&1 || { tail -30 "$build/build.log"; echo "sanitize: build failed" >&2; exit 2; }

# detect_leaks: LeakSanitizer at exit; halt on the first UBSan report with a stack.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# liblcm's one-off GStaticRecMutex (see tools/gates/valgrind.supp) for LeakSanitizer
export LSAN_OPTIONS="suppressions=$here/tools/gates/lsan.supp:print_suppressions=0"
# ASan keeps freed memory in quarantine, so RSS grows by design: the soak
# checks its counters here but not its RSS (tools/gates/soak.sh does).
export CORMP_GATES_SANITIZED=1
run() { ctest --test-dir "$build" --output-on-failure -j 2 "$@"; }
export -f run; export build
# The Python tests (label sim) load project libraries built with ASan into an
# uninstrumented python3: the ASan runtime must be preloaded there, and
# python's own allocations at exit are not ours (no leak check in that pass).
in_netns bash -c 'run -LE sim "$@"' _ "$@"
rc=$?
if [ $# -eq 0 ] && [ -n "$(ctest --test-dir "$build" -N -L sim 2>/dev/null | grep 'Test *#')" ]; then
  # libstdc++ too: ASan's __cxa_throw interceptor must find the real one when
  # the Python extensions (numpy, SUMO) throw C++ exceptions.
  libasan=$(${CC:-gcc} -print-file-name=libasan.so)
  libstdcxx=$(${CC:-gcc} -print-file-name=libstdc++.so)
  LD_PRELOAD="$libasan $libstdcxx" ASAN_OPTIONS="detect_leaks=0:abort_on_error=0" \
    ctest --test-dir "$build" --output-on-failure -j 2 -L sim || rc=1
fi
[ $rc -eq 0 ] && echo "sanitize: whole suite clean under ASan+UBSan" || echo "sanitize: FAILED" >&2
exit $rc
