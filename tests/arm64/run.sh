#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# test-arm64: the aarch64 cross build (tests/arm64/arm64.mk) run under qemu-user against the x86
# build, every output compared byte for byte.
#   run.sh A64_DIR X86_FWT_HOST X86_PANEL X86_MESH
# env: A64_RUNNER (the emulator command, e.g. "qemu-aarch64 -L /usr/aarch64-linux-gnu"), A64_CC, A64_NM;
# A64_PARTS (default "lib simd fwt panel"), A64_FWT_MODES (default "--check --small"; "list": no option) and
# A64_METHODS (default every method of qshade/methods.def) narrow the run (plant_test.sh);
# A64_OUT: where the outputs go (default A64_DIR/run, emptied first).
#  1. libqshade.a (aarch64, -ffreestanding) needs no symbol from outside at all; libqshade_linux.a
#     links whole with libqshade.a and libc alone (no libgpiod: see gpio_none.c).
#  1b. simd-exact (simd_exact.c): the NEON span head + the portable loop equal the portable loop
#     alone, span by span (every format, depth test on and off, 1..64 px, unaligned starts).
#  2. qshade-fwt-host (NEON heads), qshade-fwt-host-small (QS_CFG_SHADE_FUSED_LOOPS 0) and
#     qshade-fwt-host-portable (QS_CFG_SHADE_SIMD 0) under qemu: --check
#     (the whole list, and the host checks of sphere-bench) and --small (the micro:bit list) equal
#     the x86 qshade-fwt-host's line for line, exit status 0 both.
#  3. qshade-panel under qemu and on x86, the same commands: the simulated panel (--sim PPM with
#     --check) with the HAL stream recorded (--dump QSPD, --mosi bytes), every method, across the
#     panels, rotations, mirrors, band heights and 1 or 2 buffers; the test pattern; a .qsm blob;
#     --decode of the x86 dump; the spidev error path. Exit status, stdout, stderr, the PPM, the
#     QSPD and the MOSI files must be equal.
set -uo pipefail
abs() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }
a64=$(abs "$1") x_fwt=$(abs "$2") x_panel=$(abs "$3") x_mesh=$(abs "$4")
Q=${A64_RUNNER:-qemu-aarch64 -L /usr/aarch64-linux-gnu}
CC64=${A64_CC:-aarch64-linux-gnu-gcc} NM64=${A64_NM:-aarch64-linux-gnu-nm}
out=${A64_OUT:-$a64/run}
rm -rf "$out" && mkdir -p "$out"
fail=0
t_all=$(date +%s%N)
bad() { echo "test-arm64: FAIL $*"; fail=1; }

parts=" ${A64_PARTS:-lib simd fwt panel} "
lib=$a64/libqshade.a
# ---- 1. libraries ---------------------------------------------------------------------------
if [[ $parts == *" lib "* ]]; then
need=$(comm -23 <("$NM64" -u "$lib" | awk 'NF && $NF !~ /:$/ {print $NF}' | sort -u) \
                <("$NM64" --defined-only "$lib" | awk 'NF == 3 {print $3}' | sort -u))
[ -z "$need" ] && echo "test-arm64: ok   libqshade.a (aarch64, -ffreestanding): needs no outside symbol" \
  || bad "libqshade.a (aarch64) needs:" $need
printf 'int main(void) { return 0; }\n' >"$out/main.c"
if "$CC64" -o "$out/linux-whole" "$out/main.c" -Wl,--whole-archive "$a64/libqshade_linux.a" -Wl,--no-whole-archive \
     "$lib" 2>"$out/linux-whole.err"; then
  echo "test-arm64: ok   libqshade_linux.a (aarch64; spidev, SocketCAN, CAN_ISOTP, time) links whole with libqshade.a and libc"
else
  bad "libqshade_linux.a (aarch64) needs more than libqshade.a and libc: $(head -5 "$out/linux-whole.err")"
fi
fi

# ---- 1b. the SIMD head against the portable loop -----------------------------------------------
if [[ $parts == *" simd "* ]]; then
  if timeout 120 $Q "${A64_SIMD_EXACT:-$a64/simd-exact}" >"$out/simd-exact.txt" 2>&1; then
    cat "$out/simd-exact.txt"
  else
    bad "simd-exact: $(head -3 "$out/simd-exact.txt")"
  fi
fi

