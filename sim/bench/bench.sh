#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The speed/accuracy benchmark (make bench): measure, count, report.
#   bash sim/bench/bench.sh TRADE_BINARY OUT_DIR [--quick] [--arm]
# 1. qshade-trade measure: accuracy against the double reference, wall time (medians, rows
#    interleaved, ratio to gouraud-incr), auto's choices, crops          -> OUT/acc.tsv ...
# 2. callgrind per scene and format: one process runs every row (method, auto at E = 1, 2, 4,
#    8) in trade_row; --dump-after=trade_row gives one profile per row and frame; whole frame =
#    inclusive Ir of trade_row, span loop = the span callbacks of the rasterizer's walker
#    (callgrind_lib.sh cg_spans), per covered pixel                       -> OUT/cg.tsv
# 3. Cortex-M4 / M0+: the count-arm table (QEMU plugin) if present ($B/fw/count or
#    build/fw/count); --arm runs `make count-arm` first (QEMU: not in --quick)
# 4. memory: -fstack-usage of every shade/*.c (stack frames of each method's triangle setup
#    and of its span functions) and the .o sections (tables)             -> OUT/mem.tsv
# 4b. the cost curve (sim/bench/cost_curve.sh): sphere-bench's scene at 5 tessellations and 3
#    viewports, whole frame / span loop / the rest against size           -> OUT/curve/curve.tsv
# 5. qshade-trade report: docs/tradeoffs.md and docs/tradeoffs/*.png (--quick: OUT/report/,
#    the committed report stays as it is)
# Env: B (build dir, default build), JOBS (parallel callgrind runs, default 2), CC.
set -euo pipefail
bin=$1 out=$2; shift 2
quick=0 arm=0
for a in "$@"; do
    case $a in
        --quick) quick=1 ;;
        --arm) arm=1 ;;
        *) echo "bench: unknown option $a (--quick, --arm)" >&2; exit 2 ;;
    esac
