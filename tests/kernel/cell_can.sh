#!/bin/sh
# The simulated cell end to end with its four distance sensors on CAN, inside the kernel tier's
# VM (tests/kernel/README.md): mposd reads the signals from vcan0 (source: can), mpos-cellsim
# sends them there (--sensors can), a training (`mpos train`) and one positioning through the
# robot program's RSI tags, judged by the true error the simulator reports: below 0.02 mm on
# X, Y and Z. The same cell as tests/e2e/test_cell.py's accuracy case (scripts/cell_harness.py
# writes the rsi/udp configs this one is modelled on), at the 12 ms cycle, without DDS.
#
# busybox sh only: no bash, no python (the VM has neither); JSON is read with awk from the
# tools' indented output. RSI runs over the VM's own loopback, which no other test shares (the
# tier runs one test at a time), so a fixed port serves; MPOS_CELL_PORT overrides it.
#
# Usage: cell_can.sh BIN_DIR   (a directory with mposd, mpos and mpos-cellsim)
#        cell_can.sh MPOSD MPOS MPOS_CELLSIM   (tests.list: the tier copies each into the image)
#        cell_can.sh --gpio-handshake …   the robot program's handshake on the gpio-sim lines
#          instead of RSI tags: this script raises mpos-request (pull-up), waits for mpos-done,
#          and lowers it again, as a PLC would.
# Prints each step and a last line `cell_can: PASS` or `cell_can: FAIL: why`; exit 0 / 1.

handshake=rsi
if [ "${1:-}" = --gpio-handshake ]; then
  handshake=gpio
  shift
fi
bin=${1:-}
# Given the programs themselves (all in one directory, as the build puts them): their directory.
[ -f "$bin" ] && bin=$(dirname "$bin")
port=${MPOS_CELL_PORT:-49152}
can=vcan0
tolerance_mm=0.02
part="5 -3 2 0.5 0 0" # the first part of test_cell.py's accuracy case

step() { echo "cell_can: $*"; }
fail() {
  echo "cell_can: FAIL: $*"
  exit 1
}

if [ -z "$bin" ]; then
  echo "usage: cell_can.sh BIN_DIR" >&2
  exit 1
fi
if [ "${MPOS_KERNEL_TIER:-}" != 1 ]; then
  # Elsewhere there is no vcan0 to send on (as the driver's device tests, it skips saying why).
  step "SKIP: not in the kernel tier's VM (MPOS_KERNEL_TIER is not 1)"
  exit 0
fi
for program in mposd mpos mpos-cellsim; do
  [ -x "$bin/$program" ] || fail "$bin/$program is not in the image"
done
flags=$(cat "/sys/class/net/$can/flags" 2>/dev/null) || fail "there is no $can"
[ $((flags & 1)) -eq 1 ] || fail "$can is down"
/usr/bin/ip link set lo up 2>/dev/null || ip link set lo up 2>/dev/null

tmp=$(mktemp -d) || fail "no temporary directory"
mposd_pid=
cell_pid=
cleanup() {
  for pid in $cell_pid $mposd_pid; do
    kill "$pid" 2>/dev/null && wait "$pid" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# fail_with_logs WHY: the tails of both logs, then FAIL.
fail_with_logs() {
  for log in mposd cellsim; do
    echo "--- $log.log (last 30 lines) ---"
    tail -n 30 "$tmp/$log.log" 2>/dev/null
  done
  fail "$*"
}

# wait_for_socket PATH PID: until PATH is a socket, while PID runs (10 s at most).
wait_for_socket() {
  tries=0
  while [ ! -S "$1" ]; do
    kill -0 "$2" 2>/dev/null || return 1
    tries=$((tries + 1))
    [ $tries -le 200 ] || return 1
    sleep 0.05
  done
}

cell() { "$bin/mpos-cellsim" ctl --control "$tmp/cell.sock" "$@"; }
mpos() { "$bin/mpos" "$@" --socket "$tmp/mposd.sock"; }

# Four CAN signals as mpos-cellsim sends them: sensor i on id 0x180 + i, bytes 0..3 a
# little-endian int32 in µm; the limits as scripts/cell_harness.py has them.
signals=""
for i in 0 1 2 3; do
  id=$(printf '0x%x' $((0x180 + i)))
  signals="$signals  - {name: s$((i + 1)), source: can, interface: $can, id: $id,
     bytes: 4, byte_order: little, signed: true, scale: 0.001, unit: mm,
     min: 20, max: 150, timeout_ms: 50, max_jump: 2}
