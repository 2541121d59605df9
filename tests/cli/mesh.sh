#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end checks of `qshade-mesh`: damaged files on which assimp crashes or loops in
# process exit 1 with one line on stderr (the import runs in a child, sim/mesh.h), --symbol
# names a generated header cannot use exit 2 (a bad option value) naming the rule, and the
# analysis (--analyze; qs_mesh_analyze) of the built-in meshes, an open and a dented one, with
# its flags in the header and the version-2 blob.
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
expect_out() { grep -qE -e "$1" "$tmp/out" && ok || { bad "$2: stdout lacks /$1/:"; cat "$tmp/out"; }; }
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
expect_err "^qshade-mesh: no output for .*cube.ply: give -o OUT.h, --blob OUT.qsm, both or --analyze \(see qshade-mesh --help\)$" "no output named"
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

# analysis: analyze NAME IN [EXTRA...]: --analyze alone (no output needed), exit 0, no stderr
analyze() {
  local name=$1 in=$2; shift 2
  expect_rc 0 "--analyze $name" -- "$meshtool" "$in" --analyze "$@"
  [ ! -s "$tmp/err" ] && ok || { bad "--analyze $name wrote to stderr:"; cat "$tmp/err"; }
}
analyze cube cube
expect_out "^qshade-mesh: cube: 24 vertices, 12 triangles, .*\[closed convex faceted uniform-rgb\]$" "cube summary"
expect_out "^closed: yes \(8 points, 36 directed edges: 0 open, 0 repeated\)$" "cube closed"
expect_out "^convex: yes$" "cube convex"
expect_out "^faceted: yes \(12 of 12 triangles flat\)$" "cube faceted"
expect_out "^uniform colour: yes \(no per-vertex colour\)$" "cube colour"
expect_out "^degenerate: 0 triangles \(0 with a repeated index, 0 of zero area\)$" "cube degenerate"
expect_out "^flags: 0x001f \(QS_MESH_F_ANALYSED \| QS_MESH_F_CLOSED \| QS_MESH_F_CONVEX \| QS_MESH_F_FACETED \| QS_MESH_F_UNIFORM_RGB\)$" "cube flags"
expect_out "^size: triangles by longest edge in position steps: \[2\^14,2\^15\) 12$" "cube size histogram"
expect_out "^spread: .*degrees: <=1 12, <=5 0, <=15 0, <=30 0, <=60 0, <=90 0, >90 or no normal 0$" "cube spread histogram"
analyze cube:rgb cube:rgb
expect_out "^uniform colour: no$" "cube:rgb colour"
expect_out "^flags: 0x000f " "cube:rgb flags"
# the 32 x 32 sphere: closed and smooth; not convex as stored: its quads are planar, but
# rounded to int16 steps some of their far corners end up a fraction of a step in front of
# the other triangle's plane (exact integers, no tolerance: docs/mesh-blob.md)
analyze sphere sphere
expect_out "^qshade-mesh: sphere: 1089 vertices, 1984 triangles, .*\[closed smooth uniform-rgb\]$" "sphere summary"
expect_out "^closed: yes \(994 points, 5952 directed edges: 0 open, 0 repeated\)$" "sphere closed (seam and poles welded)"
expect_out "^convex: no \(vertex [0-9]+ is 0\.[0-9]+ position steps in front of triangle [0-9]+'s plane\)$" "sphere: not convex by less than a step"
expect_out "^faceted: no \(0 of 1984 triangles flat\)$" "sphere smooth"
expect_out "^size: .*: \[2\^10,2\^11\) 448, \[2\^11,2\^12\) 1536$" "sphere size histogram"
expect_out "^spread: .*degrees: <=1 0, <=5 0, <=15 1984, <=30 0, " "sphere spread histogram"
analyze sphere:4:4 sphere:4:4
expect_out "^closed: yes" "sphere:4:4 closed"
expect_out "^convex: yes$" "sphere:4:4 convex (rounding happens to keep it so)"
expect_out "^faceted: no " "sphere:4:4 smooth"
analyze torus torus
expect_out "\[closed smooth uniform-rgb\]$" "torus summary"
expect_out "^closed: yes \(1152 points, 6912 directed edges: 0 open, 0 repeated\)$" "torus closed"
expect_out "^convex: no " "torus not convex"
expect_out "^spread: .*degrees: <=1 0, <=5 0, <=15 224, <=30 2080, <=60 0, " "torus spread histogram"
# open: the PLY cube with its last face missing (assimp welds nothing away: 8 points)
printf "$cube" | sed 's/^element face 6$/element face 5/; /^4 3 7 4 0$/d' >"$tmp/open.ply"
analyze "open cube" "$tmp/open.ply"
expect_out "^closed: no \(8 points, 30 directed edges: 4 open, 0 repeated\)$" "open cube: not closed, the hole's 4 edges"
expect_out "^convex: no \(not closed\)$" "open cube: not convex"
expect_out "\[smooth uniform-rgb\]$|\[faceted uniform-rgb\]$" "open cube summary"
# the valid PLY cube: closed and convex
analyze "PLY cube" "$tmp/cube.ply"
expect_out "^closed: yes " "PLY cube closed"
expect_out "^convex: yes$" "PLY cube convex"
# dented: the PLY cube with corner 6 pulled to the middle (0.7 0.7 0.7 inside the others' hull)
printf "$cube" | sed 's/^1 1 1$/0.7 0.7 0.7/' >"$tmp/dent.ply"
analyze "dented cube" "$tmp/dent.ply"
expect_out "^closed: yes " "dented cube closed"
expect_out "^convex: no \(vertex " "dented cube not convex"
# the outputs carry the flags: the header's .flags, the blob's version 2 header
expect_rc 0 "cube header and blob" -- "$meshtool" cube -o "$tmp/fl.h" --blob "$tmp/fl.qsm"
grep -q "^    \.flags = QS_MESH_F_ANALYSED | QS_MESH_F_CLOSED | QS_MESH_F_CONVEX | QS_MESH_F_FACETED | QS_MESH_F_UNIFORM_RGB,$" "$tmp/fl.h" \
  && ok || { bad "fl.h: no .flags line:"; grep -n flags "$tmp/fl.h"; }
