# Sourced by the shell tests: waits on events, never on a clock. Nothing here sleeps or polls with a
# deadline; a wait that never ends is bounded by the test's ctest TIMEOUT alone. Needs inotifywait
# (Debian inotify-tools) and python3 (for pidfd_open).

# wait_until DIR COMMAND...: returns 0 once COMMAND succeeds. COMMAND is run first once a watch on
# DIR and everything below it (inotifywait -r, new directories included) is in place, then again
# after every change there (a file created, written, closed, renamed or removed), so a change that
# happens between a check and the next cannot be missed. Returns 1 if the watch cannot be set up
# or ends. Reads and opens are not changes: COMMAND's own reads do not wake it.
wait_until() {
  local dir="$1" line established=""
  shift
  coproc EVENT_WATCH {
    exec inotifywait -m -r -e create,modify,attrib,close_write,moved_to,moved_from,delete \
      --format 'event %e %w%f' "$dir" 2>&1
  }
  local watch_pid="$EVENT_WATCH_PID" watch_out="${EVENT_WATCH[0]}" status=1
  # inotifywait says "Watches established." (on stderr, here in the same stream) once in place.
  while read -r line <&"$watch_out"; do
    if [ "$line" = "Watches established." ]; then
      established=1
      break
    fi
  done
  if [ -n "$established" ]; then
    while :; do
      if "$@"; then
        status=0
        break
      fi
      read -r line <&"$watch_out" || break
    done
  else
    echo "wait_until: cannot watch $dir: $line" >&2
  fi
  kill "$watch_pid" 2>/dev/null || true
  wait "$watch_pid" 2>/dev/null || true
  return "$status"
}

# wait_for_exit PID...: returns once any of the processes has exited (they need not be children of
# this shell), through a pidfd each (Linux >= 5.3); prints the pid that exited. A pid that is
# already gone counts as exited.
wait_for_exit() {
  python3 - "$@" <<'EOF'
import os, select, sys
fds = {}
for pid in map(int, sys.argv[1:]):
    try:
        fds[os.pidfd_open(pid)] = pid
    except ProcessLookupError:
        print(pid)
        sys.exit(0)
ready, _, _ = select.select(list(fds), [], [])
print(fds[ready[0]])
EOF
}
