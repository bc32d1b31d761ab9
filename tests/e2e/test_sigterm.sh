#!/usr/bin/env bash
# SIGTERM while tracking: mposd keeps answering with zero corrections (relative mode) while the
# robot is still sending, up to its shutdown grace, then exits 0 and removes its control socket.
# Usage: test_sigterm.sh <bin dir> <source dir>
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
"$bin/mpos" solve --trace "$src/training/examples/xyz.trace.csv" --out "$tmp/model.json" >/dev/null
cat >"$tmp/mposd.yaml" <<YAML
robot: {listen_address: 127.0.0.1, listen_port: $port, cycle_ms: 4}
signals:
  - {name: s1, source: replay}
  - {name: s2, source: replay}
  - {name: s3, source: replay}
  - {name: s4, source: replay}
replay: {trace: $src/training/examples/xyz.trace.csv}
model: $tmp/model.json
limits: {max_offset_mm: 50}
telemetry: {domain_id: $LEASED_DOMAIN}
control: {socket: $tmp/mposd.sock}
YAML
"$bin/mposd" --config "$tmp/mposd.yaml" 2>"$tmp/mposd.log" &
daemon=$!
for _ in $(seq 50); do [ -S "$tmp/mposd.sock" ] && break; sleep 0.1; done
"$bin/mpos-robotsim" --port "$port" --cycle-ms 4 --seconds 5 --csv "$tmp/answers.csv" >"$tmp/robot.txt" &
robot=$!
sleep 0.5
"$bin/mpos" track --socket "$tmp/mposd.sock" >/dev/null
sleep 1.0
kill -TERM "$daemon"
term_at_ms=1500  # about when, in robot time
rc=0
wait "$daemon" || rc=$?
wait "$robot"
if [ "$rc" -ne 0 ]; then
  echo "FAIL: mposd exited $rc after SIGTERM"; cat "$tmp/mposd.log"; exit 1
fi
[ -e "$tmp/mposd.sock" ] && { echo "FAIL: control socket left behind"; exit 1; }
grep -q "stopped after" "$tmp/mposd.log" || { echo "FAIL: no clean stop in the log"; exit 1; }
python3 - "$tmp/answers.csv" "$term_at_ms" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
term = int(sys.argv[2])
moving = [r for r in rows if float(r["latency_us"]) >= 0 and any(float(r[a]) != 0 for a in "XYZ")]
after = [r for r in rows if int(r["ipoc"]) - 1000 > term + 300 and float(r["latency_us"]) >= 0]
if not moving:
    sys.exit("FAIL: mposd never corrected before SIGTERM")
if len(after) < 100:
    sys.exit(f"FAIL: only {len(after)} answers after SIGTERM; expected the grace period's worth")
bad = [r["ipoc"] for r in after if any(float(r[a]) != 0 for a in "XYZABC")]
if bad:
    sys.exit(f"FAIL: nonzero corrections after SIGTERM at IPOC {bad[:5]}")
print(f"sigterm: {len(moving)} corrections while tracking, then {len(after)} zero answers "
      "during the shutdown grace; exit 0")
PY
