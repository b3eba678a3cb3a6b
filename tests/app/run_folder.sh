#!/usr/bin/env bash
# The run folder as a scene file from someone else cannot bend it (docs/security.md): the default
# output directory is the scene's name reduced to one safe path component under runs/, and one
# run at a time writes into an --out (a second is refused, naming the first). Waits only on
# events: the first run's banner, read from a FIFO, says that it holds its folder.
# Usage: run_folder.sh PTNSB
set -euo pipefail
ptnsb="$1"
work="$(mktemp -d)"
first=""
cleanup() {
  if [ -n "$first" ]; then kill -KILL "$first" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
cd "$work"
mkdir inside && cd inside

# A name that climbs out of runs/, an absolute one, and one with a newline and shell text: each
# lands in one directory directly under runs/, and nothing is written elsewhere.
scene() {
  cat >"$work/$1.yaml" <<YAML
name: $2
time: {dt: 1.0e-3, duration: 0.05}
leader: {start: [0, 0], input: ["0", "0"]}
followers: [{name: "1", start: [0.5, 0.3], offset: [1, 0]}]
graph: {type: chain}
YAML
}
scene climb '"../../escaped"'
scene absolute "\"$work/absolute\""
scene newline '"x\nsystem \"touch PWNED\"\n#$(touch PWNED2)"'
scene dots '".."'
for s in climb absolute newline dots; do
  "$ptnsb" run "$work/$s.yaml" --no-video --no-figures -q || fail "$s: ptnsb run exit $?"
done
[ ! -e "$work/escaped" ] && [ ! -e "$work/../escaped" ] || fail "a run escaped runs/ (../../escaped)"
[ ! -e "$work/absolute" ] || fail "a run wrote to the absolute path its name gave"
[ ! -e PWNED ] && [ ! -e PWNED2 ] && [ ! -e "$work/PWNED" ] || fail "a scene name ran a command"
[ "$(ls -A "$work/inside")" = "runs" ] || fail "written beside runs/: $(ls -A "$work/inside")"
listing="$(ls -A runs | tr '\n' ' ')"
[ "$(ls -A runs | wc -l)" -eq 4 ] || fail "runs/ holds not 4 folders: $listing"
for d in runs/*; do
  [ -f "$d/summary.json" ] || fail "$d has no summary.json: $listing"
done
if ls -A runs | grep '^\.' >/dev/null; then fail "a hidden folder in runs/: $listing"; fi
[ -d runs/__ ] || fail "name '..' did not become runs/__: $listing"
[ -d runs/_._.._escaped ] || fail "name '../../escaped' did not become runs/_._.._escaped: $listing"

# One run per output directory: while the first holds G, a second into G exits 2 naming it.
mkfifo "$work/first.err"
"$ptnsb" run paper-corrected --out G --force --no-video --no-figures --no-trajectory \
  --set time.duration=1e5 2>"$work/first.err" &
first=$!
exec 3<"$work/first.err"
banner=""
while IFS= read -r line <&3; do
  case "$line" in "ptnsb: running "*) banner="$line"; break ;; esac
done
[ -n "$banner" ] || fail "the first run ended before its banner"
cat <&3 >/dev/null &  # keep draining its stderr
status=0
"$ptnsb" run paper-corrected --out G --force --no-video --no-figures -q 2>"$work/second.err" ||
  status=$?
[ "$status" -eq 2 ] || fail "a second run into G exit $status (expected 2): $(cat "$work/second.err")"
grep -q "another run is running in G (process $first: .*ptnsb run paper-corrected --out G" \
  "$work/second.err" || fail "the refusal does not name the holder: $(cat "$work/second.err")"
kill -INT "$first"
status=0
wait "$first" || status=$?
first=""
[ "$status" -eq 130 ] || fail "the first run, interrupted, exit $status (expected 130)"
grep -q '"status": "interrupted"' G/summary.json || fail "G/summary.json: $(head -c 300 G/summary.json)"
# Free again: the next run takes G.
"$ptnsb" run paper-corrected --out G --force --no-video --no-figures -q ||
  fail "G was not free after the first run ended"
echo "run_folder: 2 passed, 0 failed"
