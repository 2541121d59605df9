#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end checks of `qshade-sim render` (with sanitizers: QS_SIM=build/san/qshade-sim).
set -uo pipefail
cd "$(dirname "$0")/../.."
sim=${QS_SIM:-build/qshade-sim}
models=/usr/share/assimp/models
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "render-cli: FAIL: $*"; }
expect_rc() { # expect_rc RC DESC -- cmd...
  local want=$1 desc=$2; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" = "$want" ]; then ok; else bad "$desc: exit $rc, wanted $want"; cat "$tmp/err"; fi
}
expect_out() { # expect_out ERE DESC
  if grep -qE -e "$1" "$tmp/out"; then ok; else bad "$2: stdout lacks /$1/:"; cat "$tmp/out"; fi
}
expect_err() { # expect_err ERE DESC
  if grep -qE -e "$1" "$tmp/err"; then ok; else bad "$2: stderr lacks /$1/:"; cat "$tmp/err"; fi
}
is_png() { [ "$(head -c 4 "$1" | od -An -tx1 | tr -d ' ')" = 89504e47 ]; }

# sphere-bench: 200 frames by default, ~39,580 covered px (+-2%), timing line
expect_rc 0 "sphere-bench" -- "$sim" render --scene sphere-bench --method gouraud-incr --frames 20 -o "$tmp/sb.png"
expect_out "^render: sphere-bench, 1089 vertices, 1984 triangles, 320x240 rgb888, gouraud-incr" "sphere-bench header"
cov=$(sed -nE 's/^frame 19: covered ([0-9]+) px.*/\1/p' "$tmp/out")
[ -n "$cov" ] && [ "$cov" -ge 38788 ] && [ "$cov" -le 40372 ] && ok || bad "sphere-bench covered '$cov' not 39580 +- 2%"
expect_out "^time: median [0-9.]+ ms/frame .* over 20 frames, [0-9.]+ Mpx/s" "timing line"
is_png "$tmp/sb.png" && ok || bad "sb.png is not a PNG"

# --specular: an approximation from the specular module; the reference stays exact
expect_rc 0 "specular lut" -- "$sim" render --scene sphere-bench --method phong --frames 1 --specular lut --metrics
expect_out "covered: max [0-6] " "phong with a 256-entry LUT: within the exact-power bound of test_render (6/255)"
expect_rc 0 "specular schlick" -- "$sim" render --scene sphere-bench --method gouraud-incr --frames 1 --specular schlick
expect_rc 2 "specular unknown" -- "$sim" render --scene sphere-bench --specular nope
expect_err "^qshade-sim render: --specular 'nope': unknown specular term; want one of: exact lut .*schlick" "specular unknown lists the names"
[ ! -s "$tmp/out" ] && ok || bad "specular unknown: rendered before refusing the name"

# --metrics: same model within a few 8-bit steps on covered pixels, coverage nearly equal
for m in gouraud-incr phong; do
  expect_rc 0 "metrics $m" -- "$sim" render --scene sphere-bench --method "$m" --frames 1 --metrics
  expect_out "^vs truth \(per-pixel Blinn-Phong\): max " "metrics $m truth line"
  expect_out "^vs exact same model: max " "metrics $m model line"
  d=$(sed -nE 's/^coverage vs reference: ([0-9]+) px differ.*/\1/p' "$tmp/out")
  [ -n "$d" ] && [ "$d" -le 20 ] && ok || bad "$m: coverage differs on '$d' px (want <= 20 of ~39580)"
done

# procedural meshes, options, formats, PPM output
expect_rc 0 "torus ppm" -- "$sim" render --mesh torus --method phong --spin 10 --tilt 45 --shininess 80 --frames 3 -o "$tmp/t.ppm"
[ "$(head -c 2 "$tmp/t.ppm")" = P6 ] && ok || bad "t.ppm is not a binary PPM"
expect_out "^frame 2: covered [1-9][0-9]+ px" "torus covered line"
expect_rc 0 "cube gray8" -- "$sim" render --mesh cube --format gray8 --size 100x80 -o "$tmp/c.png"
is_png "$tmp/c.png" && ok || bad "c.png is not a PNG"
expect_rc 0 "sphere odd size" -- "$sim" render --mesh sphere:12:9 --size 33x17 --method flat