# ---- 2. the firmware test set's host program ---------------------------------------------------
[[ $parts == *" fwt "* ]] || A64_FWT_MODES=" "
for mode in ${A64_FWT_MODES:---check --small}; do
  args=(); [ $mode = list ] || args=("$mode")
  "$x_fwt" "${args[@]}" >"$out/fwt-x86$mode.txt"; rc_x=$?
  n=$(grep -vc '^end ' "$out/fwt-x86$mode.txt")
  for prog in qshade-fwt-host qshade-fwt-host-small qshade-fwt-host-portable; do
    t0=$(date +%s%N)
    timeout 120 $Q "$a64/$prog" "${args[@]}" >"$out/fwt-a64-$prog$mode.txt" 2>"$out/fwt-a64-$prog$mode.err"; rc=$?
    ms=$((($(date +%s%N) - t0) / 1000000))
    if [ $rc_x != 0 ] || [ $rc != 0 ]; then
      bad "$prog $mode: exit status $rc (x86: $rc_x) $(head -3 "$out/fwt-a64-$prog$mode.err")"
    elif ! cmp -s "$out/fwt-x86$mode.txt" "$out/fwt-a64-$prog$mode.txt"; then
      bad "$prog $mode: checksums differ from x86's:"; diff "$out/fwt-x86$mode.txt" "$out/fwt-a64-$prog$mode.txt" | head -10
    else
      echo "test-arm64: ok   $prog $mode: $n checksum lines equal x86's, ${ms} ms under qemu"
    fi
  done
done

# ---- 3. qshade-panel ---------------------------------------------------------------------------
if [[ $parts == *" panel "* ]]; then
"$x_mesh" sphere:24:24:rgb --blob "$out/ball.qsm" >/dev/null || bad "qshade-mesh --blob"
n_panel=0 n_panel_bad=0 n_bytes=0
# same NAME WANT_RC ARGS...: run both builds in their own directory (OUT = a file name there)
same() {
  local name=$1 want=$2; shift 2
  local d
  for d in x86 a64; do
    mkdir -p "$out/panel-$d/$name"
    local runner=("$x_panel")
    [ $d = a64 ] && runner=($Q "$a64/qshade-panel")
    (cd "$out/panel-$d/$name" && timeout 120 "${runner[@]}" "$@" >stdout 2>stderr; echo $? >rc)
  done
  local rc_x rc_a
  rc_x=$(cat "$out/panel-x86/$name/rc") rc_a=$(cat "$out/panel-a64/$name/rc")
  if [ "$rc_x" != "$want" ] || [ "$rc_a" != "$want" ]; then
    bad "qshade-panel $name: exit status x86 $rc_x, aarch64 $rc_a, wanted $want: $(head -2 "$out/panel-a64/$name/stderr")"
    n_panel_bad=$((n_panel_bad + 1))
  elif ! diff -r "$out/panel-x86/$name" "$out/panel-a64/$name" >"$out/panel-$name.diff"; then
    bad "qshade-panel $name: outputs differ:"; head -10 "$out/panel-$name.diff"
    n_panel_bad=$((n_panel_bad + 1))
  else
    n_panel=$((n_panel + 1))
    n_bytes=$((n_bytes + $(cat "$out/panel-a64/$name"/* | wc -c)))
  fi
}
rec=(--dump s.qspd --mosi s.bin)
panels=("st7789:240x320" "ili9341:240x320 --rotate 90" "gc9a01:240x240 --mirror x" "st7789:135x240 --rotate 270"
        "st7789:172x320 --rotate 180 --mirror xy" "st7789:240x240 --bgr 1 --invert 0")
meshes=(torus sphere cube "$out/ball.qsm")
bands=("" "--band 7" "--buffers 1" "--band 1 --buffers 1")
methods=${A64_METHODS:-$(sed -n 's/^QS_METHOD_DEF([A-Z0-9_]*, *[0-9]*, *"\([a-z0-9-]*\)".*/\1/p' \
          "$(dirname "$0")/../../firmware/include/qshade/methods.def")}
[ -n "$methods" ] || bad "no method list (firmware/include/qshade/methods.def)"
i=0
for m in $methods; do
  # shellcheck disable=SC2206
  p=(${panels[$((i % ${#panels[@]}))]}) b=(${bands[$((i % ${#bands[@]}))]})
  same "$m" 0 --panel "${p[@]}" --mesh "${meshes[$((i % ${#meshes[@]}))]}" --method "$m" --frames 2 "${b[@]}" \
    --sim s.ppm --check "${rec[@]}"
  i=$((i + 1))
done
same pattern 0 --panel st7789:240x320 --rotate 90 --pattern --frames 3 --band 7 --sim s.ppm --check "${rec[@]}"
same pattern-gc9a01 0 --panel gc9a01:240x240 --pattern --buffers 1 --sim s.ppm --check "${rec[@]}"
# the x86 dump replayed by both (same glass, same counts)
same decode 0 --decode "$out/panel-x86/pattern/s.qspd" --panel st7789:240x320 --rotate 90 --sim d.ppm
# the real-hardware path up to the missing device: spidev's open fails first, the same way
same no-spidev 1 --spi /nonexistent/spidev0.0 --gpiochip gpiochip0 --dc 25 --panel st7789:240x320 --pattern
[ $n_panel_bad = 0 ] && echo "test-arm64: ok   qshade-panel: $n_panel runs, exit status, stdout, stderr and every" \
     "file (PPM, QSPD, MOSI) equal to x86's ($n_bytes bytes compared)"
fi
echo "test-arm64: $([ $fail = 0 ] && echo "all checks passed" || echo FAILED) ($((($(date +%s%N) - t_all) / 1000000)) ms)"
exit $fail
