# The serial engine against the batch engine (docs/sweeps.md, "The batch engine"): one sweep of
# N seeds of scenes/paper-random-starts.yaml (the paper's scene, 6 s at dt = 1e-3, no trajectory),
# run into a fresh directory by each mode in turn, ROUNDS times, so that the load of a shared
# machine falls on every mode alike:
#
#   serial    ptnsb sweep --engine serial (one forked `ptnsb run` per run)
#   batch-1   ptnsb sweep --engine batch --jobs 1 (every run a world of a batch, one thread)
#   batch-2   ptnsb sweep --engine batch --jobs 2
#   parallel  ptnsb sweep --engine parallel --jobs 2 (20 runs per GNU parallel job)
#
# Prints, per mode, the median over the rounds of the wall time and of the CPU time (user + sys,
# children included) per run, and each median ratio to the serial engine's time of the same round.
# Leaves everything in OUT. Usage: sweep_engines.sh PTNSB OUT [N] [ROUNDS]
set -euo pipefail
ptnsb="$(realpath "$1")"
out="$2"
n="${3:-200}"
rounds="${4:-5}"
root="$(cd "$(dirname "$0")/../.." && pwd)"
rm -rf "$out"
mkdir -p "$out"
out="$(realpath "$out")"
cat >"$out/sweep.yaml" <<EOF
name: engines
scene: $root/scenes/paper-random-starts.yaml
repeat: $n
seed: generate.seed
EOF
modes=(serial batch-1 batch-2 parallel)
arguments() { # mode
  case "$1" in
    serial) echo "--engine serial" ;;
    batch-1) echo "--engine batch --jobs 1" ;;
    batch-2) echo "--engine batch --jobs 2" ;;
    parallel) echo "--engine parallel --jobs 2" ;;
  esac
}
for r in $(seq 1 "$rounds"); do
  for mode in "${modes[@]}"; do
    # shellcheck disable=SC2046
    /usr/bin/time -f "$r %e %U %S" -a -o "$out/$mode.times" \
      "$ptnsb" sweep "$out/sweep.yaml" --out "$out/$mode/$r" $(arguments "$mode") \
      >/dev/null 2>"$out/$mode-$r.log"
    grep -q "all $n runs done" "$out/$mode-$r.log" || {
      echo "sweep_engines: $mode, round $r did not finish: $(tail -3 "$out/$mode-$r.log")" >&2
      exit 1
    }
  done
done
python3 - "$out" "$n" "${modes[@]}" <<'EOF'
import statistics, sys
out, n, modes = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
times = {}
for mode in modes:
    rows = [line.split() for line in open("%s/%s.times" % (out, mode))]
    times[mode] = {int(r): (float(w), float(u) + float(s)) for r, w, u, s in rows}
rounds = sorted(times[modes[0]])
print("%d runs per sweep, %d rounds; medians over the rounds" % (n, len(rounds)))
print("%-9s %14s %14s %22s" % ("mode", "wall/run (ms)", "CPU/run (ms)", "vs serial, wall / CPU"))
for mode in modes:
    wall = statistics.median(times[mode][r][0] for r in rounds)
    cpu = statistics.median(times[mode][r][1] for r in rounds)
    ratio_wall = statistics.median(times[mode][r][0] / times["serial"][r][0] for r in rounds)
    ratio_cpu = statistics.median(times[mode][r][1] / times["serial"][r][1] for r in rounds)
    print("%-9s %14.2f %14.2f %15.2f / %.2f" % (mode, 1000 * wall / n, 1000 * cpu / n, ratio_wall,
                                                 ratio_cpu))
EOF
