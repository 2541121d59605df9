#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make size: flash and RAM of the size images (image_size.c, -Os) per target and profile, and
# of the test image on the STM32F411 board map. Flash = .vectors + .text + .rodata + .data load
# image; RAM = .data + .bss (static; the stack comes on top: the test images report their
# high-water mark, about 4 KB). "lib" = the part of flash from libqshade.a, "gcc" = from
# libgcc (division, 64-bit multiply), from the link maps. Writes OUT/size-table.md.
#   size.sh OUT "CPUS" "PROFILES"
set -euo pipefail
out=$1 cpus=$2 profiles=$3
table=$out/size-table.md
# flash of the input sections in FLASH-placed output sections, by origin (lib, libgcc, other)
split_map() {
  awk '
    /^Linker script and memory map/ { on = 1; next }
    !on { next }
    /^\.(vectors|text|rodata|data|ARM\.exidx)/ { sec = 1; next }
    /^\.(bss|comment|debug|ARM\.attributes|riscv\.attributes)/ || /^\/DISCARD\// { sec = 0; next }
    /^[^ ]/ && !/^\.(vectors|text|rodata|data|ARM\.exidx)/ { sec = 0 }
    sec && /^ +(\.[^ ]+ +)?0x[0-9a-f]+ +0x[0-9a-f]+ +[^ ]/ {
      n = split($0, f, " "); size = strtonum_(f[n - 1]); file = f[n]
      if (file ~ /libqshade\.a/) lib += size; else if (file ~ /libgcc\.a/) gcc += size
    }
    function strtonum_(h,    i, c, v) { v = 0; h = tolower(h); sub(/^0x/, "", h)
      for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; v = v * 16 + c }
      return v }
    END { printf "%d %d\n", lib, gcc }' "$1"
}
row() { # elf -> "flash ram lib gcc"
  local elf=$1 sz
  case $elf in */rv32/*) sz=riscv64-unknown-elf-size ;; *) sz=arm-none-eabi-size ;; esac
  read -r text data bss _ < <("$sz" "$elf" | tail -1)
  read -r lib gcc < <(split_map "$elf.map")
  echo "$((text + data)) $((data + bss)) $lib $gcc"
}
{
  echo "| target | profile | app | flash B | of which lib | of which libgcc | RAM B (static) |"
  echo "|---|---|---|---:|---:|---:|---:|"
  for c in $cpus; do
    for p in $profiles; do
      for k in 2d 3d; do
        read -r fl ram lib gcc < <(row "$out/$c/size-$p-$k.elf")
        echo "| $c | $p | $k | $fl | $lib | $gcc | $ram |"
      done
    done
  done
  read -r fl ram lib gcc < <(row "$out/stm32f411/test.elf")
  echo "| stm32f411 (M4 board map) | all | test image (-O2, sphere-bench mesh 28 KB) | $fl | $lib | $gcc | $ram |"
} | tee "$table"
# the compact form kept in README.md: flash / RAM bytes, profile x app rows, target columns
awk -F'|' -v cpus="$cpus" 'NR > 2 && $2 !~ /stm32/ {
    for (i = 2; i <= 8; i++) gsub(/ /, "", $i)
    key = $3 " " $4; if (!(key in seen)) { seen[key] = 1; keys[++n] = key }
    v[key, $2] = $5 " / " $8
  }
  END {
    nt = split(cpus, ts, " ")
    printf "| profile | app |"; for (j = 1; j <= nt; j++) printf " %s |", ts[j]; printf "\n|---|---|"
    for (j = 1; j <= nt; j++) printf "---:|"; printf "\n"
    for (i = 1; i <= n; i++) {
      split(keys[i], q, " "); printf "| %s | %s |", q[1], q[2]
      for (j = 1; j <= nt; j++) printf " %s |", v[keys[i], ts[j]]; printf "\n"
    }
  }' "$table" >"$out/size-readme.md"
echo "size: flash / static RAM in bytes (README form, $out/size-readme.md):"
cat "$out/size-readme.md"
g=$(awk -F'|' '$2 ~ /m0plus/ && $3 ~ /gouraud/ && $4 ~ /2d/ {gsub(/ /, "", $5); print $5}' "$table")
echo "size: Gouraud-only profile on Cortex-M0+ (2-D draw calls): $g B flash (target: < 8192 B)$([ "$g" -lt 8192 ] && echo ", met" || echo ", NOT met")"
