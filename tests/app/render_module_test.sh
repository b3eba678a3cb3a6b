#!/usr/bin/env bash
# The render module (render/render_module.hpp) is loaded only to draw a frame.
#
# render_module_test.sh not-loaded PTNSB MODULE [PYTHON_EXTENSION]
#   Neither the program nor the Python extension links OSMesa or LLVM (ldd), and `--version`,
#   `check`, `scene`, a headless run (with its viewer.html), a sweep, `collect` and `render
#   --viewer` never load them nor the module
#   (LD_DEBUG=libs lists every object the dynamic loader opens, also by dlopen). The control: a
#   run with --frames does load the module and OSMesa, seen the same way, and ldd of the module
#   shows OSMesa, so both greps can see what they look for.
#
# render_module_test.sh errors PTNSB MODULE FROM_BINDIR FAKE_ABI FAKE_BUILD FAKE_NO_ENTRY
#   A copy of the program in a temporary bin/ with no module: a run asking for frames exits 2
#   naming both paths searched (bin/ and bin/FROM_BINDIR, the install layout) and writes nothing,
#   while --version, check, scene and a headless run succeed. Then a module that is not a shared
#   object (dlerror quoted), one without the entry point, one of another interface version and one
#   of another build are each refused with exit 2; the real module copied to bin/FROM_BINDIR
#   draws the frames.
set -euo pipefail
mode="$1"
ptnsb="$2"
module="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
headless=(run paper-corrected --no-video --no-figures --no-trajectory -q --force)
frames=(run paper-corrected --frames --no-video --no-figures --no-trajectory --duration 0.1 -q
  --force)
# LD_DEBUG=libs names a library by path as it is searched ("trying file=...") and initialised
# ("calling init: ..."); a dlopen by path shows only the second.
loaded='(file=|calling init: )[^ ]*'
renderer="$loaded(osmesa|llvm|ptnsb_render\.so)"

if [ "$mode" = not-loaded ]; then
  python_extension="${4:-}"
  for object in "$ptnsb" $python_extension; do
    if ldd "$object" | grep -i -E 'osmesa|llvm'; then fail "$object links OSMesa or LLVM"; fi
  done
  # grep reads all of ldd's output: with -q it could exit first, and pipefail would then see
  # ldd die of SIGPIPE.
  ldd "$module" | grep -i osmesa >/dev/null || fail "control: ldd shows no OSMesa in $module"

  scenes="$(cd "$(dirname "$0")/../../scenes" && pwd)"
  cat >"$work/sweep.yaml" <<YAML
name: two
scene: $scenes/paper-corrected.yaml
set: {time.duration: 0.2}
axes:
  gamma: [6, 7]
YAML
  commands=("--version" "check paper-corrected" "scene paper-corrected" "scene --list"
    "${headless[*]} --out $work/headless" "sweep $work/sweep.yaml --out $work/sweep"
    "collect $work/sweep"
    "run paper-corrected --no-video --no-figures -q --duration 0.2 --out $work/viewer"
    "render $work/viewer --viewer")
  for command in "${commands[@]}"; do
    # shellcheck disable=SC2086  # the command's words
    LD_DEBUG=libs "$ptnsb" $command >"$work/out.txt" 2>"$work/libs.txt" ||
      fail "ptnsb $command failed: $(grep -v '^ *[0-9]*:' "$work/libs.txt")"
    grep -q -E "${loaded}libstdc\+\+" "$work/libs.txt" || fail "control: LD_DEBUG=libs printed no libraries"
    if grep -i -E "$renderer" "$work/libs.txt"; then fail "ptnsb $command loaded the renderer"; fi
  done
  LD_DEBUG=libs "$ptnsb" "${frames[@]}" --out "$work/frames" 2>"$work/libs.txt" ||
    fail "control: the frames run failed: $(grep -v '^ *[0-9]*:' "$work/libs.txt")"
  grep -q -E "${loaded}ptnsb_render\.so" "$work/libs.txt" || fail "control: no module in a frames run"
  grep -q -i -E "${loaded}osmesa" "$work/libs.txt" || fail "control: no OSMesa in a frames run"
  echo "ok: nothing but a run with frames loads the render module or OSMesa"
  exit 0
fi

[ "$mode" = errors ] || fail "unknown mode '$mode'"
from_bindir="$4"
fake_abi="$5"
fake_build="$6"
fake_no_entry="$7"
mkdir -p "$work/bin"
cp "$ptnsb" "$work/bin/ptnsb"
program="$work/bin/ptnsb"
beside="$work/bin/ptnsb_render.so"
installed="$(realpath -m "$work/bin/$from_bindir")/ptnsb_render.so"

# expect_refusal WHAT PATTERN...: a frames run exits 2, writes nothing, and stderr matches each
# PATTERN (grep -E).
expect_refusal() {
  local what="$1" status=0
  shift
  rm -rf "$work/out"
  "$program" "${frames[@]}" --out "$work/out" 2>"$work/err.txt" || status=$?
  [ "$status" -eq 2 ] || fail "$what: exit $status, expected 2: $(cat "$work/err.txt")"
  [ ! -e "$work/out" ] || fail "$what: the refused run wrote $work/out"
  for pattern in "$@"; do
    grep -q -E -- "$pattern" "$work/err.txt" || fail "$what: stderr lacks '$pattern': $(cat "$work/err.txt")"
  done
  echo "ok: $what: $(cat "$work/err.txt")"
}

expect_refusal "no module" "cannot find the render module ptnsb_render.so" \
  "$beside: not found" "$installed: not found" "nothing was run"
"$program" --version >/dev/null || fail "--version without the module"
"$program" check paper-corrected >/dev/null || fail "check without the module"
"$program" scene paper-corrected >/dev/null || fail "scene without the module"
"$program" "${headless[@]}" --out "$work/headless" || fail "a headless run without the module"
[ -s "$work/headless/summary.json" ] || fail "the headless run wrote no summary.json"

echo "not a shared object" >"$beside"
expect_refusal "a module that is no shared object" \
  "the render module $beside cannot be loaded: .*$beside.*(invalid ELF header|file too short)"
cp "$fake_no_entry" "$beside"
expect_refusal "a module without the entry point" \
  "$beside is not a ptnsb render module: .*ptnsb_render_module_v1"
cp "$fake_abi" "$beside"
expect_refusal "a module of another interface version" \
  "$beside has interface version 999, this program needs version 1"
cp "$fake_build" "$beside"
expect_refusal "a module of another build" \
  "$beside is of another build: it is 'ptnsb 0.0.0 \\(fake\\)', this program 'ptnsb [0-9.]+ "

rm "$beside"
mkdir -p "$(dirname "$installed")"
cp "$module" "$installed"
"$program" "${frames[@]}" --out "$work/frames" || fail "frames with the module in $installed"
[ -s "$work/frames/frames/frame_000000.png" ] || fail "no frame written with the installed module"
echo "ok: the module in the install layout ($installed) draws the frames"
