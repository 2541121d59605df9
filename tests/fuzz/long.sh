#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Long fuzzing (make fuzz-long): every target given for FUZZ_LONG_SECONDS (default 600), one
# after the other, each on a fresh copy of its committed seeds (tests/fuzz/corpus_NAME) in
# DIR/long/NAME, so nothing is written into tests/. Per target: execs and coverage from
# libFuzzer's final stats, corpus size, and the crash/leak/timeout/oom artifacts it wrote
# (libFuzzer stops a target at its first one). The table goes to stdout and DIR/long.txt.
#   usage: FUZZ_LONG_SECONDS=N bash tests/fuzz/long.sh DIR TARGET...
# Exit status 1 if any target crashed or did not run.
set -u
dir=$1
shift
secs=${FUZZ_LONG_SECONDS:-600}
out=$dir/long
rm -rf "$out"
mkdir -p "$out"
table=$dir/long.txt
fmt='%-8s %6s %12s %8s %7s %7s %6s %6s  %s\n'
{
    echo "make fuzz-long: $secs s per target, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git describe --always --dirty 2>/dev/null || echo '?')"
    printf "$fmt" target seconds execs exec/s cov ft seeds corpus crashes
} >"$table"
head -2 "$table"
fail=0
for t in "$@"; do
    c=$out/$t
    mkdir -p "$c"
    if [ -d "tests/fuzz/corpus_$t" ]; then cp tests/fuzz/corpus_"$t"/* "$c"/ 2>/dev/null; fi
    seeds=$(find "$c" -type f | wc -l)
    start=$(date +%s)
    # -timeout: an input running 30 s is reported as a hang (every target does bounded work)
    "$dir/fuzz_$t" -max_total_time="$secs" -print_final_stats=1 -timeout=30 \
        -artifact_prefix="$out/$t-" "$c" >"$out/$t.log" 2>&1
    rc=$?
    took=$(($(date +%s) - start))
    execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/$t.log" | grep -o '[0-9]*$' | tail -1)
    rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$out/$t.log" | grep -o '[0-9]*$' | tail -1)
    last=$(grep -E '^#[0-9]+.*cov: [0-9]+ ft: [0-9]+' "$out/$t.log" | tail -1)
    cov=$(sed -E 's/.*cov: ([0-9]+).*/\1/' <<<"$last")
    ft=$(sed -E 's/.*ft: ([0-9]+).*/\1/' <<<"$last")
    corpus=$(find "$c" -type f | wc -l)
    arts=$(find "$out" -maxdepth 1 -type f -name "$t-*" \( -name "$t-crash-*" -o -name "$t-leak-*" \
        -o -name "$t-timeout-*" -o -name "$t-oom-*" \) | sort)
    ncrash=$(grep -c . <<<"$arts")
    note=""
    if [ "$ncrash" -gt 0 ]; then
        note=" ($(basename -a $arts | tr '\n' ' ' | sed 's/ $//'))"
        fail=1
    elif [ "$rc" -ne 0 ]; then
        note=" (exit status $rc, no artifact: see $out/$t.log)"
        ncrash=1
        fail=1
    fi
    printf "$fmt" "$t" "$took" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$seeds" "$corpus" "$ncrash$note" | tee -a "$table"
done
echo "table: $table"
exit $fail
