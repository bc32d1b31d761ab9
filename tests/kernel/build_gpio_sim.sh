#!/usr/bin/env bash
# build_gpio_sim.sh RELEASE OUT.ko: builds gpio-sim.ko out of tree for kernel RELEASE from
# Debian's linux-source-X.Y against linux-headers-RELEASE (both installed), writing OUT.ko.
#
# Debian's kernels build neither CONFIG_GPIO_SIM nor CONFIG_IRQ_SIM, the interrupt simulator
# gpio-sim selects (kernel/irq/irq_sim.c, a bool: never a module). So the module links its own
# copy of irq_sim.c. One change to it: it calls handle_simple_irq(irq_to_desc(n)), and
# irq_to_desc is not exported to modules; generic_handle_irq(n) is, and runs the same handler
# (the one irq_sim installed) with the same lock. CONFIGFS_FS is a module here (configfs.ko),
# which modprobe loads as gpio-sim's dependency.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
[ $# -eq 2 ] || kt_die "usage: build_gpio_sim.sh RELEASE OUT.ko"
release=$1
out=$2
headers=/usr/src/linux-headers-$release
series=$(echo "$release" | cut -d. -f1,2)
tarball=/usr/src/linux-source-$series.tar.xz
[ -f "$headers/Makefile" ] || kt_die "no kernel headers at $headers (apt-get install linux-headers-$release)"
[ -f "$tarball" ] || kt_die "no kernel source at $tarball (apt-get install linux-source-$series)"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
top=linux-source-$series
tar -xJf "$tarball" -C "$work" "$top/drivers/gpio/gpio-sim.c" "$top/drivers/gpio/gpiolib.h" \
  "$top/kernel/irq/irq_sim.c" || kt_die "$tarball lacks gpio-sim.c, gpiolib.h or irq_sim.c"
src=$work/module
mkdir "$src"
# The module keeps the name gpio-sim, so its main object needs another file name.
cp "$work/$top/drivers/gpio/gpio-sim.c" "$src/gpio-sim-main.c"
cp "$work/$top/drivers/gpio/gpiolib.h" "$src/"
cp "$work/$top/kernel/irq/irq_sim.c" "$src/"
sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq(irqnum);/' "$src/irq_sim.c"
grep -q 'generic_handle_irq(irqnum);' "$src/irq_sim.c" ||
  kt_die "irq_sim.c in $tarball changed: the irq_to_desc call to replace is not there"
printf 'obj-m := gpio-sim.o\ngpio-sim-y := gpio-sim-main.o irq_sim.o\n' >"$src/Kbuild"

make -s -C "$headers" M="$src" modules >"$work/build.log" 2>&1 || {
  cat "$work/build.log" >&2
  kt_die "gpio-sim.ko did not build against $headers"
}
vermagic=$(modinfo -F vermagic "$src/gpio-sim.ko")
case "$vermagic" in
  "$release "*) ;;
  *) kt_die "gpio-sim.ko has vermagic '$vermagic', not for $release" ;;
esac
mkdir -p "$(dirname "$out")"
cp "$src/gpio-sim.ko" "$out.tmp"
mv "$out.tmp" "$out"
