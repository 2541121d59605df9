#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# firmware-test catches a wrong Helium span head: in a scratch copy of firmware/src, lane 3's
# RGB565 red rounding constant of the head (kernel/helium/span_helium.h) is raised by 2^23 (a
# quarter of a 5-bit level); gouraud_incr.o rebuilt from it replaces its member in a copy of the
# m55mve library, and the m55mve test image (sphere-bench and the rest: 625 checksums) and the
# span-level simd-exact image linked with that copy must both fail under run.sh. Nothing of the
# tree is changed.
#   plant_helium.sh FWT_DIR HOST_PROGRAM   (after `make firmware`: build/fw, build/fw/qshade-fwt-host)
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
fwt=$1 host=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cc=arm-none-eabi-gcc
arch=(-mcpu=cortex-m55+nofp -mthumb -mfloat-abi=softfp)
cflags=(-O2 -std=c11 -g -ffreestanding -nostdlib -ffunction-sections -fdata-sections -Ifirmware/include -Ifirmware/config)
cp -r firmware/src "$tmp/src"
h=$tmp/src/shade/kernel/helium/span_helium.h
sed -i 's/vaddq_n_u32(vmulq_n_u32(r, QS_K5_Q17), k5)/vaddq_u32(vmulq_n_u32(r, QS_K5_Q17), vsetq_lane_u32(k5 + (1u << 23), vdupq_n_u32(k5), 3))/' "$h"
if cmp -s "$h" firmware/src/shade/kernel/helium/span_helium.h; then
  echo "plant-helium: FAIL the sed found nothing to change in span_helium.h"; exit 1
fi
"$cc" "${arch[@]}" "${cflags[@]}" -c "$tmp/src/shade/gouraud/gouraud_incr.c" -o "$tmp/gouraud_incr.o" || exit 1
cp "$fwt/m55mve/lib-all-O2/libqshade.a" "$tmp/libqshade.a"
arm-none-eabi-ar r "$tmp/libqshade.a" "$tmp/gouraud_incr.o" 2>/dev/null || exit 1
img() { # img OUT SOURCE EXTRA...
  local out=$1 src=$2; shift 2
  "$cc" "${arch[@]}" "${cflags[@]}" -I"$fwt/gen" -Itests/firmware "$@" -nostdlib -Wl,--gc-sections -Llinker/cortex-m \
    -T linker/cortex-m/mps3-an547.ld -o "$out" linker/cortex-m/startup.c tests/firmware/fwt.c tests/firmware/sb_mesh.c \
    tests/firmware/semihost.c tests/firmware/libc_support.c "$src" "$tmp/libqshade.a" -lgcc
}
img "$tmp/test.elf" tests/firmware/image_test.c || exit 1
img "$tmp/simd-exact.elf" tests/firmware/image_simd_exact.c -I"$tmp/src/shade/kernel" || exit 1
caught=0
for spec in m55mve-planted:"$tmp/test.elf":qemu-system-arm:mps3-an547:full \
            m55mve-simd-exact-planted:"$tmp/simd-exact.elf":qemu-system-arm:mps3-an547:self; do
  if bash tests/firmware/run.sh "$tmp/out" "$host" "$spec" >"$tmp/log" 2>&1; then
    echo "plant-helium: FAIL planted fault not caught by ${spec%%:*}"; cat "$tmp/log"
  else
    caught=$((caught + 1))
    echo "plant-helium: caught by ${spec%%:*}: $(grep -m1 'FAIL' "$tmp/log")"
    [ "${spec%%:*}" = m55mve-planted ] && echo "plant-helium:   lines differing from the host's: $(diff "$tmp/out/run/host-full.txt" "$tmp/out/run/m55mve-planted.cmp" | grep -c '^>')"
    [ "${spec%%:*}" = m55mve-simd-exact-planted ] && grep -E '^(FAIL|info first)' "$tmp/out/run/m55mve-simd-exact-planted.txt" | sed 's/^/plant-helium:   /'
  fi
done
echo "plant-helium: $caught of 2 runs caught the planted fault"
[ $caught = 2 ]
