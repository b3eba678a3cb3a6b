#!/usr/bin/env bash
# `ptnsb sweep --engine batch` (and `--engine parallel --batch`) against the serial engine: the
# same results.csv cell for cell but wall_seconds and peak_rss_bytes, the same contacts.csv,
# followers.csv and links.csv byte for byte and the same summary.json but for those two and the
# command line, for sweeps with repeats over a random network's seed and an axis, over crowds of two
# sizes (two Batches in one block), and with runs failing --fail-on-contact; a resume of a
# directory some of whose runs forked children did; --retry-failed; the refusal, at load, of a
# sweep that keeps a trajectory (or asks for --every, or --batch without parallel or slurm); Slurm's
# array script with --batch; and SIGINT while a run steps: the runs that ended are kept, the one
# stepping is discarded and logged interrupted, nothing partial is left. Every wait is on an event (tests/shell/event_wait.sh).
# Usage: batch_sweep.sh PTNSB
source "$(dirname "$0")/sweep_test_support.sh"
scenes="$(cd "$(dirname "$0")/../../scenes" && pwd)"

# results.csv less the process's own measurements, one line per run; the columns that differ from
# another results.csv are checked by same_runs.
same_runs() { # SERIAL_DIR BATCH_DIR
  python3 - "$1" "$2" <<'EOF' || fail "$2 differs from the serial engine's $1"
import csv, json, sys
serial, batch = sys.argv[1], sys.argv[2]
a = list(csv.DictReader(open(serial + "/results.csv")))
b = list(csv.DictReader(open(batch + "/results.csv")))
ok = len(a) == len(b) > 0 and list(a[0]) == list(b[0])
if not ok:
    print("results.csv: other rows or columns:", len(a), len(b), file=sys.stderr)
differing = set()
for x, y in zip(a, b):
    for key in x:
        if x[key] != y[key]:
            differing.add(key)
            if key not in ("wall_seconds", "peak_rss_bytes"):
                print("run %s, %s: %r serial, %r batch" % (x["index"], key, x[key], y[key]),
                      file=sys.stderr)
                ok = False
# Every summary.json field but the measurements and the command line (its --out names the
# attempt's partial directory, with the process's pid).
for x in a:
    s = json.load(open("%s/runs/%s/summary.json" % (serial, x["index"])))
    t = json.load(open("%s/runs/%s/summary.json" % (batch, x["index"])))
    for key in set(s) | set(t):
        if key not in ("wall_seconds", "peak_rss_bytes", "command_line") and s.get(key) != t.get(key):
            print("run %s: summary.json's %s differs" % (x["index"], key), file=sys.stderr)
            ok = False
print("columns that differ:", ", ".join(sorted(differing)) or "none")
sys.exit(0 if ok else 1)
EOF
  local run file
  for run in "$1"/runs/*/; do
    run="$(basename "$run")"
    for file in contacts.csv followers.csv links.csv; do
      if [ -e "$1/runs/$run/$file" ] || [ -e "$2/runs/$run/$file" ]; then
        cmp -s "$1/runs/$run/$file" "$2/runs/$run/$file" || fail "run $run: $file differs"
      fi
    done
  done
}

sweep_and_collect() { # SWEEP DIR ARGS...
  local sweep="$1" dir="$2"
  shift 2
  "$ptnsb" sweep "$sweep" --out "$dir" "$@" >"$dir.txt" 2>&1 || fail "sweep $*: $(cat "$dir.txt")"
  "$ptnsb" collect "$dir" 2>"$dir.collect.txt" || fail "collect $dir: $(cat "$dir.collect.txt")"
}

# A network that loses messages at random (Gilbert-Elliott), so every seed is another run; an
# axis; the seed fastest.
cat >"$work/lossy.yaml" <<'EOF'
name: lossy
scene: paper-lossy
set: {time.duration: 1}
axes:
  gamma: [5, 6]
repeat: 3
seed: network.seed
EOF
# Two crowd sizes: each block of the batch engine holds one Batch per follower count.
cat >"$work/crowds.yaml" <<EOF
name: crowds
scene: $scenes/crowd-permutation.yaml
set: {time.duration: 2}
axes:
  generate.followers.count: [9, 16]
repeat: 2
seed: generate.seed
EOF
# Without the safety layer the antipodal swap collides: those runs fail --fail-on-contact.
cat >"$work/contact.yaml" <<EOF
name: contact
scene: $scenes/crowd-antipodal.yaml
set: {time.duration: 3, max_speed: 1e300}
axes:
  safety: [true, false]
  disturbance: {values: [['0', '0'], ['0.1*sin(t)', '0']]}
options: [--fail-on-contact]
EOF
for sweep in lossy crowds contact; do
  sweep_and_collect "$work/$sweep.yaml" "$work/$sweep-serial"
  sweep_and_collect "$work/$sweep.yaml" "$work/$sweep-batch" --engine batch --jobs 2
  grep -q "engine batch" "$work/$sweep-batch.txt" || fail "not the batch engine: $(cat "$work/$sweep-batch.txt")"
  same_runs "$work/$sweep-serial" "$work/$sweep-batch"
done
# The seeds matter: the lossy runs of one gamma lost different numbers of messages.
[ "$(cut -d, -f3 "$work/lossy-batch/results.csv" | sort -u | wc -l)" -eq 4 ] || fail "seeds: $(cut -d, -f1-3 "$work/lossy-batch/results.csv")"
python3 - "$work/lossy-batch/results.csv" <<'EOF' || fail "the seeds changed no run"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
sys.exit(0 if len({r["messages_dropped"] for r in rows if r["gamma"] == "5"}) == 3 else 1)
EOF
grep -q "4 runs: 2 completed, 2 failed, 0 missing" "$work/contact-batch.collect.txt" ||
  fail "contact sweep: $(cat "$work/contact-batch.collect.txt")"
grep -q '^2,false,"\[""0"", ""0""\]",failed,1,.*fail-on-contact: Box2D reported [0-9]* contact(s)$' \
  "$work/contact-batch/results.csv" || fail "results.csv row 2: $(sed -n 4p "$work/contact-batch/results.csv")"

# GNU parallel's jobs, each its chunk as one batch (sweep-task --batch): the same.
sweep_and_collect "$work/lossy.yaml" "$work/lossy-parallel" --engine parallel --jobs 2 --chunk 4 --batch
grep -q "sweep-task .*--batch" "$work/lossy-parallel.txt" || fail "no --batch task: $(cat "$work/lossy-parallel.txt")"
same_runs "$work/lossy-serial" "$work/lossy-parallel"

# Slurm's tasks with --batch: the array script runs `sweep-task DIR --batch`.
"$ptnsb" sweep "$work/lossy.yaml" --out "$work/lossy-slurm" --engine slurm --chunk 3 --batch --emit-only \
  >"$work/lossy-slurm.txt" 2>&1 || fail "slurm --emit-only --batch: $(cat "$work/lossy-slurm.txt")"
grep -q "^exec .* sweep-task .*/lossy-slurm --batch --chunk 3 --task \"\$SLURM_ARRAY_TASK_ID\"$" \
  "$work/lossy-slurm/slurm/sweep.sbatch" || fail "sweep.sbatch: $(cat "$work/lossy-slurm/slurm/sweep.sbatch")"

# --retry-failed runs exactly the two failed runs again, as batches.
"$ptnsb" sweep "$work/contact.yaml" --out "$work/contact-batch" --engine batch --retry-failed \
  >"$work/retry.txt" 2>&1 || fail "retry: $(cat "$work/retry.txt")"
grep -q "2 failed run(s) will run again" "$work/retry.txt" || fail "retry: $(cat "$work/retry.txt")"
grep -q "2 done, 2 to run" "$work/retry.txt" || fail "retry: $(cat "$work/retry.txt")"
[ "$(grep -c '^\[[12]/2\] run [23]: failed' "$work/retry.txt")" -eq 2 ] || fail "retry: $(cat "$work/retry.txt")"

# Resume: a directory two of whose runs forked `ptnsb run` children did (sweep-task without
# --batch; the slurm engine's --emit-only prepares the directory and runs nothing). The batch
# engine runs exactly the other four, each once, and the whole equals the serial sweep.
mkdir -p "$work/resume"
"$ptnsb" sweep "$work/lossy.yaml" --out "$work/resume/out" --engine slurm --emit-only \
  >"$work/resume/emit.txt" 2>&1 || fail "emit-only: $(cat "$work/resume/emit.txt")"
"$ptnsb" sweep-task "$work/resume/out" 1 4 >"$work/resume/task.txt" 2>&1 ||
  fail "sweep-task: $(cat "$work/resume/task.txt")"
sweep_and_collect "$work/lossy.yaml" "$work/resume/out" --engine batch
grep -q "2 done, 4 to run" "$work/resume/out.txt" || fail "resume: $(cat "$work/resume/out.txt")"
for i in 0 1 2 3 4 5; do
  n="$(grep -c "^$i completed " "$work/resume/out/runs.log" || true)"
  [ "$n" -eq 1 ] || fail "run $i completed $n times: $(cat "$work/resume/out/runs.log")"
done
[ "$(grep -c '^\[[1-4]/4\] run [0235]: completed' "$work/resume/out.txt")" -eq 4 ] ||
  fail "resume ran other runs: $(cat "$work/resume/out.txt")"
same_runs "$work/lossy-serial" "$work/resume/out"

# A sweep the batch engine cannot honour is refused at load, naming the key and the engines that
# can; nothing is written.
cat >"$work/trajectory.yaml" <<'EOF'
name: trajectory
scene: paper-corrected
axes:
  gamma: [5, 6]
keep: {trajectory: true}
EOF
refused() { # EXPECTED_MESSAGE SWEEP ARGS...
  local expected="$1" sweep="$2" status=0
  shift 2
  "$ptnsb" sweep "$sweep" --out "$work/refused" "$@" >"$work/refused.txt" 2>&1 || status=$?
  [ "$status" -eq 2 ] || fail "$sweep $*: exit $status (expected 2): $(cat "$work/refused.txt")"
  grep -q -- "$expected" "$work/refused.txt" || fail "$sweep $*: $(cat "$work/refused.txt")"
  [ ! -e "$work/refused" ] || fail "$sweep $*: the refused sweep wrote $work/refused"
}
refused "trajectory.yaml: keep.trajectory: the batch engine keeps no trajectory .*; run this sweep with --engine serial or --engine parallel$" \
  "$work/trajectory.yaml" --engine batch
refused "keep.trajectory: the batch engine keeps no trajectory .*(without --batch)$" \
  "$work/trajectory.yaml" --engine parallel --batch
sed 's/^keep: .*/options: [--every=10]/' "$work/trajectory.yaml" >"$work/every.yaml"
refused "every.yaml: options: --every=10: the batch engine records no trajectory" "$work/every.yaml" --engine batch
refused "^ptnsb: sweep: --batch runs each job of --engine parallel or slurm as one batch" \
  "$work/lossy.yaml" --batch

# SIGINT while run 1 steps (1e8 steps: it cannot end by itself first), sent once runs 0 and 2 of
# the same Batch have ended and are in place: exit 130, 0 and 2 kept, 1 discarded and logged
# interrupted, nothing partial left, the sweep says what is left.
cat >"$work/stop.yaml" <<'EOF'
name: stop
scene: paper-corrected
axes:
  time.duration: [1, 1.0e5, 1]
EOF
mkdir -p "$work/stop"
"$ptnsb" sweep "$work/stop.yaml" --out "$work/stop/out" --engine batch >"$work/stop/out.txt" 2>&1 &
sweep_pid=$!
wait_until "$work/stop" grep -qs '^2 completed ' "$work/stop/out/runs.log" ||
  fail "runs 0 and 2 did not end: $(cat "$work/stop/out.txt")"
kill -INT "$sweep_pid"
status=0
wait "$sweep_pid" || status=$?
sweep_pid=""
[ "$status" -eq 130 ] || fail "SIGINT: exit $status (expected 130): $(cat "$work/stop/out.txt")"
[ "$(cut -d' ' -f1-2 "$work/stop/out/runs.log")" = "$(printf '0 completed\n2 completed\n1 interrupted')" ] ||
  fail "SIGINT: runs.log: $(cat "$work/stop/out/runs.log")"
[ "$(ls "$work/stop/out/runs" | tr '\n' ' ')" = "0 2 " ] || fail "SIGINT: runs done: $(ls "$work/stop/out/runs")"
[ -z "$(ls -A "$work/stop/out/runs/.partial")" ] || fail "SIGINT: partial runs left"
grep -q "sweep interrupted by signal 2; 1 run(s) not done" "$work/stop/out.txt" ||
  fail "SIGINT: $(cat "$work/stop/out.txt")"
for i in 0 2; do
  grep -q '"final_time": 1.0' "$work/stop/out/runs/$i/summary.json" || fail "SIGINT: run $i's summary"
done
echo "batch sweep: ok (serial = batch = parallel --batch; resume; retry; refusals; SIGINT)"
