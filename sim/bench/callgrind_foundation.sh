#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Instructions per covered pixel of the foundation methods, counted by callgrind.
#
#   bash sim/bench/callgrind_foundation.sh [BENCH_BINARY]     (make bench-foundation)
#
# One process per method and format runs qshade-bench under
#   valgrind --tool=callgrind --toggle-collect=render_frame
# so only the N measured frames are counted (not the mesh build nor the pixel-count frame).
# instr/px whole frame = inclusive Ir of render_frame / (frames * covered px),
# instr/px span loop   = inclusive Ir of the method's *_span function, divided the same way.
# Outputs (callgrind.out.*, callgrind_annotate listings, program output, table.md) go to
# build/bench/. Env: QS_BENCH_FRAMES (default 3), QS_BENCH_JOBS (default 2).
set -euo pipefail

bin=${1:-build/qshade-bench}
frames=${QS_BENCH_FRAMES:-3}
jobs=${QS_BENCH_JOBS:-2}
out=build/bench

for tool in valgrind callgrind_annotate; do
    if ! command -v "$tool" >/dev/null 2>&1; then
        echo "bench-foundation: '$tool' not found; install valgrind:  apt-get install valgrind" >&2
        exit 1
    fi
done
if [ ! -x "$bin" ]; then
    echo "bench-foundation: no benchmark binary '$bin' (make build/qshade-bench)" >&2
    exit 1
fi

mkdir -p "$out"
methods=(flat gouraud gouraud-incr phong)
formats=(rgb888 rgb565)
declare -A span_fn=([flat]=flat_span [gouraud]=gouraud_span [gouraud-incr]=qs_incr_span
                    [phong]=phong_span)

start=$SECONDS

who=bench-foundation
. "$(dirname "$0")/callgrind_lib.sh"
for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        cg_queue "$m.$f" render_frame --method "$m" --format "$f" --frames "$frames"
    done
done
cg_wait

table="$out/table.md"
{
    echo "| method | format | covered px/frame | instr/px whole frame | instr/px span loop |"
    echo "|---|---|---:|---:|---:|"
} >"$table"
for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        tag="$m.$f"
        cov=$(key "$out/run.$tag.txt" covered_px_per_frame)
        whole=$(cg_incl "$out/callgrind.out.$tag" render_frame) ||
            { echo "bench-foundation: render_frame not in $out/callgrind.out.$tag" >&2; exit 1; }
        span=$(cg_incl "$out/callgrind.out.$tag" "${span_fn[$m]}") ||
            { echo "bench-foundation: ${span_fn[$m]} not in $out/callgrind.out.$tag" >&2; exit 1; }
        if [ -z "$cov" ] || [ "$cov" -le 0 ]; then
            echo "bench-foundation: no covered pixels in $out/run.$tag.txt" >&2
            exit 1
        fi
        awk -v m="$m" -v f="$f" -v c="$cov" -v w="$whole" -v s="$span" -v n="$frames" \
            'BEGIN { printf "| %s | %s | %d | %.1f | %.1f |\n", m, f, c, w / (n * c), s / (n * c) }' \
            >>"$table"
    done
done

r0="$out/run.${methods[0]}.${formats[0]}.txt"
echo "scene: 320x240, $(key "$r0" triangles_per_frame) ptri/frame," \
     "$(key "$r0" spans_per_frame) spans/frame, $frames frames per run;" \
     "$(valgrind --version); $("${CC:-cc}" --version 2>/dev/null | head -1), -std=c11 -O2 -g"
cat "$table"
echo "bench-foundation: $(( ${#methods[@]} * ${#formats[@]} )) runs in $((SECONDS - start)) s; outputs in $out/"
