#!/usr/bin/env bash
# Builds the RSI parser fuzzer in build-fuzz/ (clang, libFuzzer + ASan + UBSan) and runs it for
# SECONDS on a copy of the seed corpus, so the corpus in git stays small. Exits non-zero when the
# fuzzer finds a crash or a broken invariant; the input is kept in build-fuzz/fuzz-artifacts/.
# CI runs it for 20 s (scripts/test.sh); a real search is an hour: run_fuzz.sh 3600.
# Usage: drivers/rsi/fuzz/run_fuzz.sh SECONDS
set -euo pipefail
seconds=${1:?usage: run_fuzz.sh SECONDS}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
build=$root/build-fuzz

CC=clang CXX=clang++ bash "$root/scripts/build.sh" "$build" -DMPOS_FUZZ=ON -DMPOS_BUILD_TESTS=OFF \
  -DMPOS_BUILD_BENCHMARKS=OFF --target fuzz_rsi_parser

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp -r "$here/corpus" "$work/corpus"
mkdir -p "$build/fuzz-artifacts"
echo "fuzz_rsi_parser: ${seconds} s on a copy of $(ls "$here/corpus" | wc -l) seeds"
"$build/bin/fuzz_rsi_parser" -max_total_time="$seconds" -max_len=4096 -dict="$here/rsi.dict" \
  -print_final_stats=1 -artifact_prefix="$build/fuzz-artifacts/" "$work/corpus" || {
  echo "fuzz_rsi_parser failed; reproduce with: $build/bin/fuzz_rsi_parser $build/fuzz-artifacts/<file>"
  exit 1
}
