#!/usr/bin/env bash
# A real Slurm cluster on this machine, no mock: munged, slurmctld and slurmd on localhost with a
# generated minimal slurm.conf (one node with 2 CPUs, proctrack/linuxproc, task/none, no cgroups,
# every state directory, socket, key and log in a temporary directory), then a 24-run sweep
# submitted as a job array with sbatch (12 tasks of 2 runs, at most 2 at once), waited for,
# collected and checked (with --time and --mem reaching Slurm's job); then a second sweep whose
# running task is killed and whose array is cancelled, and its resubmission. The daemons run in
# the foreground, children of this script, which stops them by their pids on exit.
# Where a daemon cannot start, the test fails and prints the daemons' logs; it never skips. Every
# wait is on an event (tests/shell/event_wait.sh: a file appearing, a process exiting, `sbatch
# --wait`), none on a clock; ctest's TIMEOUT bounds them.
# Usage: slurm_sweep.sh PTNSB
set -uo pipefail
ptnsb="$1"
root="$(dirname "$0")/../.."
source "$root/tests/shell/event_wait.sh"
work="$(mktemp -d /tmp/ptnsb-slurm.XXXXXX)"
chmod 755 "$work"
daemons=() # pids of munged, slurmctld and slurmd, in the order started
dump_logs() {
  for log in "$work"/munge/munged.log "$work"/slurmctld.log "$work"/slurmd.log "$work"/*.stdout \
    "$work"/munge/*.stdout "$work"/out/slurm/*.out; do
    [ -f "$log" ] || continue
    echo "----- $log" >&2
    tail -n 40 "$log" >&2
  done
}
stop_daemons() {
  # Only the daemons started here, last first, each waited for (its pid, a child of this shell).
  local k
  for ((k = ${#daemons[@]} - 1; k >= 0; k--)); do
    kill "${daemons[k]}" 2>/dev/null || true
    wait "${daemons[k]}" 2>/dev/null || true
  done
  daemons=()
}
cleanup() {
  stop_daemons
  rm -rf "$work"
}
trap cleanup EXIT
trap 'echo "FAIL: interrupted" >&2; dump_logs; exit 143' INT TERM  # the EXIT trap still runs
fail() {
  echo "FAIL: $*" >&2
  dump_logs
  exit 1
}
for tool in munged slurmctld slurmd sbatch; do
  command -v "$tool" >/dev/null || PATH="$PATH:/usr/sbin"
  command -v "$tool" >/dev/null || fail "$tool is not installed (bash .ci/setup tests installs slurm-wlm and munge)"
done

# munge: a fresh key of our own, its socket in the temporary directory.
mkdir -p "$work/munge" && chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge/munge.key"
chmod 755 "$work/munge"  # the socket's directory must be searchable by slurmstepd's users
munged --foreground --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" --force >"$work/munge/munged.stdout" 2>&1 &
daemons+=($!)
# munged's socket appears, or munged exits (closing its log and output, which is a change too).
munge_up() { [ -S "$work/munge/munge.socket" ] || ! kill -0 "${daemons[0]}" 2>/dev/null; }
wait_until "$work/munge" munge_up || fail "cannot watch $work/munge"
[ -S "$work/munge/munge.socket" ] || fail "munged exited"
munge -S "$work/munge/munge.socket" -n | unmunge -S "$work/munge/munge.socket" >/dev/null ||
  fail "munge does not encode and decode"

# Ports away from Slurm's defaults, so a real cluster's daemons are never touched
# (PTNSB_SLURM_PORT chooses them: it and the next one).
port="${PTNSB_SLURM_PORT:-$((20000 + ($$ % 20000)))}"
host="$(hostname -s)"
user="$(id -un)"
mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<EOF
ClusterName=ptnsbtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.socket
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
MinJobAge=3600
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=ptnsb Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -f "$SLURM_CONF" >"$work/slurmctld.stdout" 2>&1 &
daemons+=($!)
slurmd -D -f "$SLURM_CONF" -N "$host" >"$work/slurmd.stdout" 2>&1 &
daemons+=($!)
# Slurm is up when a job runs: a one-line job submitted with --wait, which ends once it has run
# on the node, unless a daemon exits first. sbatch itself waits for slurmctld to listen (it retries
# the connection for a while); one that gave up on it is submitted again.
ready=""
until [ -n "$ready" ]; do
  sbatch --wait --partition ptnsb --output /dev/null --wrap true >"$work/ready.txt" 2>&1 &
  ready_pid=$!
  first="$(wait_for_exit "$ready_pid" "${daemons[1]}" "${daemons[2]}")"
  [ "$first" = "$ready_pid" ] || fail "a daemon exited (pid $first) before a job could run"
  if wait "$ready_pid"; then
    ready=1
  elif ! grep -q "Unable to contact slurm controller" "$work/ready.txt"; then
    fail "the first job did not run: $(cat "$work/ready.txt")"
  fi
done

mkdir -p "$work/sweeps" "$work/scenes"
cp "$root/scenes/paper-random-starts.yaml" "$work/scenes/"
cat >"$work/sweeps/s.yaml" <<'EOF'
name: slurm24
scene: ../scenes/paper-random-starts.yaml
set: {time.duration: 2}
axes:
  gamma: [5, 6, 8, 12]
repeat: 6
seed: generate.seed
EOF
start="$(date +%s.%N)"
"$ptnsb" sweep "$work/sweeps/s.yaml" --out "$work/out" --engine slurm --chunk 2 --max-running 2 \
  --partition ptnsb --time 10 --mem 200M --wait >"$work/sweep.txt" 2>&1 ||
  fail "slurm sweep: $(cat "$work/sweep.txt")"
end="$(date +%s.%N)"
grep -q "^#SBATCH --array=0-11%2$" "$work/out/slurm/sweep.sbatch" || fail "array line: $(cat "$work/out/slurm/sweep.sbatch")"
grep -q "^#SBATCH --mem=200M$" "$work/out/slurm/sweep.sbatch" || fail "no --mem line: $(cat "$work/out/slurm/sweep.sbatch")"
# Slurm took the limits: the array's record (kept MinJobAge) has them.
job="$(head -1 "$work/out/slurm/sbatch.out" | cut -d';' -f1)"
scontrol show job "${job}_0" >"$work/job.txt" 2>&1 || fail "scontrol show job ${job}_0: $(cat "$work/job.txt")"
grep -q "MinMemoryNode=200M" "$work/job.txt" || fail "Slurm's job has no 200M memory limit: $(cat "$work/job.txt")"
grep -q "TimeLimit=00:10:00" "$work/job.txt" || fail "Slurm's job has no 10 min limit: $(cat "$work/job.txt")"
grep -q "all 24 runs done" "$work/sweep.txt" || fail "sweep: $(cat "$work/sweep.txt")"
ls "$work/out/slurm/"*_11.out >/dev/null 2>&1 || fail "no output of array task 11"
"$ptnsb" collect "$work/out" 2>"$work/collect.txt" || fail "collect: $(cat "$work/collect.txt")"
grep -q "24 runs: 24 completed, 0 failed, 0 missing" "$work/collect.txt" || fail "$(cat "$work/collect.txt")"
[ "$(wc -l <"$work/out/results.csv")" -eq 25 ] || fail "results.csv rows"
for i in $(seq 0 23); do
  n="$(grep -c "^$i completed " "$work/out/runs.log" || true)"
  [ "$n" -eq 1 ] || fail "run $i completed $n times"
done
# Submitting again submits nothing: every run is done.
"$ptnsb" sweep "$work/sweeps/s.yaml" --out "$work/out" --engine slurm --wait >"$work/again.txt" 2>&1 ||
  fail "re-submission: $(cat "$work/again.txt")"
grep -q "24 done, 0 to run" "$work/again.txt" || fail "re-submission: $(cat "$work/again.txt")"

# A lost node and a cancelled array: a second sweep of 12 longer runs (4 tasks of 3, two at a
# time) is submitted without waiting. After its first run, one task in progress is killed with
# SIGKILL, as a node that is lost takes its processes (nothing can clean up), and the array is
# cancelled with scancel (Slurm sends SIGTERM to the other task in progress). No run that did not finish may count as done, and
# resubmitting the same command runs exactly the rest, each run once.
cat >"$work/sweeps/lost.yaml" <<'EOF'
name: lost
scene: ../scenes/paper-random-starts.yaml
set: {time.dt: 5.0e-5}
repeat: 12
seed: generate.seed
EOF
"$ptnsb" sweep "$work/sweeps/lost.yaml" --out "$work/lost" --engine slurm --chunk 3 --max-running 2 \
  --partition ptnsb >"$work/lost.txt" 2>&1 || fail "slurm sweep without --wait: $(cat "$work/lost.txt")"
job="$(head -1 "$work/lost/slurm/sbatch.out" | cut -d';' -f1)"
[ -n "$job" ] || fail "no job id: $(cat "$work/lost.txt")"
# A task in the middle of a run, after some run has completed: its pid is in the name of the run's
# partial directory (<index>.<host>.<pid>). If it ends before it is killed, the next one is taken.
task_in_a_run() {
  grep -qs " completed " "$work/lost/runs.log" || return 1
  task_pid="$(find "$work/lost/runs/.partial" -mindepth 1 -maxdepth 1 -name '[0-9]*' -printf '%f\n' \
    2>/dev/null | head -1 | cut -d. -f3)"
  [ -n "$task_pid" ]
}
killed=""
until [ -n "$killed" ]; do
  wait_until "$work/lost" task_in_a_run || fail "cannot watch $work/lost"
  if kill -KILL "$task_pid" 2>/dev/null; then killed="$task_pid"; fi
done
scancel "$job" || fail "scancel $job"
# The array has ended, in Slurm's own account, once a job that depends on its end has run.
sbatch --wait --partition ptnsb --output /dev/null --dependency="afterany:$job" --wrap true \
  >"$work/after.txt" 2>&1 || fail "a job after the cancelled array: $(cat "$work/after.txt")"
[ -z "$(squeue -h -j "$job" -t PENDING,RUNNING 2>/dev/null)" ] ||
  fail "array $job still pending or running after scancel: $(squeue -j "$job")"
# Its processes are ended by slurmstepd (or, for the killed task's run, by PR_SET_PDEATHSIG).
for pid in $(pgrep -f -- "$work/lost"); do wait_for_exit "$pid" >/dev/null; done
if pgrep -f -- "$work/lost" >/dev/null; then fail "a run of the cancelled array started after scancel"; fi
done_lost="$(find "$work/lost/runs" -mindepth 1 -maxdepth 1 -name '[0-9]*' | wc -l)"
{ [ "$done_lost" -ge 1 ] && [ "$done_lost" -lt 12 ]; } || fail "$done_lost of 12 runs done after the loss"
for d in "$work/lost/runs"/[0-9]*; do
  { [ -f "$d/sweep-run.json" ] && [ -f "$d/summary.json" ]; } || fail "$d counted but incomplete"
done
"$ptnsb" sweep "$work/sweeps/lost.yaml" --out "$work/lost" --engine slurm --chunk 3 --partition ptnsb \
  --wait >"$work/lost-again.txt" 2>&1 || fail "resubmission after the loss: $(cat "$work/lost-again.txt")"
grep -q "$done_lost done, $((12 - done_lost)) to run" "$work/lost-again.txt" ||
  fail "resubmission: $(cat "$work/lost-again.txt")"
grep -q "all 12 runs done" "$work/lost-again.txt" || fail "resubmission: $(cat "$work/lost-again.txt")"
for i in $(seq 0 11); do
  n="$(grep -c "^$i completed " "$work/lost/runs.log" || true)"
  [ "$n" -eq 1 ] || fail "run $i of the second sweep completed $n times: $(cat "$work/lost/runs.log")"
done
"$ptnsb" collect "$work/lost" 2>"$work/collect-lost.txt" || fail "collect: $(cat "$work/collect-lost.txt")"
grep -q "12 runs: 12 completed, 0 failed, 0 missing" "$work/collect-lost.txt" || fail "$(cat "$work/collect-lost.txt")"
# and every run went to its end (a run stopped by the signals and counted would end early)
python3 -c 'import csv, sys
ends = [float(r["final_time"]) for r in csv.DictReader(open(sys.argv[1]))]
sys.exit(0 if len(ends) == 12 and all(abs(t - 6) < 1e-9 for t in ends) else "final times: %s" % ends)' \
  "$work/lost/results.csv" || fail "a run of the second sweep did not go to t = 6 s"
awk -v a="$start" -v b="$end" -v lost="$done_lost" 'BEGIN {
  printf "slurm sweep: ok, 24 runs through sbatch in %.1f s; after a killed task and scancel, %d of 12 runs were done and the resubmission ran the rest, each once\n", b - a, lost }'
