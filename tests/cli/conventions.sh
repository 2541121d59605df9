#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The command-line conventions every tool follows (sim/cli.h, docs/tools.md), checked for each
# of the nine: `--help` (and COMMAND --help) prints the usage with the exit statuses to stdout
# and exits 0; `--version` exits 0 with the version line; an unknown option exits 2 with one
# line naming it and pointing at --help; a bad value of a numeric option exits 2 naming the
# option and the value; `--opt=value` parses as `--opt value`.
#   QS_BIN=build/san bash tests/cli/conventions.sh
set -u
cd "$(dirname "$0")/../.."
bin=${QS_BIN:-build}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "conventions: FAIL: $*"; }
run() { # run CMD...: stdout, stderr and the exit status into $tmp (120 s at most)
  timeout 120 "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
}
want_rc() { [ "$rc" = "$1" ] && ok || { bad "$2: exit $rc, wanted $1"; cat "$tmp/out" "$tmp/err"; }; }
want_out() { grep -qE -e "$1" "$tmp/out" && ok || { bad "$2: stdout lacks /$1/:"; cat "$tmp/out"; }; }
want_err() { grep -qF -e "$1" "$tmp/err" && ok || { bad "$2: stderr lacks '$1':"; cat "$tmp/err"; }; }
one_line() { [ "$(wc -l <"$tmp/err")" = 1 ] && ok || { bad "$1: stderr is not one line:"; cat "$tmp/err"; }; }

# help TOOL [COMMAND]: usage on stdout (with the exit statuses), nothing on stderr, exit 0
help() {
  local t=$1; shift
  for h in --help -h; do
    run "$bin/$t" "$@" $h
    want_rc 0 "$t $* $h"
    want_out "^usage: " "$t $* $h prints the usage"
    want_out "^exit status:$" "$t $* $h names the exit statuses"
    want_out "^  1  ." "$t $* $h says what exit status 1 means"
    want_out "^  2  usage error" "$t $* $h says what exit status 2 means"
    [ ! -s "$tmp/err" ] && ok || { bad "$t $* $h wrote to stderr:"; cat "$tmp/err"; }
  done
}
# version TOOL
version() {
  run "$bin/$1" --version
  want_rc 0 "$1 --version"
  grep -qE "^$1 qshade [0-9]+\.[0-9]+\.[0-9]+ \(CAN protocol [0-9]+\)$" "$tmp/out" && ok || bad "$1 --version: '$(cat "$tmp/out")'"
}
# bad_option TOOL [COMMAND]: an unknown option after the command (or alone): 2, named, one line
bad_option() {
  local t=$1; shift
  local who="$t${1:+ $1}"
  run "$bin/$t" "$@" --no-such-option
  want_rc 2 "$who --no-such-option"
  want_err "$who: unknown option '--no-such-option' (see $who --help)" "$who names the unknown option"
  one_line "$who --no-such-option"
  run "$bin/$t" "$@" --no-such-option=3
  want_rc 2 "$who --no-such-option=3"
  want_err "unknown option '--no-such-option'" "$who names the unknown option without its value"
}
# bad_value OPTION VALUE CMD...: exit 2, one line naming the option and the value
bad_value() {
  local opt=$1 val=$2; shift 2
  run "$@"
  want_rc 2 "$* (a bad $opt)"
  want_err "$opt '$val': " "$(basename "$1") names $opt '$val'"
  grep -qF -e "$opt '$val': " "$tmp/err" && grep -q "want" "$tmp/err" && ok || bad "$(basename "$1") $opt '$val': what is wanted not said"
  one_line "$(basename "$1") $opt '$val'"
}

# ---- qshade-sim: run, render, demo, --candump ---------------------------------------------
version qshade-sim
help qshade-sim
for c in run render demo profile --candump; do help qshade-sim $c; bad_option qshade-sim $c; done
bad_value --frames 0 "$bin/qshade-sim" render --mesh cube --frames 0
run "$bin/qshade-sim" render --mesh=cube --size=64x48 --frames=1 -o "$tmp/sim.png"
want_rc 0 "qshade-sim render --mesh=cube --size=64x48"
want_out "^render: cube, .*, 64x48 rgb888" "qshade-sim --size=64x48 taken"
run "$bin/qshade-sim" --candump="$tmp/none.log"
want_rc 1 "qshade-sim --candump=FILE"
want_err "none.log: cannot open" "qshade-sim --candump=FILE reads FILE"
run "$bin/qshade-sim" --no-such-option
want_rc 2 "qshade-sim --no-such-option"
want_err "qshade-sim: unknown option '--no-such-option'" "qshade-sim names an option before the command"
run "$bin/qshade-sim" frob
want_rc 2 "qshade-sim frob"
want_err "qshade-sim: unknown command 'frob' (one of: run render demo profile --candump; see qshade-sim --help)" "unknown command named"

