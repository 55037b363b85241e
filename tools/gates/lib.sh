# Shared by the gate scripts: paths and running ctest-like commands inside a
# private network namespace with a multicast route on loopback (udpm tests).
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
export CORMP_SRC_DIR="$here"
[ -x "$here/.venv/bin/python" ] && export CORMP_PYTHON="$here/.venv/bin/python"

# in_netns CMD...: run CMD in a private network namespace when possible
# (test traffic never leaves the machine), else on the host.
in_netns() {
  if [ "${CORMP_NO_NETNS:-0}" != 1 ] && unshare -n true 2>/dev/null; then
    unshare -n bash -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && "$@"' _ "$@"
  else
    echo "gates: no private network namespace (unshare -n); udpm tests use the host's routes" >&2
    "$@"
  fi
}