"
done
if [ "$handshake" = gpio ]; then
  robot_tags=""
  handshake_yaml="handshake:
  source: gpio
  gpio:
    request: {line: mpos-request, debounce_ms: 2}
    done: {line: mpos-done}
    fault: {line: mpos-fault}
    in_tolerance: {line: mpos-in-tolerance}
    camera_trigger: {line: mpos-camera-trigger}"
else
  robot_tags="  input_tags: [In.i1]
  status_tag: DiO
  done_tag: Out.o1
  fault_tag: Out.o2
  request_tag: In.i1"
  handshake_yaml=""
fi
cat >"$tmp/mposd.yaml" <<YAML
# written by tests/kernel/cell_can.sh
rt: {lock_memory: false, cpu_dma_latency: false}
robot:
  listen_address: 127.0.0.1
  listen_port: $port
  robot_address: 127.0.0.1
  cycle_ms: 12
  correction_mode: relative
  holdon: false
  dofs: [X, Y, Z, A]
$robot_tags
signals:
${signals}controller: {kind: predictive}
positioning: {tolerance_mm: 0.01, tolerance_deg: 0.01, hold_ms: 120, timeout_s: 20}
training:
  dofs: [X, Y, Z, A]
  range_mm: 5
  range_deg: 0.5
  speed_mm_s: 10
  speed_deg_s: 1
  directory: $tmp/training
telemetry: {enabled: false}
control: {socket: $tmp/mposd.sock}
$handshake_yaml
YAML

step "starting mposd (signals s1..s4 from $can, ids 0x180..0x183)"
"$bin/mposd" --config "$tmp/mposd.yaml" >"$tmp/mposd.log" 2>&1 &
mposd_pid=$!
wait_for_socket "$tmp/mposd.sock" "$mposd_pid" || fail_with_logs "mposd did not come up"

step "starting mpos-cellsim --sensors can --can-interface $can (250 Hz), 12 ms RSI cycle"
"$bin/mpos-cellsim" --address 127.0.0.1 --port "$port" --cycle-ms 12 --mode relative \
  --control "$tmp/cell.sock" --seed 1 --rt-priority 70 \
  --sensors can --can-interface "$can" --can-base-id 0x180 --sensor-hz 250 \
  >"$tmp/cellsim.log" 2>&1 &
cell_pid=$!
wait_for_socket "$tmp/cell.sock" "$cell_pid" || fail_with_logs "mpos-cellsim did not come up"

step "waiting for mposd to see the robot"
tries=0
until mpos status 2>/dev/null | grep -q '^  "robot_connected": true'; do
  tries=$((tries + 1))
  [ $tries -le 200 ] || fail_with_logs "mposd never saw the simulated robot"
  sleep 0.05
done

# As cell_harness.py's train(): the program's nominal pose relative to the part is the reference.
step "training X, Y, Z, A"
cell home >/dev/null || fail_with_logs "cellsim home refused"
sleep 0.5
cell teach >/dev/null || fail_with_logs "cellsim teach refused"
mpos train >"$tmp/train.out" 2>&1
rc=$?
sed 's/^/  /' "$tmp/train.out"
[ $rc -eq 0 ] || fail_with_logs "mpos train exited $rc"

