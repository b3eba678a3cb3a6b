#!/usr/bin/env bash
# `ptnsb sweep --engine parallel` (GNU parallel, --joblog/--resume): SIGINT (Ctrl-C), then SIGTERM,
# while both job slots hold a run that cannot end by itself stop parallel and those runs, which are
# not counted, and leave no task, run or partial directory; started again, parallel's --resume runs
# exactly the jobs not done (DIR/runs.log has one line per attempt that ended). Every wait is on an
# event (tests/shell/event_wait.sh), none on a clock.
# Usage: parallel_sweep.sh PTNSB
source "$(dirname "$0")/sweep_test_support.sh"
command -v parallel >/dev/null || fail "GNU parallel is not installed (bash .ci/setup tests installs it)"

# Runs 0-5 take 1000 steps; runs 6 and 7 take 1e8 (minutes to hours), so with two job slots
# (one run a job) the sweep reaches a state it cannot leave by itself: runs 0-5 done, 6 and 7 in
# progress.
cat >"$work/s.yaml" <<'EOF'
name: par
scene: ../scenes/paper-random-starts.yaml
axes:
  time.duration: [1, 1, 1, 1, 1, 1, 1.0e5, 1.0e5]
keep: {trajectory: true}
options: [--every=1000]
EOF
mkdir -p "$work/scenes" "$work/sweeps" "$work/stop/out"
cp "$(dirname "$0")/../../scenes/paper-random-starts.yaml" "$work/scenes/"
mv "$work/s.yaml" "$work/sweeps/s.yaml"

lines() { # lines of runs.log matching $1 (0 before it exists)
  local n
  n="$(grep -c -- "$1" "$work/stop/out/runs.log" 2>/dev/null || true)"
  echo "${n:-0}"
}
# Start the sweep, wait until runs 6 and 7 are stepping, then send it `signal`: it must exit
# 128 + signal and leave no task, run or partial directory behind, with runs 0-5 done once each.
stop_in_long_runs() { # signal expected_exit
  local signal="$1" expected="$2" i n
  "$ptnsb" sweep "$work/sweeps/s.yaml" --out "$work/stop/out" --engine parallel --jobs 2 \
    >"$work/stop/$signal.txt" 2>&1 &
  sweep_pid=$!
  wait_until "$work/stop" runs_in_progress "$work/stop/out" 6 7 ||
    fail "SIG$signal: runs 6 and 7 did not start: $(cat "$work/stop/$signal.txt")"
  kill "-$signal" "$sweep_pid"
  status=0
  wait "$sweep_pid" || status=$?
  sweep_pid=""
  [ "$status" -eq "$expected" ] ||
    fail "SIG$signal: sweep exit $status (expected $expected): $(cat "$work/stop/$signal.txt")"
  if pgrep -f -- "sweep-task $work/stop/out" >/dev/null; then fail "SIG$signal: a sweep task survived"; fi
  # exec'd runs have --out $work/stop/out/runs/... on their command line, forked ones the task's
  if pgrep -f -- "$work/stop/out" >/dev/null; then fail "SIG$signal: a run survived"; fi
  [ -z "$(ls -A "$work/stop/out/runs/.partial")" ] || fail "SIG$signal: partial runs left"
  [ "$(ls "$work/stop/out/runs" | sort -n | tr '\n' ' ')" = "0 1 2 3 4 5 " ] ||
    fail "SIG$signal: runs done: $(ls "$work/stop/out/runs")"
  for i in 0 1 2 3 4 5; do
    n="$(grep -c "^$i completed " "$work/stop/out/runs.log" || true)"
    [ "$n" -eq 1 ] || fail "SIG$signal: run $i completed $n times: $(cat "$work/stop/out/runs.log")"
  done
}
stop_in_long_runs INT 130 # Ctrl-C
[ "$(lines '^[67] interrupted ')" -eq 2 ] || fail "SIGINT: runs 6 and 7 not interrupted: $(cat "$work/stop/out/runs.log")"
[ -s "$work/stop/out/parallel.joblog" ] || fail "no joblog"
# Started again: parallel's --resume skips the six done jobs (run again, one would complete twice)
# and runs jobs 7 and 8 again.
stop_in_long_runs TERM 143
grep -q "6 done, 2 to run" "$work/stop/TERM.txt" || fail "resume: $(cat "$work/stop/TERM.txt")"
grep -q -- "--joblog $work/stop/out/parallel.joblog --resume" "$work/stop/TERM.txt" ||
  fail "parallel's --resume not used"
[ "$(lines '^[67] interrupted ')" -eq 4 ] || fail "SIGTERM: runs 6 and 7 not interrupted again: $(cat "$work/stop/out/runs.log")"
[ "$(wc -l <"$work/stop/out/runs.log")" -eq 10 ] || fail "runs.log: $(cat "$work/stop/out/runs.log")"
# parallel's joblog (Seq, Host, Starttime, JobRuntime, Send, Receive, Exitval, ...): jobs 1-6 ended
# well exactly once each; a stopped job (7, 8) may or may not be in it, never with exit 0.
[ "$(awk -F'\t' 'NR > 1 && $7 == 0 { print $1 }' "$work/stop/out/parallel.joblog" | sort -n | tr '\n' ' ')" = \
  "1 2 3 4 5 6 " ] || fail "joblog: $(cat "$work/stop/out/parallel.joblog")"
status=0
"$ptnsb" collect "$work/stop/out" 2>"$work/collect.txt" || status=$?
[ "$status" -eq 1 ] || fail "collect with runs missing: exit $status (expected 1): $(cat "$work/collect.txt")"
grep -q "8 runs: 6 completed, 0 failed, 2 missing" "$work/collect.txt" || fail "$(cat "$work/collect.txt")"
grep -q "missing (not run, or not finished): 6-7$" "$work/collect.txt" || fail "$(cat "$work/collect.txt")"
echo "parallel sweep: ok (stopped by SIGINT and SIGTERM in runs 6 and 7, runs 0-5 done once)"
