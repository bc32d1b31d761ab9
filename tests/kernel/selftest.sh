#!/bin/sh
# The kernel tier's own test, run in the VM (busybox sh): proves the kernel is PREEMPT_RT and
# that the devices init.sh set up work with the stock tools: CAN and CAN FD frames on vcan,
# the gpio-sim lines by name in both directions, frames captured from vivid. Each check prints
# what it saw; the exit status is the number of failed checks.
failures=0
pass() { echo "selftest: PASS $*"; }
fail() {
  echo "selftest: FAIL $*"
  failures=$((failures + 1))
}
# until_true TRIES COMMAND...: retries a check whose effect lands asynchronously, 0.1 s apart.
until_true() {
  tries=$1
  shift
  while ! "$@"; do
    tries=$((tries - 1))
    [ "$tries" -gt 0 ] || return 1
    sleep 0.1
  done
}

check_realtime() {
  realtime=$(cat /sys/kernel/realtime 2>/dev/null)
  if [ "$realtime" = 1 ]; then
    pass "/sys/kernel/realtime reads 1 ($(uname -r))"
  else
    fail "/sys/kernel/realtime reads '$realtime' on $(uname -r), not 1"
  fi
}

# can_round_trip IFACE FRAME EXPECTED: candump -n 1 reads back what cansend sent. The frame is
# sent again until candump, started first, has it (it may not be bound yet at the first one).
can_round_trip() {
  seen=/tmp/candump-$1
  candump -n 1 "$1" >"$seen" 2>&1 &
  dumper=$!
  sent=0
  while kill -0 "$dumper" 2>/dev/null && [ $sent -lt 50 ]; do
    cansend "$1" "$2" || break
    sent=$((sent + 1))
    sleep 0.1
  done
  kill "$dumper" 2>/dev/null
  wait "$dumper" 2>/dev/null
  got=$(tr -s ' ' <"$seen")
  case "$got" in
    *"$3"*) pass "$1: cansend $2 read back by candump as '$got'" ;;
    *) fail "$1: cansend $2 ($sent times), candump saw '$got', wanted '$3'" ;;
  esac
}

# vcan1 carries CAN FD frames only with the FD MTU (72); iproute2 (by path: ash prefers its
# own ip applet) shows the link's MTU and type.
check_can_fd_link() {
  link=$(/usr/bin/ip -details link show vcan1 | tr -s ' \n' ' ')
  case "$link" in
    *"mtu 72 "*"vcan"*) pass "vcan1 is up as CAN FD: $link" ;;
    *) fail "vcan1 is not a vcan with mtu 72: $link" ;;
  esac
}

check_gpio_names() {
  info=$(gpioinfo "$MPOS_GPIO_CHIP")
  echo "$info"
  names=$(echo "$info" | awk '/^[[:space:]]*line/ { print $3 }' | tr '\n' ' ')
  wanted='"mpos-request" "mpos-done" "mpos-fault" "mpos-in-tolerance" "mpos-camera-trigger" unnamed unnamed unnamed '
  if [ "$names" = "$wanted" ]; then
    pass "gpioinfo $MPOS_GPIO_CHIP names its 8 lines $names"
  else
    fail "gpioinfo $MPOS_GPIO_CHIP names its lines '$names', wanted '$wanted'"
  fi
}

# offset_of NAME: the line's offset on its chip, found by name as the driver will.
offset_of() { gpiofind "$1" | awk '{ print $2 }'; }

# The simulated outside world drives an input: the pull of sim_gpio0 is what gpioget reads.
check_gpio_input() {
  offset=$(offset_of mpos-request)
  [ -n "$offset" ] || {
    fail "gpiofind does not find mpos-request"
    return
  }
  echo pull-down >"$MPOS_GPIO_SIM_DIR/sim_gpio$offset/pull"
  low=$(gpioget "$MPOS_GPIO_CHIP" "$offset")
  echo pull-up >"$MPOS_GPIO_SIM_DIR/sim_gpio$offset/pull"
  high=$(gpioget "$MPOS_GPIO_CHIP" "$offset")
  if [ "$low" = 0 ] && [ "$high" = 1 ]; then
    pass "mpos-request (offset $offset): gpioget reads $low pulled down, $high pulled up"
  else
    fail "mpos-request (offset $offset): gpioget reads '$low' pulled down, '$high' pulled up"
  fi
  echo pull-down >"$MPOS_GPIO_SIM_DIR/sim_gpio$offset/pull"
}

