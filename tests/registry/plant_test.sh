#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Shows check.sh can fail: on a copy of README.md, docs/ and firmware/ it must pass clean, then
# reject each planted fault (one per copy) with exit 1 and a line naming the planted method.
set -uo pipefail
cd "$(dirname "$0")/../.." || exit 1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/clean/tests" && cp -r README.md docs firmware "$tmp/clean/" && cp -r tests/registry tests/lib "$tmp/clean/tests/"

fail=0  # a failing clean tree still runs the plants: each must be named among the problems
if bash "$tmp/clean/tests/registry/check.sh" "$tmp/clean" >"$tmp/clean.log" 2>&1; then
  echo "plant-test: clean tree: $(cat "$tmp/clean.log")"
else
  echo "plant-test: FAILED: the clean tree does not pass:"; cat "$tmp/clean.log"; fail=1
fi

# edit DIR FILE OLD NEW: replace the one occurrence of OLD (NEW may be empty); fails when OLD
# is not there exactly once, so a plant that no longer applies is reported, not passed
edit() {
  python3 - "$1/$2" "$3" "$4" <<'PY'
import sys
path, old, new = sys.argv[1:]
s = open(path, encoding="utf-8").read()
if s.count(old) != 1: sys.exit(f"plant: {path}: {old!r} found {s.count(old)} times, not once")
open(path, "w", encoding="utf-8").write(s.replace(old, new))
PY
}
def_line() { grep -m1 "\"$2\"" "$1/firmware/include/qshade/methods.def"; }

# each plant edits its copy and prints the method name check.sh must report, then the words
# the problem lines must contain (one per problem the plant makes)
plant_readme_row() {  # the README row of phong-pair removed
  local row; row=$(grep -m1 '^| `phong-pair` |' "$1/README.md")
  edit "$1" README.md "$row"$'\n' "" && echo "phong-pair README.md"
}
plant_proto_code() {  # phong-bisect's code 10 -> 11 in the protocol table
  edit "$1" docs/protocol.md '| 10 | `phong-bisect` |' '| 11 | `phong-bisect` |' && echo "phong-bisect 'code 11'"
}
plant_new_method() {  # a method line with no config default, entry, README/bench/protocol rows
  local last; last=$(def_line "$1" auto)
  edit "$1" firmware/include/qshade/methods.def "$last" \
    "$last"$'\n''QS_METHOD_DEF(PLANT_NEW,          15, "plant-new",          QS_MF_FAMILY_PHONG | QS_MF_NORMALS,     qs_shade_plant_new)' &&
    echo "plant-new QS_CFG_METHOD_PLANT_NEW qs_shade_plant_new README.md docs/tradeoffs.md docs/protocol.md"
}
plant_missing_page() {  # phong-slerp's docs link to a page that does not exist
  edit "$1" docs/protocol.md '(phong/slerp.md)' '(phong/slerp-gone.md)' && echo "phong-slerp 'does not exist'"
}
plant_no_mention() {  # quadratic's docs link to a section that does not mention it
  edit "$1" docs/protocol.md '(phong/quadratic.md)' '(gouraud-family.md#g2-gouraud-sierpinski)' &&
    echo "quadratic 'does not mention'"
}
plant_missing_anchor() {  # adaptive's docs link to a heading that does not exist
  edit "$1" docs/protocol.md '(gouraud-family.md#g5-adaptive)' '(gouraud-family.md#g5-adaptive-gone)' &&
    echo "adaptive 'no heading'"
}
plant_empty_name() {  # gouraud-evenodd's name field emptied
  local l; l=$(def_line "$1" gouraud-evenodd)
  edit "$1" firmware/include/qshade/methods.def "$l" "${l/\"gouraud-evenodd\"/\"\"}" && echo "GOURAUD_EVENODD 'no name'"
}
plant_empty_entry() {  # quadratic's entry field emptied
  local l; l=$(def_line "$1" quadratic)
  edit "$1" firmware/include/qshade/methods.def "$l" "${l/qs_shade_quadratic/}" && echo "quadratic 'no entry'"
}
plant_bench_rows() {  # every docs/tradeoffs.md row of gouraud-highlight removed (bench not rerun)
  python3 - "$1/docs/tradeoffs.md" <<'PY' && echo "gouraud-highlight docs/tradeoffs.md"
import sys
p = sys.argv[1]; s = open(p).read().split("\n")
k = [l for l in s if not l.startswith("| gouraud-highlight |")]
if len(k) == len(s): sys.exit("plant: no gouraud-highlight row in " + p)
open(p, "w").write("\n".join(k))
PY
}
plant_extra_row() {  # a protocol table row for a method methods.def does not have
  local r='| 14 | `auto` | auto | [tradeoffs.md: auto](tradeoffs.md#the-auto-method) |'
  edit "$1" docs/protocol.md "$r" "$r"$'\n''| 15 | `ghost` | phong | [phong/pair.md](phong/pair.md) |' && echo "ghost 'no such method'"
}

plants="readme_row proto_code new_method missing_page no_mention missing_anchor empty_name empty_entry bench_rows extra_row"
n=0
for p in $plants; do
  n=$((n + 1))
  cp -r "$tmp/clean" "$tmp/$p"
  if ! want=$(plant_"$p" "$tmp/$p"); then echo "plant-test: FAILED: plant $p did not apply"; fail=1; continue; fi
  eval "set -- $want"; name=$1; shift
  bash "$tmp/$p/tests/registry/check.sh" "$tmp/$p" >"$tmp/$p.log" 2>&1; rc=$?
  if [ $rc = 0 ]; then
    echo "plant-test: FAILED: planted $p ($name) accepted"; fail=1; continue
  elif [ $rc != 1 ]; then
    echo "plant-test: FAILED: check.sh exited $rc on planted $p:"; cat "$tmp/$p.log"; fail=1; continue
  fi
  ok=1
  for w in "" "$@"; do  # "": at least one line names the method
    if ! grep "^registry: " "$tmp/$p.log" | grep -qE "(^registry: |[^A-Za-z0-9_-])$name([^A-Za-z0-9_-]|$)" ||
       ! grep "^registry: " "$tmp/$p.log" | grep -E "(^registry: |[^A-Za-z0-9_-])$name([^A-Za-z0-9_-]|$)" | grep -qF -- "$w"; then
      echo "plant-test: FAILED: rejection of planted $p has no line naming $name${w:+ with '$w'}:"; cat "$tmp/$p.log"; ok=0; fail=1; break
    fi
  done
  [ $ok = 1 ] && echo "plant-test: planted $p rejected: $(grep -m1 -E "[^A-Za-z0-9_-]$name([^A-Za-z0-9_-]|$)" "$tmp/$p.log")"
done
[ $fail = 0 ] && echo "plant-test: clean tree passed, $n plants caught"
exit $fail
