#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A minimal build per product renders what the full build renders: for each product of
# products.sh, `qshade-sim profile` writes its qshade_config.h and the full build's checksum of
# every frame; the library is compiled with that config (QS_CONFIG_FILE, as check-config and
# check-freestanding use a profile) and tests/profile/render.c, linked against it, renders the
# same frames with auto deciding among the methods compiled in; every frame's pixels and
# z-buffer must be the same, byte for byte (a checksum per frame), and auto must never have
# drawn with a method compiled out.
#   QS_SIM=build/qshade-sim bash tests/profile/check.sh [PRODUCT...]
# PROFILE_DROP=ID (tests/profile/plant_test.sh): the fault of a config without
# QS_CFG_METHOD_ID, which this check must catch.
set -euo pipefail
cd "$(dirname "$0")/../.."
sim=${QS_SIM:-build/qshade-sim}
out=${OUT:-build/profile-test}
assimp=${PROFILE_ASSIMP:-1}
# shellcheck source=products.sh
source tests/profile/products.sh
[ $# -gt 0 ] && products=("$@")
[ -x "$sim" ] || { echo "profile: no $sim (make build/qshade-sim)"; exit 1; }
fw_src=$(find firmware/src -name '*.c' | sort)
sim_src="sim/profile.c sim/scene_defs.c sim/mesh.c sim/mesh_import.c sim/cli.c sim/image.c"
flags=(-std=c11 -O1 -Wall -Wextra -Wundef -Werror -Ifirmware/include -Ifirmware/config -Isim
       -DQSIM_WITH_PNG=0 -DQSIM_WITH_ASSIMP="$assimp")
libs=(-lm); [ "$assimp" = 1 ] && libs+=(-lassimp)
fail=0
for p in "${products[@]}"; do
  declare -n args="product_$p"
  d=$out/$p
  rm -rf "$d"; mkdir -p "$d/obj"
  "$sim" profile "${args[@]}" -o "$d/qshade_config.h" --checksums "$d/full.sums" >"$d/profile.log"
  if [ -n "${PROFILE_DROP:-}" ]; then
    grep -q "^#define QS_CFG_METHOD_${PROFILE_DROP} 1" "$d/qshade_config.h" || { echo "profile: $p: no QS_CFG_METHOD_$PROFILE_DROP to drop"; exit 1; }
    sed -i "/^#define QS_CFG_METHOD_${PROFILE_DROP} 1/d" "$d/qshade_config.h"
  fi
  cfg=(-DQS_CONFIG_FILE="\"$PWD/$d/qshade_config.h\"")
  # the library and the renderer's sim sources, all with the product's config
  if ! printf '%s\n' $fw_src $sim_src | xargs -P 2 -I{} sh -c 'o="$1/obj/$(echo "$0" | tr / _).o"; shift; cc "$@" -c "$0" -o "$o"' \
         {} "$d" "${flags[@]}" "${cfg[@]}" 2>"$d/build.log" ||
     ! cc "${flags[@]}" "${cfg[@]}" -o "$d/render" tests/profile/render.c "$d"/obj/*.o "${libs[@]}" 2>>"$d/build.log"; then
    echo "profile: $p: the minimal build failed:"; head -5 "$d/build.log"; fail=1; continue
  fi
  if ! "$d/render" "${args[@]}" >"$d/min.sums" 2>"$d/render.log"; then
    echo "profile: $p: the minimal build's render failed: $(head -1 "$d/render.log")"; fail=1; continue
  fi
  n=$(wc -l <"$d/full.sums")
  diffs=$(diff "$d/full.sums" "$d/min.sums" | grep -c '^<' || true)
  methods=$(grep -o '^#define QS_CFG_METHOD_[A-Z0-9_]* 1' "$d/qshade_config.h" | awk '{print $2}' | sed 's/QS_CFG_METHOD_//' | tr '\n' ' ')
  if [ "$diffs" != 0 ] || [ "$n" = 0 ]; then
    echo "profile: $p: $diffs of $n frames differ between the minimal build (${methods% }) and the full one"; fail=1
  else
    echo "profile: $p: $n frames, the minimal build (${methods% }) draws every one byte for byte as the full build"
  fi
done
exit $fail
