#!/usr/bin/env bash
# `ptnsb sweep --engine serial` end to end: --dry-run, a sweep with a failing run (recorded failed
# with its reason, the sweep goes on), a re-run that skips every done run, `ptnsb collect`, SIGINT
# between two runs (no run started or marked after it, exit 130) and the resume after it (every run
# done exactly once), and SIGINT and SIGTERM in a run (stopped, nothing half-written counted, exit
# 130 and 143). Every wait is on an event (tests/shell/event_wait.sh), none on a clock.
# Usage: serial_sweep.sh PTNSB
source "$(dirname "$0")/sweep_test_support.sh"

# Without the safety layer the antipodal swap collides: with --fail-on-contact those runs exit 1,
# and are recorded failed with ptnsb run's reason.
scenes="$(cd "$(dirname "$0")/../../scenes" && pwd)"
cat >"$work/small.yaml" <<EOF
name: small
scene: $scenes/crowd-antipodal.yaml
set: {time.duration: 3, max_speed: 1e300}
axes:
  safety: [true, false]
  disturbance: {values: [['0', '0'], ['0.1*sin(t)', '0']]}
options: [--fail-on-contact]
EOF

"$ptnsb" sweep "$work/small.yaml" --dry-run >"$work/dry.txt"
grep -q "4 runs of .*crowd-antipodal.yaml" "$work/dry.txt" || fail "dry run: $(cat "$work/dry.txt")"
grep -q "ptnsb run .*crowd-antipodal.yaml --set time.duration=3 --set max_speed=1e300 --set safety=true --set 'disturbance=\\[\"0\", \"0\"\\]' --out DIR/runs/0 --no-video --no-figures --no-trajectory --fail-on-contact$" \
  "$work/dry.txt" || fail "dry run's first line: $(cat "$work/dry.txt")"
[ "$(grep -c '^  ptnsb run' "$work/dry.txt")" -eq 4 ] || fail "dry run lists 4 runs"
[ ! -e "$work/out" ] || fail "dry run wrote something"

status=0
"$ptnsb" sweep "$work/small.yaml" --out "$work/out" >"$work/serial.txt" 2>&1 || status=$?
[ "$status" -eq 0 ] || fail "serial sweep exit $status: $(cat "$work/serial.txt")"
for i in 0 1 2 3; do
  [ -f "$work/out/runs/$i/summary.json" ] || fail "run $i has no summary"
  [ -f "$work/out/runs/$i/sweep-run.json" ] || fail "run $i has no marker"
done
grep -q '"status": "completed"' "$work/out/runs/1/sweep-run.json" ||
  fail "run 1 not completed: $(cat "$work/out/runs/1/sweep-run.json"); run.log: $(tail -5 "$work/out/runs/1/run.log")"
grep -q '"status": "failed"' "$work/out/runs/2/sweep-run.json" || fail "run 2 not recorded failed"
grep -q '"exit_code": 1' "$work/out/runs/2/sweep-run.json" || fail "run 2's exit code"
grep -q 'fail-on-contact: Box2D reported' "$work/out/runs/2/sweep-run.json" ||
  fail "run 2's reason: $(cat "$work/out/runs/2/sweep-run.json")"

# Re-running skips the done runs: nothing is run again.
"$ptnsb" sweep "$work/small.yaml" --out "$work/out" >"$work/again.txt" 2>&1 || fail "re-run: $(cat "$work/again.txt")"
grep -q "4 done, 0 to run" "$work/again.txt" || fail "re-run did not skip: $(cat "$work/again.txt")"
[ "$(wc -l <"$work/out/runs.log")" -eq 4 ] || fail "runs.log: $(cat "$work/out/runs.log")"

"$ptnsb" collect "$work/out" 2>"$work/collect.txt" || fail "collect: $(cat "$work/collect.txt")"
grep -q "4 runs: 2 completed, 2 failed, 0 missing" "$work/collect.txt" || fail "collect: $(cat "$work/collect.txt")"
[ "$(wc -l <"$work/out/results.csv")" -eq 5 ] || fail "results.csv rows"
head -1 "$work/out/results.csv" | grep -q '^index,safety,disturbance,status,exit_code,.*contacts.*,reason$' ||
  fail "results.csv header: $(head -1 "$work/out/results.csv")"
