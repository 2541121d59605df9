#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# qshade cross-built for Cortex-M4 the way an outside project does it, in a temporary
# directory outside the repository: a CMake project that add_subdirectory()s qshade with
# cmake/arm-none-eabi-cortex-m4.cmake and links tests/consumer/cortex_m_main.c with
# qshade::cortex_m and -T generic.ld; the same program linked again by one arm-none-eabi-gcc
# line with -L linker/cortex-m; then QSHADE_FLOAT_ABI=hard. Checks: libqshade.a is ARM code
# that needs nothing but libgcc (no libc, no heap, no soft-float helper: tests/firmware/
# check_images.sh), carries the float ABI asked for, and with hard float holds no FPU
# arithmetic (data moves through FPU registers are allowed: startup.c enables the FPU); the
# images start at qs_reset_handler with the vector table at 0, and run under
# QEMU (mps2-an386) to exit status 0 (skipped without qemu-system-arm). About two minutes.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
for t in cmake arm-none-eabi-gcc; do
  command -v $t >/dev/null || { echo "cortex-m: skipped: $t not installed (make deps)"; exit 0; }
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
case $tmp in "$root"/*) echo "cortex-m: the temporary directory is inside the repository"; exit 1 ;; esac
fail=0
bad() { echo "cortex-m: FAIL: $*"; fail=1; }
mkdir -p "$tmp/app" "$tmp/plain"
cp "$root/tests/consumer/cortex_m_main.c" "$tmp/app/main.c"
cp "$root/tests/consumer/cortex_m_main.c" "$tmp/plain/main.c"
cat >"$tmp/app/CMakeLists.txt" <<CM
cmake_minimum_required(VERSION 3.13)
project(cm4_app C)
add_subdirectory("$root" qshade)
add_executable(app.elf main.c)
target_link_libraries(app.elf PRIVATE qshade::qshade qshade::cortex_m gcc)
target_link_options(app.elf PRIVATE -nostdlib -T generic.ld)
CM

# check_elf ELF: entry at qs_reset_handler (Thumb bit set), .vectors at 0, no float helper or heap
check_elf() {
  local e=$1 entry sym
  entry=$(arm-none-eabi-readelf -h "$e" | awk '/Entry point/ {print $NF}')
  sym=$(arm-none-eabi-nm "$e" | awk '$3 == "qs_reset_handler" {print $1}')
  [ -n "$sym" ] && [ $((entry)) = $((0x$sym | 1)) ] || bad "$e: entry $entry is not qs_reset_handler (0x$sym)"
  arm-none-eabi-readelf -S "$e" | grep -qE '\.vectors +PROGBITS +00000000 ' || bad "$e: .vectors not at 0"
  bash "$root/tests/firmware/check_images.sh" "$e" >/dev/null || bad "$e: $(bash "$root/tests/firmware/check_images.sh" "$e")"
}
# run ELF: under QEMU's mps2-an386 (Cortex-M4), exit status 0 expected
run() {
  command -v qemu-system-arm >/dev/null || { echo "cortex-m: $1 not run: qemu-system-arm not installed"; return; }
  local rc=0
  timeout 60 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -kernel "$1" >"$tmp/qemu.log" 2>&1 || rc=$?
  [ $rc = 0 ] && echo "cortex-m: $(basename "$(dirname "$1")")/$(basename "$1") ran under QEMU mps2-an386: exit 0" \
    || { bad "$1 under QEMU: exit status $rc"; cat "$tmp/qemu.log"; }
}
# check_lib LIB ABI: ARM objects only, the float ABI tag, needs only libgcc
check_lib() {
  local lib=$1 abi=$2 n_obj n_arm
  n_obj=$(arm-none-eabi-ar t "$lib" | wc -l)
  n_arm=$(arm-none-eabi-readelf -h "$lib" | grep -cE 'Machine: +ARM$' || true)
  [ "$n_obj" -gt 30 ] && [ "$n_arm" = "$n_obj" ] || bad "$lib: $n_arm of $n_obj members are ARM objects"
  local vfp; vfp=$(arm-none-eabi-readelf -A "$lib" | grep -c 'Tag_ABI_VFP_args: VFP registers' || true)
  if [ "$abi" = hard ]; then [ "$vfp" = "$n_obj" ] || bad "$lib: $vfp of $n_obj members use the hard-float ABI"
  else [ "$vfp" = 0 ] || bad "$lib: $vfp members use the hard-float ABI"; fi
  bash "$root/tests/firmware/check_images.sh" "$lib" >"$tmp/ci.log" || { bad "$lib:"; cat "$tmp/ci.log"; }
}

for abi in soft hard; do
  b=$tmp/build-$abi
  if ! cmake -S "$tmp/app" -B "$b" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/arm-none-eabi-cortex-m4.cmake" \
       -DQSHADE_FLOAT_ABI=$abi -DCMAKE_BUILD_TYPE=MinSizeRel >"$tmp/log" 2>&1 ||
     ! cmake --build "$b" -j2 >>"$tmp/log" 2>&1; then
    tail -30 "$tmp/log"; bad "cross build ($abi float ABI) failed"; continue
  fi
  grep -q 'warning:' "$tmp/log" && { grep 'warning:' "$tmp/log" | head; bad "the $abi build warns"; }
  lib=$b/qshade/libqshade.a
  check_lib "$lib" $abi
  if [ $abi = hard ]; then
    # no float arithmetic; gcc may still move 64-bit integers through FPU registers (vldr,
    # vstr, vmov, vpush), which is why startup.c enables the FPU and the image must run
    n=$(arm-none-eabi-objdump -d "$lib" | grep -E $'\tv[a-z]+(\\.[a-z0-9.]+)?\t' |
        grep -cvE $'\tv(ldr|str|ldm[a-z]*|stm[a-z]*|push|pop|mov)(\\.[0-9]+)?\t' || true)
    [ "$n" = 0 ] || bad "$lib: $n FPU arithmetic instructions in the hard-float build"
  fi
  check_elf "$b/app.elf"
  run "$b/app.elf"
  echo "cortex-m: $abi float ABI: libqshade.a ($(arm-none-eabi-ar t "$lib" | wc -l) ARM objects, nothing but libgcc needed), app.elf linked with qshade::cortex_m"
done

# the plain way, from a directory outside the repository: -L to the scripts, -T by bare name
lib=$tmp/build-soft/qshade/libqshade.a
if [ -f "$lib" ]; then
  (cd "$tmp/plain" && arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=soft -Os -std=c11 -ffreestanding \
     -ffunction-sections -fdata-sections -I"$root/firmware/include" main.c "$root/linker/cortex-m/startup.c" \
     -nostdlib -Wl,--gc-sections -L"$root/linker/cortex-m" -T generic.ld "$lib" -lgcc -o plain.elf) \
    && { check_elf "$tmp/plain/plain.elf"; run "$tmp/plain/plain.elf"; } || bad "the plain link from $tmp/plain failed"
fi
[ $fail = 0 ] && echo "cortex-m: toolchain file, qshade::cortex_m, linker scripts from outside the repository: ok"
exit $fail
