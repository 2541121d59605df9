#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerate firmware/src/shade/auto/auto_table.h (make auto-table): the auto method's cost model and
# error bounds, measured on whatever methods are compiled in.
#   bash sim/bench/auto_table.sh TRADE_BINARY OUT_DIR [SAMPLES]
# 1. cost: for every method (but auto) and format, callgrind over auto's probe (qshade-trade
#    autocost: 400 small triangles of ~9 px in probe_small, 12 large ones of ~1900 px in
#    probe_big, each drawn through one qs_draw_batch as the scene pipeline draws); per triangle t
#    and per pixel a from the two inclusive costs: Ir_small = t N_s + a P_s, Ir_big = t N_b + a P_b;
#    and auto's decision alone (autocost --decide: probe_decide / triangles). -> OUT_DIR/costs.txt
# 2. error: qshade-trade autotable (random triangles against the double reference, binned as
#    auto.h says) writes the table.
set -euo pipefail
bin=$1 out=$2 samples=${3:-3000}
jobs=${QS_BENCH_JOBS:-2}
who=auto-table
mkdir -p "$out"
. "$(dirname "$0")/callgrind_lib.sh"
command -v valgrind >/dev/null || { echo "auto-table: valgrind not found (apt-get install valgrind)" >&2; exit 1; }
start=$SECONDS
mapfile -t methods < <("$bin" rows | grep -v '^auto-e')
n=$(( ${#methods[@]} * 2 )) i=0
cost_run() { # METHOD FORMAT
    local tag="cost.$1.$2"
    valgrind --tool=callgrind --toggle-collect=probe_small --toggle-collect=probe_big \
        --callgrind-out-file="$out/callgrind.out.$tag" "$bin" autocost --method "$1" --format "$2" \
        >"$out/run.$tag.txt" 2>"$out/valgrind.$tag.log" || { echo "auto-table: $tag failed" >&2; return 1; }
}
pids=()
for m in "${methods[@]}"; do
    for f in rgb888 rgb565; do
        while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
        i=$((i + 1)); printf '\rauto-table: cost %-22s %s %3d%%' "$m" "$f" $((100 * i / n)) >&2
        cost_run "$m" "$f" & pids+=($!)
    done
done
for f in rgb888 rgb565; do # the decision alone: instructions per triangle
    valgrind --tool=callgrind --toggle-collect=probe_decide --callgrind-out-file="$out/callgrind.out.decide.$f" \
        "$bin" autocost --decide --format "$f" >"$out/run.decide.$f.txt" 2>"$out/valgrind.decide.$f.log" &
    pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
echo >&2
: >"$out/costs.txt"
for f in rgb888 rgb565; do
    d=$(cg_incl "$out/callgrind.out.decide.$f" probe_decide)
    awk -v d="$d" -v n="$(key "$out/run.decide.$f.txt" tris)" -v f="$f" \
        'BEGIN { printf "auto %s %.0f 0\n", f, d / n }' >>"$out/costs.txt"
done
for m in "${methods[@]}"; do
    for f in rgb888 rgb565; do
        tag="cost.$m.$f"
        s=$(cg_incl "$out/callgrind.out.$tag" probe_small) b=$(cg_incl "$out/callgrind.out.$tag" probe_big)
        awk -v m="$m" -v f="$f" -v s="$s" -v b="$b" -v ns="$(key "$out/run.$tag.txt" small_tris)" \
            -v ps="$(key "$out/run.$tag.txt" small_px)" -v nb="$(key "$out/run.$tag.txt" big_tris)" \
            -v pb="$(key "$out/run.$tag.txt" big_px)" 'BEGIN {
              det = ns * pb - nb * ps; t = (s * pb - b * ps) / det; a = (ns * b - nb * s) / det
              if (t < 1) t = 1; if (a < 0) a = 0
              printf "%s %s %.0f %.3f\n", m, f, t, a }' >>"$out/costs.txt"
    done
done
"$bin" autotable --costs "$out/costs.txt" --out firmware/src/shade/auto/auto_table.h --samples "$samples" | tee "$out/bins.txt"
cp "$out/costs.txt" "$out/costs.final.txt"
echo "auto-table: firmware/src/shade/auto/auto_table.h written in $((SECONDS - start)) s (costs in $out/costs.txt)"
