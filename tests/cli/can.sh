#!/usr/bin/env bash
# End-to-end checks of the CAN tools without kernel CAN: `qshade-can --sim` (the client's
# library ISO-TP against the simulated node on a virtual bus), its candump -L recording,
# `qshade-sim --candump` replaying that recording, `qshade-can dump --log`, and the Linux
# error paths a host without SocketCAN can show.
#   QS_CAN=build/san/qshade-can QS_SIM=build/san/qshade-sim QS_NODE=build/san/qshade-node
#   QS_MESH=build/qshade-mesh bash tests/cli/can.sh
set -uo pipefail
cd "$(dirname "$0")/../.."
can=${QS_CAN:-build/qshade-can}
sim=${QS_SIM:-build/qshade-sim}
node=${QS_NODE:-build/qshade-node}
meshtool=${QS_MESH:-build/qshade-mesh}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
pass=0; fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "can-cli: FAIL: $*"; }
expect_rc() { # expect_rc RC DESC -- cmd...   (no hang: 120 s at most)
  local want=$1 desc=$2; shift 3
  timeout 120 "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" = "$want" ]; then ok; else bad "$desc: exit $rc, wanted $want"; cat "$tmp/out" "$tmp/err"; fi
}
expect_out() { grep -qE -e "$1" "$tmp/out" && ok || { bad "$2: stdout lacks /$1/:"; cat "$tmp/out"; }; }
expect_err() { grep -qE -e "$1" "$tmp/err" && ok || { bad "$2: stderr lacks /$1/:"; cat "$tmp/err"; }; }
same() { cmp -s "$1" "$2" && ok || bad "$3: $1 and $2 differ"; }

