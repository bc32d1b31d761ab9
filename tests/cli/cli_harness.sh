# The pieces the CLI tests share: a temporary directory, the counters, and
#   run EXPECTED_EXIT CMD...   the command, its stdout/stderr kept in $tmp/out, $tmp/err
#   check NAME FUNCTION        counts the function's outcome
#   out_has TEXT, err_has TEXT
# Sourced by the scripts here; it sets tmp (removed at exit), passed and failed.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

run() {
  local want=$1
  shift
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "  exit $got, expected $want: $*"
    sed 's/^/    /' "$tmp/err" | head -5
    return 1
  fi
}
check() {
  local name=$1
  shift
  if "$@"; then
    passed=$((passed + 1))
  else
    echo "FAIL: $name"
    failed=$((failed + 1))
  fi
}
out_has() { grep -qF -- "$1" "$tmp/out" || { echo "  stdout lacks: $1"; return 1; }; }
err_has() { grep -qF -- "$1" "$tmp/err" || { echo "  stderr lacks: $1"; cat "$tmp/err"; return 1; }; }
