#!/usr/bin/env bash
# A device the config names but the box does not have stops mposd at start with an error that
# names the device and the config line, and exit status 1; nothing is left listening.
#   test_mposd_missing_device.sh MPOSD
set -u
mposd=$1
# shellcheck source=../support/test_lease.sh
. "$(dirname "$0")/../support/test_lease.sh"
lease_ports 1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
expect() { # expect WHAT TEXT: the log holds TEXT
  if grep -qF -- "$2" "$dir/log"; then echo "ok   $1"; else echo "FAIL $1: no '$2' in:"; cat "$dir/log"; fail=1; fi
}
cat >"$dir/mposd.yaml" <<YAML
robot: {listen_address: 127.0.0.1, listen_port: $LEASED_PORT}
telemetry: {enabled: false}
control: {socket: $dir/mposd.sock}
signals:
  - {name: d1, source: can, interface: mposcan9, id: 0x181, bytes: 2, scale: 0.01}
YAML
timeout 20 "$mposd" --config "$dir/mposd.yaml" >"$dir/log" 2>&1
status=$?
[ "$status" = 1 ] && echo "ok   exit status 1" || { echo "FAIL exit status $status"; fail=1; }
expect "names the config line" "mposd.yaml:5:"
expect "names the signal" "signals[0] 'd1'"
expect "names the interface and what is wrong" "CAN interface mposcan9: no such interface"
[ ! -e "$dir/mposd.sock" ] && echo "ok   no control socket left" || { echo "FAIL control socket left"; fail=1; }
exit $fail
