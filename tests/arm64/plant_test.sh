#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# test-arm64's comparison catches planted faults: one changed checksum line of the x86 host
# program's list, one changed byte of the x86 qshade-panel's PPM, an aarch64 libqshade.a
# that calls malloc, and a NEON head with a wrong rounding constant in one lane (simd-exact). Each narrowed run of run.sh (A64_PARTS) must fail and name the fault.
#   plant_test.sh A64_DIR X86_FWT_HOST X86_PANEL X86_MESH   (env as run.sh's, and A64_AR)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
abs() { echo "$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"; }
a64=$(abs "$1") x_fwt=$(abs "$2") x_panel=$(abs "$3") x_mesh=$(abs "$4")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
expect() { # expect NAME PATTERN -- run.sh args...: run.sh must exit non-zero with PATTERN in its output
  local name=$1 pat=$2; shift 3
  "$@" >"$tmp/$name.log" 2>&1; local rc=$?
  if [ $rc != 0 ] && grep -qE -e "$pat" "$tmp/$name.log"; then pass=$((pass + 1))
  else fail=$((fail + 1)); echo "test-arm64 plant: FAIL $name not caught (exit $rc):"; tail -5 "$tmp/$name.log"; fi
}
# 1. the x86 list with line 5's CRC zeroed
cat >"$tmp/fwt" <<SH
#!/usr/bin/env bash
set -o pipefail
"$x_fwt" "\$@" | sed '5s/ [0-9a-f]\{8\} / 00000000 /'
SH
chmod +x "$tmp/fwt"
expect fwt-crc 'FAIL qshade-fwt-host --small: checksums differ' -- \
  env A64_PARTS=fwt A64_FWT_MODES=--small A64_OUT="$tmp/o1" bash "$here/run.sh" "$a64" "$tmp/fwt" "$x_panel" "$x_mesh"
# 2. the x86 panel's glass with its last byte flipped
cat >"$tmp/panel" <<SH
#!/usr/bin/env bash
"$x_panel" "\$@"; rc=\$?
[ -f s.ppm ] && python3 -c 'import sys; b=bytearray(open("s.ppm","rb").read()); b[-1]^=1; open("s.ppm","wb").write(b)'
exit \$rc
SH
chmod +x "$tmp/panel"
expect panel-ppm 'FAIL qshade-panel gouraud-incr: outputs differ' -- \
  env A64_PARTS=panel A64_METHODS=gouraud-incr A64_OUT="$tmp/o2" bash "$here/run.sh" "$a64" "$x_fwt" "$tmp/panel" "$x_mesh"
# 3. an aarch64 libqshade.a with a malloc call in it
mkdir -p "$tmp/a64"
cp "$a64/libqshade.a" "$a64/libqshade_linux.a" "$tmp/a64/"
printf '#include <stdlib.h>\nvoid *qs_planted(void);\nvoid *qs_planted(void) { return malloc(1); }\n' >"$tmp/planted.c"
"${A64_CC:-aarch64-linux-gnu-gcc}" -c "$tmp/planted.c" -o "$tmp/planted.o" && "${A64_AR:-aarch64-linux-gnu-ar}" rs "$tmp/a64/libqshade.a" "$tmp/planted.o" 2>/dev/null
expect lib-malloc 'libqshade.a \(aarch64\) needs: malloc' -- \
  env A64_PARTS=lib A64_OUT="$tmp/o3" bash "$here/run.sh" "$tmp/a64" "$x_fwt" "$x_panel" "$x_mesh"
# 4. the NEON head's RGB565 red rounding off by half a level in lane 3 (a copy of firmware/src)
cp -r "$here/../../firmware/src" "$tmp/src"
sed -i 's/vmlaq_n_u32(vdupq_n_u32(k5), r, QS_K5_Q17)/vmlaq_n_u32(vsetq_lane_u32(k5 + (1u << 23), vdupq_n_u32(k5), 3), r, QS_K5_Q17)/' \
  "$tmp/src/shade/kernel/neon/span_neon.h"
if cmp -s "$tmp/src/shade/kernel/neon/span_neon.h" "$here/../../firmware/src/shade/kernel/neon/span_neon.h"; then
  fail=$((fail + 1)); echo "test-arm64 plant: FAIL simd-rounding: the sed found nothing to change in span_neon.h"
else
  "${A64_CC:-aarch64-linux-gnu-gcc}" -std=c11 -O2 -I"$here/../../firmware/include" -I"$here/../../firmware/config" \
    -I"$tmp/src/shade/kernel" -I"$here/../firmware" -o "$tmp/simd-exact" "$here/simd_exact.c"
  expect simd-rounding 'FAIL simd-exact: simd-exact: FAIL RGB565-LE' -- \
    env A64_PARTS=simd A64_SIMD_EXACT="$tmp/simd-exact" A64_OUT="$tmp/o4" bash "$here/run.sh" "$a64" "$x_fwt" "$x_panel" "$x_mesh"
fi
echo "test-arm64 plant: $pass of 4 planted faults caught"
[ $fail = 0 ]
