#!/usr/bin/env bash
# All reliability and security gates in order, each with a bounded time, and a
# summary; exits non-zero if any gate failed.
#   tools/gates/all.sh            fuzz 60 s per harness, soak 10 min
#   CORMP_FUZZ_SECONDS=30 CORMP_SOAK_MINUTES=1 tools/gates/all.sh
#   CORMP_GATES="hardening analyse" tools/gates/all.sh   (a subset)
set -uo pipefail
dir=$(cd "$(dirname "$0")" && pwd)
gates=(${CORMP_GATES:-hardening analyse sanitize valgrind coverage fuzz soak})
declare -A result secs
rc=0
for g in "${gates[@]}"; do
  case $g in
    fuzz) cmd=("$dir/fuzz.sh" "${CORMP_FUZZ_SECONDS:-60}") ;;
    soak) cmd=("$dir/soak.sh" "${CORMP_SOAK_MINUTES:-10}") ;;
    hardening|analyse|sanitize|valgrind|coverage) cmd=("$dir/$g.sh") ;;
    *) echo "all: unknown gate $g" >&2; exit 2 ;;
  esac
  echo "=== $g: ${cmd[*]}"
  t0=$(date +%s)
  "${cmd[@]}"
  r=$?
  secs[$g]=$(( $(date +%s) - t0 ))
  if [ $r -eq 0 ]; then result[$g]=pass; else result[$g]="FAIL ($r)"; rc=1; fi
done
echo
echo "=== summary"
for g in "${gates[@]}"; do printf '  %-10s %-10s %5ss\n' "$g" "${result[$g]}" "${secs[$g]}"; done
exit $rc
