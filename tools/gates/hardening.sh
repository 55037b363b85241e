#!/usr/bin/env bash
# Hardening gate.
#  1. The runtime binaries (cormpd, cormp-replay, cormp-echo), built with the
#     default options (CORMP_HARDEN=ON, RelWithDebInfo) in build-harden, are
#     PIE, full RELRO (GNU_RELRO + BIND_NOW), non-executable stack, carry the
#     stack protector (__stack_chk_fail) and _FORTIFY_SOURCE (*_chk imports),
#     and import none of system/popen/exec*/fork/posix_spawn.
#  2. No shell or exec in project C sources: system(), popen(), exec*(),
#     posix_spawn*(), fork() are refused outside the allowlist below (test and
#     benchmark drivers that start the daemon under test). Python tools may run
#     programs with an argument list (subprocess.run([...])) but never through
#     a shell (shell=True, os.system, os.popen).
#   tools/gates/hardening.sh [BUILD_DIR]
set -uo pipefail
source "$(dirname "$0")/lib.sh"
build="${1:-$here/build-harden}"
fail=0

if [ $# -eq 0 ]; then
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCORMP_HARDEN=ON -DCORMP_BUILD_TESTS=OFF \
    >/dev/null || exit 2
  cmake --build "$build" -j 2 --target cormpd cormp-replay cormp-echo >"$build/build.log" 2>&1 ||
    { tail -20 "$build/build.log"; echo "hardening: build failed" >&2; exit 2; }
fi

bad() { echo "  FAIL $1"; fail=1; }
printf '%-14s %-5s %-11s %-6s %-9s %-8s %-7s\n' binary PIE RELRO NX canary fortify no-exec
for name in cormpd cormp-replay cormp-echo; do
  bin=$(find "$build" -type f -name "$name" -perm -u+x | head -1)
  if [ -z "$bin" ]; then bad "$name: not built in $build"; continue; fi
  hdr=$(readelf -h "$bin"); dyn=$(readelf -d "$bin"); ph=$(readelf -lW "$bin"); syms=$(readelf --dyn-syms -W "$bin")
  pie=no;    grep -q 'Type:.*DYN' <<<"$hdr" && grep -q 'FLAGS_1.*PIE' <<<"$dyn" && pie=yes
  relro=no;  grep -q GNU_RELRO <<<"$ph" && relro=partial
  [ $relro = partial ] && grep -qE 'BIND_NOW|FLAGS_1.*NOW' <<<"$dyn" && relro=full
  nx=no;     grep -E 'GNU_STACK' <<<"$ph" | grep -qv 'RWE' && nx=yes
  canary=no; grep -q '__stack_chk_fail' <<<"$syms" && canary=yes
  nchk=$(grep -oE '__[a-z0-9_]+_chk\b' <<<"$syms" | sort -u | wc -l)
  fortify=no; [ "$nchk" -gt 0 ] && fortify="yes($nchk)"
  noexec=yes
  if grep -qE '\b(system|popen|exec[lv]p?e?|execvpe|fexecve|fork|vfork|posix_spawnp?)(@|\b)' \
       <<<"$(awk '$7=="UND"{print $8}' <<<"$syms")"; then noexec=no; fi
  printf '%-14s %-5s %-11s %-6s %-9s %-8s %-7s\n' "$name" $pie $relro $nx $canary "$fortify" $noexec
  [ $pie = yes ] || bad "$name: not a PIE"
  [ $relro = full ] || bad "$name: RELRO $relro (want GNU_RELRO and BIND_NOW)"
  [ $nx = yes ] || bad "$name: executable stack"
  [ $canary = yes ] || bad "$name: no __stack_chk_fail (stack protector missing)"
  [ "$nchk" -gt 0 ] || bad "$name: no *_chk imports (_FORTIFY_SOURCE missing)"
  [ $noexec = yes ] || bad "$name: imports a process-spawning function"
done

# Files allowed to start programs, with the reason.
allow=(
  "tests/"              # test drivers start the daemon under test (fault injection, e2e)
  "fuzz/"               # (none today) harnesses never spawn; listed so the rule is explicit
  "src/daemon/bench.c"  # cormpd-bench: starts the cormpd it measures (optionally under a profiler)
)
echo "no shell, no exec in C sources (allowed: ${allow[*]}):"
hits=$(cd "$here" && grep -rnE '\b(system|popen|exec[lv]p?e?|execvpe|fexecve|posix_spawnp?|fork|vfork)[[:space:]]*\(' \
         --include='*.c' --include='*.h' src tools bench include 2>/dev/null)
bad_hits=""
while IFS= read -r line; do
  [ -z "$line" ] && continue
  ok=0
  for a in "${allow[@]}"; do [[ "$line" == "$a"* ]] && ok=1; done
  [ $ok = 1 ] && echo "  allowed: $line" || bad_hits+="$line"$'\n'
done <<<"$hits"
if [ -n "$bad_hits" ]; then printf '%s' "$bad_hits" | sed 's/^/  FAIL /'; fail=1; else echo "  none outside the allowlist"; fi

echo "no shell in Python tools:"
py=$(cd "$here" && grep -rnE 'shell[[:space:]]*=[[:space:]]*True|os\.system[[:space:]]*\(|os\.popen[[:space:]]*\(|commands\.getoutput' \
       --include='*.py' tools tests 2>/dev/null)
if [ -n "$py" ]; then printf '%s\n' "$py" | sed 's/^/  FAIL /'; fail=1; else echo "  none"; fi

[ $fail -eq 0 ] && echo "hardening: ok" || echo "hardening: FAILED" >&2
exit $fail
