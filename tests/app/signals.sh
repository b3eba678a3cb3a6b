#!/usr/bin/env bash
# Signals lose nothing (README, "exit status"; docs/security.md): a video run in its own process
# group is sent SIGINT twice in a row by group, as a terminal's Ctrl-C pressed twice does. The run
# exits 130 with a valid summary.json ("interrupted"), a video ffprobe reads, and no .tmp file.
# The signals wait on an event: the run's banner, read from a FIFO, comes after the encoder has
# started.
# Usage: signals.sh PTNSB
set -euo pipefail
ptnsb="$1"
work="$(mktemp -d)"
group=""
cleanup() {
  if [ -n "$group" ]; then kill -KILL -- "-$group" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null ||
  fail "ffmpeg and ffprobe are needed (bash .ci/setup installs them)"

mkfifo "$work/err"
# setsid: the run leads a process group of its own, as a shell's foreground job does.
setsid "$ptnsb" run paper-corrected --out "$work/out" --video --no-figures --no-trajectory \
  --fps 2 --width 160 --height 96 --set time.duration=20000 2>"$work/err" &
group=$!
exec 3<"$work/err"
while IFS= read -r line <&3; do
  echo "$line" >>"$work/stderr.txt"
  case "$line" in "ptnsb: running "*) break ;; esac
done
cat <&3 >>"$work/stderr.txt" &
kill -INT -- "-$group"
kill -INT -- "-$group"
status=0
wait "$group" || status=$?
group=""
wait  # the reader of the FIFO
[ "$status" -eq 130 ] || fail "exit $status (expected 130): $(cat "$work/stderr.txt")"
python3 -c 'import json, sys
s = json.load(open(sys.argv[1]))
sys.exit(0 if s["status"] == "interrupted" else 1)' "$work/out/summary.json" ||
  fail "summary.json: $(head -c 400 "$work/out/summary.json")"
[ -s "$work/out/video.mp4" ] || fail "no video.mp4: $(ls -A "$work/out"); $(cat "$work/stderr.txt")"
frames="$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
  -of csv=p=0 "$work/out/video.mp4")" || fail "ffprobe cannot read video.mp4"
[ "$frames" -ge 1 ] || fail "video.mp4 has $frames frames"
leftovers="$(find "$work/out" -name '*.tmp')"
[ -z "$leftovers" ] || fail "left behind: $leftovers"
echo "signals: 4 passed, 0 failed"
