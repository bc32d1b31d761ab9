#!/usr/bin/env bash
# mposd reading a trace without its end line ('# end: N rows': a copy cut short, or an older
# file) says so in its log, for the model's trace and for a replayed one, and still starts.
# Usage: test_trace_warnings.sh <bin dir> <source dir>
set -euo pipefail
bin=$1
src=$2
# The robot's port and the DDS domain, free at run time (tests/support/test_lease.sh).
source "$src/tests/support/test_lease.sh"
lease_ports 1
lease_domain
port=$LEASED_PORT
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
# The first 1856 of the 2750 rows, as a copy cut at a row boundary leaves them.
awk 'h && !/^#/ {if (++k > 1856) exit} {print} /^t,/ {h=1}' \
  "$src/training/examples/xyz.trace.csv" >"$tmp/cut.trace.csv"
"$bin/mpos" solve --trace "$tmp/cut.trace.csv" --out "$tmp/model.json" >/dev/null 2>&1
cat >"$tmp/mposd.yaml" <<YAML
robot: {listen_address: 127.0.0.1, listen_port: $port, cycle_ms: 4}
signals:
  - {name: s1, source: replay}
  - {name: s2, source: replay}
  - {name: s3, source: replay}
  - {name: s4, source: replay}
replay: {trace: $tmp/cut.trace.csv}
model: $tmp/model.json
limits: {max_offset_mm: 50}
telemetry: {domain_id: $LEASED_DOMAIN}
control: {socket: $tmp/mposd.sock}
YAML
"$bin/mposd" --config "$tmp/mposd.yaml" 2>"$tmp/mposd.log" &
daemon=$!
for _ in $(seq 50); do [ -S "$tmp/mposd.sock" ] && break; sleep 0.1; done
kill -TERM "$daemon"
rc=0
wait "$daemon" || rc=$?
fail() { echo "FAIL: $1"; sed 's/^/  /' "$tmp/mposd.log"; exit 1; }
[ "$rc" -eq 0 ] || fail "mposd exited $rc"
want="no end line ('# end: N rows'): the file may be cut short (1856 data rows read"
grep -qF "mposd: warning: the model's trace: $tmp/cut.trace.csv: $want" "$tmp/mposd.log" ||
  fail "no warning about the model's trace"
grep -qF "mposd: warning: replay trace: $tmp/cut.trace.csv: $want" "$tmp/mposd.log" ||
  fail "no warning about the replayed trace"
echo "trace warnings: mposd named the cut trace as the model's and as the replayed one"
