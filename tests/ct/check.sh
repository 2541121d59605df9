#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Constant-time check of the AES-128 / AES-CMAC code (tests/ct/ct_cmac.c) under valgrind's
# memcheck: the host build of firmware/src/cmac at -O2 and -Os must show no conditional jump
# and no memory address that depends on the key, the message or the tag; and a planted
# secret-indexed table lookup (-DCT_PLANT) must be caught, so a clean run means something.
# x86-64 machine code only: the Cortex-M code is the same C through another back end (see
# docs/cmac.md). Skipped, with the reason, without valgrind's header.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${OUT:-build/ct}
mkdir -p "$out"
command -v valgrind >/dev/null && [ -f /usr/include/valgrind/memcheck.h ] ||
  { echo "ct: skipped: valgrind not installed (apt-get install valgrind)"; exit 0; }
cc=${CC:-cc}
flags=(-std=c11 -g -Wall -Wextra -Werror -Ifirmware/include -Ifirmware/config)
srcs=(tests/ct/ct_cmac.c firmware/src/cmac/aes128.c firmware/src/cmac/cmac.c firmware/src/fixed/err.c)
run() { # name, extra flags...: 0 if memcheck reports nothing
  local n=$1; shift
  "$cc" "${flags[@]}" "$@" "${srcs[@]}" -o "$out/ct_$n"
  valgrind --tool=memcheck --error-exitcode=3 --track-origins=yes -q "$out/ct_$n" >"$out/ct_$n.log" 2>&1
}
for opt in -O2 -Os; do
  run "${opt#-}" "$opt" || { echo "ct: FAILED at $opt: secret-dependent branch or address:"; head -40 "$out/ct_${opt#-}.log"; exit 1; }
  echo "ct: ok   $opt: no branch or address depends on key, message or tag ($(tail -1 "$out/ct_${opt#-}.log"))"
done
if run plant -O2 -DCT_PLANT; then
  echo "ct: FAILED: the planted secret-indexed lookup was not reported"; exit 1
fi
grep -q "uninitialised" "$out/ct_plant.log" || { echo "ct: FAILED: plant run failed for another reason:"; head -20 "$out/ct_plant.log"; exit 1; }
echo "ct: ok   a planted secret-indexed table lookup is reported"
