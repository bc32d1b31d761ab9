#!/usr/bin/env bash
# Style and static analysis over the tree: clang-format (no diff allowed) and clang-tidy with
# .clang-tidy's checks on every production translation unit, once each; a unit whose inputs have
# not changed since a clean check is not checked again (scripts/tidy_cached.py). Needs a built
# tree for the compile database and Ninja's header lists. Usage: scripts/lint.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}

mapfile -t sources < <(git ls-files --cached --others --exclude-standard -- '*.cpp' '*.hpp')
echo "lint: clang-format on ${#sources[@]} files"
clang-format --dry-run --Werror "${sources[@]}"

# Benchmarks are not in this tree: scripts/bench.sh builds and checks them.
mapfile -t units < <(printf '%s\n' "${sources[@]}" | grep -E '^(hal|rt|drivers|training|telemetry|apps)/' |
  grep -vE '/(tests|bench)/' | grep '\.cpp$')
python3 scripts/tidy_cached.py "$build" "${units[@]}"
echo "lint: clean"
