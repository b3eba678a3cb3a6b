#!/usr/bin/env bash
# Time of `ptnsb collect` over N run summaries (docs/sweeps.md, "Overhead"; the aim is under 5 s
# for 10^4). The sweep directory is prepared by `ptnsb sweep --engine slurm --emit-only` (which
# runs nothing), and every run directory is filled with the outputs of one real run of the same
# scene (a real summary.json, about 8 kB) and its own sweep-run.json, so collect parses N real
# summaries. Prints the wall time of collect, median of REPEATS.
# Usage: collect_bench.sh PTNSB [N] [REPEATS]
set -euo pipefail
ptnsb="$(realpath "$1")"
n="${2:-10000}"
repeats="${3:-3}"
root="$(cd "$(dirname "$0")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cat >"$work/s.yaml" <<EOF
name: collect-bench
scene: $root/scenes/paper-random-starts.yaml
repeat: $n
seed: generate.seed
EOF
"$ptnsb" sweep "$work/s.yaml" --out "$work/out" --engine slurm --emit-only >/dev/null 2>&1
"$ptnsb" run "$root/scenes/paper-random-starts.yaml" --out "$work/one" --no-video --no-figures \
  --no-trajectory 2>/dev/null
for i in $(seq 0 $((n - 1))); do
  mkdir "$work/out/runs/$i"
  cp "$work/one/summary.json" "$work/one/contacts.csv" "$work/out/runs/$i/"
  printf '{"index": %d, "status": "completed", "exit_code": 0, "reason": "", "values": {"generate.seed": "%d"}}\n' \
    "$i" "$((i + 1))" >"$work/out/runs/$i/sweep-run.json"
done
times=()
for _ in $(seq 1 "$repeats"); do
  sync
  start="$(date +%s.%N)"
  "$ptnsb" collect "$work/out" --plot max_input_norm:generate.seed 2>"$work/collect.txt"
  end="$(date +%s.%N)"
  times+=("$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.3f", b - a }')")
done
grep -q "$n runs: $n completed" "$work/collect.txt" || { cat "$work/collect.txt"; exit 1; }
printf '%s\n' "${times[@]}" | sort -n | awk -v n="$n" -v bytes="$(stat -c %s "$work/one/summary.json")" \
  '{ t[NR] = $1 } END { printf "collect over %d summaries (%d bytes each), with one plot: median %.2f s (of %s)\n", n, bytes, t[int((NR + 1) / 2)], NR }'
