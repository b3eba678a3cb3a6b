#!/usr/bin/env bash
# Whole-run wall time of `ptnsb run` on the default scene (the paper's, 6 s at dt = 1 ms, 1280x720,
# 30 fps) for each output mode, against the headless run. Medians of RUNS runs (default 3).
#   tests/bench/output_modes.sh [PTNSB_BINARY] [RUNS]
set -euo pipefail
binary=${1:-./build/release/ptnsb}
runs=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
declare -A modes=(
  [headless]="--no-video --no-figures"
  [png]="--frames --no-video --no-figures"
  [mp4]="--video --no-figures"
  [figures]="--no-video --figures"
  [default]=""
)
median() { sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}'; }
echo "| output mode | options | median wall time (s) | vs headless |"
echo "|---|---|---|---|"
base=""
for mode in headless png mp4 figures default; do
  times=()
  for ((k = 0; k < runs; k++)); do
    start=$(date +%s.%N)
    # shellcheck disable=SC2086
    "$binary" run --force --out "$out/$mode" ${modes[$mode]} 2>/dev/null
    end=$(date +%s.%N)
    times+=("$(awk -v a="$start" -v b="$end" 'BEGIN {print b - a}')")
  done
  m=$(printf '%s\n' "${times[@]}" | median)
  [ -z "$base" ] && base=$m
  printf '| %s | `%s` | %.2f | %.1fx |\n' "$mode" "${modes[$mode]:-(none)}" "$m" "$(awk -v a="$m" -v b="$base" 'BEGIN {print a / b}')"
done
