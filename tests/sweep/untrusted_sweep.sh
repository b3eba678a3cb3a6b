#!/usr/bin/env bash
# Sweep files and sweep directories from someone else (docs/security.md): `options:` that
# `ptnsb run` would refuse fail the load, not every run; --jobs is bounded by the cores; and
# `ptnsb collect` over run folders that are not what they claim (a summary.json that is an array,
# a number, a string, empty, missing, of another schema, or a link to /dev/zero) counts each such
# run failed with the reason, reading none without a bound.
# Usage: untrusted_sweep.sh PTNSB
source "$(dirname "$0")/sweep_test_support.sh"

cat >"$work/tiny.yaml" <<'EOF2'
name: tiny
scene: paper-corrected
set: {time.duration: 0.05}
axes:
  gamma: {from: 5, to: 12, step: 1}
EOF2
cp "$work/tiny.yaml" "$work/bad-options.yaml"
echo 'options: ["--threads=1000"]' >>"$work/bad-options.yaml"
status=0
"$ptnsb" sweep "$work/bad-options.yaml" --out "$work/b" 2>"$work/bad.txt" || status=$?
[ "$status" -eq 2 ] || fail "a sweep with options: [--threads=1000] exit $status: $(cat "$work/bad.txt")"
grep -q "options: --threads: expected 0 (all hardware threads) to " "$work/bad.txt" ||
  fail "the load's error: $(cat "$work/bad.txt")"
[ ! -e "$work/b" ] || fail "a refused sweep wrote its directory"
status=0
"$ptnsb" sweep "$work/tiny.yaml" --out "$work/j" --engine parallel --jobs 4096 2>"$work/jobs.txt" ||
  status=$?
[ "$status" -eq 2 ] || fail "--jobs 4096 exit $status: $(cat "$work/jobs.txt")"
grep -q -- "--jobs: expected 1 to [0-9]* (the hardware threads of this machine; 0 for all of them; --jobs-over-cores" \
  "$work/jobs.txt" || fail "--jobs 4096: $(cat "$work/jobs.txt")"

"$ptnsb" sweep "$work/tiny.yaml" --out "$work/s" >"$work/sweep.txt" 2>&1 || fail "sweep: $(cat "$work/sweep.txt")"
runs="$work/s/runs"
echo '[1,2,3]' >"$runs/0/summary.json"
echo '42' >"$runs/1/summary.json"
echo '"a string"' >"$runs/2/summary.json"
: >"$runs/3/summary.json"
rm "$runs/4/summary.json"
echo '{"schema_version": 999, "status": "completed", "contacts": 0, "steps": 1}' >"$runs/5/summary.json"
rm "$runs/6/summary.json" && ln -s /dev/zero "$runs/6/summary.json"
# run 7 keeps its real summary; run 3's marker holds bytes that are not UTF-8
printf '{"index": 3, "status": "completed", "exit_code": 0, "reason": "\xf3\xf3"}\n' \
  >"$runs/3/sweep-run.json"

status=0
"$ptnsb" collect "$work/s" 2>"$work/collect.txt" || status=$?
[ "$status" -eq 0 ] || fail "collect exit $status: $(cat "$work/collect.txt")"
grep -q "8 runs: 1 completed, 7 failed, 0 missing" "$work/collect.txt" || fail "$(cat "$work/collect.txt")"
row() { python3 -c 'import csv, sys
rows = {r["index"]: r for r in csv.DictReader(open(sys.argv[1]))}
r = rows[sys.argv[2]]
print(r["status"] + "|" + r["reason"])' "$work/s/results.csv" "$1"; }
expect() {
  local got
  got="$(row "$1")"
  case "$got" in "failed|"*"$2"*) ;; *) fail "run $1: '$got', expected failed with '$2'" ;; esac
}
expect 0 "a JSON array, expected an object"
expect 1 "a JSON number, expected an object"
expect 2 "a JSON string, expected an object"
expect 3 "ill-formed UTF-8 byte"  # the marker fails first; its empty summary says the same as 4
expect 4 "no summary.json"
expect 5 "not a run summary of schema_version"
expect 6 "not a regular file"
[ "$(row 7)" = "completed|" ] || fail "run 7: $(row 7)"
python3 -c 'import json, sys; json.load(open(sys.argv[1]))' "$work/s/results.json" ||
  fail "results.json is not JSON"
# Only the scalar fields of valid summaries make columns: no column is named 0, 1, 2 or "".
head -1 "$work/s/results.csv" | python3 -c 'import csv, sys
header = next(csv.reader(sys.stdin))
bad = [c for c in header if c in ("", "0", "1", "2")]
sys.exit(1 if bad else 0)' || fail "results.csv header: $(head -1 "$work/s/results.csv")"
# A sweep whose name is made to run commands in the scripts ptnsb writes for it: gnuplot's (collect
# --plot: backticks in a double-quoted string, a newline starting a command) and bash's (the
# sbatch script, run here by bash itself as Slurm would). Nothing runs; the plot is drawn.
cat >"$work/hostile.yaml" <<'EOF2'
name: "s`touch PWNED1`$(touch PWNED2)'\nsystem \"touch PWNED3\"\ntouch PWNED4\n#"
scene: paper-corrected
set: {time.duration: 0.05}
axes:
  gamma: [5, 6]
EOF2
( cd "$work" && "$ptnsb" sweep hostile.yaml --out "$work/h" >"$work/h.txt" 2>&1 ) ||
  fail "hostile sweep: $(cat "$work/h.txt")"
( cd "$work" && "$ptnsb" collect "$work/h" --plot max_input_norm:gamma 2>"$work/hc.txt" ) ||
  fail "collect --plot: $(cat "$work/hc.txt")"
[ -s "$work/h/plots/max_input_norm_vs_gamma.png" ] || fail "no plot: $(cat "$work/hc.txt")"
# A fresh directory: the script is written only while runs are left to do.
( cd "$work" && "$ptnsb" sweep hostile.yaml --out "$work/hs" --engine slurm --emit-only \
  >"$work/hs.txt" 2>&1 ) || fail "--emit-only: $(cat "$work/hs.txt")"
( cd "$work/hs/slurm" && SLURM_ARRAY_TASK_ID=0 bash sweep.sbatch >/dev/null 2>&1 ) ||
  fail "the sbatch script does not run: $(cat "$work/hs/slurm/sweep.sbatch")"
[ -f "$work/hs/runs/0/sweep-run.json" ] || fail "the sbatch script ran no run"
# --time, --partition and --mem become #SBATCH lines of the script: a line break in one ended the
# directive, and bash ran the rest of the value. Refused before the directory is made.
for option in --time --partition --mem; do
  status=0
  ( cd "$work" && "$ptnsb" sweep tiny.yaml --out "$work/nl$option" --engine slurm --emit-only \
    "$option" $'1:00\ntouch PWNED5' >"$work/nl.txt" 2>&1 ) || status=$?
  [ "$status" -eq 2 ] || fail "$option with a line break: exit $status: $(cat "$work/nl.txt")"
  grep -q -- "$option: expected a value on one line without control characters (it becomes an #SBATCH line of sweep.sbatch), got a line break at character 5" \
    "$work/nl.txt" || fail "$option with a line break: $(cat "$work/nl.txt")"
  [ ! -e "$work/nl$option" ] || fail "a refused $option wrote $work/nl$option"
done
pwned="$(find "$work" -name 'PWNED*')"
[ -z "$pwned" ] || fail "a sweep's name ran a command: $pwned"
echo "untrusted_sweep: 14 passed, 0 failed"
