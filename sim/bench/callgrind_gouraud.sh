#!/usr/bin/env bash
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

run_one() { # tag toggle args...
    local tag=$1 toggle=$2; shift 2
    rm -f "$out/callgrind.out.$tag"
    if ! valgrind --tool=callgrind --toggle-collect="$toggle" --callgrind-out-file="$out/callgrind.out.$tag" \
            "$bin" "$@" >"$out/run.$tag.txt" 2>"$out/valgrind.$tag.log"; then
        echo "bench-gouraud: run $tag failed, see $out/valgrind.$tag.log" >&2
        return 1
    fi
}

pids=()
queue() {
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
    run_one "$@" &
    pids+=($!)
}
for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        queue "sphere.$m.$f" render_frame3d sphere --method "$m" --format "$f" --frames "$frames"
    done
done
for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        for g in 40x25 10x6; do
            queue "hfm.$m.$f.$g" render_frame --method "$m" --format "$f" --frames 3 --grid "$g"
        done
    done
done
grids=(40x25 20x12 10x6 5x4 3x2)
for g in "${grids[@]}"; do
    for m in gouraud-incr gouraud-sierpinski; do
        queue "hf.$m.$g" render_frame --method "$m" --format rgb565 --frames 3 --grid "$g"
    done
done
fail=0
for p in "${pids[@]}"; do wait "$p" || fail=1; done
[ "$fail" = 0 ] || exit 1

# From a callgrind.out: "incl FN" = inclusive Ir of FN; "spans" = the Ir and the count of the
# span callbacks (the calls the walker - qs_raster_walk and walk_part, if gcc kept it apart -
# makes to anything but its own helpers walk_part / edge_start); "walk" = the walker's own Ir
# plus its helpers'. Names are compressed as "(id) name".
cg() {
    awk -v MODE="$2" -v FN="${3:-}" '
        function fname(s,   id, rest) {
            if (s ~ /^\(/) {
                id = s; sub(/\).*$/, "", id); sub(/^\(/, "", id)
                rest = s; sub(/^\([0-9]+\) ?/, "", rest)
                if (rest != "") names[id] = rest
                return names[id]
            }
            return s
        }
        function walker(f) { return f == "qs_raster_walk" || f ~ /^walk_part/ }
        function helper(f) { return f ~ /^walk_part/ || f ~ /^edge_start/ }
        /^fn=/    { cur = fname(substr($0, 4)); next }
        /^cfn=/   { callee = fname(substr($0, 5)); next }
        /^calls=/ { incall = 1; split(substr($0, 7), cc, " "); ncalls = cc[1]; next }
        /^[0-9+*-]/ {
            c = (NF >= 2) ? $2 : 0
            if (incall) {
                if (callee != cur) incl[cur] += c
                if (walker(cur) && !helper(callee)) { spanc += c; spann += ncalls }
                if (walker(cur) && helper(callee) && callee ~ /^edge_start/) walk += c
                incall = 0
            } else {
                incl[cur] += c
                if (walker(cur)) walk += c
            }
            next
        }
        END {
            if (MODE == "incl") printf "%.0f\n", incl[FN]
            else if (MODE == "walk") printf "%.0f\n", walk
            else printf "%.0f %.0f\n", spanc, spann
        }' "$1"
}
key() { sed -n "s/^$2=//p" "$1"; }

table="$out/table.md"
{
    echo "sphere-bench, $frames frames per run (covered pixels summed over them); instructions per covered pixel"
    echo
    echo "| method | format | whole frame | span loop | walk | spans/frame | px/span |"
    echo "|---|---|---:|---:|---:|---:|---:|"
} >"$table"
for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        tag="sphere.$m.$f"
        cov=$(key "$out/run.$tag.txt" covered_px_total)
        whole=$(cg "$out/callgrind.out.$tag" incl render_frame3d)
        read -r span nspan < <(cg "$out/callgrind.out.$tag" spans)
        walk=$(cg "$out/callgrind.out.$tag" walk)
        awk -v m="$m" -v f="$f" -v c="$cov" -v w="$whole" -v s="$span" -v k="$walk" -v n="$nspan" -v fr="$frames" \
            'BEGIN { printf "| %s | %s | %.1f | %.1f | %.1f | %.0f | %.2f |\n", m, f, w / c, s / c, k / c, n / (2 * fr), 2 * c / n }' \
            >>"$table"
    done
done
{
    echo
    echo "The foundation's height field (no z-buffer, every pixel covered once), 3 frames: grid 40x25"
    echo "(triangles ~10 px tall) and 10x6 (~40 px)"
    echo
    echo "| method | format | grid | whole frame | span loop | walk | px/span |"
    echo "|---|---|---|---:|---:|---:|---:|"
} >>"$table"
for m in "${methods[@]}"; do
    for f in "${formats[@]}"; do
        for g in 40x25 10x6; do
            tag="hfm.$m.$f.$g"
            cov=$(key "$out/run.$tag.txt" covered_px_per_frame)
            whole=$(cg "$out/callgrind.out.$tag" incl render_frame)
            read -r span nspan < <(cg "$out/callgrind.out.$tag" spans)
            walk=$(cg "$out/callgrind.out.$tag" walk)
            awk -v m="$m" -v f="$f" -v g="$g" -v c="$cov" -v w="$whole" -v s="$span" -v k="$walk" -v n="$nspan" \
                'BEGIN { printf "| %s | %s | %s | %.1f | %.1f | %.1f | %.2f |\n", m, f, g, w / (3 * c), s / (3 * c), k / (3 * c), 4 * c / n }' \
                >>"$table"
        done
    done
done
{
    echo
    echo "G2 size sweep: the height field (sim/tools/qshade_bench.c) at coarser grids, RGB565, 3 frames"
    echo
    echo "| grid | triangle height px | method | whole frame | span loop | walk | spans/frame |"
    echo "|---|---:|---|---:|---:|---:|---:|"
} >>"$table"
for g in "${grids[@]}"; do
    for m in gouraud-incr gouraud-sierpinski; do
        tag="hf.$m.$g"
        cov=$(key "$out/run.$tag.txt" covered_px_per_frame)
        whole=$(cg "$out/callgrind.out.$tag" incl render_frame)
        read -r span nspan < <(cg "$out/callgrind.out.$tag" spans)
        walk=$(cg "$out/callgrind.out.$tag" walk)
        gy=${g#*x}
        awk -v g="$g" -v gy="$gy" -v m="$m" -v c="$cov" -v w="$whole" -v s="$span" -v k="$walk" -v n="$nspan" \
            'BEGIN { printf "| %s | %.0f | %s | %.1f | %.1f | %.1f | %.0f |\n", g, 240 / gy, m, w / (3 * c), s / (3 * c), k / (3 * c), n / 4 }' \
            >>"$table"
    done
done
echo "$(valgrind --version); $("${CC:-cc}" --version 2>/dev/null | head -1), -std=c11 -O2 -g"
cat "$table"
echo "bench-gouraud: done in $((SECONDS - start)) s; outputs in $out/"
