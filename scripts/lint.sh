#!/usr/bin/env bash
# Style and static analysis over the tree: clang-format (no diff allowed) and clang-tidy with
# .clang-tidy's checks on the production sources. Needs a configured build tree for the
# compile database. Usage: scripts/lint.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}

mapfile -t sources < <(git ls-files --cached --others --exclude-standard -- '*.cpp' '*.hpp')
echo "lint: clang-format on ${#sources[@]} files"
clang-format --dry-run --Werror "${sources[@]}"

mapfile -t units < <(printf '%s\n' "${sources[@]}" | grep -E '^(hal|text|rt|drivers|training|telemetry|apps)/' |
  grep -v '/tests/' | grep '\.cpp$')
echo "lint: clang-tidy on ${#units[@]} translation units"
run-clang-tidy -quiet -p "$build" -j "$(nproc)" "${units[@]/#/$PWD/}" >"$build/clang-tidy.log" 2>&1 || {
  grep -E 'error:|warning:' -A3 "$build/clang-tidy.log" | head -100
  echo "lint: clang-tidy found problems (full log: $build/clang-tidy.log)"
  exit 1
}
echo "lint: clean"
