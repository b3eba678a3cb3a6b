#!/usr/bin/env bash
# A real Slurm cluster on this machine, no mock: munged, slurmctld and slurmd on localhost with a
# generated minimal slurm.conf (one node with 2 CPUs, proctrack/linuxproc, task/none, no cgroups,
# every state directory, socket, key and log in a temporary directory), then a 24-run sweep
# submitted as a job array with sbatch (12 tasks of 2 runs, at most 2 at once), waited for,
# collected and checked (with --time and --mem reaching Slurm's job); then a second sweep whose
# running task is killed and whose array is cancelled, and its resubmission. The daemons this script started are stopped by their pids on exit.
# Where a daemon cannot start, the test fails and prints the daemons' logs; it never skips.
# Usage: slurm_sweep.sh PTNSB
set -uo pipefail
ptnsb="$1"
root="$(dirname "$0")/../.."
work="$(mktemp -d /tmp/ptnsb-slurm.XXXXXX)"
chmod 755 "$work"
pids=()
dump_logs() {
  for log in "$work"/munge/munged.log "$work"/slurmctld.log "$work"/slurmd.log "$work"/out/slurm/*.out; do
    [ -f "$log" ] || continue
    echo "----- $log" >&2
    tail -n 40 "$log" >&2
  done
}
stop_daemons() {
  # Only the daemons started here, by the pids they wrote (they fork into the background).
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -s "$pidfile" ] || continue
    pid="$(cat "$pidfile")"
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
  done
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
  command -v "$tool" >/dev/null || fail "$tool is not installed (bash .ci/setup installs slurm-wlm and munge)"
done

# munge: a fresh key of our own, its socket in the temporary directory.
mkdir -p "$work/munge" && chmod 700 "$work/munge"
dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$work/munge/munge.key"
munged --key-file="$work/munge/munge.key" --socket="$work/munge/munge.socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" --force ||
  fail "munged did not start"
chmod 755 "$work/munge"  # the socket's directory must be searchable by slurmstepd's users
for _ in $(seq 1 50); do [ -S "$work/munge/munge.socket" ] && break; sleep 0.1; done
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
alive() { [ -s "$work/$1.pid" ] && kill -0 "$(cat "$work/$1.pid")" 2>/dev/null; }
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N "$host" || fail "slurmd did not start"
ready=""
for _ in $(seq 1 60); do
  sleep 0.5
  alive slurmctld || fail "slurmctld exited"
  alive slurmd || fail "slurmd exited"
  if timeout 5 sinfo -h -o %T 2>/dev/null | grep -q idle; then ready=1; break; fi
done
[ -n "$ready" ] || fail "the node did not become idle within 30 s: $(timeout 5 sinfo 2>&1)"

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
for _ in $(seq 1 600); do
  grep -q " completed " "$work/lost/runs.log" 2>/dev/null && break
  sleep 0.1
done
grep -q " completed " "$work/lost/runs.log" || fail "no run of the second sweep completed in 60 s"
task_pid="$(pgrep -f -- "sweep-task $work/lost" | head -1)"
kill -KILL "$task_pid"
scancel "$job" || fail "scancel $job"
for _ in $(seq 1 300); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && ! pgrep -f -- "$work/lost" >/dev/null && break
  sleep 0.1
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "array $job still queued after scancel: $(squeue -j "$job")"
if pgrep -f -- "$work/lost" >/dev/null; then fail "a run of the cancelled array survived"; fi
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