# bands equal the full frame, bit for bit, through the CLI (every format)
for f in rgb565 rgb565be rgb888 gray8; do
  expect_rc 0 "full $f" -- "$sim" render --scene sphere-bench --method phong --format "$f" --frames 3 -o "$tmp/full_$f.ppm"
  for b in 1 7 16; do
    expect_rc 0 "band $b $f" -- "$sim" render --scene sphere-bench --method phong --format "$f" --frames 3 --band "$b" -o "$tmp/band_$f.ppm"
    cmp -s "$tmp/full_$f.ppm" "$tmp/band_$f.ppm" && ok || bad "band $b $f differs from the full frame"
  done
done
expect_rc 0 "torus band" -- "$sim" render --mesh torus --method gouraud --band 5 -o "$tmp/tb.ppm"
expect_rc 0 "torus full" -- "$sim" render --mesh torus --method gouraud -o "$tmp/tf.ppm"
cmp -s "$tmp/tb.ppm" "$tmp/tf.ppm" && ok || bad "torus band 5 differs from the full frame"

# real meshes from assimp-testmodels, when installed
if [ -f "$models/OFF/Wuson.off" ]; then
  expect_rc 0 "Wuson.off" -- "$sim" render --mesh "$models/OFF/Wuson.off" --method gouraud-incr --metrics -o "$tmp/w.png"
  expect_out "^coverage vs reference: " "Wuson metrics"
else
  echo "render-cli: note: assimp-testmodels not installed, real-mesh cases skipped"
