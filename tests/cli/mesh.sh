#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end checks of `qshade-mesh`: damaged files on which assimp crashes or loops in
# process exit 1 with one line on stderr (the import runs in a child, sim/mesh.h), and
# --symbol names a generated header cannot use exit 2 (a bad option value) naming the rule.
#   QS_MESH=build/qshade-mesh bash tests/cli/mesh.sh
set -uo pipefail
cd "$(dirname "$0")/../.."
meshtool=${QS_MESH:-build/qshade-mesh}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "mesh-cli: FAIL: $*"; }
expect_rc() { # expect_rc RC DESC -- cmd...   (no hang: 60 s at most)
  local want=$1 desc=$2; shift 3
  timeout 60 "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" = "$want" ]; then ok; else bad "$desc: exit $rc, wanted $want"; cat "$tmp/out" "$tmp/err"; fi
}
expect_err() { grep -qE -e "$1" "$tmp/err" && ok || { bad "$2: stderr lacks /$1/:"; cat "$tmp/err"; }; }
one_line() { [ "$(wc -l <"$tmp/err")" = 1 ] && ok || { bad "$1: stderr is not one line:"; cat "$tmp/err"; }; }

# a valid PLY cube; with assimp 5.2.5 in process: NUL after the first face's count -> SIGBUS,
# cut in the vertex lines -> SIGABRT, end_headerX -> endless loop
cube='ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0 0 1\n0 1 1\n0 1 0\n1 0 0\n1 0 1\n1 1 1\n1 1 0\n4 0 1 2 3\n4 7 6 5 4\n4 0 4 5 1\n4 1 5 6 2\n4 2 6 7 3\n4 3 7 4 0\n'
printf "$cube" >"$tmp/cube.ply"
expect_rc 0 "valid cube" -- "$meshtool" "$tmp/cube.ply" --blob "$tmp/cube.qsm"
printf "$cube" | sed 's/^4 0 1 2 3$/4\x000 1 2 3/' >"$tmp/nul.ply"
expect_rc 1 "NUL in a face line" -- "$meshtool" "$tmp/nul.ply" --blob "$tmp/x.qsm"
expect_err "nul.ply: cannot be read \(the importer" "NUL in a face line message"
one_line "NUL in a face line"
printf "$cube" | head -c 170 >"$tmp/cut.ply"
expect_rc 1 "cut in the vertex lines" -- "$meshtool" "$tmp/cut.ply" --blob "$tmp/x.qsm"
expect_err "cut.ply: cannot be read \(the importer" "cut message"
one_line "cut"
printf "$cube" | sed 's/^end_header$/end_headerX/' >"$tmp/endx.ply"
expect_rc 1 "end_headerX" -- "$meshtool" "$tmp/endx.ply" --blob "$tmp/x.qsm"
expect_err 'not exactly end_header' "end_headerX message"
one_line "end_headerX"
[ ! -e "$tmp/x.qsm" ] && ok || bad "a blob was written for a damaged file"

# --symbol
for s in int _Bool _Foo __x _x qs_ball QS_BALL qsim_x QSM_DECLARE_ONLY size_t int16_t q1_14_t main 1ball a-b ''; do
  expect_rc 2 "--symbol '$s'" -- "$meshtool" cube -o "$tmp/s.h" --symbol "$s"
  expect_err "symbol" "--symbol '$s' message"
  one_line "--symbol '$s'"
  [ ! -e "$tmp/s.h" ] && ok || { bad "--symbol '$s' wrote a header"; rm -f "$tmp/s.h"; }
done
expect_rc 2 "--symbol int without -o" -- "$meshtool" cube --blob "$tmp/s.qsm" --symbol int
expect_err "^qshade-mesh: --symbol 'int': want a C name the header can use: symbol 'int' is a C11 keyword" "keyword message"

# usage: what is missing is said in one line (exit 2), not the whole usage
expect_rc 2 "no output" -- "$meshtool" "$tmp/cube.ply"
expect_err "^qshade-mesh: no output for .*cube.ply: give -o OUT.h, --blob OUT.qsm or both \(see qshade-mesh --help\)$" "no output named"
one_line "no output"
expect_rc 2 "no input" -- "$meshtool" --blob "$tmp/s.qsm"
expect_err "missing the input mesh" "no input named"
expect_rc 2 "two inputs" -- "$meshtool" cube torus --blob "$tmp/s.qsm"
expect_err "more than one input \('torus'\)" "second input named"
expect_rc 0 "--blob=OUT" -- "$meshtool" cube --blob="$tmp/eq.qsm"
[ -s "$tmp/eq.qsm" ] && ok || bad "--blob=OUT wrote nothing"
expect_rc 0 "--symbol ball" -- "$meshtool" cube -o "$tmp/ball.h" --symbol ball
grep -q "^extern const qs_mesh ball;" "$tmp/ball.h" && ok || bad "ball.h lacks the declaration"
# default names from the file name that break a rule get "mesh_"
for f in int 1cube _x qs_x size_t main; do
  expect_rc 0 "default symbol from $f.h" -- "$meshtool" cube -o "$tmp/$f.h"
  grep -q "^extern const qs_mesh mesh_$f;" "$tmp/$f.h" && ok || bad "$f.h: symbol is not mesh_$f"
done
printf '#include "int.h"\n#include "1cube.h"\n#include "ball.h"\nint f(void);\nint f(void) { return mesh_int.n_vert + mesh_1cube.n_vert + ball.n_vert; }\n' >"$tmp/use.c"
cc -std=c11 -pedantic -Wall -Wextra -Werror -Ifirmware/include -Ifirmware/config -I"$tmp" -fsyntax-only "$tmp/use.c" \
  && ok || bad "generated headers do not compile"

echo "mesh-cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
