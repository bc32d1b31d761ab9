#!/bin/sh
# /init of the kernel tier's VM (busybox ash, PID 1). Sets up the devices the tests use, runs
# each test of /mpos/tests.list with a time limit and prints one verdict line that run_tier.sh
# reads from the serial console, then powers off. With mpos.shell on the kernel command line it
# opens a shell after the set-up instead (boot_shell.sh).
#
# What the tests get, in their environment:
#   MPOS_KERNEL_TIER=1
#   vcan0 (classic CAN) and vcan1 (CAN FD, mtu 72), up
#   MPOS_GPIO_CHIP     /dev/gpiochipN of a gpio-sim chip with 8 lines, the first five named
#   MPOS_GPIO_SIM_DIR  its sysfs dir, with sim_gpioN/pull (pull-up|pull-down) and sim_gpioN/value
#   MPOS_V4L2_DEVICE   /dev/videoN, vivid's capture node
export PATH=/usr/bin:/usr/sbin
export HOME=/root

mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
# Without a /dev/console in the archive the kernel gave /init no output; devtmpfs has one.
[ -t 1 ] || exec </dev/console >/dev/console 2>&1
mkdir -p /dev/pts /dev/shm
mount -t devpts devpts /dev/pts
mount -t tmpfs tmpfs /dev/shm
# A build dir under /tmp is in the image at its host path: carry it into the new tmpfs.
if [ -n "$(ls -A /tmp)" ]; then
  mv /tmp /tmp.image && mkdir /tmp && mount -t tmpfs tmpfs /tmp &&
    cp -a /tmp.image/. /tmp/ && rm -rf /tmp.image
else
  mount -t tmpfs tmpfs /tmp
fi
mount -t tmpfs tmpfs /run
echo "MPOS-KERNEL-BOOTED: $(uname -r) $(uname -v)"

setup_failures=""
# setup WHAT COMMAND...: runs a set-up step; a failure is printed and fails the verdict.
setup() {
  what=$1
  shift
  if ! "$@"; then
    echo "MPOS-KERNEL-SETUP: FAIL $what"
    setup_failures="$setup_failures setup:$what"
    return 1
  fi
}

# wait_for PATH: devtmpfs and sysfs nodes of a new device appear shortly after it registers.
wait_for() {
  tries=0
  while [ ! -e "$1" ]; do
    tries=$((tries + 1))
    [ $tries -le 50 ] || return 1
    sleep 0.1
  done
}

setup_configfs() {
  modprobe configfs && mount -t configfs configfs /sys/kernel/config
}

# Debian's busybox ash runs its own applets before PATH: iproute2's ip only by its path.
ip() { /usr/bin/ip "$@"; }

setup_can() {
  modprobe can-raw && modprobe vcan &&
    ip link add dev vcan0 type vcan && ip link set vcan0 mtu 16 && ip link set vcan0 up &&
    ip link add dev vcan1 type vcan && ip link set vcan1 mtu 72 && ip link set vcan1 up
}

# One gpio-sim chip, one bank of 8 lines: the handshake lines by name, then three unnamed.
setup_gpio_sim() {
  modprobe gpio-sim || return 1
  sim=/sys/kernel/config/gpio-sim/mpos
  mkdir "$sim" "$sim/bank0" && echo 8 >"$sim/bank0/num_lines" &&
    echo mpos-sim >"$sim/bank0/label" || return 1
  line=0
  for name in mpos-request mpos-done mpos-fault mpos-in-tolerance mpos-camera-trigger; do
    mkdir "$sim/bank0/line$line" && echo "$name" >"$sim/bank0/line$line/name" || return 1
    line=$((line + 1))
  done
  echo 1 >"$sim/live" || return 1
  chip=$(cat "$sim/bank0/chip_name")
  export MPOS_GPIO_CHIP="/dev/$chip"
  device=$(cat "$sim/dev_name")
  export MPOS_GPIO_SIM_DIR="/sys/devices/platform/$device/$chip"
  wait_for "$MPOS_GPIO_CHIP" && wait_for "$MPOS_GPIO_SIM_DIR/sim_gpio0/value"
}

# vivid with one instance that has only a video capture node.
setup_vivid() {
  modprobe vivid n_devs=1 node_types=0x1 || return 1
  for node in /sys/class/video4linux/video*; do
    grep -q 'vid-cap' "$node/name" 2>/dev/null || continue
    export MPOS_V4L2_DEVICE="/dev/${node##*/}"
    wait_for "$MPOS_V4L2_DEVICE"
    return
  done
  return 1
}

setup configfs setup_configfs
setup can setup_can
setup gpio-sim setup_gpio_sim
setup vivid setup_vivid
export MPOS_KERNEL_TIER=1
echo "MPOS-KERNEL-ENV: MPOS_GPIO_CHIP=${MPOS_GPIO_CHIP:-} MPOS_GPIO_SIM_DIR=${MPOS_GPIO_SIM_DIR:-}" \
  "MPOS_V4L2_DEVICE=${MPOS_V4L2_DEVICE:-}"

if grep -qw mpos.shell /proc/cmdline; then
  echo "MPOS-KERNEL-SHELL: tests are in /mpos/tests.list; exit the shell to power off"
  echo "MPOS-KERNEL-SHELL: busybox applets win over PATH here: iproute2 is /usr/bin/ip"
  cd "$(cat /mpos/workdir)" && setsid cttyhack sh
  poweroff -f
fi

# From here the console carries the tests' output and the markers; kernel messages go to dmesg.
dmesg -n 1
uptime_seconds() { cut -d' ' -f1 /proc/uptime; }
workdir=$(cat /mpos/workdir)
tab=$(printf '\t')
total=0
passed=0
failed=""
while IFS="$tab" read -r name limit command; do
  total=$((total + 1))
  program=${command%% *}
  echo "MPOS-KERNEL-TEST-BEGIN: $name (limit $limit s): $command"
  start=$(uptime_seconds)
  if [ ! -f "$program" ]; then
    echo "MPOS-KERNEL-TEST: $name: $program is not in this build"
    rc=missing
  else
    # TERM at the limit, KILL 10 s later; the test reads nothing from the console.
    (cd "$workdir" && exec timeout -s TERM -k 10 "$limit" sh -c "exec $command") </dev/null
    rc=$?
  fi
  seconds=$(awk -v a="$start" -v b="$(uptime_seconds)" 'BEGIN { printf "%.1f", b - a }')
  if [ "$rc" = 0 ]; then
    passed=$((passed + 1))
    status=PASS
  else
    status=FAIL
    cause="rc=$rc"
    [ "$rc" = missing ] && cause=missing
    awk -v s="$seconds" -v l="$limit" 'BEGIN { exit !(s >= l) }' && cause="timeout"
    failed="$failed $name($cause)"
  fi
  echo
  echo "MPOS-KERNEL-TEST-END: $name $status rc=$rc $seconds s"
done </mpos/tests.list

failed="$setup_failures$failed"
echo
if [ -z "$failed" ] && [ "$passed" -eq "$total" ]; then
  echo "MPOS-KERNEL-VERDICT: PASS $passed/$total"
else
  echo "--- dmesg (last 60 lines) ---"
  dmesg | tail -n 60
  echo "--- end of dmesg ---"
  echo "MPOS-KERNEL-VERDICT: FAIL $passed/$total passed; failed:$failed"
fi
sync
poweroff -f