# ---- qshade-mesh (no commands; no numeric option: --symbol's value instead) ----------------
version qshade-mesh
help qshade-mesh
bad_option qshade-mesh
bad_value --symbol 1ball "$bin/qshade-mesh" cube --blob "$tmp/x.qsm" --symbol 1ball
run "$bin/qshade-mesh" cube --blob="$tmp/cube.qsm" --symbol=my_cube
want_rc 0 "qshade-mesh --blob=FILE"
[ -s "$tmp/cube.qsm" ] && ok || bad "qshade-mesh --blob=FILE wrote nothing"

# ---- qshade-can: send, upload, draw, dump --------------------------------------------------
version qshade-can
help qshade-can
for c in send upload draw dump keygen; do help qshade-can $c; bad_option qshade-can $c; done
bad_value --node 200 "$bin/qshade-can" send --sim --node 200 sim/scenes/basic.qss
bad_value --stmin 0x80 "$bin/qshade-can" send --sim --node 5 --stmin 0x80 sim/scenes/basic.qss
run "$bin/qshade-can" send --sim --node=5 --msg-bytes=64 sim/scenes/basic.qss
want_rc 0 "qshade-can send --node=5 --msg-bytes=64"
want_out "^qshade-can: [0-9]+ messages, .* all acknowledged" "qshade-can --node=5 taken"
# authenticated mode: keygen, the key file's permission checks, a sealed exchange, dump verification
run "$bin/qshade-can" keygen "$tmp/k.key"
want_rc 0 "qshade-can keygen KEY"
[ "$(stat -c %a "$tmp/k.key")" = 600 ] && ok || bad "qshade-can keygen: KEY not mode 600"
run "$bin/qshade-can" keygen "$tmp/k.key"
want_rc 1 "qshade-can keygen: an existing KEY is not replaced"
run "$bin/qshade-can" keygen
want_rc 2 "qshade-can keygen without KEY"
bad_value --tag-len 3 "$bin/qshade-can" send --sim --node 5 --key-file "$tmp/k.key" --tag-len 3 sim/scenes/basic.qss
run "$bin/qshade-can" send --sim --node 5 --tag-len 8 sim/scenes/basic.qss
want_rc 2 "qshade-can --tag-len without --key-file"
run "$bin/qshade-can" send --sim --node=5 --key-file="$tmp/k.key" --tag-len=12 --log="$tmp/a.log" sim/scenes/basic.qss
want_rc 0 "qshade-can send --key-file=KEY --tag-len=12"
want_out "^qshade-can: authenticated: 12-byte tags" "qshade-can --key-file taken"
run "$bin/qshade-can" dump --log="$tmp/a.log" --node=5 --key-file="$tmp/k.key" --tag-len=12
want_rc 0 "qshade-can dump --key-file=KEY"
want_out "^qshade-can: authenticated messages: 2 verified, 0 did not verify" "qshade-can dump --key-file verifies"
run "$bin/qshade-can" dump --log="$tmp/a.log" --key-file="$tmp/k.key"
want_rc 2 "qshade-can dump --key-file without --node"
cp "$tmp/k.key" "$tmp/open.key" && chmod 644 "$tmp/open.key"
run "$bin/qshade-can" send --sim --node 5 --key-file "$tmp/open.key" sim/scenes/basic.qss
want_rc 1 "qshade-can --key-file: a world-readable key is refused"
want_err "readable by others (mode 0644)" "qshade-can names the key file's mode"

# ---- qshade-node (no commands; needs CAN: the parse shown by the interface it looks for) ---
version qshade-node
help qshade-node
bad_option qshade-node
bad_value --node 200 "$bin/qshade-node" --can qsnocan0 --node 200 --sim "$tmp/n.png"
run "$bin/qshade-node" --can=qsnocan0 --node=5 --sim="$tmp/n.png"
want_rc 1 "qshade-node --can=qsnocan0 (no such interface: a runtime error)"
want_err "qshade-node: " "qshade-node --can=IF"
grep -qE "qsnocan0|no SocketCAN" "$tmp/err" && ok || { bad "qshade-node --can=qsnocan0 not taken:"; cat "$tmp/err"; }
bad_value --tag-len 17 "$bin/qshade-node" --can qsnocan0 --node 5 --sim "$tmp/n.png" --key-file "$tmp/k.key" --tag-len 17
run "$bin/qshade-node" --can qsnocan0 --node 5 --sim "$tmp/n.png" --reserve 5
want_rc 2 "qshade-node --reserve without --key-file"
run "$bin/qshade-node" --can qsnocan0 --node 5 --sim "$tmp/n.png" --key-file "$tmp/open.key"
want_rc 1 "qshade-node --key-file: a world-readable key is refused"
want_err "readable by others (mode 0644)" "qshade-node names the key file's mode"

