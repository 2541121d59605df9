#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tests/kernel/run.sh - qshade's real-kernel tests: Debian's 6.1 kernel under QEMU (TCG).
#
#   run.sh host      only the host packages (installed as root; exit 77 = skipped).
#   run.sh prepare   host packages, Debian kernel packages (cached in build/kernel/), the
#                    uncompressed vmlinux, and the out-of-tree modules (gpio-sim + irq_sim
#                    from linux-source-6.1, qshade_vspi from tests/kernel/module).
#                    Exit 0 = ready, 77 = skipped (the reason is printed), other = error.
#   run.sh boot      initramfs (busybox-static, modules, tests/kernel/guest/*, cases, test
#                    programs, can-utils/gpiod tools) -> QEMU -> serial log -> result line
#                    "kernel: N passed, M failed"; exit 1 on a failure, no result or timeout.
#
# Environment: KT_DIR (build/kernel), KT_PROGS (static test programs, from kernel.mk),
# KT_EXTRA_BINS (more static binaries for /bin), KT_MODULES (Debian modules to load, in
# dependency order after resolution), KT_TIMEOUT (QEMU hard timeout, s), KT_CASES (names of
# the cases to run, e.g. "10-raw 30-panel"; default all), KT_CASE_TIMEOUT (per case in the
# guest, s), KT_SOAK_FRAMES (frames per fault rate in cases/63-can-soak.sh), KT_SOAK_RUNS (which
# of its runs: "1000 10000 50000 auth-10000", the default), KT_REFRESH=1
# (forget the cached kernel and download the current one).
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
KT_DIR=${KT_DIR:-$root/build/kernel}
mkdir -p "$KT_DIR"
KT_DIR=$(cd "$KT_DIR" && pwd)
KT_TIMEOUT=${KT_TIMEOUT:-360}
KT_MODULES=${KT_MODULES:-"configfs can-dev can can-raw can-isotp vcan"}
# Host packages: tools put into the guest, QEMU, and what building modules needs (the
# unpacked linux-kbuild tools link libelf; Debian's 6.1 kernel was built with gcc-12).
KT_HOST_PKGS=${KT_HOST_PKGS:-"qemu-system-x86 busybox-static can-utils gpiod libgpiod-dev libpng-dev cpio xz-utils gcc-12 make binutils libelf1 libc6-dev"}

say() { printf 'kernel: %s\n' "$*"; }
skip() { printf 'kernel tests skipped: %s\n' "$*"; exit 77; }
die() { printf 'kernel: ERROR: %s\n' "$*" >&2; exit 1; }
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$(now)" 'BEGIN{printf "%.1f", b-a}'; }
is_root() { [ "$(id -u)" = 0 ]; }
is_dynamic() { readelf -l "$1" 2>/dev/null | grep -q 'Requesting program interpreter'; }

missing_pkgs() {
  local p out=""
  for p in $KT_HOST_PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || out="$out $p"
  done
  echo "$out"
}

# Can we reach the archive at all? (only to tell "no network" from a real failure). apt's own
# transport, so its proxy settings apply: fetch the first source's InRelease file.
archive_reachable() {
  local base
  base=$(apt-get indextargets --format '$(BASE_URI)' 2>/dev/null | head -1)
  [ -n "$base" ] || base=http://deb.debian.org/debian/dists/bookworm/
  timeout 60 /usr/lib/apt/apt-helper download-file "${base}InRelease" "$KT_DIR/.probe" >/dev/null 2>&1
  local rc=$?
  rm -f "$KT_DIR/.probe"
  return $rc
}

# A download-side failure: skipped without network, or when not root (package lists cannot be
# refreshed); as root with a network it is an error (CI must run the tests).
cannot() {
  archive_reachable || skip "the Debian archive is unreachable (no network): $*"
  is_root || skip "not root, cannot refresh the package lists: $*"
  die "$*"
}

apt_update_done=0
apt_update() {
  [ $apt_update_done = 1 ] && return 0
  is_root || return 0
  apt-get update -qq -o DPkg::Lock::Timeout=300 >"$KT_DIR/apt-update.log" 2>&1 || return 1
  apt_update_done=1
}

# ---- host packages --------------------------------------------------------------------------
ensure_host_pkgs() {
  local miss
  miss=$(missing_pkgs)
  [ -z "$miss" ] && return 0
  if ! is_root; then
    skip "not root and host packages missing:$miss (install them: sudo apt-get install -y$miss)"
  fi
  say "installing host packages:$miss"
  if ! { apt_update && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
          -o DPkg::Lock::Timeout=300 $miss >"$KT_DIR/apt-install.log" 2>&1; }; then
    if ! archive_reachable; then skip "the Debian archive is unreachable (no network) and packages are missing:$miss"; fi
    tail -n 15 "$KT_DIR/apt-install.log" "$KT_DIR/apt-update.log" 2>/dev/null
    die "apt-get install$miss failed (see $KT_DIR/apt-install.log)"
  fi
}

