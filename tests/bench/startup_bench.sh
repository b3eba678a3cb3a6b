#!/usr/bin/env bash
# What a process of ptnsb costs before and around its work: medians over RUNS runs (default 15) of
#   ptnsb --version
#   ptnsb check paper-corrected
#   ptnsb run paper-corrected --no-video --no-figures --no-trajectory -q   (the headless paper run)
# for NEW and, side by side, OLD (e.g. a build of main before the render module): the wall time,
# the CPU time (user + system, from bash's `times`: less sensitive than the wall time to other
# processes on a busy machine) and the peak memory (one run under /usr/bin/time, when installed).
# The two programs are run alternately, so that a change of load affects both alike.
#   tests/bench/startup_bench.sh NEW_PTNSB [OLD_PTNSB] [RUNS]
set -euo pipefail
new=${1:?usage: startup_bench.sh NEW_PTNSB [OLD_PTNSB] [RUNS]}
old=${2:-}
runs=${3:-15}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

names=("--version" "check paper-corrected" "headless paper run")
commands=("--version" "check paper-corrected"
  "run paper-corrected --no-video --no-figures --no-trajectory -q --force --out $work/run")
aims=(10 15 30)
programs=("$new")
if [ -n "$old" ]; then programs=("$old" "$new"); fi  # the order of the table's columns

median() { sort -n | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
# cpu_ms FILE: user + system CPU time of the finished children in FILE (the output of `times`).
cpu_ms() {
  awk 'NR == 2 { n = 0; for (f = 1; f <= 2; f++) { split($f, p, /[ms]/); n += p[1] * 60 + p[2] }
    printf "%.3f\n", n * 1000 }' "$1"
}
# measure PROGRAM COMMAND: "WALL CPU" of one run, in ms with one decimal. `times` runs in this
# shell (no subshell): it counts this shell's children.
measure() {
  local start end
  start=$(date +%s%N)
  times >"$work/times.before"
  # shellcheck disable=SC2086  # the command's words
  "$1" $2 >/dev/null 2>&1
  times >"$work/times.after"
  end=$(date +%s%N)
  awk -v ns=$((end - start)) -v a="$(cpu_ms "$work/times.before")" \
    -v b="$(cpu_ms "$work/times.after")" 'BEGIN {printf "%.1f %.1f\n", ns / 1e6, b - a}'
}
peak_mb() {
  if [ ! -x /usr/bin/time ]; then echo "-"; return; fi
  # shellcheck disable=SC2086
  /usr/bin/time -f %M -o "$work/rss" "$1" $2 >/dev/null 2>&1
  awk '{printf "%.1f\n", $1 / 1024}' "$work/rss"
}

if [ -n "$old" ]; then
  echo "| command | old: wall ms | new: wall ms | aim (ms) | old: CPU ms | new: CPU ms | old: peak MB | new: peak MB |"
  echo "|---|---|---|---|---|---|---|---|"
else
  echo "| command | wall ms | aim (ms) | CPU ms | peak MB |"
  echo "|---|---|---|---|---|"
fi
for c in "${!commands[@]}"; do
  for p in "${programs[@]}"; do measure "$p" "${commands[$c]}" >/dev/null; done  # warm-up
  wall=("" "")
  cpu=("" "")
  for ((k = 0; k < runs; k++)); do
    for p in "${!programs[@]}"; do
      read -r w u < <(measure "${programs[$p]}" "${commands[$c]}")
      wall[$p]+="$w"$'\n'
      cpu[$p]+="$u"$'\n'
    done
  done
  row="| ${names[$c]} |"
  for p in "${!programs[@]}"; do row+=" $(grep . <<<"${wall[$p]}" | median) |"; done
  row+=" ${aims[$c]} |"
  for p in "${!programs[@]}"; do row+=" $(grep . <<<"${cpu[$p]}" | median) |"; done
  for p in "${!programs[@]}"; do row+=" $(peak_mb "${programs[$p]}" "${commands[$c]}") |"; done
  echo "$row"
done
# The floor: a process that does nothing, on this machine, now.
wall=""
cpu=""
for ((k = 0; k < runs; k++)); do
  read -r w u < <(measure /bin/true "")
  wall+="$w"$'\n'
  cpu+="$u"$'\n'
done
echo
echo "medians of $runs runs each; a process doing nothing (/bin/true): wall" \
  "$(grep . <<<"$wall" | median) ms, CPU $(grep . <<<"$cpu" | median) ms;" \
  "$(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
