#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# make count-arm64: aarch64 instructions per covered pixel of sphere-bench (frame 0, 320x240,
# gouraud-incr, z-buffer, 15 bands) with the NEON span heads and with QS_CFG_SHADE_SIMD 0 (the
# same compiler and flags), counted under qemu-aarch64 with the count plugin
# (tests/firmware/count_plugin.c; QEMU counts instructions, not cycles).
#   count.sh OUT_DIR PLUGIN.so COUNT_NEON COUNT_PORTABLE   (env A64_RUNNER, A64_NM as run.sh's)
# Columns per format: frame (prepare + clears + draws) and draw (the 15 bands' draw calls) per
# covered px, and "incr body": the instructions executed inside qs_incr_draw (the walker,
# inlined there: rows, span starts, the pixel loops and the NEON head; not the plane setup
# or the scene's per-triangle work), per covered px. The two builds' frames must be equal
# (the CRCs of the S lines). Writes OUT_DIR/count-table.md.
set -euo pipefail
out=$1 plugin=$2
Q=${A64_RUNNER:-qemu-aarch64 -L /usr/aarch64-linux-gnu} NM=${A64_NM:-aarch64-linux-gnu-nm}
mkdir -p "$out"
for v in neon portable; do
  elf=$([ $v = neon ] && echo "$3" || echo "$4")
  sym() { "$NM" -S "$elf" | awk -v s="$1" '$NF == s { print $1, $2; exit }'; }
  read -r b _ <<<"$(sym count_mark_begin)"; read -r e _ <<<"$(sym count_mark_end)"
  read -r lo sz <<<"$(sym qs_incr_draw)"
  [ -n "$b" ] && [ -n "$e" ] && [ -n "$lo" ] || { echo "count-arm64: symbols missing in $elf"; exit 1; }
  hi=$(printf '0x%x' $((0x$lo + 0x$sz)))
  $Q -plugin "$plugin,begin=0x$b,end=0x$e,range=0x$lo:$hi,out=$out/$v.plugin" "$elf" >"$out/$v.notes"
  paste -d' ' <(grep '^R ' "$out/$v.notes") <(grep -v '^total' "$out/$v.plugin") >"$out/$v.count"
  grep '^S ' "$out/$v.notes" >"$out/$v.frames"
  echo "$(( 0x$sz )) $v" >"$out/$v.size"
done
cmp -s "$out/neon.frames" "$out/portable.frames" || { echo "count-arm64: FAIL the NEON and portable frames differ"; exit 1; }
table="$out/count-table.md"
{
  echo "| format | build | frame insns | /px | draw insns | /px | incr body insns | /px | qs_incr_draw B |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
  for f in rgb565be rgb565le rgb888; do
    for v in portable neon; do
      awk -v f=$f -v v=$v -v size="$(cut -d' ' -f1 "$out/$v.size")" '
        $2 == "empty" { e = $3; er = $4; next }
        $2 == f { ins = $7 - e; rg = $8 - er; all += ins; if ($3 == "draw") { d += ins; r += rg; px += $5 } }
        END { printf "| %s | %s | %d | %.1f | %d | %.1f | %d | %.1f | %d |\n", f, v, all, all / px, d, d / px, r, r / px, size }' \
        "$out/$v.count"
    done
  done
} | tee "$table"
echo "count-arm64: the frames of both builds are equal ($(wc -l <"$out/neon.frames") formats, $(awk '{print $4}' "$out/neon.frames" | head -1) covered px each)"
