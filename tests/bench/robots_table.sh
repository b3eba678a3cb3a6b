#!/usr/bin/env bash
# The robots table of README.md and docs/robots.md: each robot scene as shipped and with
# `--set robot=point`, and swarm-10k as point, unicycle and diff_drive robots, RUNS runs each
# (default 5; 3 for swarm-10k), interleaved. Prints one line per scene and model: the median cost
# per follower-step of the loop (ns), the verdicts of the first run (the runs are deterministic),
# and the contacts, wheel-limit excesses and clipped steps summed over all runs.
#   tests/bench/robots_table.sh [PTNSB_BINARY] [RUNS]
set -euo pipefail
binary=${1:-./build/release/ptnsb}
runs=${2:-5}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
run() {  # scene model rep extra-options...
  local scene=$1 model=$2 rep=$3
  shift 3
  "$binary" run "$scene" --set robot="$model" "$@" --out "$out/$scene-$model-$rep" \
    --no-trajectory --no-video --no-figures --no-viewer --threads 1 >/dev/null 2>&1
}
for ((rep = 1; rep <= runs; rep++)); do
  for pair in paper-unicycle:unicycle crowd-antipodal-diff-drive:diff_drive \
    robotarium-arena:diff_drive; do
    run "${pair%%:*}" "${pair##*:}" "$rep"
    run "${pair%%:*}" point "$rep"
  done
done
for ((rep = 1; rep <= (runs < 3 ? runs : 3); rep++)); do
  for model in point unicycle diff_drive; do
    run swarm-10k "$model" "$rep" --set duration=2 --set wheel_base=0.1 --set max_wheel_speed=4
  done
done
python3 - "$out" <<'PY'
import collections, json, pathlib, statistics, sys
runs = collections.defaultdict(list)
for summary in sorted(pathlib.Path(sys.argv[1]).glob("*/summary.json")):
    scene, model, _ = summary.parent.name.rsplit("-", 2)
    runs[(scene, model)].append(json.loads(summary.read_text()))
for (scene, model), summaries in runs.items():
    cost = statistics.median(s["wall_seconds"] / (s["steps"] * s["followers"]) * 1e9
                             for s in summaries)
    s = summaries[0]  # the runs are deterministic: the verdicts of one, the sums of all
    total = lambda key: sum(r[key] for r in summaries)
    print(f"{scene} {model}: {cost:.0f} ns per follower-step (median of {len(summaries)}), "
          f"time to formation {s['time_to_formation']}, away {s['followers_away_final']}, "
          f"max wheel speed used {max(r['max_wheel_speed_used'] for r in summaries):.4g} m/s, "
          f"max turn rate {s['max_angular_speed']:.3g} rad/s, "
          f"deadlock events {s['deadlock_events']}, infeasible samples "
          f"{s['safety_infeasible_samples']}; over all runs: contacts {total('contacts')} / "
          f"{total('obstacle_contacts')}, wheel limit exceeded {total('wheel_limit_exceeded_samples')}, "
          f"clipped steps {total('clipped_steps')} moves / {total('clipped_turn_steps')} turns")
PY
