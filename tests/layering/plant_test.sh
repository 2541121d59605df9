#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Shows check.sh can fail: on a copy of the tree it must pass clean, then reject each planted
# fault (an upward include, an include cycle, an undeclared folder, an ISA intrinsics header
# outside its per-ISA folder, <arm_mve.h> in
# the NEON folder, an umbrella header that misses a public header) and name the
# planted file.
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/clean/tests" && cp -r firmware "$tmp/clean/" && cp -r tests/layering "$tmp/clean/tests/"

fail=0  # a failing clean tree still runs the plants: each must be named among the offences
if bash "$tmp/clean/tests/layering/check.sh" "$tmp/clean" >"$tmp/clean.log" 2>&1; then
  echo "plant-test: clean tree: $(cat "$tmp/clean.log")"
else
  echo "plant-test: FAILED: the clean tree does not pass:"; cat "$tmp/clean.log"; fail=1
fi

plant_upward() {  # a fixed file reaching up to scene
  local f=firmware/src/fixed/plant_up.c
  { echo '#include "qshade/scene.h"'; cat "$1/firmware/src/fixed/fixed.c"; } >"$1/$f"; echo "$f"
}
plant_cycle() {  # two headers of one module that include each other
  local d=firmware/src/raster
  printf '#include "plant_b.h"\n' >"$1/$d/plant_a.h"
  printf '#include "plant_a.h"\n' >"$1/$d/plant_b.h"; echo "$d/plant_a.h"
}
plant_folder() {  # a module folder modules.txt does not declare
  mkdir -p "$1/firmware/src/plantmod"
  printf '#include "qshade/err.h"\n' >"$1/firmware/src/plantmod/plant.c"; echo firmware/src/plantmod/plant.c
}

plant_intrinsics() {  # an ISA intrinsics header outside its per-ISA folder
  local f=firmware/src/shade/kernel/plant_simd.h
  printf '#include <arm_neon.h>\n' >"$1/$f"; echo "$f"
}

plant_intrinsics_mve() {  # the Helium intrinsics header outside its helium/ folder (in neon/)
  local f=firmware/src/shade/kernel/neon/plant_mve.h
  printf '#include <arm_mve.h>\n' >"$1/$f"; echo "$f"
}

plant_umbrella() {  # the umbrella loses one public header
  local f=firmware/include/qshade.h
  grep -v '"qshade/panel.h"' "$1/$f" >"$1/$f.new" && mv "$1/$f.new" "$1/$f"; echo "$f"
}

for p in upward cycle folder intrinsics intrinsics_mve umbrella; do
  cp -r "$tmp/clean" "$tmp/$p"
  f=$(plant_$p "$tmp/$p")
  if bash "$tmp/$p/tests/layering/check.sh" "$tmp/$p" >"$tmp/$p.log" 2>&1; then
    echo "plant-test: FAILED: planted $p ($f) accepted"; fail=1
  elif ! grep -qF "$f" "$tmp/$p.log"; then
    echo "plant-test: FAILED: rejection of planted $p does not name $f:"; cat "$tmp/$p.log"; fail=1
  else
    echo "plant-test: planted $p rejected: $(grep -m1 -F "$f" "$tmp/$p.log")"
  fi
done
[ $fail = 0 ] && echo "plant-test: clean tree passed, 6 plants caught"
exit $fail
