#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# An outside project adopts qshade, each way docs/adopting.md calls tested:
#  1. CMake: the root CMakeLists.txt built and installed into a temporary prefix;
#     examples/consumer (qshade::qshade, and qshade::linux where built) and examples/hello
#     build against it with find_package; consumer and its Linux-HAL twin again with pkg-config
#     and a bare cc. Everything runs.
#  2. The CMake options: QSHADE_PROFILE=gouraud-only, QSHADE_METHODS=flat and a
#     QSHADE_CONFIG_DIR that switches phong on, installed elsewhere; a probe built with
#     pkg-config sees the same method set and formats as the library (the installed
#     qshade_config.h), and unknown names stop the configure step.
#  3. The Makefile: make install DESTDIR=D PREFIX=P (headers, both libraries, the .pc files, the
#     CMake package, the tools), consumers by find_package and pkg-config against it, an
#     installed tool run; make uninstall leaves no file behind.
#  4. examples/hello by its Makefile (the plain sources): runs, writes a 160x120 binary PPM
#     that is not one colour and equals the CMake-built one.
# Skipped (with the reason) without cmake. Uses build/ for the Makefile's install (it builds
# what is missing there).
set -euo pipefail
command -v cmake >/dev/null || { echo "consumer: skipped: cmake not installed (apt-get install cmake)"; exit 0; }
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
log=$tmp/log
step() { "$@" >>"$log" 2>&1 || { tail -30 "$log"; echo "consumer: FAILED: $*"; exit 1; }; }
# check_ppm FILE: "P6\n160 120\n255\n" + 160*120*3 bytes, more than one colour
check_ppm() {
  [ "$(head -c 15 "$1" | od -An -c | tr -d ' \n')" = 'P6\n160120\n255\n' ] || { echo "consumer: $1: not a 160x120 P6"; exit 1; }
  [ "$(stat -c %s "$1")" = $((15 + 160 * 120 * 3)) ] || { echo "consumer: $1: $(stat -c %s "$1") bytes"; exit 1; }
  local colours; colours=$(tail -c +16 "$1" | od -An -v -tx1 -w3 | sort -u | wc -l)
  [ "$colours" -gt 16 ] || { echo "consumer: $1: $colours colours only"; exit 1; }
}
pc_build() { # pc_build PCDIR OUT SRC PACKAGE...: a bare cc with pkg-config's flags
  local dir=$1 out=$2 src=$3; shift 3
  step cc -std=c11 -Wall -Wextra -Werror "$src" $(PKG_CONFIG_PATH=$dir pkg-config --cflags --libs "$@") -o "$out"
}

# ---- 1. CMake install, find_package and pkg-config consumers ---------------------------------
step cmake -S "$root" -B "$tmp/build" -DCMAKE_BUILD_TYPE=Release
step cmake --build "$tmp/build" -j2
grep -q 'warning:' "$log" && { grep 'warning:' "$log" | head; echo "consumer: the CMake build warns"; exit 1; }
step cmake --install "$tmp/build" --prefix "$tmp/prefix"
linux=$(sed -n 's/^QSHADE_LINUX_HAL:BOOL=//p' "$tmp/build/CMakeCache.txt")
step cmake -S "$root/examples/consumer" -B "$tmp/cons" -DCMAKE_PREFIX_PATH="$tmp/prefix"
step cmake --build "$tmp/cons"
"$tmp/cons/consumer"
pc=$(dirname "$(find "$tmp/prefix" -name qshade.pc | head -1)")
pc_build "$pc" "$tmp/consumer-pc" "$root/examples/consumer/main.c" qshade
"$tmp/consumer-pc"
if [ "$linux" = ON ]; then
  "$tmp/cons/consumer_linux"
  pc_build "$pc" "$tmp/consumer-linux-pc" "$root/examples/consumer/linux.c" qshade_linux
  "$tmp/consumer-linux-pc" >/dev/null
else
  echo "consumer: qshade::linux not built here (QSHADE_LINUX_HAL OFF: no libgpiod 1.x)"
fi
step cmake -S "$root/examples/hello" -B "$tmp/hello-cmake" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release
[ -d "$tmp/hello-cmake/qshade" ] && { echo "consumer: examples/hello did not find the installed qshade"; exit 1; }
step cmake --build "$tmp/hello-cmake"
(cd "$tmp" && "$tmp/hello-cmake/hello" "$tmp/hello-cmake.ppm")
check_ppm "$tmp/hello-cmake.ppm"
echo "consumer: cmake install; find_package (qshade::qshade$([ "$linux" = ON ] && echo ', qshade::linux')) and pkg-config builds ran"

# ---- 2. profile, method list and config directory ---------------------------------------------
mkdir -p "$tmp/cfg"
printf '/* a product config: phong on besides the profile and QSHADE_METHODS */\n#define QS_CFG_METHOD_PHONG 1\n' >"$tmp/cfg/qshade_config.h"
step cmake -S "$root" -B "$tmp/build-p" -DQSHADE_PROFILE=gouraud-only -DQSHADE_METHODS=flat \
  -DQSHADE_CONFIG_DIR="$tmp/cfg" -DQSHADE_LINUX_HAL=OFF
