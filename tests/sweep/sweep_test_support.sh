# Sourced by the sweep tests: `ptnsb` from $1, a temporary `work` directory removed on exit with
# the sweep the test started in the background ($sweep_pid, if still running), and fail().
set -euo pipefail
ptnsb="$1"
work="$(mktemp -d)"
sweep_pid=""
cleanup() {
  if [ -n "$sweep_pid" ]; then kill "$sweep_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
