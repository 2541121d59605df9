# SPDX-License-Identifier: MIT
# Sourced by the callgrind benchmark scripts (after setting bin, out, jobs and who): runs, and
# numbers out of a callgrind.out file, parsed directly (callgrind_annotate --inclusive=yes
# splits one function by inlined file).
#   cg_queue TAG TOGGLE ARGS...  run "$bin ARGS..." under callgrind --toggle-collect=TOGGLE in
#                     the background (at most $jobs at a time): $out/callgrind.out.TAG,
#                     run.TAG.txt (its output), valgrind.TAG.log, annotate.TAG.txt
#   cg_wait           wait for every queued run; exit 1 if one failed
#   cg_incl FILE FN   inclusive Ir of FN: its own cost lines (any fi=/fe= inline file) plus the
#                     inclusive cost of every call it makes (recursive self-calls not added
#                     again); exit status 1 if FN is not in FILE
#   cg_spans FILE     "IR COUNT" of the span callbacks: the calls the rasterizer's walker
#                     (qs_raster_walk, and walk_part if gcc kept it apart) makes to anything but
#                     its helpers walk_part / edge_start, plus the own instructions of the
#                     kernels on the fused walker (qs_incr_draw, qs_fill_q8 - flat's and the one-colour
#                     fill -, qs_phong_lit_const, qs_shade_phong_fd: loop, rows and
#                     span starts; COUNT has no calls of theirs). callgrind counts calls also
#                     outside the collected function, so COUNT includes unmeasured passes.
#   cg_walk FILE      the walker's own Ir plus its helpers'
#   key FILE NAME     the value of a NAME=value line
# Names are compressed in callgrind files as "(id) name".
cg_run() { # TAG TOGGLE ARGS...
    local tag=$1 toggle=$2; shift 2
    rm -f "$out/callgrind.out.$tag"
    if ! valgrind --tool=callgrind --toggle-collect="$toggle" --callgrind-out-file="$out/callgrind.out.$tag" \
            "$bin" "$@" >"$out/run.$tag.txt" 2>"$out/valgrind.$tag.log"; then
        echo "$who: run $tag failed, see $out/valgrind.$tag.log" >&2
        return 1
    fi
    callgrind_annotate --inclusive=yes --threshold=100 "$out/callgrind.out.$tag" >"$out/annotate.$tag.txt"
}
cg_pids=()
cg_queue() {
    while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
    cg_run "$@" &
    cg_pids+=($!)
}
cg_wait() {
    local p fail=0
    for p in "${cg_pids[@]}"; do wait "$p" || fail=1; done
    [ "$fail" = 0 ] || exit 1
}
cg_parse() { # MODE FILE [FN]
    awk -v MODE="$1" -v FN="${3:-}" '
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
        # the kernels on the fused walker (span.h qs_tri_walk, inlined into their draw
        # function): their own instructions are the span loop, rows and span starts
        function fused(f) { return f ~ /^qs_incr_draw/ || f ~ /^qs_fill_q8/ || f ~ /^qs_phong_lit_const/ || f ~ /^qs_shade_phong_fd/ }
        function helper(f) { return f ~ /^walk_part/ || f ~ /^edge_start/ }
        /^fn=/    { cur = fname(substr($0, 4)); next }
        /^cfn=/   { callee = fname(substr($0, 5)); next }
        /^calls=/ { incall = 1; split(substr($0, 7), cc, " "); ncalls = cc[1]; next }
        /^[0-9+*-]/ {
            c = (NF >= 2) ? $2 : 0
            if (incall) {
                if (callee != cur) incl[cur] += c
                if (walker(cur) && !helper(callee)) { spanc += c; spann += ncalls }
                if (walker(cur) && callee ~ /^edge_start/) walk += c
                incall = 0
            } else {
                incl[cur] += c
                if (walker(cur)) walk += c
                if (fused(cur)) spanc += c
            }
            next
        }
        END {
            if (MODE == "incl") { if (!(FN in incl)) exit 1; printf "%.0f\n", incl[FN] }
            else if (MODE == "walk") printf "%.0f\n", walk
            else printf "%.0f %.0f\n", spanc, spann
        }' "$2"
}
cg_incl() { cg_parse incl "$1" "$2"; }
cg_spans() { cg_parse spans "$1"; }
cg_walk() { cg_parse walk "$1"; }
key() { sed -n "s/^$2=//p" "$1"; }
