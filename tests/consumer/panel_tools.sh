#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# qshade-panel and qshade-node as a Raspberry Pi user builds them: `make panel-tools` with
# WITH_PNG=0 WITH_ASSIMP=0 into a fresh build directory, so only a C compiler, libc and
# libgpiod are used. Proves from the build log, nm and ldd that no libpng or assimp header,
# symbol or library is involved, then runs what needs no hardware: --help and --version, the
# simulated panel writing PPM and matching a full-frame render (pattern, a procedural mesh, a
# .qsm blob), the refusals that name the missing library (.png output, a model file), and the
# Linux error paths of both tools (no SPI device, no CAN interface). About a minute on two cores.
#   bash tests/consumer/panel_tools.sh [BUILD_DIR]   (default: a temporary directory)
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
b=${1:-$tmp/b}
pass=0 fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "panel-tools: FAIL: $*"; }
if ! make -C "$root" --no-print-directory B="$b" WITH_PNG=0 WITH_ASSIMP=0 panel-tools >"$tmp/build.log" 2>&1; then
  tail -30 "$tmp/build.log"; echo "panel-tools: FAIL: make panel-tools WITH_PNG=0 WITH_ASSIMP=0 did not build"; exit 1
fi
# compile and link lines: no libpng or assimp flag, no warning
grep -E -- '-lpng|libpng|-lassimp|assimp/' "$tmp/build.log" && bad "the build log names libpng or assimp" || ok
grep -E 'warning:' "$tmp/build.log" && bad "the minimal build warns" || ok
# libqshade_linux.a whole, with nothing but libqshade.a, libc and libgpiod
printf 'int main(void) { return 0; }\n' >"$tmp/main.c"
cc -o "$tmp/linux-whole" "$tmp/main.c" -Wl,--whole-archive "$b/libqshade_linux.a" -Wl,--no-whole-archive \
  "$b/libqshade.a" -lgpiod 2>"$tmp/err" && ok || { bad "libqshade_linux.a needs more than libqshade.a, libc and libgpiod:"; cat "$tmp/err"; }
panel=$b/qshade-panel node=$b/qshade-node
for t in "$panel" "$node"; do
  n=$(basename "$t")
  syms=$(nm "$t" | awk '{print $NF}' | grep -E '^(png_|ai[A-Z]|_ZN6Assimp)' || true)
  [ -z "$syms" ] && ok || bad "$n has libpng/assimp symbols: $(echo $syms | head -c 200)"
  libs=$(ldd "$t" 2>&1 | grep -E 'libpng|libassimp|libz\.so|libstdc\+\+' || true)
  [ -z "$libs" ] && ok || bad "$n loads: $libs"
  grep -q 'libgpiod' <<<"$(ldd "$t")" && ok || bad "$n does not link libgpiod"
  "$t" --help >"$tmp/out" 2>&1 && grep -q '^usage: ' "$tmp/out" && ok || bad "$n --help"
  "$t" --version >"$tmp/out" 2>&1 && grep -q "^$n qshade [0-9]" "$tmp/out" && ok || bad "$n --version: $(cat "$tmp/out")"
done

