#!/usr/bin/env bash
# `ptnsb collect --plot` draws series that can be told apart: a sweep whose two series (R = 0.3
# and R = 0.5) have equal values (final_time) gets one colour, open marker and dash pattern each,
# the key shows each series' line with its marker, and the axes say their units
# ("final_time (s)", from summary.json's units table; gamma's from the parameter table).
# Usage: plot_sweep.sh PTNSB
source "$(dirname "$0")/sweep_test_support.sh"
command -v gnuplot >/dev/null || fail "gnuplot is not installed (bash .ci/setup installs it)"

cat >"$work/plot.yaml" <<EOF2
name: plot
scene: paper-corrected
set: {time.duration: 0.2}
axes:
  gamma: [5, 6]
  R: [0.3, 0.5]
EOF2
"$ptnsb" sweep "$work/plot.yaml" --out "$work/out" >"$work/sweep.txt" 2>&1 ||
  fail "sweep: $(cat "$work/sweep.txt")"
"$ptnsb" collect "$work/out" --plot final_time:gamma,R 2>"$work/collect.txt" ||
  fail "collect: $(cat "$work/collect.txt")"
gp="$work/out/plots/final_time_vs_gamma_by_R.gp"
dat="$work/out/plots/final_time_vs_gamma_by_R.dat"
[ -s "${gp%.gp}.png" ] && [ -s "${gp%.gp}.svg" ] || fail "no images: $(cat "$work/collect.txt")"
# The case this is about: the two series' means are the same numbers.
python3 - "$dat" <<'EOF2' || fail "the two series of $dat are not equal: $(cat "$dat")"
import sys
blocks = [b for b in open(sys.argv[1]).read().split("\n\n\n") if b.strip()]
means = [[l for l in b.splitlines() if l and not l.startswith("#")] for b in blocks[1::2]]
sys.exit(0 if len(means) == 2 and means[0] == means[1] else 1)
EOF2
problems=""
grep -q "^set ylabel 'final_time (s)'$" "$gp" || problems+=" ylabel: $(grep ylabel "$gp");"
grep -q "^set xlabel 'gamma (m/s)'$" "$gp" || problems+=" xlabel: $(grep xlabel "$gp");"
python3 - "$gp" <<'EOF2' || problems+=" the series of $gp cannot be told apart (above);"
import re, sys
plot = [l for l in open(sys.argv[1]) if l.startswith("plot ")][0]
clauses = [c.strip() for c in re.split(r", (?=')", plot[len("plot "):])]
titled = [c for c in clauses if " title " in c]
ok = True
def style(c, key):
    m = re.search(r"\b" + key + r" (\d+)", c)
    return m.group(1) if m else None
if len(titled) != 2:
    print(f"expected 2 series in the key, got {titled}"); ok = False
for c in titled:
    if "with linespoints" not in c:
        print(f"the key shows no line and marker: {c}"); ok = False
for key in ("lc", "pt", "dt"):
    values = [style(c, key) for c in titled]
    if None in values or len(set(values)) != len(values):
        print(f"series share {key}: {values} in {titled}"); ok = False
sys.exit(0 if ok else 1)
EOF2
[ -z "$problems" ] || fail "$problems"
echo "plot_sweep: two equal series drawn apart, axes with units"