# Edge events come from gpio-sim's interrupts, the irq_sim copy built into gpio-sim.ko: a
# rising pull on mpos-request must reach gpiomon. The pull is toggled until gpiomon, started
# first, has its event (it may not have requested the line at the first toggle).
check_gpio_edge() {
  offset=$(offset_of mpos-request)
  pull=$MPOS_GPIO_SIM_DIR/sim_gpio$offset/pull
  events=/tmp/gpiomon-events
  echo pull-down >"$pull"
  gpiomon --num-events=1 --rising-edge "$MPOS_GPIO_CHIP" "$offset" >"$events" 2>&1 &
  monitor=$!
  toggles=0
  while kill -0 "$monitor" 2>/dev/null && [ $toggles -lt 50 ]; do
    sleep 0.1
    echo pull-up >"$pull"
    echo pull-down >"$pull"
    toggles=$((toggles + 1))
  done
  kill "$monitor" 2>/dev/null
  wait "$monitor" 2>/dev/null
  got=$(cat "$events")
  case "$got" in
    *"RISING EDGE"*"offset: $offset"*) pass "mpos-request: gpiomon saw '$got'" ;;
    *) fail "mpos-request: $toggles rising pulls, gpiomon saw '$got'" ;;
  esac
}

value_is() { [ "$(cat "$1")" = "$2" ]; }

# An output the driver sets shows in the simulator's value while the line is held.
check_gpio_output() {
  offset=$(offset_of mpos-done)
  value=$MPOS_GPIO_SIM_DIR/sim_gpio$offset/value
  before=$(cat "$value")
  gpioset --mode=signal "$MPOS_GPIO_CHIP" "$offset=1" &
  setter=$!
  until_true 50 value_is "$value" 1
  held=$(cat "$value")
  kill "$setter"
  wait "$setter" 2>/dev/null
  if [ "$before" = 0 ] && [ "$held" = 1 ]; then
    pass "mpos-done (offset $offset): sim value $before before gpioset, $held while it holds 1"
  else
    fail "mpos-done (offset $offset): sim value '$before' before gpioset, '$held' while it holds 1"
  fi
}

check_v4l2_capture() {
  frames=/tmp/vivid-frames
  v4l2-ctl -d "$MPOS_V4L2_DEVICE" --all | grep -E 'Driver name|Card type|Width/Height|Size Image'
  size=$(v4l2-ctl -d "$MPOS_V4L2_DEVICE" --get-fmt-video | awk -F: '/Size Image/ { print $2 + 0 }')
  v4l2-ctl -d "$MPOS_V4L2_DEVICE" --stream-mmap --stream-count=5 --stream-to="$frames" 2>&1
  bytes=$(wc -c <"$frames" 2>/dev/null || echo 0)
  if [ "${size:-0}" -gt 0 ] && [ "$bytes" -eq $((5 * size)) ]; then
    pass "$MPOS_V4L2_DEVICE: captured 5 frames of $size bytes ($bytes bytes)"
  else
    fail "$MPOS_V4L2_DEVICE: captured $bytes bytes, wanted 5 frames of '${size:-?}' bytes"
  fi
}

check_realtime
can_round_trip vcan0 '123#DEADBEEF' '123 [4] DE AD BE EF'
check_can_fd_link
can_round_trip vcan1 '456##1.00112233445566778899AABB' \
  '456 [12] 00 11 22 33 44 55 66 77 88 99 AA BB'
check_gpio_names
check_gpio_input
check_gpio_edge
check_gpio_output
check_v4l2_capture
echo "selftest: $failures failed"
exit "$failures"
