#!/usr/bin/env bash
# Box2D's step timers are ptnsb's (src/plant/box2d_timer.cpp) in the program or module OBJECT:
# with every symbol bound at load (LD_BIND_NOW), glibc's dynamic linker reports (LD_DEBUG=bindings)
# which object each of libbox2d.so's calls to b2Timer's constructor, Reset() and
# GetMilliseconds() binds to; each must bind to OBJECT, never to libbox2d.so's own definition.
# COMMAND is what loads OBJECT (the program itself, or python3 importing the module).
# Usage: box2d_timers.sh OBJECT COMMAND [ARG...]
set -euo pipefail
object="$(readlink -f "$1")"
shift
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
if ! LD_BIND_NOW=1 LD_DEBUG=bindings "$@" >/dev/null 2>"$log"; then
  tail -n 20 "$log" >&2
  fail "'$*' failed"
fi
for symbol in _ZN7b2TimerC1Ev _ZN7b2Timer5ResetEv _ZNK7b2Timer15GetMillisecondsEv; do
  lines="$(grep -E "binding file [^ ]*libbox2d\.so[^ ]* \[[0-9]+\] to .*: normal symbol \`$symbol'" \
    "$log" || true)"
  [ -n "$lines" ] || fail "no binding of libbox2d.so's $symbol reported by '$*' (LD_DEBUG=bindings)"
  while IFS= read -r line; do
    to="${line#* to }"
    to="${to%% \[*}"
    [ "$(readlink -f "$to")" = "$object" ] ||
      fail "libbox2d.so's $symbol binds to $to, not to $object: $line"
  done <<<"$lines"
  echo "libbox2d.so's $symbol binds to $object"
done
