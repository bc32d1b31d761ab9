#!/usr/bin/env bash
# The kernel tier's initramfs builder on the host, without qemu: a good test list becomes the
# VM's list and an archive holding /init, busybox, the helpers, the programs with their
# libraries; each kind of bad line stops it with an error naming the file and line.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/assets/modules/lib/modules/test-release" "$work/build/bin"
cp /usr/bin/true "$work/build/bin/dynamic"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# build LIST-TEXT: runs the builder on a list with that text; its stderr lands in $work/err.
build() {
  printf '%s\n' "$1" >"$work/tests.list"
  bash "$here/build_initramfs.sh" "$work/assets" "$work/build" "$work/tests.list" \
    "$work/out/initramfs.cpio" 2>"$work/err"
}

if build 'dynamic  bin/dynamic --flag x
# a comment line
self timeout=7 @src/tests/kernel/selftest.sh   # and a trailing one
absent   bin/not_built_yet'; then
  expected=$(printf '%s\t%s\t%s\n' dynamic 300 "$work/build/bin/dynamic --flag x" \
    self 7 "$(cd "$here/../.." && pwd)/tests/kernel/selftest.sh" \
    absent 300 "$work/build/bin/not_built_yet")
  [ "$(cat "$work/out/initramfs.cpio.tests.list")" = "$expected" ] ||
    fail "the VM's test list is '$(cat "$work/out/initramfs.cpio.tests.list")'"
  grep -q 'test absent: .*not_built_yet does not exist in this build; it will FAIL' "$work/err" ||
    fail "no warning for the missing program: $(cat "$work/err")"
  listing=$(cpio -t --quiet <"$work/out/initramfs.cpio")
  libc=$(ldd /usr/bin/true | awk '/libc.so/ { print $3 }')
  libc=${libc#/}
  [[ $libc == usr/* ]] || libc=usr/$libc # /lib is a link to usr/lib, as on the host
  for member in init usr/bin/busybox usr/bin/sh usr/bin/ip usr/bin/cansend usr/bin/v4l2-ctl \
    "${work#/}/build/bin/dynamic" "$libc" mpos/tests.list usr/lib/modules/test-release; do
    grep -qx "$member" <<<"$listing" || fail "the archive has no $member"
  done
  # iproute2's ip, not a busybox link in its place.
  cmp -s "$(command -v ip)" <(cd "$work" && cpio -i --quiet --to-stdout usr/bin/ip \
    <"$work/out/initramfs.cpio") || fail "usr/bin/ip in the archive is not iproute2's"
else
  fail "a good list did not build: $(cat "$work/err")"
fi

# bad LIST-TEXT EXPECTED-ERROR: the builder must refuse the list, saying EXPECTED-ERROR.
bad() {
  if build "$1"; then
    fail "accepted '$1'"
  elif ! grep -qF -- "$2" "$work/err"; then
    fail "for '$1' said '$(cat "$work/err")', not '$2'"
  fi
}
bad 'a bin/dynamic
a bin/dynamic' "tests.list:2: test a is listed twice"
bad 'a timeout=0 bin/dynamic' "tests.list:1: timeout '0' is not whole seconds"
bad 'a timeout=5s bin/dynamic' "timeout '5s' is not whole seconds"
bad 'a /usr/bin/true' "tests.list:1: program /usr/bin/true must be relative to the build dir"
bad 'a timeout=5' "tests.list:1: test a has no program"
bad 'a/b bin/dynamic' "test name 'a/b' is not"
bad '# nothing but a comment' "lists no test"
printf '#!/usr/bin/python3\n' >"$work/build/bin/python_test"
bad 'p bin/python_test' "runs under /usr/bin/python3, which the VM does not have"

echo "build_initramfs: $failures failed"
[ "$failures" -eq 0 ]
