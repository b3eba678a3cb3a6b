#!/usr/bin/env bash
# The README's two commands and the pip install, timed as a new user meets them: from a fresh
# clone of this checkout's HEAD, with an empty ccache (its own, in the scratch directory), the
# Debian packages already installed (.ci/setup's part is timed apart, and is 0 s once they are).
#   tests/bench/build_bench.sh [SCRATCH]     (default: a new directory under /tmp)
# Prints one line per step: wall seconds and CPU seconds (user + sys of the step's processes).
# Steps, in the order a user takes them:
#   app       cmake --preset release && cmake --build --preset app   (the README's first command,
#             less its run)
#   run       ./build/release/ptnsb run --out runs/paper-corrected --force   (its run)
#   tests     cmake --build --preset release   (what the test command builds on top)
#   ctest     ctest --preset release
#   pip       python3 -m venv --system-site-packages V && V/bin/pip install --no-index CLONE, in a
#             second fresh clone, without ccache (a user's first pip install)
#   full      a full build of the release preset from nothing, without ccache (the compile cost
#             every CI preset pays)
set -euo pipefail
source_dir="$(cd "$(dirname "$0")/../.." && pwd)"
scratch="${1:-$(mktemp -d /tmp/ptnsb-build-bench.XXXXXX)}"
mkdir -p "$scratch"
export CCACHE_DIR="$scratch/ccache"
rm -rf "$scratch/clone" "$scratch/pip-clone" "$scratch/full-clone" "$CCACHE_DIR"

# step NAME COMMAND...: runs COMMAND, prints NAME, wall and CPU seconds; fails with its log.
step() {
  local name=$1
  shift
  local log="$scratch/$name.log"
  if ! /usr/bin/time -f "%e %U %S" -o "$scratch/$name.time" "$@" >"$log" 2>&1; then
    echo "build_bench: step '$name' failed; its log, $log, ends:" >&2
    tail -20 "$log" >&2
    exit 1
  fi
  read -r wall user sys <"$scratch/$name.time"
  printf '%-6s wall %7.1f s   cpu %7.1f s\n' "$name" "$wall" "$(echo "$user + $sys" | bc)"
}

echo "build_bench: $(git -C "$source_dir" log -1 --format='%h %s' | cut -c1-70); $(nproc) cores;" \
  "load $(cut -d' ' -f1-3 /proc/loadavg)"
step setup bash "$source_dir/.ci/setup" tests
git clone --quiet --no-hardlinks "$source_dir" "$scratch/clone"
cd "$scratch/clone"
step app sh -c 'cmake --preset release && cmake --build --preset app'
step run ./build/release/ptnsb run --out runs/paper-corrected --force
step tests cmake --build --preset release
step ctest ctest --preset release
git clone --quiet --no-hardlinks "$source_dir" "$scratch/pip-clone"
python3_debian=/usr/bin/python3
step pip sh -c "$python3_debian -m venv --system-site-packages '$scratch/venv' && \
  PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_CACHE_DIR=1 '$scratch/venv/bin/pip' install --no-index \
  '$scratch/pip-clone'"
git clone --quiet --no-hardlinks "$source_dir" "$scratch/full-clone"
cd "$scratch/full-clone"
step full sh -c 'cmake --preset release -DPTNSB_CCACHE=OFF && cmake --build --preset release'
echo "build_bench: logs in $scratch"
