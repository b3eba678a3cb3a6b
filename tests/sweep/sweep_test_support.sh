# Sourced by the sweep tests: `ptnsb` from $1, a temporary `work` directory removed on exit with
# the sweep the test started in the background ($sweep_pid, if still running), fail(), and the
# event waits of tests/shell/event_wait.sh with two conditions of sweeps.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../shell/event_wait.sh"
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
command -v inotifywait >/dev/null || fail "inotifywait is not installed (bash .ci/setup tests installs inotify-tools)"

# runs_in_progress DIR INDEX...: each run has a partial directory whose trajectory.csv is being
# written (the sweep must keep the trajectory): the run is stepping, not starting or ending.
runs_in_progress() {
  local dir="$1" i
  shift
  for i in "$@"; do
    [ -n "$(find "$dir/runs/.partial" -mindepth 2 -maxdepth 2 -path "*/.partial/$i.*/trajectory.csv" \
      -size +0c 2>/dev/null)" ] || return 1
  done
}

# fill_fifo FIFO: fills the buffer of FIFO, which this shell holds open for reading, to its last
# byte, so that the next write to it blocks until something reads it.
fill_fifo() {
  python3 - "$1" <<'EOF'
import os, sys
fd = os.open(sys.argv[1], os.O_WRONLY | os.O_NONBLOCK)
for size in (4096, 1):  # whole pages, then the last bytes: a pipe write either fits or fails
    try:
        while True:
            os.write(fd, b"\n" * size)
    except BlockingIOError:
        pass
EOF
}
