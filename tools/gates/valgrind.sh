#!/usr/bin/env bash
# Memcheck gate: valgrind (--leak-check=full, exit 97 on an error; definite,
# indirect and possible leaks are errors) over
#  - the daemon and replay tests of the ctest suite (and the config and event
#    log reader harnesses on their seeds), each test's own command under
#    valgrind, udpm tests in a private network namespace;
#  - the real cormpd under valgrind, driven by the soak at 10 Hz for 15 s.
# The only suppression is liblcm's own known leak (tools/gates/valgrind.supp).
#   tools/gates/valgrind.sh [TEST_REGEX]
set -uo pipefail
source "$(dirname "$0")/lib.sh"
build="${CORMP_VALGRIND_BUILD_DIR:-$here/build-valgrind}"
regex="${1:-^(daemon_|replay|gates_fuzz_seeds_(config|eventlog))}"
# daemon_alloc*: those tests interpose malloc to prove the cycle never
# allocates, which cannot work while valgrind replaces malloc itself.
# daemon_e2e_udpm: the test process there is only a publisher with timing
# assertions on a cormpd it starts itself (not under valgrind); the real
# cormpd under valgrind is the soak step at the end.
skip="${CORMP_VALGRIND_SKIP:-^(daemon_alloc|daemon_e2e)}"
supp="$here/tools/gates/valgrind.supp"
command -v valgrind >/dev/null || { echo "valgrind: not installed" >&2; exit 2; }

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null || exit 2
cmake --build "$build" -j 2 >"$build/build.log" 2>&1 || { tail -30 "$build/build.log"; echo "valgrind: build failed" >&2; exit 2; }
logs="$build/valgrind"; rm -rf "$logs"; mkdir -p "$logs"
vg=(valgrind -q --error-exitcode=97 --leak-check=full --show-leak-kinds=definite,indirect,possible
    --errors-for-leak-kinds=definite,indirect,possible --track-origins=yes --suppressions="$supp")

# One line per selected test (ELF commands only), sourced by run.sh:
#   runtest NAME WORKDIR [--pass=REGEX...] [--will-fail] [VAR=VALUE...] -- ARGV...
ctest --test-dir "$build" --show-only=json-v1 2>/dev/null | python3 -c '
import json, re, shlex, sys
rx, skip = re.compile(sys.argv[1]), re.compile(sys.argv[2])
for t in json.load(sys.stdin)["tests"]:
    cmd = t.get("command") or []
    if not rx.search(t["name"]) or skip.search(t["name"]) or not cmd:
        continue
    try:
        with open(cmd[0], "rb") as f:
            if f.read(4) != b"\x7fELF":
                continue
    except OSError:
        continue
    props = {p["name"]: p["value"] for p in t.get("properties", [])}
    # the pass criteria of ctest: PASS_REGULAR_EXPRESSION on the output, WILL_FAIL
    crit = ["--pass=" + r for r in props.get("PASS_REGULAR_EXPRESSION", [])]
    if props.get("WILL_FAIL"):
        crit.append("--will-fail")
    words = [t["name"], props.get("WORKING_DIRECTORY", ".")] + crit + props.get("ENVIRONMENT", []) + ["--"] + cmd
    print("runtest " + " ".join(shlex.quote(w) for w in words))
' "$regex" "$skip" >"$logs/tests.sh"

cat >"$logs/run.sh" <<'RUN'
#!/usr/bin/env bash
# runs inside the network namespace: every selected test under valgrind
fail=0; n=0
runtest() {
  local name=$1 wd=$2; shift 2
  local envv=() pass=() will_fail=0
  while [ "$1" != "--" ]; do
    case $1 in
      --pass=*) pass+=("${1#--pass=}") ;;
      --will-fail) will_fail=1 ;;
      *) envv+=("$1") ;;
    esac
    shift
  done
  shift
  n=$((n + 1))
  local start=$(date +%s)
  (cd "$wd" && env "${envv[@]}" "${VG[@]}" --log-file="$LOGS/$name.log" "$@" >"$LOGS/$name.out" 2>&1)
  local rc=$?
  # memcheck errors (97) always fail; otherwise the test's own ctest criteria
  if [ $rc -ne 97 ]; then
    if [ ${#pass[@]} -gt 0 ]; then
      rc=1
      for r in "${pass[@]}"; do grep -qE -- "$r" "$LOGS/$name.out" && rc=0; done
    elif [ $will_fail = 1 ]; then
      [ $rc -ne 0 ] && rc=0 || rc=1
    fi
  fi
  if [ $rc -eq 0 ]; then
    printf '  %-36s ok   (%ss)\n' "$name" $(( $(date +%s) - start ))
  else
    local why="memcheck errors"; [ $rc -ne 97 ] && why="test failed under valgrind (exit $rc)"
    printf '  %-36s FAIL (%ss) %s, see %s\n' "$name" $(( $(date +%s) - start )) "$why" "$LOGS/$name.log"
    grep -E 'Invalid|uninitialised|definitely|indirectly|possibly|ERROR SUMMARY' "$LOGS/$name.log" | head -5 | sed 's/^/      /'
    tail -3 "$LOGS/$name.out" | sed 's/^/      /'
    fail=1
  fi
}
source "$LOGS/tests.sh"
[ $n -gt 0 ] || { echo "  no test matched"; fail=1; }
# The real daemon under valgrind, driven over udpm by the soak at 10 Hz.
cormpd=$(find "$BUILD/src/daemon" -maxdepth 1 -name cormpd -type f -perm -u+x | head -1)
soak="$BUILD/tests/gates/cormp-gates-soak"
if [ -n "$cormpd" ] && [ -x "$soak" ]; then
  wrap="$LOGS/cormpd-under-valgrind"
  printf '#!/bin/sh\nexec %s --log-file=%s "%s" "$@"\n' "${VG[*]}" "$LOGS/cormpd.%p.log" "$cormpd" >"$wrap"
  chmod +x "$wrap"
  if "$soak" "$wrap" 0.25 7880 10 >"$LOGS/cormpd-soak.out" 2>&1; then
    echo "  cormpd (soak 15 s at 10 Hz)            ok"
  else
    echo "  cormpd (soak 15 s at 10 Hz)            FAIL"
    grep -hE 'Invalid|uninitialised|definitely|indirectly|possibly|ERROR SUMMARY' "$LOGS"/cormpd.*.log | head -5 | sed 's/^/      /'
    grep -E 'FAIL' "$LOGS/cormpd-soak.out" | sed 's/^/      /'
    fail=1
  fi
fi
exit $fail
RUN
chmod +x "$logs/run.sh"
export LOGS="$logs" BUILD="$build" VG_STR="${vg[*]}"
echo "valgrind memcheck ($(valgrind --version)), suppressions: $supp"
in_netns bash -c 'read -r -a VG <<<"$VG_STR"; export VG; source "$LOGS/run.sh"' 
rc=$?
[ $rc -eq 0 ] && echo "valgrind: clean" || echo "valgrind: FAILED" >&2
exit $rc