# The paper's metrics first, in the README's order, the straight-line bound beside the time to
# formation (summary.json's names: observer_error_at_T was renamed in schema 1).
paper_metrics='contacts,collision_free,min_distance,min_clearance,observer_error_at_prescribed_time,'
paper_metrics+='max_observer_error_after_prescribed_time,formation_error_at_prescribed_time,'
paper_metrics+='max_formation_error_after_prescribed_time,max_input_norm,time_to_formation,'
paper_metrics+='formation_lower_bound,efficiency,converged_fraction_at_prescribed_time,nonfinite_values,'
head -1 "$work/out/results.csv" | grep -q "^index,safety,disturbance,status,exit_code,$paper_metrics" ||
  fail "results.csv: the paper's metrics are not first: $(head -1 "$work/out/results.csv")"
grep -q '^2,false,"\[""0"", ""0""\]",failed,1,.*fail-on-contact: Box2D reported [0-9]* contact(s)$' "$work/out/results.csv" ||
  fail "results.csv row 2: $(sed -n 4p "$work/out/results.csv")"

# The runs of a sweep are forked children of this same program (no exec); with PTNSB_SWEEP_EXEC=1
# each run exec's ptnsb, like a bare loop of `ptnsb run`. Both give the same results: every column
# but the process's own measurements (wall_seconds, peak_rss_bytes: a forked child does not count
# the library pages it shares with its parent) is identical.
PTNSB_SWEEP_EXEC=1 "$ptnsb" sweep "$work/small.yaml" --out "$work/exec" >"$work/exec.txt" 2>&1 ||
  fail "sweep with PTNSB_SWEEP_EXEC=1: $(cat "$work/exec.txt")"
"$ptnsb" collect "$work/exec" 2>"$work/collect-exec.txt" || fail "collect: $(cat "$work/collect-exec.txt")"
results_without_measurements() {
  python3 -c 'import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for row in rows:
    print({k: v for k, v in row.items() if k not in ("wall_seconds", "peak_rss_bytes")})' "$1"
}
diff <(results_without_measurements "$work/out/results.csv") \
  <(results_without_measurements "$work/exec/results.csv") >"$work/exec.diff" ||
  fail "forked and exec'd runs differ: $(cat "$work/exec.diff")"

# --retry-failed runs exactly the failed runs again.
"$ptnsb" sweep "$work/small.yaml" --out "$work/out" --retry-failed >"$work/retry.txt" 2>&1 || fail "retry: $(cat "$work/retry.txt")"
grep -q "2 failed run(s) will run again" "$work/retry.txt" || fail "retry: $(cat "$work/retry.txt")"
grep -q "2 done, 2 to run" "$work/retry.txt" || fail "retry: $(cat "$work/retry.txt")"
[ "$(grep -c " failed " "$work/out/runs.log")" -eq 4 ] || fail "runs.log after retry: $(cat "$work/out/runs.log")"
[ "$(grep -c " completed " "$work/out/runs.log")" -eq 2 ] || fail "runs.log after retry: $(cat "$work/out/runs.log")"

# SIGINT between two runs: the sweep starts no further run and marks none interrupted (none was
# stopped; runs.log has a line per attempt that ended), says how many are left and exits 130; the
# resume runs the rest, each run once. The sweep is held between its runs 0 and 1, not by timing:
# its stdout is a FIFO whose buffer this script has filled, so it blocks writing run 0's report
# line, after run 0 is done and before run 1 starts, until the script drains the FIFO.
cat >"$work/six.yaml" <<'EOF'
name: six
scene: paper-corrected
set: {time.duration: 1}
axes:
  gamma: {from: 5, to: 10, step: 1}
EOF
mkdir -p "$work/between/out"
mkfifo "$work/between/stdout"
exec {held}<>"$work/between/stdout" # read and write: the FIFO's buffer lives while this is open
fill_fifo "$work/between/stdout"
"$ptnsb" sweep "$work/six.yaml" --out "$work/between/out" >"$work/between/stdout" \
  2>"$work/between/err.txt" {held}>&- &
sweep_pid=$!
wait_until "$work/between" grep -qs '^0 completed ' "$work/between/out/runs.log" ||
  fail "run 0 did not complete: $(cat "$work/between/err.txt")"
