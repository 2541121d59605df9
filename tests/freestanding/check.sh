#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Proof that firmware/ is freestanding, integer-only and heap-free:
#  (a) every source compiles for the host with -ffreestanding -nostdlib -mgeneral-regs-only
#      -Wpedantic
#      -Werror (any float/double use is a compile error there);
#  (b) every source compiles for Cortex-M0+ soft-float and links into an image with libgcc only
#      (an undefined symbol = a libc or heap dependency), and the image holds no soft-float
#      helper (__aeabi_f*, __aeabi_d*, __*sf*, __*df*) and no malloc/free/calloc/realloc/sbrk.
# Usage: check.sh [EXTRA_SOURCE...]   (extra sources: used by plant_test.sh)
# Env: M0_OPT (default -O2), SKIP_HOST=1 skips (a); QS_CONFIG_FILE (optional profile header), OUT (work dir, default build/freestanding).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${OUT:-build/freestanding}
rm -rf "$out"; mkdir -p "$out/host" "$out/m0"
mapfile -t srcs < <(find firmware/src -name "*.c" | sort); srcs+=("$@")
inc=(-Ifirmware/include -Ifirmware/config)
cfg=()
[ -n "${QS_CONFIG_FILE:-}" ] && cfg=("-DQS_CONFIG_FILE=\"$QS_CONFIG_FILE\"")
warn=(-Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion -Wstrict-prototypes
      -Wmissing-prototypes -Wundef -Wcast-align -Wvla -Wpedantic -Werror)
fail=0

for s in "${srcs[@]}"; do
  [ -n "${SKIP_HOST:-}" ] && break  # plant_test.sh: reach the image check
  o="$out/host/$(echo "$s" | tr / _).o"
  gcc -std=c11 -O2 -ffreestanding -nostdlib -mgeneral-regs-only "${warn[@]}" "${inc[@]}" "${cfg[@]}" \
      -c "$s" -o "$o" 2>"$o.log" || { echo "check-freestanding: host build failed: $s"; cat "$o.log"; fail=1; }
done

m0=(-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft -std=c11 ${M0_OPT:--O2} -ffreestanding -nostdlib
    -ffunction-sections -fdata-sections)
objs=()
for s in "${srcs[@]}" linker/cortex-m/startup.c tests/freestanding/image_main.c; do
  o="$out/m0/$(echo "$s" | tr / _).o"
  arm-none-eabi-gcc "${m0[@]}" "${warn[@]}" "${inc[@]}" "${cfg[@]}" -c "$s" -o "$o" 2>"$o.log" \
    || { echo "check-freestanding: cortex-m0+ build failed: $s"; cat "$o.log"; fail=1; }
  objs+=("$o")
done
[ $fail = 0 ] || exit 1

img="$out/m0/check.elf"
if ! arm-none-eabi-gcc "${m0[@]}" -L linker/cortex-m -T linker/cortex-m/generic.ld -Wl,--no-gc-sections "${objs[@]}" \
      -lgcc -o "$img" 2>"$out/m0/link.log"; then
  undef=$(grep -o "undefined reference to \`[^']*'" "$out/m0/link.log" | sort -u | sed "s/undefined reference to //")
  echo "check-freestanding: the firmware needs symbols outside libgcc (libc or heap): ${undef:-see log}"
  head -20 "$out/m0/link.log"
  exit 1
fi
bad=$(arm-none-eabi-nm "$img" | awk '{print $NF}' |
      grep -E '^(__aeabi_[fd]|__.*[sd]f[0-9]?(i|si|di)?[0-9]?$|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord|fix|fixuns|float|floatun|extend|trunc)[sdt]f|_?(malloc|free|calloc|realloc|_?sbrk)$)' || true)
if [ -n "$bad" ]; then
  echo "check-freestanding: forbidden symbols in the Cortex-M0+ image:"; echo "$bad"; exit 1
fi
echo "check-freestanding: OK (${#srcs[@]} sources; host -mgeneral-regs-only and Cortex-M0+ image clean)"
arm-none-eabi-size "$img" | tail -1 | awk '{printf "check-freestanding: M0+ image text %d B, data %d B, bss %d B\n", $1, $2, $3}'
