#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The cost curve (make bench; docs/tradeoffs.md "Cost curve"): whole-frame x86 instructions of
# sphere-bench's scene against its size, to show where the per-triangle cost overtakes the
# per-pixel cost.
#
#   bash sim/bench/cost_curve.sh BENCH_BINARY OUT_DIR [--quick] [--methods "M1 M2 ..."]
#
# Grid: UV sphere 8x8, 16x16, 32x32, 64x64, 128x128 (stacks x slices; 128x128 = 16,641
# vertices and 32,512 triangles, within qs_mesh's 65535) at 160x120, 320x240, 640x480, RGB888
# (the format the report's other x86 figures lead with), frame 0, the sphere-bench camera
# (qshade-bench sphere --sphere --size; at 32x32 and 320x240 exactly sphere-bench). Methods:
# --methods, default "gouraud-incr phong-pair", plus phong-fd whenever BENCH_BINARY accepts it
# (probed natively on a 3x3 sphere: qs_method_parse refuses an unknown or compiled-out name and
# the tool exits 2). --quick: 8x8 and 32x32 at 160x120 only (a smoke test).
#
# One callgrind run per point (--toggle-collect=render_frame3d: prepare, clears, draw; not the
# mesh build nor the counting pass), at most 2 at a time ($JOBS, default 2: the machine has 2
# cores; more would only queue). Per point, from callgrind_lib.sh:
#   whole = inclusive Ir of render_frame3d
#   span  = cg_spans: the span callbacks of the rasterizer's walker plus the fused kernels' own
#           loop (per covered pixel and per span start)
#   clear = inclusive Ir of qs_fb_clear + qs_zbuf_clear (per viewport pixel, not per covered)
#   the rest (whole - span - clear) is the per-triangle / per-vertex part: vertex pass, the
#   triangle loop (culled ones too), triangle setup.
# Outputs: OUT/curve.tsv (method, format, sphere, w, h, whole, span, covered px, drawn
# triangles, clear, mesh triangles, mesh vertices), OUT/info.txt (time_curve=, jobs=), the
# runs in OUT/cg/. The report (qshade-trade report --curve OUT/curve.tsv) draws the table and
# the plot. 20 to 30 s for two methods on 2 cores (each run is under 1 s of callgrind).
set -euo pipefail
bin=$1 out=$2; shift 2
quick=0
methods="gouraud-incr phong-pair"
while [ $# -gt 0 ]; do
    case $1 in
        --quick) quick=1 ;;
        --methods) [ $# -ge 2 ] || { echo "cost-curve: --methods needs a list" >&2; exit 2; }; methods=$2; shift ;;
        *) echo "cost-curve: unknown option $1 (--quick, --methods LIST)" >&2; exit 2 ;;
    esac
    shift
done
command -v valgrind >/dev/null || { echo "cost-curve: valgrind not found (apt-get install valgrind)" >&2; exit 1; }
[ -x "$bin" ] || { echo "cost-curve: no benchmark binary '$bin' (make build/qshade-bench)" >&2; exit 1; }
jobs=${JOBS:-2}
[ "$jobs" -ge 1 ] 2>/dev/null || jobs=2
[ "$jobs" -le 2 ] || jobs=2
start=$SECONDS

probe() { "$bin" sphere --method "$1" --frames 1 --sphere 3x3 --size 8x6 >/dev/null 2>&1; }
read -r -a ms <<<"$methods"
case " $methods " in *" phong-fd "*) ;; *) probe phong-fd && ms+=(phong-fd) ;; esac
for m in "${ms[@]}"; do
    probe "$m" || { echo "cost-curve: $bin does not accept --method $m" >&2; exit 1; }
done
if [ $quick = 1 ]; then spheres=(8x8 32x32) sizes=(160x120); else
    spheres=(8x8 16x16 32x32 64x64 128x128) sizes=(160x120 320x240 640x480); fi
fmt=rgb888

rm -rf "$out"; mkdir -p "$out/cg"
who=cost-curve
outdir=$out
out=$out/cg # callgrind_lib.sh writes its files under $out
. "$(dirname "$0")/callgrind_lib.sh"
n=$(( ${#ms[@]} * ${#sizes[@]} * ${#spheres[@]} )) i=0
for m in "${ms[@]}"; do
    for z in "${sizes[@]}"; do
        for s in "${spheres[@]}"; do
            i=$((i + 1)); printf '\rcost-curve: %-13s %-8s %-8s %3d/%d' "$m" "$s" "$z" "$i" "$n" >&2
            cg_queue "$m.$s.$z" render_frame3d sphere --method "$m" --format "$fmt" --frames 1 --sphere "$s" --size "$z"
        done
    done
done
cg_wait
printf '\rcost-curve: %d runs done%40s\n' "$n" "" >&2

tsv=$outdir/curve.tsv
printf 'method\tformat\tsphere\tw\th\twhole\tspan\tcovered\tdrawn\tclear\tmesh_tri\tmesh_vtx\n' >"$tsv"
for m in "${ms[@]}"; do
    for z in "${sizes[@]}"; do
        for s in "${spheres[@]}"; do
            t="$m.$s.$z" f="$out/callgrind.out.$m.$s.$z" r="$out/run.$m.$s.$z.txt"
            whole=$(cg_incl "$f" render_frame3d) || { echo "cost-curve: no render_frame3d in $f" >&2; exit 1; }
            read -r span _ < <(cg_spans "$f")
            c1=$(cg_incl "$f" qs_fb_clear || echo 0) c2=$(cg_incl "$f" qs_zbuf_clear || echo 0)
            cov=$(key "$r" covered_px_total) drawn=$(key "$r" triangles_drawn_total)
            mt=$(key "$r" mesh_triangles) mv=$(key "$r" mesh_vertices)
            [ -n "$cov" ] && [ -n "$drawn" ] || { echo "cost-curve: $t: no counts in $r" >&2; exit 1; }
            printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$m" "$fmt" "$s" "${z%x*}" "${z#*x}" \
                "$whole" "$span" "$cov" "$drawn" $((c1 + c2)) "$mt" "$mv" >>"$tsv"
        done
    done
done
{ echo "time_curve=$((SECONDS - start))"; echo "jobs=$jobs"; echo "points=$n"; echo "quick=$quick"; } >"$outdir/info.txt"
echo "cost-curve: $n points in $((SECONDS - start)) s ($jobs jobs): $tsv" >&2
