#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Flash and RAM of the authenticated mode (docs/protocol-auth.md, "Cost") on Cortex-M0+ and M4,
# at -Os and -O2, with arm-none-eabi-gcc and the firmware libraries' flags (tests/firmware/
# firmware.mk: -ffreestanding -ffunction-sections -fdata-sections, the Makefile's warnings):
#   bash sim/bench/auth_size.sh [FW_DIR]     (make bench-auth-size; FW_DIR default build/fw)
# Needs FW_DIR/{m0plus,m4}/lib-all-{Os,O2}/libqshade.a (built with QS_CFG_PROTO_AUTH 1, the
# default; make bench-auth-size builds them). Prints and writes build/bench/auth-size/auth-size.md:
#  1. objects: flash (text + rodata + data, arm-none-eabi-size) of auth.o, cmac.o and aes128.o,
#     and of proto.o and node.o compiled with QS_CFG_PROTO_AUTH 0 and 1; the mode's sum;
#  2. a node image (sim/bench/auth_node_image.c: qs_node, one band, a stub CAN driver) linked
#     with --gc-sections against each: flash and static RAM, plain vs authenticated, i.e. only
#     what a node reaches;
#  3. sizeof the node's structs with QS_CFG_PROTO_AUTH 0 and 1 on these 32-bit targets, and
#     what the caller holds besides (qs_cmac_key, qs_auth_cfg).
set -euo pipefail
cd "$(dirname "$0")/../.."
fw=${1:-build/fw}
out=build/bench/auth-size
mkdir -p "$out"
warn=(-Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion -Wstrict-prototypes -Wmissing-prototypes
      -Wundef -Wcast-align -Wvla)
cflags=(-std=c11 -g -ffreestanding -nostdlib -ffunction-sections -fdata-sections "${warn[@]}"
        -Ifirmware/include -Ifirmware/config)
declare -A arch=([m0plus]="-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft" [m4]="-mcpu=cortex-m4 -mthumb -mfloat-abi=soft")
targets=(m0plus m4) opts=(-Os -O2)
for t in "${targets[@]}"; do for o in "${opts[@]}"; do
  [ -f "$fw/$t/lib-all$o/libqshade.a" ] || { echo "bench-auth-size: no $fw/$t/lib-all$o/libqshade.a (make bench-auth-size)" >&2; exit 1; }
done; done
command -v arm-none-eabi-gcc >/dev/null || { echo "bench-auth-size: arm-none-eabi-gcc not found (make deps)" >&2; exit 1; }

flash() { arm-none-eabi-size "$@" | awk 'NR > 1 { s += $1 + $2 } END { print s }'; } # text + data
ram() { arm-none-eabi-size "$1" | awk 'NR == 2 { print $2 + $3 }'; }                  # data + bss

{
  echo "| target | opt | auth.o | cmac.o | aes128.o | proto.o, AUTH 0 -> 1 | node.o, AUTH 0 -> 1 | the mode's objects |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|"
  for t in "${targets[@]}"; do for o in "${opts[@]}"; do
    lib=$fw/$t/lib-all$o/firmware/src w=$out/$t$o
    mkdir -p "$w"
    # the protocol node without the mode: the only sources QS_CFG_PROTO_AUTH changes (proto.c
    # by #if, node.c by qs_proto_node's layout); the rest of the library is the same object
    for s in proto node; do
      # shellcheck disable=SC2086
      arm-none-eabi-gcc ${arch[$t]} "$o" "${cflags[@]}" -DQS_CFG_PROTO_AUTH=0 -c firmware/src/proto/$s.c -o "$w/${s}0.o"
    done
    a=$(flash "$lib/auth/auth.o") c=$(flash "$lib/cmac/cmac.o") e=$(flash "$lib/cmac/aes128.o")
    p0=$(flash "$w/proto0.o") p1=$(flash "$lib/proto/proto.o")
    n0=$(flash "$w/node0.o") n1=$(flash "$lib/proto/node.o")
    printf '| %s | %s | %d | %d | %d | %d -> %d (%+d) | %d -> %d (%+d) | %d |\n' "$t" "$o" "$a" "$c" "$e" "$p0" "$p1" \
      $((p1 - p0)) "$n0" "$n1" $((n1 - n0)) $((a + c + e + p1 - p0 + n1 - n0))
  done; done
  echo
  echo "| target | opt | node image flash, plain | authenticated | added | static RAM, plain | authenticated | added |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|"
  for t in "${targets[@]}"; do for o in "${opts[@]}"; do
    w=$out/$t$o
    for m in 0 1; do
      objs=()
      [ $m = 0 ] && objs=("$w/proto0.o" "$w/node0.o") # ahead of the archive: its proto.o, node.o stay out
      # shellcheck disable=SC2086
      arm-none-eabi-gcc ${arch[$t]} "$o" "${cflags[@]}" -DQS_CFG_PROTO_AUTH=$m -nostdlib -Wl,--gc-sections \
        -Llinker/cortex-m -T linker/cortex-m/generic.ld -Wl,-Map="$w/node$m.elf.map" -o "$w/node$m.elf" \
        linker/cortex-m/startup.c sim/bench/auth_node_image.c tests/firmware/libc_support.c "${objs[@]}" \
        "$fw/$t/lib-all$o/libqshade.a" -lgcc
    done
    if [ "$(arm-none-eabi-nm "$w/node0.elf" | grep -c ' qs_auth_\| qs_cmac_\| qs_aes128_' || true)" != 0 ]; then
      echo "bench-auth-size: the plain node image links authentication code" >&2; exit 1
    fi
    f0=$(flash "$w/node0.elf") f1=$(flash "$w/node1.elf") r0=$(ram "$w/node0.elf") r1=$(ram "$w/node1.elf")
    echo "| $t | $o | $f0 | $f1 | +$((f1 - f0)) | $r0 | $r1 | +$((r1 - r0)) |"
  done; done
  echo
  echo "| target | qs_proto_node, AUTH 0 | AUTH 1 | of which qs_auth_rx | qs_node, AUTH 0 | AUTH 1 | qs_cmac_key | qs_auth_cfg |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|"
  for t in "${targets[@]}"; do
    declare -A sz=()
    for m in 0 1; do
      # each struct's size as the size of an array symbol (nm -S), no need to run target code
      # shellcheck disable=SC2086
      arm-none-eabi-gcc ${arch[$t]} -O2 "${cflags[@]}" -DQS_CFG_PROTO_AUTH=$m -x c -c -o "$out/sizeof-$t-$m.o" - <<'EOF'
#include "qshade/proto.h"
char sz_proto_node[sizeof(qs_proto_node)], sz_node[sizeof(qs_node)], sz_auth_rx[sizeof(qs_auth_rx)],
    sz_cmac_key[sizeof(qs_cmac_key)], sz_auth_cfg[sizeof(qs_auth_cfg)];
EOF
      while read -r _ size _ name; do sz[$name$m]=$((16#$size)); done < <(arm-none-eabi-nm -S "$out/sizeof-$t-$m.o" | grep ' sz_')
    done
    echo "| $t | ${sz[sz_proto_node0]} | ${sz[sz_proto_node1]} (+$((sz[sz_proto_node1] - sz[sz_proto_node0]))) | ${sz[sz_auth_rx1]} | ${sz[sz_node0]} | ${sz[sz_node1]} | ${sz[sz_cmac_key1]} | ${sz[sz_auth_cfg1]} |"
    unset sz
  done
} | tee "$out/auth-size.md"
