#!/bin/sh
# mposd's real-time set-up on the PREEMPT_RT kernel, in the kernel tier's VM: with require_rt
# every step must succeed (a failed one stops start-up), and the kernel must show what mposd
# claims: its RT threads under SCHED_FIFO at the configured priorities, pinned where configured,
# and its memory locked.
#   rt_setup.sh MPOSD
set -u
mposd=$1
dir=/tmp/rt_setup
mkdir -p "$dir"
cat >"$dir/mposd.yaml" <<YAML
rt:
  require_rt: true
  lock_memory: true
  cpu_dma_latency: true
  threads:
    rsi: {priority: 90, cpu: 1}
    compute: {priority: 85, cpu: 1}
    acquisition: {priority: 80, cpu: 0}
robot: {listen_address: 127.0.0.1, listen_port: 49152}
telemetry: {enabled: false}
control: {socket: $dir/mposd.sock}
YAML
failures=0
check() { # check WHAT CONDITION...
  what=$1
  shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; failures=$((failures + 1)); fi
}

"$mposd" --config "$dir/mposd.yaml" >"$dir/mposd.log" 2>&1 &
pid=$!
waited=0
while ! grep -q "answering the robot" "$dir/mposd.log" 2>/dev/null; do
  if ! kill -0 "$pid" 2>/dev/null || [ "$waited" -ge 200 ]; then
    echo "FAIL mposd did not come up; its log:"
    cat "$dir/mposd.log"
    exit 1
  fi
  sleep 0.1
  waited=$((waited + 1))
done
cat "$dir/mposd.log"

check "mposd reports the PREEMPT_RT kernel" grep -q "ok   PREEMPT_RT kernel" "$dir/mposd.log"
check "mposd reports mlockall done" grep -q "ok   mlockall" "$dir/mposd.log"
check "mposd reports no failed step" sh -c "! grep -q '^FAIL' '$dir/mposd.log'"
locked=$(awk '/^VmLck:/ {print $2}' "/proc/$pid/status")
check "the kernel has mposd's memory locked (VmLck ${locked:-?} kB)" [ "${locked:-0}" -gt 0 ]

# /proc/PID/task/TID/stat: field 2 is (comm); after it, policy is field 41 and rt_priority 40
# (counted from the start; comm has no blanks here).
thread_check() { # thread_check NAME PRIORITY CPU
  for task in /proc/$pid/task/*; do
    [ "$(cat "$task/comm")" = "$1" ] || continue
    stat=$(cat "$task/stat")
    prio=$(echo "$stat" | awk '{print $40}')
    policy=$(echo "$stat" | awk '{print $41}')
    cpus=$(awk '/^Cpus_allowed_list:/ {print $2}' "$task/status")
    check "$1: SCHED_FIFO (policy $policy) priority $prio on CPUs $cpus" \
      [ "$policy" = 1 ] && [ "$prio" = "$2" ] && [ "$cpus" = "$3" ]
    return
  done
  echo "FAIL no thread named $1"
  failures=$((failures + 1))
}
thread_check mpos-rsi 90 1
thread_check mpos-compute 85 1
thread_check mpos-acq 80 0

kill -TERM "$pid"
wait "$pid"
status=$?
check "mposd stops on SIGTERM with status 0 ($status)" [ "$status" = 0 ]
[ "$failures" = 0 ] && echo "PASS rt_setup" && exit 0
echo "FAIL rt_setup: $failures checks failed"
exit 1
