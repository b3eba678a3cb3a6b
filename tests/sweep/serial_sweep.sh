#!/usr/bin/env bash
# `ptnsb sweep --engine serial` end to end: --dry-run, a sweep with a failing run (recorded failed
# with its reason, the sweep goes on), a re-run that skips every done run, SIGINT in the middle of
# a sweep (children stopped, nothing half-written counted, exit 130) and the resume after it
# (every run done exactly once), and `ptnsb collect`.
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
grep -q '"status": "completed"' "$work/out/runs/1/sweep-run.json" || fail "run 1 not completed"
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

# SIGINT in the middle of a longer sweep: the run in progress stops, is not counted, and the sweep
# exits 130; running the command again finishes the rest, each run exactly once.
cat >"$work/long.yaml" <<'EOF'
name: long
scene: paper-corrected
set: {time.dt: 2.5e-4}
axes:
  gamma: {from: 5, to: 10, step: 1}
EOF
"$ptnsb" sweep "$work/long.yaml" --out "$work/long" >"$work/long.txt" 2>&1 &
sweep_pid=$!
for _ in $(seq 1 300); do
  [ -s "$work/long/runs.log" ] && break
  sleep 0.05
done
[ -s "$work/long/runs.log" ] || fail "no run finished: $(cat "$work/long.txt")"
# Interrupt while a run is in progress (a directory in runs/.partial), not between two runs, which
# a loaded machine can stretch.
for _ in $(seq 1 300); do
  [ -n "$(ls -A "$work/long/runs/.partial" 2>/dev/null)" ] && break
  sleep 0.02
done
sleep 0.05
kill -INT "$sweep_pid"
status=0
wait "$sweep_pid" || status=$?
sweep_pid=""
[ "$status" -eq 130 ] || fail "interrupted sweep exit $status (expected 130): $(cat "$work/long.txt")"
grep -q " interrupted " "$work/long/runs.log" || fail "no run was interrupted: $(cat "$work/long/runs.log")"
[ -z "$(ls -A "$work/long/runs/.partial")" ] || fail "partial runs left: $(ls "$work/long/runs/.partial")"
# Every process of the sweep has its directory on its command line: exec'd runs their --out, forked
# ones the sweep's own.
if pgrep -f -- "$work/long" >/dev/null; then fail "a run survived the interrupt"; fi
done_before="$(ls "$work/long/runs" | wc -l)"
[ "$done_before" -lt 6 ] || fail "the interrupt came too late: $done_before runs done"
"$ptnsb" sweep "$work/long.yaml" --out "$work/long" >"$work/resume.txt" 2>&1 || fail "resume: $(cat "$work/resume.txt")"
for i in 0 1 2 3 4 5; do
  n="$(grep -c "^$i completed " "$work/long/runs.log" || true)"
  [ "$n" -eq 1 ] || fail "run $i completed $n times: $(cat "$work/long/runs.log")"
done
"$ptnsb" collect "$work/long" 2>"$work/collect.txt" || fail "collect after resume"
grep -q "6 runs: 6 completed, 0 failed, 0 missing" "$work/collect.txt" || fail "$(cat "$work/collect.txt")"
echo "serial sweep: ok (interrupted after $done_before runs, resumed)"
