#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Host (x86-64) instruction counts of qshade/auth.h, counted by callgrind:
#   bash sim/bench/callgrind_auth.sh [LIBQSHADE_A]     (make bench-auth; default build/libqshade.a)
# Builds sim/bench/auth_cost.c against the optimized library (-O2) and runs one call per case
# under valgrind --tool=callgrind --toggle-collect=measure: open of a valid message, of a
# forged one (tag changed, CRC fixed) and of a corrupted one (CRC refuses), and seal, with the
# default 8-byte tag: records of 16, 47 (a 64-byte message), 64 and 256 bytes, forgeries of 0
# (the smallest message), 2 and 45 (the most AES blocks per bus second on classic CAN and CAN
# FD: sim/bench/auth_bus.c) and 64, at floor 0 (forged) and at 2^32 + 100 (forged2: the tag
# tried twice). Prints a markdown table; outputs in build/bench/auth/.
set -euo pipefail
cd "$(dirname "$0")/../.."
lib=${1:-build/libqshade.a}
out=build/bench/auth
command -v valgrind >/dev/null || { echo "bench-auth: valgrind not found (apt-get install valgrind)" >&2; exit 1; }
[ -f "$lib" ] || { echo "bench-auth: no $lib (make $lib)" >&2; exit 1; }
mkdir -p "$out"
${CC:-cc} -std=c11 -O2 -g -Wall -Wextra -Werror -Ifirmware/include -Ifirmware/config sim/bench/auth_cost.c "$lib" -o "$out/auth_cost"
echo "| call | records | message | x86-64 instructions | AES blocks |"
echo "|---|---:|---:|---:|---:|"
declare -A lens=([open]="16 47 64 256" [forged]="0 2 45 64" [forged2]="0 2 45 64" [crc]="64" [seal]="16 47 64 256")
for op in open forged forged2 crc seal; do
  for len in ${lens[$op]}; do
    f="$out/callgrind.out.$op.$len"
    valgrind --tool=callgrind --toggle-collect=measure --callgrind-out-file="$f" \
      "$out/auth_cost" "$op" "$len" >"$out/run.$op.$len.txt" 2>"$out/valgrind.$op.$len.log" ||
      { echo "bench-auth: $op $len failed, see $out/valgrind.$op.$len.log" >&2; exit 1; }
    ir=$(awk '/^totals:/ { print $2 }' "$f")
    msg=$((len + 17))
    case $op in
      crc) blocks=0 ;;
      seal) blocks=$(((len + 15 + 15) / 16)) ;;
      forged2) blocks=$((2 * ((msg + 6 - 8 + 15) / 16))) ;;
      *) blocks=$(((msg + 6 - 8 + 15) / 16)) ;;
    esac
    echo "| $op | $len | $msg | $ir | $blocks |"
  done
done
