#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerate the seed corpora of fuzz_node, fuzz_node_auth, fuzz_bands, fuzz_blob and fuzz_candump
# (make fuzz-seeds) with the project's own encoders and tools:
#   node, node_auth, bands   tests/fuzz/gen_seeds.c (qs_proto_writer messages, inputs in the
#                 targets' formats)
#   blob          qshade-mesh cube|sphere|torus --blob, behind gen_seeds.c's control header
#   candump       qshade-can send|upload --sim --log (the logs as recorded), one log of the
#                 other line forms built from a recorded one, and recorded logs rewritten as
#                 candump prints frames without -L (classic and CAN FD, with -x's fields)
# Seeds are overwritten by name; regress_* inputs (minimized crashes) are left alone.
#   usage: bash tests/fuzz/gen_seeds.sh BUILD_DIR
set -euo pipefail
b=${1:-build}
src=$b/fuzz/seedsrc
rm -rf "$src"
mkdir -p "$src" tests/fuzz/corpus_node tests/fuzz/corpus_node_auth tests/fuzz/corpus_bands tests/fuzz/corpus_blob \
    tests/fuzz/corpus_candump

cc -std=c11 -O1 -Ifirmware/include -Ifirmware/config -o "$src/gen_seeds" tests/fuzz/gen_seeds.c "$b/libqshade.a"
"$src/gen_seeds" node tests/fuzz/corpus_node
"$src/gen_seeds" node_auth tests/fuzz/corpus_node_auth
"$src/gen_seeds" bands tests/fuzz/corpus_bands

"$b/qshade-mesh" cube --blob "$src/cube.qsm"
"$b/qshade-mesh" cube:rgb --blob "$src/cube_rgb.qsm"
"$b/qshade-mesh" sphere:6:4 --blob "$src/sphere.qsm"
"$b/qshade-mesh" sphere:5:3:rgb --blob "$src/sphere_rgb.qsm"
"$b/qshade-mesh" torus:8:6 --blob "$src/torus.qsm"
"$src/gen_seeds" blob tests/fuzz/corpus_blob "$src"/cube.qsm "$src"/cube_rgb.qsm "$src"/sphere.qsm \
    "$src"/sphere_rgb.qsm "$src"/torus.qsm

cat >"$src/tri.qss" <<'EOF'
viewport 64 48
clear 10 20 30
method gouraud-incr
tri 4 4 255 0 0  60 8 0 255 0  20 44 0 0 255
light -1 -1 2
material 0.2 0.8 0.5 16
method phong
ptri 30 5 -0.5 -0.5 1  60 40 0.5 -0.3 1  10 40 0 0.6 1
EOF
c=tests/fuzz/corpus_candump
"$b/qshade-can" send --sim --node 5 --msg-bytes 64 "$src/tri.qss" --log "$c/01_send_classic.log"
"$b/qshade-can" send --sim --fd --brs --node 9 "$src/tri.qss" --log "$c/02_send_fd.log"
"$b/qshade-can" upload --sim --node 3 "$src/cube.qsm" --log "$c/03_upload.log"
"$b/qshade-can" send --sim --node 5 --bs 2 --stmin 1 --msg-bytes 64 "$src/tri.qss" --log "$src/bs.log"
# the other line forms around a recorded exchange: comments, blank lines, a bare frame, the
# direction markers of candump -x, remote, error, 29-bit and FD frames of other IDs, `_D`
{
    echo "# candump -L log with every line form the parser takes"
    echo
    head -3 "$src/bs.log" | sed 's/$/ R/'
    echo "123#DEADBEEF"
    echo "(1700000001.000500) vcan0 7FF#R"
    echo "(1700000001.000501) vcan0 123#R8 T"
    echo "(1700000001.000502) vcan0 20000004#0000000000000000"
    echo "(1700000001.000503) vcan1 1ABCDEF0#01.02.03"
    echo "(1700000001.000504) vcan0 456##1000102030405060708090A0B"
    echo "(1700000001.000505) vcan0 321#0102030405060708_C"
    tail -n +4 "$src/bs.log"
} >"$c/04_line_forms.log"
# candump's plain output (can-utils lib.c: "%03X  " then " [%d] " classic, "[%02d] " CAN FD,
# " %02X" per byte; -x adds "RX|TX B|- E|-"), from candump -L lines: $1 -x adds the -x fields,
# $2 drops the timestamps
to_plain() {
    awk -v x="$1" -v nots="$2" '{
        fr = $3; i = index(fr, "#"); id = substr(fr, 1, i - 1); d = substr(fr, i + 1)
        fd = substr(d, 1, 1) == "#"; brs = fd && substr(d, 2, 1) ~ /[13579BbDdFf]/
        if (fd) d = substr(d, 3)
        n = length(d) / 2; b = ""
        for (k = 0; k < n; k++) b = b " " substr(d, 2 * k + 1, 2)
        printf "%s  %s  ", nots ? "" : $1, $2
        if (x) printf "%s %s -  ", NR % 2 ? "TX" : "RX", brs ? "B" : "-"
        if (fd) printf "%s  [%02d] %s\n", id, n, b; else printf "%s   [%d] %s\n", id, n, b
    }'
}
to_plain "" "" <"$c/01_send_classic.log" >"$c/05_plain_classic.log"
to_plain 1 "" <"$c/02_send_fd.log" >"$c/06_plain_fd_x.log"
# the other plain line forms around a recorded exchange: no timestamps, remote, error and
# 29-bit frames, candump -a's ASCII column
{
    echo "# candump vcan0 (plain output)"
    to_plain "" 1 <"$src/bs.log" | head -3
    echo "  vcan0  123   [4]  remote request"
    echo "  vcan0  20000004   [8]  00 04 00 00 00 00 00 00   ERRORFRAME"
    echo "  vcan1  1ABCDEF0   [3]  01 02 03"
    echo "  vcan0  456   [4]  41 42 20 43   'AB C'"
    to_plain "" 1 <"$src/bs.log" | tail -n +4
} >"$c/07_plain_forms.log"
ls -l tests/fuzz/corpus_node tests/fuzz/corpus_node_auth tests/fuzz/corpus_bands tests/fuzz/corpus_blob tests/fuzz/corpus_candump
