#!/usr/bin/env bash
# Configures and builds one tree with Ninja, through ccache when it is installed.
# Usage: scripts/build.sh <build-dir> [cmake options...] [--target t1 t2 ...]
#
# The compiler cache lives outside the tree (ccache's default, ~/.cache/ccache, or $CCACHE_DIR),
# and hashes paths relative to the checkout, so a clean clone anywhere on the same machine
# reuses what an earlier clone compiled.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$1
shift
options=()
targets=()
while [ $# -gt 0 ]; do
  if [ "$1" = "--target" ]; then
    shift
    targets=("$@")
    break
  fi
  options+=("$1")
  shift
done
generator=()
[ -f "$dir/CMakeCache.txt" ] || generator=(-G Ninja)
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1 CCACHE_COMPILERCHECK=content
  options+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
mkdir -p "$dir"
cmake -S . -B "$dir" "${generator[@]}" "${options[@]}" >"$dir/configure.log" 2>&1 ||
  { cat "$dir/configure.log"; exit 1; }
if [ ${#targets[@]} -gt 0 ]; then
  cmake --build "$dir" -j "$(nproc)" --target "${targets[@]}"
else
  cmake --build "$dir" -j "$(nproc)"
fi