[ "$(od -An -tu2 -j4 -N4 "$tmp/fl.qsm" | tr -s ' ' | sed 's/^ //')" = "2 62" ] && ok || bad "cube blob: version/flags not 2 and 0x3e"
expect_rc 0 "open header" -- "$meshtool" "$tmp/open.ply" -o "$tmp/op.h" --blob "$tmp/op.qsm"
grep -qE "^    \.flags = QS_MESH_F_ANALYSED( \| QS_MESH_F_FACETED)? \| QS_MESH_F_UNIFORM_RGB,$" "$tmp/op.h" && ok || { bad "op.h: .flags:"; grep -n flags "$tmp/op.h"; }
expect_rc 0 "blob in, analysed again" -- "$meshtool" "$tmp/fl.qsm" --analyze --blob "$tmp/fl2.qsm"
expect_out "^flags: 0x001f " "the blob's mesh analysed again"
cmp -s "$tmp/fl.qsm" "$tmp/fl2.qsm" && ok || bad "a blob written again differs"
# a version-1 blob (a seed of fuzz_blob, behind its 24-byte control header) still loads; it
# is written out as version 2 with the flags found
tail -c +25 tests/fuzz/corpus_blob/01_cube.qsm >"$tmp/v1.qsm"
[ "$(od -An -tu2 -j4 -N2 "$tmp/v1.qsm" | tr -d ' ')" = 1 ] && ok || bad "the seed is not a version-1 blob"
expect_rc 0 "version-1 blob" -- "$meshtool" "$tmp/v1.qsm" --analyze --blob "$tmp/v1to2.qsm"
expect_out "^flags: 0x001f " "version-1 cube analysed"
[ "$(od -An -tu2 -j4 -N4 "$tmp/v1to2.qsm" | tr -s ' ' | sed 's/^ //')" = "2 62" ] && ok || bad "v1 -> v2 blob: version/flags"
printf '#include "fl.h"\n#include "op.h"\nint g(void);\nint g(void) { return fl.flags + op.flags; }\n' >"$tmp/fl.c"
cc -std=c11 -pedantic -Wall -Wextra -Werror -Ifirmware/include -Ifirmware/config -I"$tmp" -fsyntax-only "$tmp/fl.c" \
  && ok || bad "headers with flags do not compile"

echo "mesh-cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
