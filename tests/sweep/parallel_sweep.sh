#!/usr/bin/env bash
# `ptnsb sweep --engine parallel` (GNU parallel, --joblog/--resume): SIGINT (Ctrl-C), then SIGTERM,
# in the middle of the sweep stop parallel and the runs in progress, which are not counted;
# running the command again runs the rest, and every run is done exactly once (DIR/runs.log
# has one line per finished run).
# Usage: parallel_sweep.sh PTNSB
source "$(dirname "$0")/sweep_test_support.sh"
command -v parallel >/dev/null || fail "GNU parallel is not installed (bash .ci/setup)"

cat >"$work/s.yaml" <<'EOF'
name: par
scene: ../scenes/paper-random-starts.yaml
set: {time.dt: 1.0e-4, time.duration: 5}
repeat: 16
seed: generate.seed
EOF
mkdir -p "$work/scenes"
cp "$(dirname "$0")/../../scenes/paper-random-starts.yaml" "$work/scenes/"
mkdir -p "$work/sweeps" && mv "$work/s.yaml" "$work/sweeps/s.yaml"

# Start the sweep, let `after` more runs finish, then send it `signal`: it must exit 128 + signal
# and leave no task, run or partial directory behind.
lines() {  # lines of runs.log matching $1 (0 before it exists)
  local n
  n="$(grep -c -- "$1" "$work/out/runs.log" 2>/dev/null || true)"
  echo "${n:-0}"
}
stop_midway() {  # signal expected_exit after
  local signal="$1" expected="$2" after="$3" done
  done="$(lines completed)"
  "$ptnsb" sweep "$work/sweeps/s.yaml" --out "$work/out" --engine parallel --jobs 2 \
    >"$work/stop-$signal.txt" 2>&1 &
  sweep_pid=$!
  for _ in $(seq 1 1200); do
    [ "$(lines completed)" -ge $((done + after)) ] && break
    sleep 0.05
  done
  sleep 0.3  # into the next runs
  kill "-$signal" "$sweep_pid"
  status=0
  wait "$sweep_pid" || status=$?
  sweep_pid=""
  [ "$status" -eq "$expected" ] || fail "SIG$signal: sweep exit $status (expected $expected): $(cat "$work/stop-$signal.txt")"
  [ "$(lines completed)" -lt 16 ] || fail "SIG$signal came too late"
  if pgrep -f -- "sweep-task $work/out" >/dev/null; then fail "SIG$signal: a sweep task survived"; fi
  # exec'd runs have --out $work/out/runs/... on their command line, forked ones the task's
  if pgrep -f -- "$work/out" >/dev/null; then fail "SIG$signal: a run survived"; fi
  [ -z "$(ls -A "$work/out/runs/.partial")" ] || fail "SIG$signal: partial runs left"
}
stop_midway INT 130 3   # Ctrl-C
stop_midway TERM 143 3
# A run caught in the middle says so (one caught while its process was starting dies silently).
grep -q " interrupted " "$work/out/runs.log" || fail "no run was interrupted: $(cat "$work/out/runs.log")"
done_before="$(ls "$work/out/runs" | wc -l)"
[ "$done_before" -lt 16 ] || fail "the stops came too late"
[ -s "$work/out/parallel.joblog" ] || fail "no joblog"

"$ptnsb" sweep "$work/sweeps/s.yaml" --out "$work/out" --engine parallel --jobs 2 \
  >"$work/resume.txt" 2>&1 || fail "resume: $(cat "$work/resume.txt")"
grep -q -- "--joblog $work/out/parallel.joblog --resume" "$work/resume.txt" || fail "parallel's --resume not used"
for i in $(seq 0 15); do
  n="$(grep -c "^$i completed " "$work/out/runs.log" || true)"
  [ "$n" -eq 1 ] || fail "run $i completed $n times: $(cat "$work/out/runs.log")"
done
# One joblog line per job, each done once, the header aside.
[ "$(tail -n +2 "$work/out/parallel.joblog" | wc -l)" -eq 16 ] || fail "joblog: $(cat "$work/out/parallel.joblog")"
"$ptnsb" collect "$work/out" 2>"$work/collect.txt" || fail "collect: $(cat "$work/collect.txt")"
grep -q "16 runs: 16 completed, 0 failed, 0 missing" "$work/collect.txt" || fail "$(cat "$work/collect.txt")"
echo "parallel sweep: ok (stopped by SIGINT and SIGTERM, $done_before runs done before the resume)"
