#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# What the z-buffer costs on sphere-bench, counted by callgrind (docs/scene-cost.md, "depth").
#
#   bash sim/bench/callgrind_depth.sh [BENCH_BINARY]        (after make build/qshade-bench)
#
# The sphere of sphere-bench split along its convex diagonals (qshade-bench sphere --convex:
# the same vertices, exactly convex) drawn with its z-buffer and without one (--no-zbuf:
# qs_scene_depth_free accepts it, nothing allocated, cleared or tested), per method and format.
# Per covered pixel (summed over the N frames): the inclusive Ir of render_frame3d (prepare,
# clears, draws). Checks that both runs end on the same frame (its FNV-1a) and cover the same
# pixels. Outputs in build/bench/depth/. Env: QS_BENCH_FRAMES (default 5), QS_BENCH_JOBS (2).
set -euo pipefail

bin=${1:-build/qshade-bench}
frames=${QS_BENCH_FRAMES:-5}
jobs=${QS_BENCH_JOBS:-2}
out=build/bench/depth
command -v valgrind >/dev/null 2>&1 || { echo "bench-depth: valgrind not found; install it:  apt-get install valgrind" >&2; exit 1; }
[ -x "$bin" ] || { echo "bench-depth: no benchmark binary '$bin' (make build/qshade-bench)" >&2; exit 1; }
mkdir -p "$out"
methods=(flat gouraud-incr gouraud phong phong-fd phong-bisect auto)
formats=(rgb565 rgb888)

who=bench-depth
. "$(dirname "$0")/callgrind_lib.sh"

for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        cg_queue "z.$m.$f" render_frame3d sphere --convex --method "$m" --format "$f" --frames "$frames"
        cg_queue "nz.$m.$f" render_frame3d sphere --convex --no-zbuf --method "$m" --format "$f" --frames "$frames"
    done
done
cg_wait

table=$out/depth-table.md
{
    printf '| method | format | z-buffered /px | without /px | saved /px | saved |\n|---|---|---:|---:|---:|---:|\n'
    for m in "${methods[@]}"; do
        for f in "${formats[@]}"; do
            zt=$out/run.z.$m.$f.txt nt=$out/run.nz.$m.$f.txt
            [ "$(key "$nt" depth_free)" = 1 ] || { echo "bench-depth: $m $f: the mesh was not drawn without depth" >&2; exit 1; }
            for k in frame_fnv1a covered_px_total; do
                [ "$(key "$zt" $k)" = "$(key "$nt" $k)" ] || { echo "bench-depth: $m $f: $k differs without the z-buffer" >&2; exit 1; }
            done
            awk -v m="$m" -v f="$f" -v c="$(key "$zt" covered_px_total)" \
                -v a="$(cg_incl "$out/callgrind.out.z.$m.$f" render_frame3d)" \
                -v b="$(cg_incl "$out/callgrind.out.nz.$m.$f" render_frame3d)" \
                'BEGIN { printf "| %s | %s | %.1f | %.1f | %.1f | %.1f %% |\n", m, f, a / c, b / c, (a - b) / c, 100 * (a - b) / a }'
        done
    done
} | tee "$table"
echo "bench-depth: $table (same frame checksum and covered pixels with and without the z-buffer)"
