#!/bin/sh
# The real-kernel CAN test's host side, before the checks (issue 7): gets Debian's kernel
# and the vcan, can-dev, can and can-raw modules (apt-get download + dpkg -x into the build
# directory, never installed), a static busybox and candump with the shared libraries and
# the loader it needs, builds an initramfs (cpio) around the static guest binary and
# guest_init.sh, and boots it in a QEMU TCG guest. The checks are can_vcan_qemu_test's.
#
#   run_vcan_guest.sh GUEST_BINARY INIT_SCRIPT WORK_DIR
#
# Writes WORK_DIR/console.log (the guest's console: results and its own output) and
# WORK_DIR/trace.log (candump -L of vcan0). Exit status: 0 the guest ran to its end marker;
# 77 QEMU cannot run here at all (no qemu and it cannot be installed, no kernel package):
# the reason is in WORK_DIR/skip_reason and on stdout; anything else is a failure.
set -u

guest=$1
init_script=$2
work=$3
mkdir -p "$work"
rm -f "$work/skip_reason" "$work/console.log" "$work/trace.log"

skip() {
  echo "$*" > "$work/skip_reason"
  echo "SKIP: $*"
  exit 77
}
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
can_install() { [ "$(id -u)" = 0 ] || sudo -n true 2> /dev/null; }
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo -n "$@"; fi; }

# --- QEMU: installed (scripts/setup), or installed now where that is allowed.
qemu=$(command -v qemu-system-x86_64 || true)
if [ -z "$qemu" ]; then
  if command -v apt-get > /dev/null && can_install; then
    echo "qemu-system-x86_64 missing: apt-get install -y qemu-system-x86"
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y qemu-system-x86 > "$work/apt-qemu.log" 2>&1
    qemu=$(command -v qemu-system-x86_64 || true)
    [ -n "$qemu" ] || skip "no qemu-system-x86_64, and apt-get install qemu-system-x86 did not provide it: $(tail -n 1 "$work/apt-qemu.log")"
  fi
  [ -n "$qemu" ] || skip "no qemu-system-x86_64, and the Debian package qemu-system-x86 cannot be installed here (needs root or passwordless sudo and apt-get)"
fi

# --- Debian packages fetched into the build directory (apt-get download needs no root).
debs="$work/debs"
fetch() {  # fetch PACKAGE DEST_DIR: download and unpack one package
  mkdir -p "$debs" "$2"
  rm -f "$debs"/"$1"_*.deb
  (cd "$debs" && apt-get download "$1") > "$debs/$1.log" 2>&1 || return 1
  dpkg -x "$debs"/"$1"_*.deb "$2" || return 1
  rm -f "$debs"/"$1"_*.deb  # unpacked; the archive itself is not kept
}