fi
if [ -d "$models/invalid" ]; then
  for f in "$models"/invalid/*; do
    [ -f "$f" ] || continue
    "$sim" render --mesh "$f" >/dev/null 2>"$tmp/err"; rc=$?
    [ $rc = 0 ] || [ $rc = 1 ] && ok || bad "invalid/$(basename "$f"): exit $rc (crash?)"
  done
fi

# a PLY cube with a NUL after its first face's count: assimp 5.2.5 raises SIGBUS on it in
# process; the import runs in a child, so this is one line and exit 1
printf 'ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n0 0 1\n0 1 1\n0 1 0\n1 0 0\n1 0 1\n1 1 1\n1 1 0\n4\0000 1 2 3\n4 7 6 5 4\n4 0 4 5 1\n4 1 5 6 2\n4 2 6 7 3\n4 3 7 4 0\n' >"$tmp/nul.ply"
expect_rc 1 "NUL in a PLY face line" -- "$sim" render --mesh "$tmp/nul.ply" -o "$tmp/nul.png"
expect_err "nul.ply: cannot be read \(the importer" "NUL in a PLY face line message"
[ "$(wc -l <"$tmp/err")" = 1 ] && ok || bad "NUL in a PLY face line: stderr is not one line"

# runtime errors (a mesh that cannot be loaded or generated, an unwritable file) exit 1
head -c 3000 /dev/urandom >"$tmp/garbage.obj"
expect_rc 1 "garbage mesh" -- "$sim" render --mesh "$tmp/garbage.obj"
expect_err "." "garbage mesh message"
expect_rc 1 "missing mesh" -- "$sim" render --mesh "$tmp/nope.obj"
expect_err "nope.obj" "missing mesh message"
expect_rc 1 "bad sphere spec" -- "$sim" render --mesh sphere:2:2
expect_rc 1 "unwritable output" -- "$sim" render --mesh cube -o /nonexistent/dir/x.png

# bad option values exit 2, naming the option, the value and what is wanted, before any work
expect_rc 2 "unknown scene" -- "$sim" render --scene teapot-bench
expect_err "--scene 'teapot-bench': unknown scene; want one of: sphere-bench$" "unknown scene message"
expect_rc 2 "bad method" -- "$sim" render --mesh cube --method nope
expect_err "--method 'nope': unknown method; want one of: flat gouraud gouraud-incr phong" "bad method message"
expect_rc 2 "bad format" -- "$sim" render --mesh cube --format rgb444
expect_err "--format 'rgb444': unknown format; want one of: rgb888 rgb565" "bad format message"
for s in 0x10 10x0 2049x10 abc 10x 10x10x 320*240; do
  expect_rc 2 "bad size $s" -- "$sim" render --mesh cube --size "$s"
  expect_err "--size '" "bad size $s message"
done
expect_rc 2 "scene size" -- "$sim" render --scene sphere-bench --size 640x480
expect_rc 2 "band 0" -- "$sim" render --mesh cube --band 0
expect_rc 2 "band > height" -- "$sim" render --mesh cube --size 64x48 --band 49
expect_err "--band '49': want rows in 1\.\.48" "band message"
expect_rc 2 "frames 0" -- "$sim" render --mesh cube --frames 0
expect_rc 2 "frames junk" -- "$sim" render --mesh cube --frames 3x
expect_err "--frames '3x': want an integer in 1\.\.1000000" "frames message"
expect_rc 2 "shininess 0" -- "$sim" render --mesh cube --shininess 0
expect_rc 2 "shininess 1001" -- "$sim" render --mesh cube --shininess 1001
expect_rc 2 "spin junk" -- "$sim" render --mesh cube --spin fast
# the output's extension is checked before the mesh is even loaded
expect_rc 2 "bad extension" -- "$sim" render --mesh "$tmp/nope.obj" -o "$tmp/x.jpg"
expect_err "^qshade-sim render: -o '.*x.jpg': want an image file name ending in .png or .ppm$" "bad extension message"
[ ! -s "$tmp/out" ] && [ ! -e "$tmp/x.jpg" ] && ok || bad "bad extension: work done before refusing it"

# usage errors exit 2
expect_rc 2 "no mesh" -- "$sim" render
expect_err "exactly one of --mesh and --scene" "no mesh message"
expect_rc 2 "mesh and scene" -- "$sim" render --mesh cube --scene sphere-bench
expect_rc 2 "unknown option" -- "$sim" render --mesh cube --colour red
expect_err "^qshade-sim render: unknown option '--colour' \(see qshade-sim render --help\)$" "unknown option named"
[ "$(wc -l <"$tmp/err")" = 1 ] && ok || bad "unknown option: more than one line on stderr"
expect_rc 2 "missing value" -- "$sim" render --mesh cube --size
expect_err "option '--size' needs a value" "missing value named"
expect_rc 0 "--opt=value" -- "$sim" render --mesh=cube --size=64x48 --frames=2 --method=flat -o "$tmp/eq.png"
expect_out "^render: cube, .* 64x48 rgb888, flat, band 48 rows, 2 frames" "--opt=value taken"
expect_rc 2 "scene with spin" -- "$sim" render --scene sphere-bench --spin 3
expect_rc 2 "no subcommand" -- "$sim"

# method options (qs_shade_opts): each changes the image of its method, bad values exit 2
expect_rc 0 "segments 1" -- "$sim" render --scene sphere-bench --method phong-segments --frames 1 --segments 1 -o "$tmp/seg1.ppm"
expect_rc 0 "segments 5" -- "$sim" render --scene sphere-bench --method phong-segments --frames 1 --segments 5 -o "$tmp/seg5.ppm"
cmp -s "$tmp/seg1.ppm" "$tmp/seg5.ppm" && bad "--segments 1 and 5 give the same image" || ok
expect_rc 0 "slerp restart 1" -- "$sim" render --scene sphere-bench --method phong-slerp --frames 1 --slerp-restart 1 -o "$tmp/sl1.ppm"
expect_rc 0 "phong" -- "$sim" render --scene sphere-bench --method phong --frames 1 -o "$tmp/ph.ppm"
cmp -s "$tmp/sl1.ppm" "$tmp/ph.ppm" && ok || bad "--slerp-restart 1 is not bit-identical to phong"
expect_rc 0 "bisect tol" -- "$sim" render --scene sphere-bench --method phong-bisect --frames 1 --bisect-tol 1e-2 -o "$tmp/bi.ppm"
expect_rc 0 "bisect default" -- "$sim" render --scene sphere-bench --method phong-bisect --frames 1 -o "$tmp/bi0.ppm"
cmp -s "$tmp/bi.ppm" "$tmp/bi0.ppm" && bad "--bisect-tol 1e-2 gives the default image" || ok
expect_rc 2 "segments 6" -- "$sim" render --scene sphere-bench --method phong-segments --segments 6
expect_err "want 0 \(adaptive\) \.\. 5" "segments range message"
expect_rc 2 "bisect-tol 0" -- "$sim" render --scene sphere-bench --method phong-bisect --bisect-tol 0
expect_rc 2 "slerp-restart 0" -- "$sim" render --scene sphere-bench --method phong-slerp --slerp-restart 0

echo "render-cli: $pass passed, $fail failed"
[ $fail = 0 ]
