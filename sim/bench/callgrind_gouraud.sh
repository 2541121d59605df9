#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Instructions per covered pixel of the Gouraud family on sphere-bench, counted by callgrind
# (docs/gouraud-family.md).
#
#   bash sim/bench/callgrind_gouraud.sh [BENCH_BINARY]        (after make build/qshade-bench)
#
# One process per method and format runs
#   valgrind --tool=callgrind --toggle-collect=render_frame3d qshade-bench sphere ...
# so only the N sphere-bench frames are counted (prepare, clears, draws), not the mesh build
# nor the pixel counting done afterwards. Per covered pixel (summed over the N frames):
#   whole frame = inclusive Ir of render_frame3d,
#   span loop   = inclusive Ir of every span callback the rasterizer's walker makes (the
#                 same definition for every method, also where a method splits a span),
#   walk        = the walker's own Ir (edge setup and stepping, the indirect calls),
#   spans       = the number of those callbacks per frame (G2: lane spans). callgrind counts
#                 calls also outside the collected function, so the counting passes (one
#                 per sphere frame, one for the height field) are divided out.
# Then the G2 size sweep: the foundation's height field at coarser grids (bigger triangles),
# gouraud-incr against gouraud-sierpinski, instructions per pixel of the frame and the span
# loop. Outputs in build/bench/gouraud/. Env: QS_BENCH_FRAMES (default 5), QS_BENCH_JOBS (2).
set -euo pipefail

bin=${1:-build/qshade-bench}
frames=${QS_BENCH_FRAMES:-5}
jobs=${QS_BENCH_JOBS:-2}
out=build/bench/gouraud

for tool in valgrind; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "bench-gouraud: '$tool' not found; install valgrind:  apt-get install valgrind" >&2
        exit 1
    fi
done
[ -x "$bin" ] || { echo "bench-gouraud: no benchmark binary '$bin' (make build/qshade-bench)" >&2; exit 1; }
mkdir -p "$out"
methods=(gouraud gouraud-incr gouraud-sierpinski gouraud-evenodd gouraud-packed565 gouraud-highlight adaptive phong)
formats=(rgb888 rgb565)
start=$SECONDS

who=bench-gouraud
. "$(dirname "$0")/callgrind_lib.sh"

for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        cg_queue "sphere.$m.$f" render_frame3d sphere --method "$m" --format "$f" --frames "$frames"
    done
done
for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        for g in 40x25 10x6; do
            cg_queue "hfm.$m.$f.$g" render_frame --method "$m" --format "$f" --frames 3 --grid "$g"
        done
    done
done
grids=(40x25 20x12 10x6 5x4 3x2)
for g in "${grids[@]}"; do
    for m in gouraud-incr gouraud-sierpinski; do
        cg_queue "hf.$m.$g" render_frame --method "$m" --format rgb565 --frames 3 --grid "$g"
    done
done
cg_wait

# One table row: the leading columns, then per covered pixel the whole frame (inclusive Ir of
# RENDER_FN), the span loop and the walk, then spans per frame and pixels per span. PX: covered
# pixels summed over the NF measured frames; NCF: frames whose calls callgrind counted (the
# measured ones plus the unmeasured counting passes).
row() { # TAG RENDER_FN PX NF NCF COLUMN...
    local tag=$1 fn=$2 px=$3 nf=$4 ncf=$5 span nspan; shift 5
    read -r span nspan < <(cg_spans "$out/callgrind.out.$tag")
    awk -v cols="$*" -v c="$px" -v w="$(cg_incl "$out/callgrind.out.$tag" "$fn")" -v s="$span" \
        -v k="$(cg_walk "$out/callgrind.out.$tag")" -v n="$nspan" -v nf="$nf" -v ncf="$ncf" \
        'BEGIN { gsub(/ /, " | ", cols)
                 printf "| %s | %.1f | %.1f | %.1f | %.0f | %.2f |\n", cols, w / c, s / c, k / c, n / ncf, (c / nf) / (n / ncf) }'
}
head_row() { # TITLE LEADING-COLUMNS...
    local title=$1; shift
    printf '\n%s\n\n| %s | whole frame | span loop | walk | spans/frame | px/span |\n' "$title" "$(echo "$*" | sed 's/ / | /g')"
    printf '|%s---:|---:|---:|---:|---:|\n' "$(printf -- '---|%.0s' "$@")"
}

table="$out/table.md"
{
    head_row "sphere-bench, $frames frames per run; instructions per covered pixel" method format
    for m in "${methods[@]}"; do
        for f in "${formats[@]}"; do
            row "sphere.$m.$f" render_frame3d "$(key "$out/run.sphere.$m.$f.txt" covered_px_total)" "$frames" \
                $((2 * frames)) "$m" "$f"
        done
    done
    head_row "The foundation's height field (no z-buffer, every pixel covered once), 3 frames: grid 40x25 (triangles ~10 px tall) and 10x6 (~40 px)" method format grid
    for m in "${methods[@]}"; do
        for f in "${formats[@]}"; do
            for g in 40x25 10x6; do
                row "hfm.$m.$f.$g" render_frame $((3 * $(key "$out/run.hfm.$m.$f.$g.txt" covered_px_per_frame))) 3 4 \
                    "$m" "$f" "$g"
            done
        done
    done
    head_row "G2 size sweep: the height field at coarser grids, RGB565, 3 frames" grid height_px method
    for g in "${grids[@]}"; do
        for m in gouraud-incr gouraud-sierpinski; do
            row "hf.$m.$g" render_frame $((3 * $(key "$out/run.hf.$m.$g.txt" covered_px_per_frame))) 3 4 \
                "$g" $((240 / ${g#*x})) "$m"
        done
    done
} >"$table"
echo "$(valgrind --version); $("${CC:-cc}" --version 2>/dev/null | head -1), -std=c11 -O2 -g"
cat "$table"
echo "bench-gouraud: done in $((SECONDS - start)) s; outputs in $out/"