if [ "$handshake" = gpio ]; then
  sim=${MPOS_GPIO_SIM_DIR:?the kernel tier sets MPOS_GPIO_SIM_DIR}
  line() { cat "$sim/sim_gpio$1/value"; } # 0 request, 1 done, 2 fault, 3 in-tolerance
  # wait_line N LEVEL SECONDS: until line N reads LEVEL.
  wait_line() {
    tries=0
    while [ "$(line "$1")" != "$2" ]; do
      tries=$((tries + 1))
      [ $tries -le $(($3 * 20)) ] || return 1
      sleep 0.05
    done
  }
  step "positioning part ($part): request raised on the gpio-sim line mpos-request"
  # shellcheck disable=SC2086 # the part is six words
  cell part $part >/dev/null || fail_with_logs "cellsim part refused"
  echo pull-up >"$sim/sim_gpio0/pull"
  wait_line 1 1 30 || fail_with_logs "mpos-done never rose (fault line: $(line 2))"
  cell status >"$tmp/cell_status.json" || fail_with_logs "cellsim status"
  step "mpos-done high; fault $(line 2), in-tolerance $(line 3)"
  [ "$(line 2)" = 0 ] || fail_with_logs "mpos-fault is high"
  awk -v tol="$tolerance_mm" '
    function value(line) { sub(/^[^:]*: */, "", line); sub(/,$/, "", line); return line }
    function abs(x) { return x < 0 ? -x : x }
    /^  "true_error": \{/ { in_error = 1; next }
    in_error && /^  \}/ { in_error = 0 }
    in_error && /^    "[XYZ]": / { d = $1; gsub(/[":]/, "", d); e[d] = value($0) }
    END {
      printf "cell_can: true error X %s Y %s Z %s mm\n", e["X"], e["Y"], e["Z"]
      ok = ("X" in e) && ("Y" in e) && ("Z" in e)
      for (d in e) if (e[d] == "null" || abs(e[d] + 0) >= tol) ok = 0
      exit ok ? 0 : 1
    }' "$tmp/cell_status.json" || fail_with_logs "the true error is not below $tolerance_mm mm"
  step "request lowered: mpos-done must fall"
  echo pull-down >"$sim/sim_gpio0/pull"
  wait_line 1 0 10 || fail_with_logs "mpos-done stayed high after the request fell"
  mpos status >"$tmp/mposd_status.json" 2>&1
  grep -q '^  "state": "idle"' "$tmp/mposd_status.json" ||
    fail_with_logs "mposd is not idle after the hand-back"
  grep -q '"kind": "gpio"' "$tmp/mposd_status.json" || fail_with_logs "status lists no gpio device"
  echo "cell_can: PASS (GPIO handshake)"
  exit 0
fi

step "positioning part ($part) through the robot program"
# shellcheck disable=SC2086 # the part is six words
cell part $part >/dev/null || fail_with_logs "cellsim part refused"
cell program position 30 >/dev/null || fail_with_logs "cellsim program position refused"
cell wait 35 >"$tmp/cell_status.json" || fail_with_logs "the positioning did not finish"

# The program's record (4-space keys inside "program"), the CAN counters and the true error.
awk -v tol="$tolerance_mm" '
  function value(line) { sub(/^[^:]*: */, "", line); sub(/,$/, "", line); gsub(/"/, "", line); return line }
  function abs(x) { return x < 0 ? -x : x }
  /^  "program": \{/ { in_program = 1; next }
  in_program && /^  \}/ { in_program = 0 }
  in_program && /^    "state": / { state = value($0) }
  in_program && /^    "cycles": / { cycles = value($0) }
  in_program && /^    "true_error": \{/ { in_error = 1; next }
  in_error && /^    \}/ { in_error = 0 }
  in_error && /^      "[XYZ]": / { d = $1; gsub(/[":]/, "", d); e[d] = value($0) }
  /^    "can_frames": / { frames = value($0) }
  /^    "can_unencodable": / { unencodable = value($0) }
  /^    "send_errors": / { send_errors = value($0) }
  END {
    printf "cell_can: robot program %s after %s cycles; true error X %s Y %s Z %s mm\n",
      state, cycles, e["X"], e["Y"], e["Z"]
    printf "cell_can: CAN frames sent %s, readings not encodable %s, send errors %s\n",
      frames, unencodable, send_errors
    ok = state == "done" && frames + 0 > 0
    for (d in e) if (e[d] == "null" || e[d] == "" || abs(e[d] + 0) >= tol) ok = 0
    if (!("X" in e) || !("Y" in e) || !("Z" in e)) ok = 0
    exit ok ? 0 : 1
  }' "$tmp/cell_status.json" || fail_with_logs "the true error is not below $tolerance_mm mm on X, Y, Z (or the program did not finish)"

mpos status >"$tmp/mposd_status.json" 2>&1
grep -q '^  "fault": "none"' "$tmp/mposd_status.json" ||
  fail_with_logs "mposd reports a fault: $(grep '^  "fault' "$tmp/mposd_status.json" | tr -d '\n')"
step "mposd reports no fault"
echo "cell_can: PASS"
