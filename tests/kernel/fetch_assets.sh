#!/usr/bin/env bash
# fetch_assets.sh: makes sure the kernel tier's assets for the current Debian PREEMPT_RT kernel
# are in the cache and prints their directory, $(kt_cache_root)/RELEASE:
#   vmlinuz   the kernel, from linux-image-RELEASE (downloaded and unpacked, never installed)
#   modules/  lib/modules/RELEASE/ with the modules of modules.list, their dependencies and
#             extra/gpio-sim.ko, already depmod'ed
#   KEY       the package versions and recipe they were made from; a different KEY remakes all
# A warm run only compares KEY. Installs the headers and source packages it needs when root.
set -euo pipefail
source "$(dirname "$0")/lib.sh"

# Host tools the tier runs, by the package that brings them (scripts/deps.sh lists them too).
tool_packages=(qemu-system-x86 busybox-static kmod can-utils gpiod v4l-utils cpio iproute2)
tool_commands=(qemu-system-x86_64 busybox depmod cpio cansend gpioinfo v4l2-ctl ip)

apt_install() {
  [ "$(id -u)" -eq 0 ] || kt_die "missing packages: $*; install them (as root: apt-get install $*)"
  kt_log "installing $*"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "$@" >&2
}

installed_version() { dpkg-query -W -f='${Status} ${Version}\n' "$1" 2>/dev/null |
  awk '$3 == "installed" { print $4 }'; }

missing_tools=()
for cmd in "${tool_commands[@]}"; do
  command -v "$cmd" >/dev/null || missing_tools+=("$cmd")
done
[ ${#missing_tools[@]} -eq 0 ] || apt_install "${tool_packages[@]}"

# A machine whose apt lists were never fetched knows no kernel packages yet.
if [ -z "$(kt_package_version linux-image-rt-amd64)" ] && [ "$(id -u)" -eq 0 ]; then
  apt-get update -q >&2
fi
release=$(kt_kernel_release)
series=$(echo "$release" | cut -d. -f1,2)
image_pkg=linux-image-$release
headers_pkg=linux-headers-$release
source_pkg=linux-source-$series
version=$(kt_package_version "$image_pkg")
[ -n "$version" ] || kt_die "apt knows no $image_pkg (run apt-get update first)"
# The headers and the source must be the image's own build: gpio-sim links against its symbols.
for pkg in "$headers_pkg" "$source_pkg"; do
  [ "$(installed_version "$pkg")" = "$version" ] || apt_install "$pkg=$version"
done

recipe=$(cat "$kt_dir/fetch_assets.sh" "$kt_dir/build_gpio_sim.sh" "$kt_dir/modules.list" |
  sha256sum | cut -c1-16)
key="release=$release
$image_pkg=$version
$headers_pkg=$version
$source_pkg=$version
recipe=$recipe"

dir=$(kt_cache_root)/$release
mkdir -p "$(kt_cache_root)"
# One maker at a time per machine; the others wait and then find the assets made.
exec {lock}>"$(kt_cache_root)/$release.lock"
flock "$lock"
if [ -f "$dir/KEY" ] && [ "$(cat "$dir/KEY")" = "$key" ] && [ -f "$dir/vmlinuz" ]; then
  echo "$dir"
  exit 0
fi

kt_log "making the assets for $release ($image_pkg $version) in $dir"
work=$(mktemp -d "$(kt_cache_root)/.make-$release.XXXXXX")
trap 'rm -rf "$work"' EXIT
# As root apt downloads as its _apt user, who may not reach a cache under root's home.
(cd "$work" && apt-get download -q -o APT::Sandbox::User=root "$image_pkg=$version" >&2) ||
  kt_die "apt-get download $image_pkg=$version failed"
dpkg-deb -x "$work"/"$image_pkg"_*.deb "$work/image"
mkdir -p "$work/out/modules/lib/modules/$release"
cp "$work/image/boot/vmlinuz-$release" "$work/out/vmlinuz"
cp "$work/image/boot/config-$release" "$work/out/config"

# Debian's package has no modules.dep (its postinst makes one); make it to resolve dependencies.
image_modules=$work/image/lib/modules/$release
depmod -b "$work/image" "$release"
out_modules=$work/out/modules/lib/modules/$release
for name in $(kt_module_names); do
  paths=$(modprobe -d "$work/image" -S "$release" --show-depends "$name" |
    awk '$1 == "insmod" { print $2 }') || kt_die "$release has no module $name"
  for path in $paths; do
    relative=${path#"$image_modules"/}
    mkdir -p "$out_modules/$(dirname "$relative")"
    cp "$path" "$out_modules/$relative"
  done
done
# Builtins, so modprobe of something built in is not an error.
cp "$image_modules"/modules.builtin* "$image_modules/modules.order" "$out_modules/"

bash "$kt_dir/build_gpio_sim.sh" "$release" "$out_modules/extra/gpio-sim.ko"
image_vermagic=$(modinfo -F vermagic "$(find "$out_modules/kernel" -name 'vcan.ko' | head -1)")
[ "$(modinfo -F vermagic "$out_modules/extra/gpio-sim.ko")" = "$image_vermagic" ] ||
  kt_die "gpio-sim.ko's vermagic differs from the image's ($image_vermagic)"
depmod -b "$work/out/modules" "$release"
echo "$key" >"$work/out/KEY"

rm -rf "$dir"
mv "$work/out" "$dir"
echo "$dir"
