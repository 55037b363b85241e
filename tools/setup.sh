#!/usr/bin/env bash
# Install what building, testing and the tools need, on a Debian machine.
# Idempotent: installs only what is missing. Run as root (or with sudo).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

apt_pkgs=(cmake gcc make pkg-config liblcm-dev liblcm-bin libglib2.0-dev libcmocka-dev libinih-dev
          iproute2 python3 python3-venv valgrind)
# Extra packages for the analysis gates (clang, analysers, coverage) when asked.
if [ "${CORMP_SETUP_GATES:-0}" = 1 ]; then
  apt_pkgs+=(clang clang-tidy cppcheck gcovr libclang-rt-14-dev)
fi

missing=()
for p in "${apt_pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# Python tools (converter, plots, bridges) live in a project venv, pinned.
# tools/requirements.txt: analysis, conversion and plots; tools/sim/requirements.txt:
# the simulator bridges (large; skipped with CORMP_SETUP_SIM=0).
reqs=()
[ -f "$here/tools/requirements.txt" ] && reqs+=("$here/tools/requirements.txt")
[ -f "$here/tools/sim/requirements.txt" ] && [ "${CORMP_SETUP_SIM:-1}" = 1 ] && reqs+=("$here/tools/sim/requirements.txt")
if [ ${#reqs[@]} -gt 0 ] && [ "${CORMP_SETUP_PYTHON:-1}" = 1 ]; then
  venv="$here/.venv"
  [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
  stamp="$venv/.req.sha"
  sum=$(cat "${reqs[@]}" | sha256sum | cut -d' ' -f1)
  if [ "$(cat "$stamp" 2>/dev/null)" != "$sum" ]; then
    echo "setup: installing Python requirements into .venv"
    args=(); for r in "${reqs[@]}"; do args+=(-r "$r"); done
    "$venv/bin/pip" install -q --disable-pip-version-check "${args[@]}"
    echo "$sum" > "$stamp"
  fi
fi
