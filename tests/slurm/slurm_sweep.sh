#!/usr/bin/env bash
# A real Slurm cluster on this machine, no mock: munged, slurmctld and slurmd on localhost with a
# generated minimal slurm.conf (one node with 2 CPUs, proctrack/linuxproc, task/none, no cgroups,
# every state directory, socket, key and log in a temporary directory), then a 24-run sweep
# submitted as a job array with sbatch (12 tasks of 2 runs, at most 2 at once), waited for,
# collected and checked. The daemons this script started are stopped by their pids on exit.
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
NodeName=$host NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN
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
  --partition ptnsb --time 10 --wait >"$work/sweep.txt" 2>&1 ||
  fail "slurm sweep: $(cat "$work/sweep.txt")"
end="$(date +%s.%N)"
grep -q "^#SBATCH --array=0-11%2$" "$work/out/slurm/sweep.sbatch" || fail "array line: $(cat "$work/out/slurm/sweep.sbatch")"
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
awk -v a="$start" -v b="$end" 'BEGIN { printf "slurm sweep: ok, 24 runs through sbatch in %.1f s\n", b - a }'
