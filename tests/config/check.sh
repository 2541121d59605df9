#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The range checks of qshade/config.h at their limits: every knob compiles at both ends of its
# stated range and stops the build (with the config's own "#error qshade config") one past
# either end; every on/off switch refuses 2; the profiles compile. Usage: check.sh [ROOT].
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '#include "qshade/config.h"\nint qs_config_probe;\n' >"$tmp/probe.c"
cc_probe() { cc -std=c11 -fsyntax-only -I"$root/firmware/include" -I"$root/firmware/config" "$@" "$tmp/probe.c" 2>"$tmp/err"; }
fail=0 n=0
accept() { n=$((n + 1)); cc_probe "$@" || { echo "config: refused $*: $(head -1 "$tmp/err")"; fail=1; }; }
refuse() {
  n=$((n + 1))
  if cc_probe "$@"; then echo "config: accepted $* (outside its range)"; fail=1
  elif ! grep -q 'qshade config' "$tmp/err"; then echo "config: $* failed without the config's message: $(head -1 "$tmp/err")"; fail=1; fi
}
# knob lo hi (as stated in config.h)
while read -r knob lo hi; do
  accept -D"$knob=$lo"; accept -D"$knob=$hi"
  refuse -D"$knob=$((lo - 1))"; refuse -D"$knob=$((hi + 1))"
done <<'KNOBS'
QS_CFG_SHADE_ADAPTIVE_SPEC_Q16 1 16777216
QS_CFG_SHADE_SIERPINSKI_MIN_ROWS 1 1024
QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16 1 16777216
QS_CFG_SHADE_SEGMENTS_TOL_Q8 1 1024
QS_CFG_SHADE_PAIR_TOL_Q8 1 1024
QS_CFG_SHADE_PAIR_SPEC_CUT_Q8 0 256
QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2 0 65536
QS_CFG_PROTO_MAX_SLOTS 1 64
QS_CFG_PROTO_REPLY_MAX 16 4095
QS_CFG_PROTO_ISOTP_TX_BURST 1 255
KNOBS
# every on/off switch the header defines: 0 and 1 pass, 2 stops the build
for sw in $(grep -o '^#define QS_CFG_\(METHOD\|SHADE\|FB\|RASTER\|SPECULAR\|PANEL\)_[A-Z0-9_]* [01]\b\|^#define QS_CFG_METHOD_[A-Z0-9_]* QS_CFG_METHOD_DEFAULT' \
            "$root/firmware/include/qshade/config.h" | awk '{print $2}' | sort -u); do
  accept -D"$sw=0"; accept -D"$sw=1"; refuse -D"$sw=2"
done
# no pixel format at all
refuse -DQS_CFG_FB_RGB888=0 -DQS_CFG_FB_RGB565=0 -DQS_CFG_FB_GRAY8=0
for p in "$root"/firmware/config/profiles/*.h; do accept -DQS_CONFIG_FILE="\"profiles/$(basename "$p")\""; done
[ "$fail" = 0 ] || exit 1
echo "config: $n builds: every range at its limits and one past them, every switch, the profiles"