step cmake --build "$tmp/build-p" -j2
step cmake --install "$tmp/build-p" --prefix "$tmp/prefix-p"
cat >"$tmp/probe.c" <<'C'
#include <stdio.h>
#include "qshade.h"
/* the consumer's view, from the installed qshade_config.h */
#if QS_CFG_FB_RGB888 || !QS_CFG_FB_RGB565 || !QS_CFG_METHOD_FLAT || !QS_CFG_METHOD_PHONG || QS_CFG_METHOD_GOURAUD
#error "the installed qshade_config.h is not the configuration asked for"
#endif
int main(void)
{
    static uint8_t px[4 * 4 * 3];
    qs_fb fb;
    for (int m = 0; m < QS_METHOD_COUNT; m++) /* the library's view */
        if (qs_method_available((qs_method)m)) printf("%s ", qs_method_name((qs_method)m));
    printf("| rgb888 %s", qs_err_name(qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB888, 4, 4, 0, 4, 0)));
    printf(" | rgb565 %s\n", qs_err_name(qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB565_BE, 4, 4, 0, 4, 0)));
    return 0;
}
C
pc_build "$(dirname "$(find "$tmp/prefix-p" -name qshade.pc | head -1)")" "$tmp/probe" "$tmp/probe.c" qshade
got=$("$tmp/probe")
want="flat gouraud-incr phong | rgb888 QS_ENOTSUP | rgb565 QS_OK"
[ "$got" = "$want" ] || { echo "consumer: profile + methods + config dir: library gives '$got', want '$want'"; exit 1; }
for bad in "-DQSHADE_METHODS=gouraud;nope" "-DQSHADE_PROFILE=nope"; do
  if cmake -S "$root" -B "$tmp/build-bad" "$bad" >"$tmp/bad.log" 2>&1; then
    echo "consumer: cmake accepted $bad"; exit 1
  fi
  grep -q 'known:' "$tmp/bad.log" || { cat "$tmp/bad.log"; echo "consumer: $bad: no list of the known names"; exit 1; }
  rm -rf "$tmp/build-bad"
done
echo "consumer: QSHADE_PROFILE + QSHADE_METHODS + QSHADE_CONFIG_DIR: library and consumer agree ($got); bad names refused"

# ---- 3. make install / uninstall ----------------------------------------------------------
stage=$tmp/stage prefix=/opt/qshade
step make -C "$root" --no-print-directory install DESTDIR="$stage" PREFIX="$prefix"
inst=$stage$prefix
for f in include/qshade.h include/qshade/config.h include/qshade/qshade_config.h include/qshade/methods.def \
         include/qshade_linux.h lib/libqshade.a lib/libqshade_linux.a lib/pkgconfig/qshade.pc \
         lib/pkgconfig/qshade_linux.pc lib/cmake/qshade/qshadeConfig.cmake lib/cmake/qshade/qshadeConfigVersion.cmake \
         bin/qshade-sim bin/qshade-panel bin/qshade-node; do
  [ -f "$inst/$f" ] || { echo "consumer: make install: no $prefix/$f"; exit 1; }
done
step cmake -S "$root/examples/consumer" -B "$tmp/cons-mk" -DCMAKE_PREFIX_PATH="$inst"
step cmake --build "$tmp/cons-mk"
"$tmp/cons-mk/consumer" >/dev/null && "$tmp/cons-mk/consumer_linux" >/dev/null
pc_build "$inst/lib/pkgconfig" "$tmp/consumer-mk-pc" "$root/examples/consumer/main.c" qshade
pc_build "$inst/lib/pkgconfig" "$tmp/consumer-linux-mk-pc" "$root/examples/consumer/linux.c" qshade_linux
"$tmp/consumer-mk-pc" >/dev/null && "$tmp/consumer-linux-mk-pc" >/dev/null
"$inst/bin/qshade-panel" --version | grep -q '^qshade-panel qshade ' || { echo "consumer: installed qshade-panel does not run"; exit 1; }
step make -C "$root" --no-print-directory uninstall DESTDIR="$stage" PREFIX="$prefix"
left=$(find "$stage" -type f)
[ -z "$left" ] || { echo "consumer: make uninstall left:"; echo "$left"; exit 1; }
echo "consumer: make install DESTDIR PREFIX: find_package (qshade::qshade, qshade::linux) and pkg-config builds ran; uninstall removed every file"

# ---- 4. examples/hello from the plain sources ---------------------------------------------------
cp -r "$root/examples/hello" "$tmp/hello"
step make -C "$tmp/hello" QSHADE="$root"
(cd "$tmp/hello" && ./hello >/dev/null)
check_ppm "$tmp/hello/hello.ppm"
cmp -s "$tmp/hello/hello.ppm" "$tmp/hello-cmake.ppm" || { echo "consumer: examples/hello: the plain build's image differs from the CMake build's"; exit 1; }
echo "consumer: examples/hello (plain sources, CMake): 160x120 PPM, $(tail -c +16 "$tmp/hello/hello.ppm" | od -An -v -tx1 -w3 | sort -u | wc -l) colours, the same image both ways"