kill -INT "$sweep_pid"
# Drain the FIFO: a reader opened before the last other one closes (a FIFO without readers would
# end the sweep with SIGPIPE); it reads to the end, when the sweep has exited.
exec {drain}<"$work/between/stdout"
cat <&"$drain" >/dev/null {held}>&- &
drain_pid=$!
exec {held}>&- {drain}<&-
status=0
wait "$sweep_pid" || status=$?
sweep_pid=""
wait "$drain_pid"
[ "$status" -eq 130 ] ||
  fail "SIGINT between runs: exit $status (expected 130): $(cat "$work/between/err.txt")"
[ "$(cut -d' ' -f1-2 "$work/between/out/runs.log")" = "0 completed" ] ||
  fail "a run was started or marked after the stop: $(cat "$work/between/out/runs.log")"
[ ! -e "$work/between/out/runs/1" ] || fail "run 1 was run after the stop"
[ -z "$(ls -A "$work/between/out/runs/.partial")" ] || fail "partial runs left"
grep -q "sweep interrupted by signal 2; 5 run(s) not done" "$work/between/err.txt" ||
  fail "the stop does not say what is left: $(cat "$work/between/err.txt")"
"$ptnsb" sweep "$work/six.yaml" --out "$work/between/out" >"$work/resume.txt" 2>&1 ||
  fail "resume: $(cat "$work/resume.txt")"
grep -q "1 done, 5 to run" "$work/resume.txt" || fail "resume: $(cat "$work/resume.txt")"
for i in 0 1 2 3 4 5; do
  n="$(grep -c "^$i completed " "$work/between/out/runs.log" || true)"
  [ "$n" -eq 1 ] || fail "run $i completed $n times: $(cat "$work/between/out/runs.log")"
done
"$ptnsb" collect "$work/between/out" 2>"$work/collect.txt" || fail "collect after resume"
grep -q "6 runs: 6 completed, 0 failed, 0 missing" "$work/collect.txt" || fail "$(cat "$work/collect.txt")"

# SIGINT, then SIGTERM, in a run that cannot end by itself (1e8 steps: minutes to hours): the run
# stops and is not counted, the sweep exits 130 (143), and run 2 is never started. The signal is
# sent once the run's trajectory.csv is being written, so the run is stepping. Resumed, the sweep
# skips run 0 and runs run 1 again.
cat >"$work/stop.yaml" <<'EOF'
name: stop
scene: paper-corrected
axes:
  time.duration: [1, 1.0e5, 1]
keep: {trajectory: true}
options: [--every=1000]
EOF
mkdir -p "$work/stop/out"
stop_in_run_1() { # signal expected_exit
  local signal="$1" expected="$2"
  "$ptnsb" sweep "$work/stop.yaml" --out "$work/stop/out" >"$work/stop/$signal.txt" 2>&1 &
  sweep_pid=$!
  wait_until "$work/stop" runs_in_progress "$work/stop/out" 1 ||
    fail "run 1 did not start: $(cat "$work/stop/$signal.txt")"
  kill "-$signal" "$sweep_pid"
  status=0
  wait "$sweep_pid" || status=$?
  sweep_pid=""
  [ "$status" -eq "$expected" ] ||
    fail "SIG$signal in run 1: exit $status (expected $expected): $(cat "$work/stop/$signal.txt")"
  [ -z "$(ls -A "$work/stop/out/runs/.partial")" ] || fail "SIG$signal: partial runs left"
  # Every process of the sweep has its directory on its command line: exec'd runs their --out,
  # forked ones the sweep's own.
  if pgrep -f -- "$work/stop" >/dev/null; then fail "SIG$signal: a run survived the stop"; fi
  [ "$(ls "$work/stop/out/runs")" = "0" ] || fail "SIG$signal: runs done: $(ls "$work/stop/out/runs")"
}
stop_in_run_1 INT 130
[ "$(cut -d' ' -f1-2 "$work/stop/out/runs.log")" = "$(printf '0 completed\n1 interrupted')" ] ||
  fail "SIGINT in run 1: $(cat "$work/stop/out/runs.log")"
stop_in_run_1 TERM 143
grep -q "1 done, 2 to run" "$work/stop/TERM.txt" || fail "resume: $(cat "$work/stop/TERM.txt")"
[ "$(cut -d' ' -f1-2 "$work/stop/out/runs.log")" = "$(printf '0 completed\n1 interrupted\n1 interrupted')" ] ||
  fail "SIGTERM in run 1 of the resumed sweep: $(cat "$work/stop/out/runs.log")"
echo "serial sweep: ok (stopped between two runs and resumed; stopped twice in a run)"
