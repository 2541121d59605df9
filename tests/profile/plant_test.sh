#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tests/profile/check.sh must fail when a generated config leaves out a method it lists: the
# logo without phong-fd (the method auto drew every triangle with: auto's safe method becomes
# phong), the demo without flat (it drew nothing, but it is the cheapest candidate, and auto's
# gate - the area under which the decision cannot pay - is computed from the candidates), and
# the demo without quadratic (it drew 67 triangles).
#   QS_SIM=build/qshade-sim bash tests/profile/plant_test.sh
set -uo pipefail
cd "$(dirname "$0")/../.."
fail=0
for fault in logo:PHONG_FD demo:FLAT demo:QUADRATIC; do
  p=${fault%%:*} m=${fault#*:}
  if msg=$(PROFILE_DROP=$m OUT=build/profile-plant bash tests/profile/check.sh "$p" 2>&1); then
    echo "profile plant: $p without $m passed: NOT caught"; fail=1
  else
    echo "profile plant: $p without $m caught: $(echo "$msg" | tail -1)"
  fi
done
exit $fail