# ---- the Debian kernel --------------------------------------------------------------------
# Everything lands in $KT_DIR; $KT_DIR/kernel.env records what was prepared.
fetch_kernel() {
  if [ "${KT_REFRESH:-0}" = 1 ]; then rm -rf "$KT_DIR/debs" "$KT_DIR/root" "$KT_DIR/src" "$KT_DIR/kernel.env"; fi
  if [ -f "$KT_DIR/kernel.env" ]; then
    . "$KT_DIR/kernel.env"
    if [ -f "$KT_DIR/vmlinux" ] && [ -d "$KDIR" ] && [ -f "$KT_DIR/src/gpio-sim.c" ]; then
      say "cached Debian kernel $KABI ($KVER)"
      return 0
    fi
  fi
  local t0 abi ver
  t0=$(now)
  apt_update || cannot "apt-get update failed (see $KT_DIR/apt-update.log)"
  # The ABI of the current kernel: what linux-image-amd64 depends on now (old ABIs leave the
  # archive, so this is never hard-coded).
  abi=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/{sub("linux-image-","",$2); print $2; exit}')
  [ -n "$abi" ] || cannot "cannot tell the kernel ABI: apt-cache knows no linux-image-amd64 (apt-get update?)"
  ver=$(apt-cache show "linux-image-$abi-unsigned" 2>/dev/null | awk '/^Version:/{print $2; exit}')
  [ -n "$ver" ] || cannot "linux-image-$abi-unsigned is not in the package lists"
  local flav=${abi##*-} base=${abi%-*}
  [ "$flav" = amd64 ] || die "unexpected kernel flavour '$flav' in ABI $abi"
  local kpkgs="linux-image-$abi-unsigned=$ver linux-headers-$abi=$ver linux-headers-$base-common=$ver linux-kbuild-6.1=$ver"
  local spkg="linux-source-6.1=$ver"
  say "downloading Debian kernel $abi ($ver): ${kpkgs//=$ver/} ${spkg//=$ver/}"
  rm -rf "$KT_DIR/debs" "$KT_DIR/root" "$KT_DIR/src"
  mkdir -p "$KT_DIR/debs/src" "$KT_DIR/root" "$KT_DIR/src"
  local d=$KT_DIR/debs
  rm -f "$KT_DIR/src.failed"
  # _apt cannot write into a root-owned build tree: download unsandboxed, quietly. Two apt
  # processes (two connections): the 140 MB source package, then the three files gpio-sim
  # needs from its tarball (--occurrence: tar stops once it has them; xz -T0: 55 blocks), in
  # the background while the kernel and headers download and unpack.
  ( (cd "$d/src" && apt-get download -qq -o APT::Sandbox::User=root $spkg) >"$KT_DIR/download-src.log" 2>&1 \
      || { echo "download" >"$KT_DIR/src.failed"; exit 1; }
    dpkg-deb --fsys-tarfile "$d"/src/linux-source-6.1_*.deb 2>/dev/null \
      | tar -x -O ./usr/src/linux-source-6.1.tar.xz \
      | xz -T0 -dc 2>/dev/null \
      | tar -x --occurrence=1 --strip-components=3 -C "$KT_DIR/src" \
          linux-source-6.1/drivers/gpio/gpio-sim.c linux-source-6.1/drivers/gpio/gpiolib.h \
          linux-source-6.1/kernel/irq/irq_sim.c
    say "linux-source-6.1 downloaded and the gpio-sim sources extracted after $(elapsed "$t0") s" ) &
  local src_pid=$!
  if ! (cd "$d" && apt-get download -qq -o APT::Sandbox::User=root $kpkgs) >"$KT_DIR/download.log" 2>&1; then
    kill "$src_pid" 2>/dev/null
    tail -n 15 "$KT_DIR/download.log"
    cannot "apt-get download $kpkgs failed: a package missing from the archive? (see $KT_DIR/download.log)"
  fi
  say "kernel and headers downloaded ($(cat "$d"/*.deb | wc -c | awk '{printf "%d", $1/1048576}') MB) after $(elapsed "$t0") s"
  # headers + kbuild, and from the image only the kernel and the modules
  local f
  for f in "$d"/linux-headers-*.deb "$d"/linux-kbuild-*.deb; do dpkg -x "$f" "$KT_DIR/root" || die "dpkg -x $f"; done
  # The headers' Makefile includes the common tree by an absolute /usr/src path: point it here.
  local kdir=$KT_DIR/root/usr/src/linux-headers-$abi
  sed -i "s#^include /usr/src/#include $KT_DIR/root/usr/src/#" "$kdir/Makefile"
  grep -q "$KT_DIR/root/usr/src/" "$kdir/Makefile" || die "could not rewrite $kdir/Makefile"
  # Our module needs only the headers: build it while the rest unpacks.
  KDIR=$kdir
  build_module vspi "$here/module/qshade_vspi.c" "$here/module/Kbuild" &
  vspi_pid=$!
  dpkg-deb --fsys-tarfile "$d"/linux-image-*.deb | tar -x -C "$KT_DIR/root" --wildcards \
      './boot/vmlinuz-*' './boot/config-*' './lib/modules/*' || die "unpacking the kernel image"
  # Uncompressed vmlinux from the bzImage's xz payload (booted through PVH: no guest decompression).
  local vmlinuz off
  vmlinuz=$(echo "$KT_DIR"/root/boot/vmlinuz-*)
  off=$(LC_ALL=C grep -obUaP '\xFD7zXZ\x00' "$vmlinuz" | head -1 | cut -d: -f1)
  [ -n "$off" ] || die "no xz payload in $vmlinuz"
  tail -c +$((off + 1)) "$vmlinuz" | xz -dc >"$KT_DIR/vmlinux.part" 2>/dev/null
  head -c 4 "$KT_DIR/vmlinux.part" | grep -q 'ELF' || die "extracting vmlinux from $vmlinuz failed"
  mv "$KT_DIR/vmlinux.part" "$KT_DIR/vmlinux"
  wait $src_pid
  if [ -f "$KT_DIR/src.failed" ]; then
    tail -n 15 "$KT_DIR/download-src.log"
    cannot "apt-get download $spkg failed (see $KT_DIR/download-src.log)"
  fi
  local s; for s in gpio-sim.c gpiolib.h irq_sim.c; do
    [ -f "$KT_DIR/src/$s" ] || die "linux-source-6.1 did not contain $s"
  done
  cat >"$KT_DIR/kernel.env" <<EOF
KABI=$abi
KVER=$ver
KDIR=$kdir
KMODS=$KT_DIR/root/lib/modules/$abi
EOF
  . "$KT_DIR/kernel.env"
  say "kernel, headers and gpio-sim sources ready after $(elapsed "$t0") s"
}

# ---- out-of-tree modules ------------------------------------------------------------------
# Rebuilt when their inputs change (a checksum of the sources is kept next to the .ko).
build_module() { # name srcdir files...
  local name=$1 dir=$KT_DIR/mod/$1; shift
  local sum; sum=$(cat "$@" "$KDIR/Makefile" | sha256sum | cut -c1-16)
  if [ -f "$dir/.sum" ] && [ "$(cat "$dir/.sum")" = "$sum" ] && ls "$dir"/*.ko >/dev/null 2>&1; then
    return 0
  fi
  rm -rf "$dir"; mkdir -p "$dir"; cp "$@" "$dir/"
  if [ "$name" = gpio-sim ]; then
    # irq_to_desc() is not exported to modules on 6.1: use the exported equivalent, and give
    # the file the module boilerplate it lacks when built in.
    sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq_safe(irqnum);/' "$dir/irq_sim.c"
    grep -q 'generic_handle_irq_safe(irqnum)' "$dir/irq_sim.c" || { echo "irq_sim.c: patch did not apply"; return 1; }
    sed -i '0,/^#include/s//#include <linux\/module.h>\n#include/' "$dir/irq_sim.c"
    printf '\nMODULE_LICENSE("GPL");\nMODULE_DESCRIPTION("irq_sim built out of tree for qshade tests");\n' >>"$dir/irq_sim.c"
    printf 'obj-m += irq_sim.o gpio-sim.o\n' >"$dir/Kbuild"
  fi
  make -C "$KDIR" M="$dir" modules >"$dir/build.log" 2>&1 || { tail -n 30 "$dir/build.log"; return 1; }
  grep -E 'warning:|error:' "$dir/build.log" | grep -v BTF | head -20
  echo "$sum" >"$dir/.sum"
}

vspi_pid=
build_modules() {
  local t0; t0=$(now)
  if [ -n "$vspi_pid" ]; then wait "$vspi_pid" || die "building qshade_vspi.ko failed (log: $KT_DIR/mod/vspi/build.log)"; fi
  build_module vspi "$here/module/qshade_vspi.c" "$here/module/Kbuild" &
  local p1=$!
  build_module gpio-sim "$KT_DIR/src/gpio-sim.c" "$KT_DIR/src/gpiolib.h" "$KT_DIR/src/irq_sim.c" &
  local p2=$!
  wait $p1 || die "building qshade_vspi.ko failed (log: $KT_DIR/mod/vspi/build.log)"
  wait $p2 || die "building gpio-sim.ko failed (log: $KT_DIR/mod/gpio-sim/build.log)"
  say "modules ready in $(elapsed "$t0") s"
}

cmd_host() { ensure_host_pkgs; }

cmd_prepare() {
  ensure_host_pkgs
  fetch_kernel
  build_modules
}

# ---- initramfs ------------------------------------------------------------------------------
# Resolve KT_MODULES into load order through each module's embedded "depends=" string.
index_modules() { find "$KMODS/kernel" -name '*.ko' >"$KT_DIR/modules.list"; }
module_path() { # name with - or _ (as modprobe)
  grep -m1 -E "/($1|${1//-/_}|${1//_/-})\.ko\$" "$KT_DIR/modules.list"
}
module_deps() { tr '\0' '\n' <"$1" | sed -n 's/^depends=//p' | head -1 | tr ',' ' '; }
declare -A seen=()
order=()
add_module() {
  local m=$1 p d
  [ -n "${seen[$m]:-}" ] && return 0
  seen[$m]=1
  p=$(module_path "$m"); [ -n "$p" ] || die "module $m is not in $KMODS"
  for d in $(module_deps "$p"); do add_module "$d"; done
  order+=("$m:$p")
}

# Copy executables and their shared-library closure (one ldd for all) into the tree.
copy_with_libs() { # tree file...
  local tree=$1 lib; shift
  mkdir -p "$tree/bin"
  install -m 0755 "$@" "$tree/bin/"
  for lib in $(ldd "$@" 2>/dev/null | grep -oE '/[^ :]+\.so[^ :]*' | sort -u); do
    [ -e "$tree$lib" ] || install -D -m 0755 "$(readlink -f "$lib")" "$tree$lib"
  done
}

KT_TOOLS="cansend candump cangen isotpsend isotprecv isotpdump isotpsniffer gpiodetect gpioinfo gpioget gpioset gpiomon gpiofind"

# Two cpio archives, concatenated (the kernel unpacks both): base.cpio (busybox, modules,
# Debian tools with their libraries; rebuilt only when its inputs change) and tests.cpio
# (init, cases, test programs; rebuilt every run).
build_initramfs() {
  local t0 m p f key
  t0=$(now)
  key=$( { echo "$KT_MODULES $KT_TOOLS"; sha256sum /bin/busybox "$KT_DIR"/mod/*/*.ko "$0"; \
           for f in $KT_TOOLS; do command -v "$f"; done; } | sha256sum | cut -c1-16)
  if [ ! -f "$KT_DIR/base.cpio" ] || [ "$(cat "$KT_DIR/base.key" 2>/dev/null)" != "$key" ]; then
    local tree=$KT_DIR/initramfs-base
    rm -rf "$tree"; mkdir -p "$tree"/{bin,sbin,lib/modules,proc,sys,dev,tmp,run,etc,root}
    is_dynamic /bin/busybox && die "/bin/busybox is not static (install busybox-static)"
    install -m 0755 /bin/busybox "$tree/bin/busybox"
    ln -s busybox "$tree/bin/sh"   # /init installs the other applet links
    # Debian modules in dependency order, then ours (irq_sim before gpio-sim).
    index_modules
    for m in $KT_MODULES; do add_module "$m"; done
    : >"$tree/lib/modules/order"
    for m in "${order[@]}"; do
      install -m 0644 "${m#*:}" "$tree/lib/modules/${m%%:*}.ko"; echo "${m%%:*}" >>"$tree/lib/modules/order"
    done
    for p in "$KT_DIR/mod/gpio-sim/irq_sim.ko" "$KT_DIR/mod/gpio-sim/gpio-sim.ko" "$KT_DIR/mod/vspi/qshade_vspi.ko"; do
      install -m 0644 "$p" "$tree/lib/modules/"; basename "$p" .ko >>"$tree/lib/modules/order"
      strip --strip-debug "$tree/lib/modules/$(basename "$p")"
    done
    # Debian's (dynamic) tools with their ldd closure.
    local tools=()
    for f in $KT_TOOLS; do p=$(command -v "$f") || die "$f not found on the host"; tools+=("$p"); done
    copy_with_libs "$tree" "${tools[@]}"
    [ -x "$tree/bin/candump" ] && [ -e "$tree/lib64/ld-linux-x86-64.so.2" ] || die "copying the host tools failed"
    (cd "$tree" && find . -print0 | LC_ALL=C sort -z | cpio --null -o -H newc --quiet -R 0:0) >"$KT_DIR/base.cpio" \
      || die "cpio failed"
    echo "$key" >"$KT_DIR/base.key"
  fi
  local tree=$KT_DIR/initramfs-tests
  rm -rf "$tree"; mkdir -p "$tree"/{bin,lib/kt,cases,etc}
  # Test programs and extra binaries. One that did not build is a failure of its own.
  build_fail=()
  for f in ${KT_PROGS:-} ${KT_EXTRA_BINS:-}; do
    if [ ! -x "$f" ]; then build_fail+=("$(basename "$f")"); continue; fi
    if is_dynamic "$f"; then copy_with_libs "$tree" "$f"
    else install -m 0755 "$f" "$tree/bin/" && strip "$tree/bin/$(basename "$f")"; fi
  done
  install -m 0755 "$here/guest/init" "$tree/init"
  install -m 0644 "$here/guest/lib.sh" "$tree/lib/kt/lib.sh"
  for f in "$here"/cases/*.sh; do [ -e "$f" ] && install -m 0755 "$f" "$tree/cases/"; done
  printf 'KT_CASES="%s"\nKT_CASE_TIMEOUT=%s\nKT_SOAK_FRAMES=%s\nKT_SOAK_RUNS="%s"\n' "${KT_CASES:-}" \
    "${KT_CASE_TIMEOUT:-150}" "${KT_SOAK_FRAMES:-30}" "${KT_SOAK_RUNS:-}" >"$tree/etc/kt.conf"
  (cd "$tree" && find . -print0 | LC_ALL=C sort -z | cpio --null -o -H newc --quiet -R 0:0) >"$KT_DIR/tests.cpio" \
    || die "cpio failed"
  cat "$KT_DIR/base.cpio" "$KT_DIR/tests.cpio" >"$KT_DIR/initrd.cpio"
  say "initramfs $(du -k "$KT_DIR/initrd.cpio" | cut -f1) KB in $(elapsed "$t0") s"
}

# ---- boot and result ------------------------------------------------------------------------
cmd_boot() {
  [ -f "$KT_DIR/kernel.env" ] || die "run '$0 prepare' first"
  . "$KT_DIR/kernel.env"
  build_initramfs
  local log=$KT_DIR/serial.log t0 rc
  t0=$(now)
  say "booting $KABI under QEMU/TCG (hard timeout ${KT_TIMEOUT} s, log $log)"
  timeout --signal=KILL "$KT_TIMEOUT" qemu-system-x86_64 -nodefaults -no-user-config -nographic -no-reboot \
    -machine pc -accel tcg -cpu max -smp 1 -m 512 -serial stdio -monitor none \
    -kernel "$KT_DIR/vmlinux" -initrd "$KT_DIR/initrd.cpio" \
    -append 'console=ttyS0 panic=-1 quiet loglevel=3 cryptomgr.notests mitigations=off nokaslr' \
    </dev/null 2>&1 | tr -d '\r' >"$log"
  rc=${PIPESTATUS[0]}
  local secs; secs=$(elapsed "$t0")
  grep -E '^kt: (PASS|FAIL|SKIP|INFO)' "$log" | sed 's/^kt: /  /'
  local pass fail
  pass=$(grep -c '^kt: PASS ' "$log"); fail=$(grep -c '^kt: FAIL ' "$log")
  local b; for b in "${build_fail[@]}"; do echo "  FAIL build-$b: did not build (build/kernel/progs.log)"; fail=$((fail + 1)); done
  if ! grep -q '^kt: END' "$log"; then
    echo "---- last lines of the serial log:"; tail -n 25 "$log"
    if [ "$rc" = 137 ] || [ "$rc" = 124 ]; then echo "kernel: QEMU killed after the ${KT_TIMEOUT} s timeout"
    else echo "kernel: the guest ended without finishing (qemu exit $rc)"; fi
    fail=$((fail + 1))
  fi
  echo "kernel: $pass passed, $fail failed (guest ${secs} s)"
  [ "$fail" = 0 ] && [ "$pass" -gt 0 ]
}

case "${1:-}" in
  host) cmd_host ;;
  prepare) cmd_prepare ;;
  boot) cmd_boot ;;
  *) echo "usage: $0 prepare|boot" >&2; exit 2 ;;
esac