done
B=${B:-build} jobs=${JOBS:-2} who=bench
command -v valgrind >/dev/null || { echo "bench: valgrind not found (apt-get install valgrind)" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "bench: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }
start=$SECONDS
rm -rf "$out"; mkdir -p "$out/cg"
qarg=(); [ $quick = 1 ] && qarg=(--quick)

echo "bench: 1/5 accuracy and wall time" >&2
"$bin" measure --out "$out" "${qarg[@]}"
t1=$((SECONDS - start))

echo "bench: 2/5 callgrind (every row of every scene and format)" >&2
mapfile -t scenes < <("$bin" scenes "${qarg[@]}")
mapfile -t rows < <("$bin" rows)
formats=(rgb888 rgb565)
frames=2; [ $quick = 1 ] && frames=1
n=$(( ${#scenes[@]} * ${#formats[@]} )) i=0
cg_one() { # SCENE FORMAT
    valgrind --tool=callgrind --toggle-collect=trade_row --dump-after=trade_row \
        --callgrind-out-file="$out/cg/cg.$1.$2" "$bin" frame --scene "$1" --format "$2" --frames "$frames" \
        >"$out/cg/run.$1.$2.txt" 2>"$out/cg/valgrind.$1.$2.log" || { echo "bench: callgrind $1 $2 failed" >&2; return 1; }
}
pids=()
for s in "${scenes[@]}"; do
    for f in "${formats[@]}"; do
        while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
        i=$((i + 1)); printf '\rbench: callgrind %-13s %s (%d rows) %3d%%' "$s" "$f" "${#rows[@]}" $((100 * (i - 1) / n)) >&2
        cg_one "$s" "$f" & pids+=($!)
    done
done
for p in "${pids[@]}"; do wait "$p"; done
printf '\rbench: callgrind done%50s\n' "" >&2
. "$(dirname "$0")/callgrind_lib.sh"
printf 'scene\tformat\trow\twhole\tspan\tcovered\tframes\n' >"$out/cg.tsv"
for s in "${scenes[@]}"; do
    for f in "${formats[@]}"; do
        run="$out/cg/run.$s.$f.txt"
        r=0
        while read -r line; do
            name=$(sed -n 's/.*name=\([^ ]*\).*/\1/p' <<<"$line")
            nf=$(sed -n 's/.*frames=\([0-9]*\).*/\1/p' <<<"$line")
            cov=$(sed -n 's/.*covered_px_total=\([0-9]*\).*/\1/p' <<<"$line")
            whole=0 span=0
            for ((k = 1; k <= nf; k++)); do
                d="$out/cg/cg.$s.$f.$((r * nf + k))"
                w=$(cg_incl "$d" trade_row) || { echo "bench: no trade_row in $d" >&2; exit 1; }
                read -r sp _ < <(cg_spans "$d")
                whole=$((whole + w)) span=$((span + sp))
            done
            printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$s" "$f" "$name" "$whole" "$span" "$cov" "$nf" >>"$out/cg.tsv"
            r=$((r + 1))
        done < <(grep '^row=' "$run")
    done
done
t2=$((SECONDS - start - t1))

# ---- peer: Mesa llvmpipe through OSMesa on sphere-bench (sim/bench/peer_osmesa.c) ------------
# qshade-trade tris writes the frames' drawn triangles after qshade's vertex pass (and qshade's
# gouraud-incr / phong images of them); qshade-peer-osmesa draws them with llvmpipe, one
# thread, under callgrind: one dump per frame, each model's cold pass (JIT compiles) then its
# warm pass (the figure), covered pixels by an occlusion query, its images against qshade's.
# The same frames as step 2 (0 and 1; --quick: 0). Without libOSMesa, or if the peer fails,
# the step is skipped and says why in OUT/peer.tsv (the report prints it): no number then.
# About 20 s, nearly all of it valgrind translating Mesa and LLVM (7 s under --tool=none); the
# warm counts repeat from run to run within 0.01 %.
#                                                                   -> OUT/peer.tsv, OUT/peer/
echo "bench: peer: Mesa llvmpipe through OSMesa (callgrind, one thread)" >&2
tp=$SECONDS pdir=$out/peer peer=$B/qshade-peer-osmesa
mkdir -p "$pdir"
printf 'renderer\tmodel\twhole\tcovered\tinstr_px\tframes\tcold_first\n' >"$out/peer.tsv"
peer_skip() { echo "bench: peer skipped: $1" >&2; echo "# skip=$1" >>"$out/peer.tsv"; }
pframes=2; [ $quick = 1 ] && pframes=1
if ! pkg-config --exists osmesa 2>/dev/null; then
    peer_skip "libOSMesa not installed: apt-get install libosmesa6-dev"
elif ! make --no-print-directory B="$B" CC="${CC:-cc}" "$peer" >"$pdir/build.log" 2>&1; then
    peer_skip "the peer did not build (see $pdir/build.log)"
elif ! "$bin" tris --frames "$pframes" --img "$pdir" -o "$pdir/tris.txt"; then
    peer_skip "qshade-trade tris failed"
elif ! LP_NUM_THREADS=0 GALLIUM_DRIVER=llvmpipe MESA_SHADER_CACHE_DISABLE=true valgrind --tool=callgrind \
        --toggle-collect=peer_frame --dump-after=peer_frame --callgrind-out-file="$pdir/cg" \
        "$peer" "$pdir/tris.txt" --img "$pdir" >"$pdir/run.txt" 2>"$pdir/valgrind.log"; then
    peer_skip "the peer run failed (see $pdir/valgrind.log)"
else
    # dump N is the peer's call=N line; whole = the warm frames' totals, cold_first = the
    # first frame of the cold pass, covered = the occlusion queries of the same frames
    declare -A pw=() pc=() pf=() pcov=()
    pbad=""
    while read -r n m k p; do
        t=$(sed -n 's/^totals: *//p' "$pdir/cg.$n" 2>/dev/null || true)
        [ -n "$t" ] || { pbad="no callgrind dump $pdir/cg.$n"; break; }
        if [ "$p" = warm ]; then pw[$m]=$(( ${pw[$m]:-0} + t )) pf[$m]=${pf[$m]:+${pf[$m]},}$k
        elif [ -z "${pc[$m]:-}" ]; then pc[$m]=$t; fi
    done < <(sed -n 's/^call=\([0-9]*\) model=\([a-z]*\) frame=\([0-9]*\) pass=\([a-z]*\)$/\1 \2 \3 \4/p' "$pdir/run.txt")
    while read -r m q; do pcov[$m]=$(( ${pcov[$m]:-0} + q )); done \
        < <(sed -n 's/^covered model=\([a-z]*\) frame=[0-9]* query=\([0-9]*\) .*/\1 \2/p' "$pdir/run.txt")
    for m in gouraud phong; do
        if [ -z "$pbad" ] && { [ -z "${pw[$m]:-}" ] || [ "${pcov[$m]:-0}" -le 0 ]; }; then
            pbad="no warm frame or no covered pixel for $m in $pdir/run.txt"
        fi
    done
    if [ -n "$pbad" ]; then
        peer_skip "$pbad"
    else
        for m in gouraud phong; do
            awk -v m="$m" -v w="${pw[$m]}" -v c="${pcov[$m]}" -v f="${pf[$m]}" -v k="${pc[$m]}" \
                'BEGIN { printf "llvmpipe\t%s\t%d\t%d\t%.2f\t%s\t%d\n", m, w, c, w / c, f, k }' >>"$out/peer.tsv"
        done
        sed -n 's/^\(renderer=\|version=\|threads=\|covered \|image \)/# &/p' "$pdir/run.txt" >>"$out/peer.tsv"
        echo "bench: peer: llvmpipe $(awk -F'\t' '$1 == "llvmpipe" { printf "%s %.1f  ", $2, $5 }' "$out/peer.tsv")instr/px" >&2
    fi
fi
echo "# time_s=$((SECONDS - tp))" >>"$out/peer.tsv"
# ---- end of the peer step ------------------------------------------------------------------

echo "bench: 3/5 Cortex-M4 / M0+ counts" >&2
armtab=""
if [ $arm = 1 ] && [ $quick = 0 ]; then make --no-print-directory B="$B" count-arm >"$out/count-arm.log" 2>&1 || echo "bench: count-arm failed (see $out/count-arm.log)" >&2; fi
for c in "$B/fw/count/count-table.md" build/fw/count/count-table.md; do
    [ -f "$c" ] && { armtab=$c; break; }
done
[ -n "$armtab" ] && echo "bench: using $armtab ($(date -r "$armtab" -u '+%Y-%m-%d %H:%M UTC'))" >&2 || echo "bench: no count-arm table (make count-arm)" >&2

echo "bench: 4/5 memory (stack frames, tables)" >&2
mkdir -p "$out/su"
printf 'file\tfunction\tstack\n' >"$out/stack.tsv"
printf 'file\trodata\tdata\tbss\n' >"$out/sections.tsv"
for c in $(find firmware/src/shade -name "*.c" | sort); do
    o="$out/su/$(basename "${c%.c}").o"
    ${CC:-cc} -std=c11 -O2 -Ifirmware/include -Ifirmware/config -fstack-usage -c "$c" -o "$o"
    awk -F'\t' -v f="$(basename "$c")" '{ split($1, a, ":"); printf "%s\t%s\t%s\n", f, a[length(a)], $2 }' "${o%.o}.su" >>"$out/stack.tsv"
    size -A "$o" | awk -v f="$(basename "$c")" '$1 ~ /^\.rodata/ { r += $2 } $1 ~ /^\.data/ { d += $2 } $1 ~ /^\.bss/ { b += $2 }
        END { printf "%s\t%d\t%d\t%d\n", f, r, d, b }' >>"$out/sections.tsv"
done
t3=$((SECONDS - start - t1 - t2))

# ---- cost curve (sim/bench/cost_curve.sh): whole-frame instructions against sphere
# tessellation and viewport, gouraud-incr and phong-pair (+ phong-fd when the tool has it),
# RGB888, 20 to 30 s for 30 points on 2 cores; --quick: a 4-point subset. Its time goes into
# OUT/curve/info.txt (the report's section prints it), not into t1..t3.
echo "bench: 4b cost curve" >&2
JOBS="$jobs" bash "$(dirname "$0")/cost_curve.sh" "$B/qshade-bench" "$out/curve" "${qarg[@]}"
curve_arg=(--curve "$out/curve/curve.tsv")
# ---- end of cost curve

echo "bench: 5/5 report" >&2
if [ $quick = 1 ]; then docs="$out/report/tradeoffs.md" plots="$out/report/tradeoffs"; else docs=docs/tradeoffs.md plots=docs/tradeoffs; fi
mkdir -p "$plots"
for c in "$out"/crops/*.png; do [ -f "$c" ] && cp "$c" "$plots/crops-$(basename "$c")"; done
info="$out/info.txt"
{ echo "cc=$(${CC:-cc} --version | head -1)"; echo "valgrind=$(valgrind --version)"; echo "cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')";
  echo "time_measure=$t1"; echo "time_callgrind=$t2"; echo "time_mem=$t3"; echo "date=$(date -u '+%Y-%m-%d %H:%M UTC')"; } >"$info"
"$bin" report --dir "$out" --docs "$docs" --plots "$plots" ${armtab:+--arm "$armtab"} "${curve_arg[@]}" "${qarg[@]}"
echo "bench: done in $((SECONDS - start)) s (measure ${t1} s, callgrind ${t2} s); report $docs, plots $plots/" >&2
