# Per-run overhead of the sweep tooling against a bare shell loop of the same `ptnsb run` calls,
# side by side on one machine (docs/sweeps.md, "Overhead"): N runs of
# scenes/paper-random-starts.yaml (the paper's scene, 6 s at dt = 1e-3, one seed per run), one at
# a time in every mode:
#
#   bare      for seed: ptnsb run SCENE --set generate.seed=seed --out ... (no sweep)
#   serial    ptnsb sweep --engine serial
#   parallel  ptnsb sweep --engine parallel --jobs 1 (its default --chunk: 20 runs per GNU
#             parallel job here; set CHUNK=K for --chunk K)
#   exec      the same with PTNSB_SWEEP_EXEC=1: every run exec's ptnsb, as a bare loop does,
#             instead of running in a forked child of the task (docs/sweeps.md, "Overhead")
#
# The modes alternate in ROUNDS rounds of N/ROUNDS runs each (the same seeds in every mode), so
# that the load of a shared machine falls on all of them alike. Prints, per mode, the wall time
# and the CPU time (user + sys of every process, the children included) per run, and their
# overheads against the bare loop. Leaves everything in OUT.
# Usage: sweep_overhead.sh PTNSB OUT [N] [ROUNDS] [EXTRA_SET]   e.g. EXTRA_SET=time.duration=1
set -euo pipefail
ptnsb="$(realpath "$1")"
out="$2"
n="${3:-1000}"
rounds="${4:-5}"
extra="${5:-}"
root="$(cd "$(dirname "$0")/../.." && pwd)"
rm -rf "$out"
mkdir -p "$out"
out="$(realpath "$out")"
scene="$root/scenes/paper-random-starts.yaml"
per=$((n / rounds))
set_args=()
if [ -n "$extra" ]; then set_args=(--set "$extra"); fi
chunk_args=()
if [ -n "${CHUNK:-}" ]; then chunk_args=(--chunk "$CHUNK"); fi
TIMEFORMAT='%R %U %S'

bare() {  # round first_seed
  mkdir -p "$out/bare/$1"
  for seed in $(seq "$2" $(($2 + per - 1))); do
    "$ptnsb" run "$scene" "${set_args[@]}" --set "generate.seed=$seed" --out "$out/bare/$1/$seed" \
      --no-video --no-figures --no-trajectory 2>/dev/null
  done
}
sweep_file() {  # round first_seed
  {
    echo "name: overhead-$1"
    echo "scene: $scene"
    if [ -n "$extra" ]; then echo "set: {${extra%%=*}: ${extra#*=}}"; fi
    echo "repeat: $per"
    echo "seed: generate.seed"
    echo "first_seed: $2"
  } >"$out/sweep-$1.yaml"
}
for r in $(seq 1 "$rounds"); do
  first=$(((r - 1) * per + 1))
  sweep_file "$r" "$first"
  { time bare "$r" "$first"; } 2>>"$out/bare.times"
  { time "$ptnsb" sweep "$out/sweep-$r.yaml" --out "$out/serial/$r" --engine serial >/dev/null 2>"$out/serial-$r.log"; } 2>>"$out/serial.times"
  { time "$ptnsb" sweep "$out/sweep-$r.yaml" --out "$out/parallel/$r" --engine parallel --jobs 1 "${chunk_args[@]}" >/dev/null 2>"$out/parallel-$r.log"; } 2>>"$out/parallel.times"
  { time PTNSB_SWEEP_EXEC=1 "$ptnsb" sweep "$out/sweep-$r.yaml" --out "$out/exec/$r" --engine parallel --jobs 1 "${chunk_args[@]}" >/dev/null 2>"$out/exec-$r.log"; } 2>>"$out/exec.times"
done
for mode in bare serial parallel exec; do
  awk -v m="$mode" '{ w += $1; c += $2 + $3 } END { print m, w, c }' "$out/$mode.times"
done | awk -v n="$((per * rounds))" -v rounds="$rounds" '
  { mode[NR] = $1; wall[NR] = $2; cpu[NR] = $3 }
  END {
    printf "%d runs per mode, one at a time, in %d alternating rounds\n", n, rounds
    printf "%-9s %9s %13s %9s %13s %12s\n", "mode", "wall (s)", "wall/run (ms)", "CPU (s)", "CPU/run (ms)", "overhead"
    for (k = 1; k <= NR; ++k) {
      over = k == 1 ? "-" : sprintf("wall %+.1f%%, CPU %+.1f%%", 100 * (wall[k] / wall[1] - 1), 100 * (cpu[k] / cpu[1] - 1))
      printf "%-9s %9.1f %13.1f %9.1f %13.1f   %s\n", mode[k], wall[k], 1000 * wall[k] / n, cpu[k], 1000 * cpu[k] / n, over
    }
  }'