run() { # run RC DESC -- cmd...   (60 s at most)
  local want=$1 desc=$2; shift 3
  timeout 60 "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  [ "$rc" = "$want" ] && ok || { bad "$desc: exit $rc, wanted $want"; cat "$tmp/out" "$tmp/err"; }
}
has_out() { grep -qE -e "$1" "$tmp/out" && ok || { bad "$2: stdout lacks /$1/"; cat "$tmp/out"; }; }
has_err() { grep -qE -e "$1" "$tmp/err" && ok || { bad "$2: stderr lacks /$1/"; cat "$tmp/err"; }; }
is_ppm() { # is_ppm FILE W H: a binary P6 of W x H, maxval 255, nothing after the pixels
  [ "$(head -c 2 "$1")" = P6 ] && [ "$(stat -c %s "$1")" = $(( ${#3} + ${#2} + 9 + $2 * $3 * 3 )) ]
}
# simulated panel, PPM out: glass equal to the framebuffer render
run 0 "pattern" -- "$panel" --panel st7789:240x320 --rotate 90 --pattern --sim "$tmp/p.ppm" --check --band 7
has_out "^check: glass equals the framebuffer render \(0 of" "pattern check"
is_ppm "$tmp/p.ppm" 320 240 && ok || bad "p.ppm is not a 320x240 P6 ($(stat -c %s "$tmp/p.ppm") bytes)"
run 0 "torus" -- "$panel" --panel ili9341:240x320 --mesh torus --method phong --frames 2 --sim "$tmp/t.ppm" --check
has_out "^check: glass equals" "torus check"
# a .qsm blob, written by the host pieces of the same minimal build
cat >"$tmp/mkblob.c" <<'C'
#include "mesh.h"
#include <stdio.h>
int main(int argc, char **argv)
{
    qsim_mesh m;
    char err[256];
    if (argc != 2 || qsim_mesh_sphere(12, 16, true, &m) != 0) return 2;
    if (qsim_mesh_write_blob(&m, argv[1], err, sizeof err) != 0) { fprintf(stderr, "%s\n", err); return 1; }
    qsim_mesh_free(&m);
    return 0;
}
C
cc -std=c11 -I"$root/sim" -I"$root/firmware/include" -o "$tmp/mkblob" "$tmp/mkblob.c" "$b/libqshade_host.a" "$b/libqshade.a" -lm \
  && "$tmp/mkblob" "$tmp/ball.qsm" && ok || bad "a blob from libqshade_host.a"
run 0 "blob mesh" -- "$panel" --panel gc9a01:240x240 --mesh "$tmp/ball.qsm" --method gouraud-incr --sim "$tmp/s.ppm" --check
has_out "^check: glass equals" "blob mesh check"
# what this build lacks, said by name (an output name is checked with the arguments: exit 2)
run 2 "png output" -- "$panel" --panel st7789:240x320 --pattern --sim "$tmp/x.png"
has_err "x\.png'.*\.png needs libpng, which this build lacks" "png refusal"
[ ! -e "$tmp/x.png" ] && ok || bad "a refused .png was still created"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"$tmp/tri.obj"
run 1 "model file" -- "$panel" --panel st7789:240x320 --mesh "$tmp/tri.obj" --sim "$tmp/x.ppm"
has_err "tri\.obj: reading model files .* needs assimp, which this build lacks" "model refusal"
run 1 "missing model" -- "$panel" --panel st7789:240x320 --mesh "$tmp/none.obj" --sim "$tmp/x.ppm"
has_err "none\.obj: No such file or directory" "missing model message"
# Linux error paths (hal/linux from libqshade_linux.a)
run 1 "missing spidev" -- "$panel" --panel st7789:240x320 --pattern --spi /dev/spidev9.9 --gpiochip gpiochip0 --dc 25
has_err "^qshade-panel: /dev/spidev9\.9: No such file or directory" "missing spidev message"
run 1 "node no can" -- "$node" --can qsnocan0 --node 5 --sim "$tmp/n.ppm"
has_err "qshade-node: (this kernel has no SocketCAN|qsnocan0: no such interface)" "node names the problem"
run 1 "node no isotp" -- "$node" --can qsnocan0 --node 5 --sim "$tmp/n.ppm" --isotp-kernel
has_err "qshade-node: .*(no ISO-TP sockets|qsnocan0: no such interface)" "node (kernel ISO-TP) names the problem"
run 2 "node bad node" -- "$node" --can qsnocan0 --node 200 --sim "$tmp/n.ppm"

echo "panel-tools: $pass passed, $fail failed (minimal build: $(basename "$panel"), $(basename "$node"); libc + libgpiod only)"
[ "$fail" = 0 ]