# 1. every scene script sent over the virtual bus (classic and FD, big and small messages)
#    equals the same script run locally, pixel for pixel (same PNG encoder: byte-equal files);
#    the recorded candump log replayed by qshade-sim --candump equals it too
for s in sim/scenes/*.qss; do
  b=$(basename "$s" .qss)
  expect_rc 0 "$b local" -- "$sim" run "$s" -o "$tmp/$b.local.png"
  for mode in classic fd small; do
    extra=(); [ $mode = fd ] && extra=(--fd --brs); [ $mode = small ] && extra=(--msg-bytes 64)
    expect_rc 0 "$b send $mode" -- "$can" send --sim --node 5 "$s" "${extra[@]}" --sim-out "$tmp/$b.$mode.png" \
      --log "$tmp/$b.$mode.log" --stats
    expect_out "all acknowledged" "$b send $mode"
    expect_out "node stats: frames 1, .*refused 0, transport errors 0" "$b $mode node stats"
    same "$tmp/$b.local.png" "$tmp/$b.$mode.png" "$b $mode: sent != local"
    expect_rc 0 "$b replay $mode" -- "$sim" --candump "$tmp/$b.$mode.log" -o "$tmp/$b.$mode.replay.png"
    expect_out "to node 5" "$b replay $mode node"
    expect_out " 0 refused, 0 transport errors, 1 presents" "$b replay $mode counters"
    same "$tmp/$b.local.png" "$tmp/$b.$mode.replay.png" "$b $mode: replayed != local"
  done
done
# the small-message recording really has many messages (demo: 2080 triangles)
expect_rc 0 "demo small" -- "$can" send --sim --node 7 sim/scenes/demo.qss --msg-bytes 64
expect_out "^qshade-can: [0-9]{4} messages" "demo in 64-byte messages"
# a log with FD frames decodes as FD (##)
grep -q '^(.*) vcan0 605##5' "$tmp/basic.fd.log" && ok || bad "the FD log has no BRS FD frames"

# 2. refusals name the script line; nothing after it is drawn
printf 'viewport 100 100\nclear 0 0 0\nmethod phong\n# a tri under phong is refused\ntri 10 10 255 0 0  90 10 0 255 0  50 90 0 0 255\n' >"$tmp/bad.qss"
expect_rc 1 "refused tri" -- "$can" send --sim --node 5 "$tmp/bad.qss"
expect_err "bad.qss:5: TRI refused by the node: EXEC \(QS_EINVAL\)" "refusal names line 5"
printf 'viewport 100 100\ntri 10 10 255 0 0\n' >"$tmp/syntax.qss"
expect_rc 1 "syntax error" -- "$can" send --sim --node 5 "$tmp/syntax.qss"
expect_err "syntax.qss:2: " "parse error names line 2"

# 3. the dump decodes a recording: requests, records, replies
expect_rc 0 "dump --log" -- "$can" dump --log "$tmp/basic.classic.log"
expect_out "^\([0-9]+\.[0-9]{6}\) vcan0 605#10" "dump prints the frames (candump -L)"
expect_out "^request [0-9]+ bytes" "dump reassembles requests"
expect_out "^  FRAME seq 0x01 len 2 id [0-9]+" "dump decodes FRAME"
expect_out "^  VIEWPORT seq 0x02 len 4 320x240" "dump decodes VIEWPORT"
expect_out "^  TRI seq 0x.. len 27 \(20,20 255,0,0\)" "dump decodes TRI"
expect_out "^reply [0-9]+ bytes" "dump reassembles replies"
expect_out "^  ACK seq 0x.. len 3 first_seq 0x00" "dump decodes ACK"

# 4. replaying damaged logs: a changed byte is refused (CRC), a malformed line stops with FILE:LINE
awk 'NR == 3 { c = substr($0, length($0)); $0 = substr($0, 1, length($0) - 1) (c == "0" ? "1" : "0") } { print }' \
  "$tmp/basic.classic.log" >"$tmp/swap.log"   # the last data byte of the first CF changed
if ! cmp -s "$tmp/swap.log" "$tmp/basic.classic.log"; then
  expect_rc 0 "replay corrupted" -- "$sim" --candump "$tmp/swap.log" -o "$tmp/swap.png"
  expect_out "0 messages applied, 1 refused" "a changed byte refuses the message"
else bad "could not corrupt the log"; fi
{ head -3 "$tmp/basic.classic.log"; echo "(1700000000.5) vcan0 605#2Z"; } >"$tmp/mal.log"
expect_rc 1 "replay malformed" -- "$sim" --candump "$tmp/mal.log"
expect_err "mal.log:4: bad hex digit" "malformed line named"
expect_rc 0 "replay other node" -- "$sim" --candump "$tmp/basic.classic.log" --node 9
expect_out "\(0 to node 9" "--node 9 takes nothing"
expect_rc 1 "replay missing" -- "$sim" --candump "$tmp/none.log"

# 4b. raw frames as cansend would send them to an FD node (docs/protocol.md's example as one
#     FD single frame, then the same again, then malformed frames): each reply as specified
doc=003C0223100201000111044001f0000312030000000913
doc=${doc}1ba00000a00000ffff09c01200800200ff3b09600900600e00ff77092014040100010055729f15CCCC
printf '(1.0) vcan0 606##1%s\n(1.1) vcan0 606##1%s\n(1.2) vcan0 606#2100\n(1.3) vcan0 606#4000\n(1.4) vcan0 606#0101\n(1.5) vcan0 606#00\n(1.6) vcan0 606#\n' \
  "$doc" "$doc" >"$tmp/raw.log"
expect_rc 0 "replay raw frames" -- "$sim" --candump "$tmp/raw.log" --verbose -o "$tmp/raw.png"
for w in "ACK seq 0x00 len 3 first_seq 0x10 records 5" "reason SEQ_DUP next_seq 0x15" "reason isotp:CF_UNEXP" \
         "reason isotp:PCI" "reason VERSION" "reason isotp:SF_DL" "reason isotp:DLC" \
         "1 messages applied, 2 refused, 4 transport errors"; do
  expect_out "$w" "raw frames: $w"
done
printf 'viewport 320 240\nclear 0 0 0\ntri 10 10 255 255 9  300 40 255 59 9  150 230 255 119 9\n' >"$tmp/doc.qss"
expect_rc 0 "doc local" -- "$sim" run "$tmp/doc.qss" -o "$tmp/doc.png"
same "$tmp/doc.png" "$tmp/raw.png" "raw frames: the doc example"

# 5. mesh upload over the virtual bus (BEGIN, DATA chunks, COMMIT in a later message)
if [ -x "$meshtool" ]; then
  expect_rc 0 "blob" -- "$meshtool" sphere:16:16 --blob "$tmp/s.qsm"
  expect_rc 0 "upload" -- "$can" upload --sim --node 5 "$tmp/s.qsm" --slot 1
  expect_out "in slot 1, committed" "upload committed"
  expect_rc 0 "upload fd" -- "$can" upload --sim --node 5 "$tmp/s.qsm" --fd
  head -c 100 "$tmp/s.qsm" >"$tmp/cut.qsm"
  expect_rc 1 "upload cut blob" -- "$can" upload --sim --node 5 "$tmp/cut.qsm"
  expect_err "not a mesh blob" "a cut blob is refused before sending"
fi

# 6. Linux paths on a host without SocketCAN (or without the interface): one clear line, exit 1
expect_rc 1 "node no can" -- "$node" --can qsnocan0 --node 5 --sim "$tmp/n.png"
expect_err "qshade-node: (this kernel has no SocketCAN|qsnocan0: no such interface)" "node names the problem"
expect_rc 1 "node no isotp" -- "$node" --can qsnocan0 --node 5 --sim "$tmp/n.png" --isotp-kernel
expect_err "qshade-node: .*(no ISO-TP sockets|qsnocan0: no such interface)" "node (kernel ISO-TP) names the problem"
expect_rc 1 "send no can" -- "$can" send --can qsnocan0 --node 5 sim/scenes/basic.qss
expect_err "qshade-can: (this kernel has no SocketCAN|qsnocan0: no such interface)" "send names the problem"
expect_rc 1 "dump no can" -- "$can" dump --can qsnocan0
expect_rc 2 "node args" -- "$node" --can vcan0
expect_rc 2 "node bad node" -- "$node" --can vcan0 --node 200 --sim x.png
expect_rc 2 "send args" -- "$can" send --node 5 sim/scenes/basic.qss
expect_rc 2 "send stmin" -- "$can" send --sim --node 5 --stmin 0x80 sim/scenes/basic.qss
expect_rc 2 "unknown command" -- "$can" frob --sim

echo "can-cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