# --- The kernel and its four CAN modules, cached per version in WORK_DIR/kernel/<version>.
kernel_dir=$(ls -d "$work"/kernel/*/ 2> /dev/null | head -n 1)
if [ -z "$kernel_dir" ] || [ ! -f "$kernel_dir/complete" ]; then
  command -v apt-get > /dev/null || skip "no apt-get: no way to get Debian's kernel package"
  package=$(apt-cache depends linux-image-amd64 2> /dev/null | awk '/Depends: linux-image-[0-9]/ { print $2; exit }')
  [ -n "$package" ] || skip "no kernel package available: apt-cache knows no linux-image-amd64 (apt-get update not run?)"
  version=${package#linux-image-}
  echo "kernel: $package"
  unpack="$work/kernel-unpack"
  rm -rf "$unpack"
  fetch "$package" "$unpack" || skip "no kernel package available: apt-get download $package failed: $(tail -n 1 "$debs/$package.log")"
  kernel_dir="$work/kernel/$version/"
  rm -rf "$kernel_dir"
  mkdir -p "$kernel_dir/modules"
  cp "$unpack/boot/vmlinuz-$version" "$kernel_dir/vmlinuz" || fail "no /boot/vmlinuz-$version in $package"
  for m in drivers/net/can/dev/can-dev drivers/net/can/vcan net/can/can net/can/can-raw; do
    src="$unpack/lib/modules/$version/kernel/$m.ko"
    name=$(basename "$m")
    if [ -f "$src" ]; then
      cp "$src" "$kernel_dir/modules/$name.ko"
    elif [ -f "$src.xz" ]; then  # compressed modules: busybox insmod takes plain ELF
      xz -dc "$src.xz" > "$kernel_dir/modules/$name.ko" || fail "cannot decompress $src.xz"
    else
      fail "$package has no $m.ko"
    fi
  done
  rm -rf "$unpack"  # ~400 MB of modules we do not need
  echo "$package" > "$kernel_dir/complete"
fi
echo "kernel: $(cat "$kernel_dir/complete")"

# --- busybox (static) and candump: the installed ones, else unpacked from the archive.
tools="$work/tools"
busybox=/bin/busybox
if ! { [ -x "$busybox" ] && ! ldd "$busybox" > /dev/null 2>&1; }; then
  busybox="$tools/busybox-static/bin/busybox"
  [ -x "$busybox" ] || fetch busybox-static "$tools/busybox-static" ||
    skip "busybox-static is not installed and apt-get download busybox-static failed"
fi
candump=$(command -v candump || true)
if [ -z "$candump" ]; then
  candump="$tools/can-utils/usr/bin/candump"
  [ -x "$candump" ] || fetch can-utils "$tools/can-utils" ||
    skip "can-utils is not installed and apt-get download can-utils failed"
fi

# --- The initramfs, rebuilt every run (the guest binary changes with the code).
root="$work/initramfs"
rm -rf "$root"
mkdir -p "$root/bin" "$root/modules" "$root/usr/bin" "$root/proc" "$root/sys" "$root/dev" "$root/tmp"
cp "$busybox" "$root/bin/busybox"
cp "$guest" "$root/bin/vcan_guest"
cp "$init_script" "$root/init"
chmod 755 "$root/init" "$root/bin/busybox" "$root/bin/vcan_guest"
cp "$kernel_dir"/modules/*.ko "$root/modules/"
cp "$candump" "$root/usr/bin/candump"
# candump is dynamically linked: every library ldd names, and the loader, at the same path.
ldd "$candump" | awk '/=> \// { print $3 } /^[[:space:]]*\// { print $1 }' | while read -r lib; do
  mkdir -p "$root$(dirname "$lib")"
  cp -L "$lib" "$root$lib"
done
[ -n "$(ls "$root"/lib64/ld-linux-* "$root"/lib/x86_64-linux-gnu/ld-linux-* 2> /dev/null)" ] ||
  fail "the dynamic loader of candump was not found by ldd"
image="$work/initramfs.cpio"
if command -v cpio > /dev/null; then
  (cd "$root" && find . | cpio -o -H newc --quiet > "$image") || fail "cpio failed"
else
  (cd "$root" && find . | "$busybox" cpio -o -H newc > "$image") || fail "busybox cpio failed"
fi

# --- Boot. TCG (no KVM needed); the console on ttyS0, the trace on ttyS1. The timeout only
# stops a hung guest: a normal run takes 10-30 s.
echo "qemu: $qemu"
timeout 240 "$qemu" -M pc -accel tcg -m 512 -smp 1 -nodefaults -net none -display none -no-reboot \
  -kernel "$kernel_dir/vmlinuz" -initrd "$image" \
  -append "console=ttyS0 rdinit=/init panic=-1 quiet loglevel=4" \
  -serial "file:$work/console.log" -serial "file:$work/trace.log" < /dev/null
status=$?
[ $status -eq 124 ] && fail "the guest did not power off within 240 s (console: $work/console.log)"
[ $status -eq 0 ] || fail "qemu exited with status $status (console: $work/console.log)"
grep -q CONCERTO_DONE "$work/console.log" || fail "the guest did not reach its end marker (console: $work/console.log)"
exit 0
