#!/usr/bin/env bash
# Static analysis gate, zero findings wanted:
#  - clang-tidy (checks and the reasons for the disabled ones in .clang-tidy:
#    clang-analyzer-*, bugprone-*, cert-*) on every project C file;
#  - cppcheck (warning, style, performance, portability) on every project C
#    file, plus its MISRA C:2012 addon on the planning code and the daemon
#    (src/core, src/lcm, src/daemon without the benchmark driver); deviations
#    and false positives, each with its reason, in
#    tools/gates/cppcheck-suppressions.txt.
# Project code = the compile_commands.json entries under src/, tools/ and
# bench/ (not tests/, not fuzz/, not the generated LCM code), from a Debug
# configuration in build-analyse (Debug: no _FORTIFY_SOURCE wrappers that
# hide the libc calls from the checkers).
#   tools/gates/analyse.sh [tidy|cppcheck]
set -uo pipefail
source "$(dirname "$0")/lib.sh"
build="${CORMP_ANALYSE_BUILD_DIR:-$here/build-analyse}"
what="${1:-all}"
supp="$here/tools/gates/cppcheck-suppressions.txt"
misra="${CORMP_MISRA_ADDON:-/usr/lib/x86_64-linux-gnu/cppcheck/addons/misra.py}"

cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null || exit 2
# the generated LCM headers are needed to parse the project code
cmake --build "$build" --target cormp_lcmtypes >/dev/null 2>&1 || { echo "analyse: lcm-gen failed" >&2; exit 2; }

python3 - "$build/compile_commands.json" "$build" <<'PY'
import json, sys
db, out = sys.argv[1], sys.argv[2]
entries = json.load(open(db))
def project(f):
    return any(d in f for d in ("/src/", "/tools/", "/bench/")) and not any(
        d in f for d in ("/tests/", "/fuzz/", "/lcmtypes/"))
proj = [e for e in entries if project(e["file"])]
misra = [e for e in proj if "/src/" in e["file"] and not e["file"].endswith("/bench.c")]
rest = [e for e in proj if e not in misra]
json.dump(proj, open(out + "/cc-project.json", "w"), indent=1)
json.dump(misra, open(out + "/cc-misra.json", "w"), indent=1)
json.dump(rest, open(out + "/cc-rest.json", "w"), indent=1)
open(out + "/project-files.txt", "w").write("\n".join(sorted(e["file"] for e in proj)) + "\n")
PY
nfiles=$(wc -l <"$build/project-files.txt")
fail=0

if [ "$what" = all ] || [ "$what" = tidy ]; then
  command -v clang-tidy >/dev/null || { echo "analyse: clang-tidy not installed" >&2; exit 2; }
  echo "clang-tidy $(clang-tidy --version | sed -n 's/.*version \([0-9.]*\).*/\1/p') on $nfiles files (.clang-tidy)"
  # two at a time; the project .clang-tidy is found from each file's folder
  xargs -a "$build/project-files.txt" -n 4 -P 2 clang-tidy -p "$build" --quiet >"$build/clang-tidy.txt" 2>/dev/null
  n=$(grep -cE '^/.*: (warning|error): ' "$build/clang-tidy.txt")
  if [ "$n" -gt 0 ]; then
    grep -E '^/.*: (warning|error): ' "$build/clang-tidy.txt" | sed "s|$here/||" | sort -u
    grep -oE '\[[a-z0-9.,-]+\]$' "$build/clang-tidy.txt" | sed 's/,-warnings-as-errors//' | sort | uniq -c | sort -rn
    echo "clang-tidy: $n findings"
    fail=1
  else
    echo "clang-tidy: 0 findings"
  fi
fi

if [ "$what" = all ] || [ "$what" = cppcheck ]; then
  command -v cppcheck >/dev/null || { echo "analyse: cppcheck not installed" >&2; exit 2; }
  [ -f "$misra" ] || { echo "analyse: MISRA addon not found at $misra" >&2; exit 2; }
  echo "$(cppcheck --version) on $nfiles files; MISRA C:2012 addon on $(python3 -c "import json;print(len(json.load(open('$build/cc-misra.json'))))") of them"
  common=(--enable=warning,style,performance,portability --inline-suppr --suppressions-list="$supp"
          --error-exitcode=1 -j 2 --quiet --template='{file}:{line}: {severity}: {id}: {message}'
          -D__GNUC__ --std=c99)
  mkdir -p "$build/cppcheck-misra" "$build/cppcheck-rest"
  cppcheck "${common[@]}" --project="$build/cc-misra.json" --addon="$misra" \
    --cppcheck-build-dir="$build/cppcheck-misra" 2>"$build/cppcheck.txt"
  r1=$?
  cppcheck "${common[@]}" --project="$build/cc-rest.json" \
    --cppcheck-build-dir="$build/cppcheck-rest" 2>>"$build/cppcheck.txt"
  r2=$?
  n=$(grep -cE '^/.*:[0-9]+: ' "$build/cppcheck.txt")
  if [ "$n" -gt 0 ] || [ $r1 -ne 0 ] || [ $r2 -ne 0 ]; then
    grep -E '^/.*:[0-9]+: ' "$build/cppcheck.txt" | sed "s|$here/||; s/ (use --rule-texts=<file> to get proper output)//" | sort -u
    grep -oE ': [a-zA-Z0-9_.-]+: [a-z]' "$build/cppcheck.txt" | awk '{print $2}' | sort | uniq -c | sort -rn
    echo "cppcheck: $n findings"
    fail=1
  else
    echo "cppcheck: 0 findings ($(grep -cvE '^(#|$)' "$supp") suppressions, each with its reason, in tools/gates/cppcheck-suppressions.txt)"
  fi
fi
[ $fail -eq 0 ] && echo "analyse: clean" || echo "analyse: FAILED (findings above)" >&2
exit $fail
