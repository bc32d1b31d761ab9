#!/usr/bin/env bash
# mpos and mposd print "<name> <version>" for --version, the version the build took from git
# (version.txt beside the generated header); and mpos --help lists every exit code
# apps/mpos/exit_codes.hpp defines.
# Usage: test_version_and_help.sh <mpos> <mposd> <exit_codes.hpp> <version.txt>
set -euo pipefail
mpos=$1
mposd=$2
codes=$3
version=$(cat "$4")
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
[[ $version =~ ^[0-9A-Za-z][0-9A-Za-z.+_-]*$ ]] || fail "configured version '$version' is not one word"
for bin in "$mpos" "$mposd"; do
  name=$(basename "$bin")
  out=$("$bin" --version) || fail "$name --version exited with $?"
  [ "$out" = "$name $version" ] || fail "$name --version printed '$out', not '$name $version'"
done
help=$("$mpos" --help) || fail "mpos --help exited with $?"
found=0
while read -r name code; do
  grep -Eq "^  $code  [a-z]" <<<"$help" || fail "exit code $code ($name) is not in mpos --help"
  found=$((found + 1))
done < <(sed -nE 's/.*constexpr int (kExit[A-Za-z]+) = ([0-9]+);.*/\1 \2/p' "$codes")
[ "$found" -gt 0 ] || fail "no exit codes found in $codes"
echo "ok: --version of both, $found exit codes in mpos --help"
