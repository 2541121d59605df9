#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end checks of `qshade-sim run` (built with sanitizers: QS_SIM=build/san/qshade-sim).
set -uo pipefail
cd "$(dirname "$0")/../.."
sim=${QS_SIM:-build/qshade-sim}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "cli: FAIL: $*"; }
expect_rc() { # expect_rc RC DESC -- cmd...
  local want=$1 desc=$2; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" = "$want" ]; then ok; else bad "$desc: exit $rc, wanted $want"; cat "$tmp/err"; fi
}
expect_err() { # expect_err PATTERN DESC
  if grep -qE -e "$1" "$tmp/err"; then ok; else bad "$2: stderr lacks /$1/:"; cat "$tmp/err"; fi
}

expect_rc 0 "basic png" -- "$sim" run sim/scenes/basic.qss -o "$tmp/a.png"
[ "$(head -c 4 "$tmp/a.png" | od -An -tx1 | tr -d ' ')" = 89504e47 ] && ok || bad "a.png is not a PNG"
expect_rc 0 "reference ppm" -- "$sim" run sim/scenes/lit.qss --ref -o "$tmp/r.ppm"
[ "$(head -c 2 "$tmp/r.ppm")" = P6 ] && ok || bad "r.ppm is not a binary PPM"

# every method: same pixel set, each pixel of the non-overlapping demo written at most once
for m in flat gouraud gouraud-incr phong; do
  expect_rc 0 "writes $m" -- "$sim" run sim/scenes/demo.qss --method "$m" --writes "$tmp/w_$m.pgm"
  [ "$(head -c 2 "$tmp/w_$m.pgm")" = P5 ] && ok || bad "w_$m.pgm is not a PGM"
  maxw=$(tail -c $((320 * 240)) "$tmp/w_$m.pgm" | od -An -v -tu1 | tr -s ' ' '\n' | sort -n | tail -1)
  [ "$maxw" = 1 ] && ok || bad "$m: a pixel was written $maxw times"
done
cmp -s "$tmp/w_flat.pgm" "$tmp/w_phong.pgm" && cmp -s "$tmp/w_gouraud.pgm" "$tmp/w_gouraud-incr.pgm" \
  && ok || bad "methods wrote different pixel sets"

expect_rc 0 "metrics" -- "$sim" run sim/scenes/demo.qss --method gouraud-incr --metrics
grep -q "vs exact same model: max [01] " "$tmp/out" && ok || { bad "gouraud-incr not within 1/255 of its exact model"; cat "$tmp/out"; }
grep -q "vs truth" "$tmp/out" && ok || bad "metrics line missing"

printf 'viewport 10 10\nmethod phong\ntri 0 0 1 2 3  5 0 1 2 3  0 5 1 2 3\n' >"$tmp/phongtri.qss"
expect_rc 1 "tri with phong" -- "$sim" run "$tmp/phongtri.qss"
expect_err "phongtri.qss:3: tri: .*ptri" "tri with phong"
printf 'viewport 10 10\ntrii 1 2\n' >"$tmp/unknown.qss"
expect_rc 1 "unknown command" -- "$sim" run "$tmp/unknown.qss"
expect_err "unknown.qss:2: unknown command 'trii'" "unknown command"
printf 'color 1 2\n' >"$tmp/short.qss"
expect_rc 1 "short line" -- "$sim" run "$tmp/short.qss"
expect_err "short.qss:1: " "short line"
printf 'material 0.1 0.2 0.3 5000\n' >"$tmp/n.qss"
expect_rc 1 "n out of range" -- "$sim" run "$tmp/n.qss"
expect_err "n.qss:1: .*1000" "n out of range"
printf 'ptri 0 0 0 0 1  40000 0 0 0 1  0 5 0 0 1\n' >"$tmp/big.qss"
expect_rc 1 "coordinate out of range" -- "$sim" run "$tmp/big.qss"
expect_err "big.qss:1: " "coordinate out of range"
head -c 3000 /dev/urandom >"$tmp/garbage.qss"
"$sim" run "$tmp/garbage.qss" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 1 ] && ok || bad "garbage script: exit $rc (wanted 1, no crash)"
expect_rc 1 "missing file" -- "$sim" run "$tmp/nope.qss"
expect_rc 2 "unknown method" -- "$sim" run sim/scenes/basic.qss --method nope
expect_rc 2 "no script" -- "$sim" run
expect_rc 1 "unwritable output" -- "$sim" run sim/scenes/basic.qss -o /nonexistent/dir/x.png
# output names are checked before the script is read: a usage error (2), not the missing file (1)
expect_rc 2 "bad -o extension" -- "$sim" run "$tmp/nope.qss" -o "$tmp/x.gif"
expect_err "-o '.*x.gif': want an image file name ending in .png or .ppm" "bad -o extension named"
expect_rc 2 "bad --writes extension" -- "$sim" run sim/scenes/basic.qss --writes "$tmp/w.ppm"
expect_err "--writes '.*w.ppm': want an image file name ending in .pgm or .png" "bad --writes extension named"
expect_rc 2 "unknown specular" -- "$sim" run sim/scenes/basic.qss --specular foo
expect_err "--specular 'foo': unknown specular term; want one of: exact lut" "unknown specular lists the names"
expect_rc 2 "segments 9" -- "$sim" run sim/scenes/basic.qss --segments 9
expect_err "--segments '9': want 0 \(adaptive\) \.\. 5" "segments named"
expect_rc 0 "--opt=value" -- "$sim" run sim/scenes/basic.qss --method=flat -o "$tmp/flat.png"
expect_rc 0 "--method flat" -- "$sim" run sim/scenes/basic.qss --method flat -o "$tmp/flat2.png"
cmp -s "$tmp/flat.png" "$tmp/flat2.png" && ok || bad "--method=flat and --method flat differ"
# --version: the library's version and the protocol's
v=$("$sim" --version) && [[ "$v" =~ ^qshade-sim\ qshade\ [0-9]+\.[0-9]+\.[0-9]+\ \(CAN\ protocol\ [0-9]+\)$ ]] && ok || bad "--version: '$v'"

echo "cli: $pass passed, $fail failed"
[ $fail = 0 ]
