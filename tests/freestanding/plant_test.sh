#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Shows check.sh can fail: a planted float and a planted malloc must each be rejected.
set -uo pipefail
cd "$(dirname "$0")/../.."
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/plant_float.c" <<'C'
#include <stdint.h>
int32_t qs_planted_float(int32_t a);
int32_t qs_planted_float(int32_t a) { volatile float f = (float)a; return (int32_t)(f * 1.5f); }
C
cat >"$tmp/plant_malloc.c" <<'C'
#include <stddef.h>
void *malloc(size_t n);
void *qs_planted_malloc(size_t n);
void *qs_planted_malloc(size_t n) { return malloc(n); }
C
ok=0
for p in float float-m0 malloc; do
  src=${p%-m0}; skip=""; [ "$p" = float-m0 ] && skip=1
  if SKIP_HOST=$skip OUT="$tmp/out_$p" bash tests/freestanding/check.sh "$tmp/plant_$src.c" >"$tmp/$p.log" 2>&1; then
    echo "plant-test: FAILED: check-freestanding accepted a planted $p"; ok=1
  elif ! grep -qiE "$src|__aeabi" "$tmp/$p.log"; then
    echo "plant-test: FAILED: rejection of planted $p does not name it"; cat "$tmp/$p.log"; ok=1
  else
    echo "plant-test: planted $p rejected: $(grep -m1 'check-freestanding' "$tmp/$p.log")"
  fi
done
[ $ok = 0 ] && echo "plant-test: 3 passed, 0 failed"
exit $ok