# ---- qshade-panel (no commands) ------------------------------------------------------------
version qshade-panel
help qshade-panel
bad_option qshade-panel
bad_value --band 0 "$bin/qshade-panel" --panel st7789:240x320 --pattern --sim "$tmp/p.png" --band 0
run "$bin/qshade-panel" --panel=st7789:240x240 --pattern --sim="$tmp/p.png" --band=8
want_rc 0 "qshade-panel --panel=st7789:240x240 --band=8"
want_out "^RAM: 2 x [0-9]+ B band buffers \(8 rows\)" "qshade-panel --band=8 taken"

# ---- qshade-bench: the height field (no command), sphere, walltime, paths, quality -------
version qshade-bench
help qshade-bench
bad_option qshade-bench
for c in sphere walltime paths quality; do help qshade-bench $c; bad_option qshade-bench $c; done
bad_value --frames 0 "$bin/qshade-bench" sphere --frames 0
run "$bin/qshade-bench" sphere --method=flat --frames=1 --sphere=3x3 --size=8x6
want_rc 0 "qshade-bench sphere --method=flat --sphere=3x3 --size=8x6"
want_out "^sphere=3x3$" "qshade-bench --sphere=3x3 taken"
bad_value --ks 2 "$bin/qshade-bench" sphere --ks 2
run "$bin/qshade-bench" sphere --method=phong --frames=1 --sphere=3x3 --size=8x6 --ks=0 --white --facets --general
want_rc 0 "qshade-bench sphere --ks=0 --white --facets --general"
want_out "^facets=1$" "qshade-bench --facets taken"

# ---- qshade-trade: measure, frame, tris, scenes, rows, autocost, autotable, report --------
version qshade-trade
help qshade-trade
for c in measure frame tris scenes rows autocost autotable report; do help qshade-trade $c; bad_option qshade-trade $c; done
bad_value --frames 0 "$bin/qshade-trade" frame --scene sphere-bench --frames 0
bad_value --scene nope "$bin/qshade-trade" frame --scene nope
run "$bin/qshade-trade" frame --scene tri-edge --format rgb565 --frames 1
want_rc 0 "qshade-trade frame --scene tri-edge"
cp "$tmp/out" "$tmp/trade.sep"
run "$bin/qshade-trade" frame --scene=tri-edge --format=rgb565 --frames=1
want_rc 0 "qshade-trade frame --scene=tri-edge"
want_out "^row=0 name=flat frames=1 covered_px_total=[0-9]+$" "qshade-trade frame output"
cmp -s "$tmp/out" "$tmp/trade.sep" && ok || bad "qshade-trade: --scene=tri-edge and --scene tri-edge differ"

# ---- qshade-spec: fit, report (cost-driver: internal) -------------------------------------
version qshade-spec
help qshade-spec
for c in fit report cost-driver; do help qshade-spec $c; bad_option qshade-spec $c; done
bad_value --jobs 0 "$bin/qshade-spec" report --jobs 0
bad_value --jobs x "$bin/qshade-spec" report --jobs=x
run "$bin/qshade-spec" report --jobs=2 --quick
want_rc 0 "qshade-spec report --jobs=2 --quick"
want_out "^qshade-spec: errors measured for 8 n x " "qshade-spec report --quick ran"
run "$bin/qshade-spec" fit
want_rc 2 "qshade-spec fit without OUT.h"
want_err "missing the output header" "qshade-spec fit names what is missing"

# ---- qshade-slerp: curve, scene -------------------------------------------------------------
version qshade-slerp
help qshade-slerp
for c in curve scene; do help qshade-slerp $c; bad_option qshade-slerp $c; done
bad_value --trials 0 "$bin/qshade-slerp" curve --trials 0
run "$bin/qshade-slerp" scene --mesh=cube --size=32x24 --method=phong --frames=1
want_rc 0 "qshade-slerp scene --mesh=cube --size=32x24"
want_out "^scene=cube method=phong size=32x24 " "qshade-slerp --size=32x24 taken"

echo "conventions: $pass passed, $fail failed"
[ "$fail" = 0 ]
