#!/usr/bin/env bash
# run_tier.sh BUILD-DIR [--shell]: the kernel test tier's CI entry point. Makes sure the cached
# assets exist (fetch_assets.sh), packs the tests of tests/kernel/tests.list from BUILD-DIR into
# an initramfs (build_initramfs.sh), boots Debian's PREEMPT_RT kernel on it under qemu and reads
# the verdict that /init (init.sh) prints on the serial console. Exits 0 only on
# "MPOS-KERNEL-VERDICT: PASS"; a FAIL, a VM that stops or times out without a verdict, or a
# missing asset exits 1. Output goes to BUILD-DIR/kernel-tier/ (serial.log, initramfs.cpio).
#
# --shell boots the same image to a shell after the device set-up, for debugging (quit qemu
# with Ctrl-a x). MPOS_KERNEL_ACCEL=tcg|kvm picks the accelerator (default tcg);
# MPOS_KERNEL_BOOT_TIMEOUT is the allowance for booting and set-up, in
# seconds, on top of the tests' own limits; MPOS_KERNEL_TESTS names another test list.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
if [ $# -lt 1 ] || [ $# -gt 2 ]; then kt_die "usage: run_tier.sh BUILD-DIR [--shell]"; fi
[ -d "$1" ] || kt_die "build dir $1 does not exist"
build=$(cd "$1" && pwd)
shell=0
case "${2:-}" in
  "") ;;
  --shell) shell=1 ;;
  *) kt_die "unknown option $2 (only --shell)" ;;
esac
out=$build/kernel-tier
mkdir -p "$out"
log=$out/serial.log
# Another list (one test, say, while writing it) instead of the tier's own.
manifest=${MPOS_KERNEL_TESTS:-$kt_dir/tests.list}
[ -f "$manifest" ] || kt_die "test list $manifest does not exist"
initramfs=$out/initramfs.cpio

report() {
  kt_stage ""
  echo "kernel-tier: stage times:"
  printf '  %s\n' "${kt_stage_report[@]}"
}
trap report EXIT

kt_stage assets
assets=$(bash "$kt_dir/fetch_assets.sh")
kt_stage initramfs
bash "$kt_dir/build_initramfs.sh" "$assets" "$build" "$manifest" "$initramfs"
echo "kernel-tier: kernel $(basename "$assets"), vmlinuz $(du -h "$assets/vmlinuz" | cut -f1)," \
  "initramfs $(du -h "$initramfs" | cut -f1)"

# Software emulation by default: this machine has a /dev/kvm, but a guest started on it hangs
# before the kernel prints anything.
case "${MPOS_KERNEL_ACCEL:-tcg}" in
  kvm | tcg) accel=(-accel "${MPOS_KERNEL_ACCEL:-tcg}") ;;
  *) kt_die "MPOS_KERNEL_ACCEL is '$MPOS_KERNEL_ACCEL', not tcg or kvm" ;;
esac
cmdline="console=ttyS0 panic=-1 quiet"
# -cpu max: the build may use the host's instruction set extensions; qemu64 lacks many.
qemu=(qemu-system-x86_64 -nographic -no-reboot -m 1536 -smp 2 -cpu max "${accel[@]}"
  -kernel "$assets/vmlinuz" -initrd "$initramfs")

if [ $shell -eq 1 ]; then
  kt_stage shell
  "${qemu[@]}" -append "$cmdline mpos.shell" 2>&1 | tee "$log"
  exit 0
fi

kt_stage boot+tests
test_seconds=$(awk -F'\t' '{ s += $2 + 10 } END { print s }' "$initramfs.tests.list")
limit=$((${MPOS_KERNEL_BOOT_TIMEOUT:-180} + test_seconds))
echo "kernel-tier: booting (${accel[*]}), at most $limit s; the console goes to $log"
set +e
timeout "$limit" "${qemu[@]}" -append "$cmdline" </dev/null 2>"$out/qemu.stderr" |
  tee "$log" | tr -d '\r' | grep --line-buffered -a '^MPOS-KERNEL-'
qemu_status=${PIPESTATUS[0]}
set -e
verdict=$(tr -d '\r' <"$log" | grep -a '^MPOS-KERNEL-VERDICT: ' | tail -n 1 || true)
if [ -z "$verdict" ]; then
  echo "--- last 40 lines of $log ---"
  tail -n 40 "$log" | tr -d '\r'
  cat "$out/qemu.stderr"
  [ "$qemu_status" -ne 124 ] || kt_die "no verdict within $limit s: the VM was stopped"
  kt_die "the VM stopped (qemu status $qemu_status) without a verdict"
fi

# The closing count CI reads ("N passed, N failed"), from "PASS n/n" or "FAIL p/t passed; ...".
counts=$(echo "$verdict" | sed -E 's|^MPOS-KERNEL-VERDICT: [A-Z]+ ([0-9]+)/([0-9]+).*|\1 \2|')
read -r passed total <<<"$counts"
case "$verdict" in
  "MPOS-KERNEL-VERDICT: PASS "*)
    echo "kernel-tier: $passed passed, 0 failed"
    exit 0
    ;;
esac
# The console output of each failed test, so CI's log shows why without the serial log.
tr -d '\r' <"$log" | awk '
  /^MPOS-KERNEL-TEST-BEGIN: / { name = $2; text = ""; inside = 1 }
  inside { text = text $0 "\n" }
  /^MPOS-KERNEL-TEST-END: / { inside = 0; if ($3 != "PASS") printf "--- %s ---\n%s", $2, text }'
echo "kernel-tier: $passed passed, $((total - passed)) failed"
kt_die "$verdict"
