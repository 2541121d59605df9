#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Flash and RAM of a minimal build per product (docs/scene-cost.md, "What a scene pays for: a
# minimal build per product") against the full build, on Cortex-M0+ and M4 at -Os, with
# arm-none-eabi-gcc and the firmware libraries' flags (tests/firmware/firmware.mk:
# -ffreestanding -ffunction-sections -fdata-sections, the Makefile's warnings):
#   bash sim/bench/profile_size.sh [FW_DIR] [QSHADE_SIM]   (make bench-profile)
# For each product of tests/profile/products.sh: `qshade-sim profile` writes its
# qshade_config.h; the library is compiled with it per core; sim/bench/profile_image.c (the
# product's frame loop: auto through qs_scene_prepare / qs_scene_draw into bands) is linked
# with --gc-sections against it and against FW_DIR/CORE/lib-all-Os/libqshade.a (every
# default: the full build), so each image holds only what the product reaches. Counted
# (arm-none-eabi-size of the image): flash = text (code, rodata, vectors) + data (its initial
# values), RAM = data + bss (static; the stack is the linker script's and not counted). The
# image's own part (startup, main, the tetrahedron, the 240x16 or 160x16 band and z-buffer) is
# the same in both, so the difference is the library's. Writes build/bench/profile/profile-size.md.
set -euo pipefail
cd "$(dirname "$0")/../.."
fw=${1:-build/fw} sim=${2:-build/qshade-sim}
out=build/bench/profile
mkdir -p "$out"
warn=(-Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion -Wstrict-prototypes -Wmissing-prototypes
      -Wundef -Wcast-align -Wvla)
cflags=(-std=c11 -g -ffreestanding -nostdlib -ffunction-sections -fdata-sections -Werror "${warn[@]}"
        -Ifirmware/include -Ifirmware/config)
declare -A arch=([m0plus]="-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft" [m4]="-mcpu=cortex-m4 -mthumb -mfloat-abi=soft")
declare -A img=([logo]="-DIMG_W=240 -DIMG_H=240" [demo]="-DIMG_W=160 -DIMG_H=120")
targets=(m0plus m4)
command -v arm-none-eabi-gcc >/dev/null || { echo "bench-profile: arm-none-eabi-gcc not found (make deps)" >&2; exit 1; }
for t in "${targets[@]}"; do
  [ -f "$fw/$t/lib-all-Os/libqshade.a" ] || { echo "bench-profile: no $fw/$t/lib-all-Os/libqshade.a (make bench-profile)" >&2; exit 1; }
done
[ -x "$sim" ] || { echo "bench-profile: no $sim (make bench-profile)" >&2; exit 1; }
# shellcheck source=../../tests/profile/products.sh
source tests/profile/products.sh
flash() { arm-none-eabi-size "$1" | awk 'NR == 2 { print $1 + $2 }'; } # text + data
ram() { arm-none-eabi-size "$1" | awk 'NR == 2 { print $2 + $3 }'; }   # data + bss
fw_src=$(find firmware/src -name '*.c' | sort)
{
  echo "| product | core | flash, full build | minimal | saved | RAM, full build | minimal | saved |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|"
  for p in "${products[@]}"; do
    declare -n args="product_$p"
    "$sim" profile "${args[@]}" -o "$out/$p.h" >"$out/$p.log"
    for t in "${targets[@]}"; do
      w=$out/$p/$t
      rm -rf "$w"; mkdir -p "$w/obj"
      cfg=(-DQS_CONFIG_FILE="\"$PWD/$out/$p.h\"")
      # shellcheck disable=SC2086
      printf '%s\n' $fw_src | xargs -P 2 -I{} sh -c 'o="$1/obj/$(echo "$0" | tr / _).o"; shift; arm-none-eabi-gcc "$@" -c "$0" -o "$o"' \
        {} "$w" ${arch[$t]} -Os "${cflags[@]}" "${cfg[@]}"
      arm-none-eabi-ar rcs "$w/libqshade.a" "$w"/obj/*.o
      for b in full min; do
        if [ $b = full ]; then lib=$fw/$t/lib-all-Os/libqshade.a c=(); else lib=$w/libqshade.a c=("${cfg[@]}"); fi
        # shellcheck disable=SC2086
        arm-none-eabi-gcc ${arch[$t]} -Os "${cflags[@]}" "${c[@]}" ${img[$p]} -nostdlib -Wl,--gc-sections \
          -Llinker/cortex-m -T linker/cortex-m/generic.ld -Wl,-Map="$w/$b.elf.map" -o "$w/$b.elf" \
          linker/cortex-m/startup.c sim/bench/profile_image.c tests/firmware/libc_support.c "$lib" -lgcc
      done
      f0=$(flash "$w/full.elf") f1=$(flash "$w/min.elf") r0=$(ram "$w/full.elf") r1=$(ram "$w/min.elf")
      echo "| $p | $t | $f0 | $f1 | $((f0 - f1)) ($((100 * (f0 - f1) / f0)) %) | $r0 | $r1 | $((r0 - r1)) |"
    done
  done
  echo
  for p in "${products[@]}"; do
    echo "$p: $(grep -o '^#define QS_CFG_METHOD_[A-Z0-9_]* 1' "$out/$p.h" | awk '{print $2}' | sed 's/QS_CFG_METHOD_//' | tr '\n' ' ')"
  done
} | tee "$out/profile-size.md"
