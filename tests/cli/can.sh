#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# End-to-end checks of the CAN tools without kernel CAN: `qshade-can --sim` (the client's
# library ISO-TP against the simulated node on a virtual bus), its candump -L recording and
# the same frames as candump prints them without -L, `qshade-sim --candump` replaying them,
# `qshade-can dump --log`, `qshade-can draw` against `qshade-sim render`, and the Linux error
# paths a host without SocketCAN can show.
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
    # every message counted as applied, the one carrying STATS too
    nm=$(sed -nE 's/^qshade-can: ([0-9]+) messages.*/\1/p' "$tmp/out")
    expect_out "node stats: .*, applied $nm, refused 0" "$b $mode: applied = the $nm messages sent"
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

# 4. replaying damaged logs. The image is the last frame the node presented, never the
#    executor's buffer: a changed byte is refused (CRC) and with it the PRESENT, so no image
#    and exit 1; each refusal is named by its log line
awk 'NR == 3 { c = substr($0, length($0)); $0 = substr($0, 1, length($0) - 1) (c == "0" ? "1" : "0") } { print }' \
  "$tmp/basic.classic.log" >"$tmp/swap.log"   # the last data byte of the first CF changed
if ! cmp -s "$tmp/swap.log" "$tmp/basic.classic.log"; then
  rm -f "$tmp/swap.png"
  expect_rc 1 "replay corrupted" -- "$sim" --candump "$tmp/swap.log" -o "$tmp/swap.png"
  expect_out "0 messages applied, 1 refused" "a changed byte refuses the message"
  last=$(grep -n ' 605#[012]' "$tmp/swap.log" | tail -1 | cut -d: -f1)  # its last CF (not a client FC)
  expect_err "swap.log:$last: message refused by node 5: CRC \(QS_EPROTO\)$" "the refusal names the message's last line"
  expect_err "swap.log: no frame was presented .*swap.png not written" "no image without a PRESENT"
  [ ! -e "$tmp/swap.png" ] && ok || bad "replay corrupted wrote an image"
else bad "could not corrupt the log"; fi
# a CF dropped from the last of several messages (the one with PRESENT): the node refuses it
# (WRONG_SN, then the rest of its frames); the image is the frame presented before, by the
# first recording (basic), not what the second (lit) drew before its lost PRESENT
expect_rc 0 "lit send" -- "$can" send --sim --node 5 sim/scenes/lit.qss --msg-bytes 64 --log "$tmp/g.log"
n=$(wc -l <"$tmp/g.log")
cf=$(awk -v n="$n" 'NR > n - 8 && / 605#2/ { print NR; exit }' "$tmp/g.log")  # a CF of the last message
{ cat "$tmp/basic.classic.log"; sed "${cf}d" "$tmp/g.log"; } >"$tmp/drop.log"
nb=$(wc -l <"$tmp/basic.classic.log")
pl=$(grep -n ' 605#[012]' "$tmp/basic.classic.log" | tail -1 | cut -d: -f1)  # the PRESENT message's end
expect_rc 0 "replay dropped CF" -- "$sim" --candump "$tmp/drop.log" -o "$tmp/drop.png"
expect_out "wrote .*drop.png \(the frame presented by .*drop.log:$pl," "the image is basic's PRESENT"
expect_err "drop.log:$((nb + cf)): node 5 dropped the request it was receiving: isotp:WRONG_SN" "WRONG_SN at the line after the gap"
same "$tmp/basic.local.png" "$tmp/drop.png" "dropped CF: image != the frame presented before"
# the same without the first recording: nothing presented, no image, exit 1
sed "${cf}d" "$tmp/g.log" >"$tmp/drop1.log"
expect_rc 1 "replay dropped CF alone" -- "$sim" --candump "$tmp/drop1.log" -o "$tmp/drop1.png"
expect_err "drop1.log:$cf: node 5 dropped the request" "WRONG_SN named"
expect_err "no frame was presented" "nothing presented"
[ ! -e "$tmp/drop1.png" ] && ok || bad "replay dropped CF alone wrote an image"
# a log cut off inside its last message: the node times out (N_Cr) after the last line
head -n $((n - 6)) "$tmp/g.log" >"$tmp/cut.log"
expect_rc 1 "replay cut" -- "$sim" --candump "$tmp/cut.log" -o "$tmp/cut.png"
expect_err "cut.log:$((n - 6)): node 5 dropped the request it was receiving: isotp:TIMEOUT_CR" "the cut named"
# malformed lines stop with FILE:LINE, with --node or without (the node search reads them too)
{ head -3 "$tmp/basic.classic.log"; echo "(1700000000.5) vcan0 605#2Z"; } >"$tmp/mal.log"
expect_rc 1 "replay malformed" -- "$sim" --candump "$tmp/mal.log"
expect_err "mal.log:4: bad hex digit" "malformed line named"
# candump's plain output (without -L; can-utils lib.c: "%03X  " then " [%d] " classic,
# "[%02d] " CAN FD, " %02X" per byte; -x adds "RX|TX B|- E|-"), made from the -L recordings:
# the same frames, so the same replay and the same decoded dump
plain() { # plain [-x] [--no-ts] < LOG.L
  awk -v x="$([ "${1:-}" = -x ] && echo 1)" -v nots="$([ "${2:-}" = --no-ts ] && echo 1)" '{
    fr = $3; i = index(fr, "#"); id = substr(fr, 1, i - 1); d = substr(fr, i + 1)
    fd = substr(d, 1, 1) == "#"; brs = fd && substr(d, 2, 1) ~ /[13579BbDdFf]/
    if (fd) d = substr(d, 3)
    n = length(d) / 2; b = ""
    for (k = 0; k < n; k++) b = b " " substr(d, 2 * k + 1, 2)
    printf "%s  %s  ", nots ? "" : $1, $2
    if (x) printf "%s %s -  ", NR % 2 ? "TX" : "RX", brs ? "B" : "-"
    if (fd) printf "%s  [%02d] %s\n", id, n, b; else printf "%s   [%d] %s\n", id, n, b
  }'
}
for m in classic fd small; do
  plain <"$tmp/basic.$m.log" >"$tmp/basic.$m.plain.log"
  expect_rc 0 "replay plain $m" -- "$sim" --candump "$tmp/basic.$m.plain.log" -o "$tmp/basic.$m.plain.png"
  expect_out " 0 refused, 0 transport errors, 1 presents" "plain $m counters"
  same "$tmp/basic.local.png" "$tmp/basic.$m.plain.png" "plain $m: replayed != local"
done
grep -q '^(.*)  vcan0  605  \[64\]  ' "$tmp/basic.fd.plain.log" && ok || bad "the plain FD log has no [64] frames"
plain -x <"$tmp/lit.fd.log" >"$tmp/lit.fd.x.log"
expect_rc 0 "replay plain -x fd" -- "$sim" --candump "$tmp/lit.fd.x.log" --node 5 -o "$tmp/lit.fd.x.png"
same "$tmp/lit.local.png" "$tmp/lit.fd.x.png" "plain -x fd: replayed != local"
plain "" --no-ts <"$tmp/demo.classic.log" >"$tmp/demo.nots.log"
expect_rc 0 "replay plain without timestamps" -- "$sim" --candump "$tmp/demo.nots.log" -o "$tmp/demo.nots.png"
same "$tmp/demo.local.png" "$tmp/demo.nots.png" "plain without timestamps: replayed != local"
# qshade-can dump decodes a plain log as the -L log it came from (classic: the same lines)
expect_rc 0 "dump -L" -- "$can" dump --log "$tmp/basic.classic.log"
cp "$tmp/out" "$tmp/dump.L.txt"
expect_rc 0 "dump plain" -- "$can" dump --log "$tmp/basic.classic.plain.log"
same "$tmp/dump.L.txt" "$tmp/out" "dump of the plain log != dump of the -L log"
# a malformed line stops the replay with FILE:LINE, in plain and -L logs, with --node or without
{ head -3 "$tmp/basic.classic.plain.log"; echo "  vcan0  605   [8]  21 00 00"; } >"$tmp/malp.log"
{ echo "# recorded on the bench"; echo "(1699999999.0) vcan0 123#0"; cat "$tmp/basic.classic.log"; } >"$tmp/mal0.log"
for a in "" "--node 5" "--node 9"; do
  expect_rc 1 "replay malformed plain ($a)" -- "$sim" --candump "$tmp/malp.log" $a -o "$tmp/malp.png"
  expect_err "^qshade-sim: .*malp.log:4: fewer data bytes than the length field says$" "malformed plain line named ($a)"
  expect_rc 1 "replay malformed first ($a)" -- "$sim" --candump "$tmp/mal0.log" $a -o "$tmp/mal0.png"
  expect_err "^qshade-sim: .*mal0.log:2: odd number of hex digits in the data$" "malformed line before the first request ($a)"
done
expect_rc 1 "dump malformed plain" -- "$can" dump --log "$tmp/malp.log"
expect_err "malp.log:4: fewer data bytes" "dump names the malformed line"
[ ! -e "$tmp/mal0.png" ] && [ ! -e "$tmp/malp.png" ] && ok || bad "a malformed log wrote an image"
# a log without a frame for the node given: exit 1, naming the node the log has
expect_rc 1 "replay other node" -- "$sim" --candump "$tmp/basic.classic.log" --node 9 -o "$tmp/n9.png"
expect_err "basic.classic.log: no frame for node 9 \(request ID 609\) in the log; requests in it go to node 5$" "--node 9 named"
[ ! -e "$tmp/n9.png" ] && ok || bad "replay other node wrote an image"
grep -v ' 605#' "$tmp/basic.classic.log" >"$tmp/noreq.log"
expect_rc 1 "replay no request" -- "$sim" --candump "$tmp/noreq.log"
expect_err "noreq.log: no request frame \(ID 601..67F\) in the log$" "no request frame"
expect_rc 1 "replay missing" -- "$sim" --candump "$tmp/none.log"

# 4b. raw frames as cansend would send them to an FD node (docs/protocol.md's example as one
#     FD single frame: FRAME .. PRESENT, then the same again, then malformed frames): each
#     reply as specified, each refusal named by its line, the image the PRESENT showed
doc=003C0223100201000111044001f0000312030000000913
doc=${doc}1ba00000a00000ffff09c01200800200ff3b09600900600e00ff77092014040100010055729f15CCCC
printf '(1.0) vcan0 606##1%s\n(1.1) vcan0 606##1%s\n(1.2) vcan0 606#2100\n(1.3) vcan0 606#4000\n(1.4) vcan0 606#0101\n(1.5) vcan0 606#00\n(1.6) vcan0 606#\n' \
  "$doc" "$doc" >"$tmp/raw.log"
expect_rc 0 "replay raw frames" -- "$sim" --candump "$tmp/raw.log" --verbose -o "$tmp/raw.png"
for w in "ACK seq 0x00 len 3 first_seq 0x10 records 5" "reason SEQ_DUP next_seq 0x15" "reason isotp:CF_UNEXP" \
         "reason isotp:PCI" "reason VERSION" "reason isotp:SF_DL" "reason isotp:DLC" \
         "1 messages applied, 2 refused, 4 transport errors, 1 presents" "wrote .*raw.png \(the frame presented by .*raw.log:1, 320x240\)"; do
  expect_out "$w" "raw frames: $w"
done
for w in "raw.log:2: message refused by node 6: SEQ_DUP \(QS_EPROTO\) at record 0 \(FRAME seq 0x10\); the node expects seq 0x15" \
         "raw.log:3: frame ignored by node 6's ISO-TP: isotp:CF_UNEXP$" "raw.log:4: frame ignored by node 6's ISO-TP: isotp:PCI$" \
         "raw.log:5: message refused by node 6: VERSION \(QS_EPROTO\)$" "raw.log:6: frame ignored by node 6's ISO-TP: isotp:SF_DL$" \
         "raw.log:7: frame ignored by node 6's ISO-TP: isotp:DLC$"; do
  expect_err "$w" "raw frames: $w"
done
[ "$(wc -l <"$tmp/err")" = 6 ] && ok || { bad "raw frames: 6 refusals on stderr, not:"; cat "$tmp/err"; }
printf 'viewport 320 240\nclear 0 0 0\ntri 10 10 255 255 9  300 40 255 59 9  150 230 255 119 9\n' >"$tmp/doc.qss"
expect_rc 0 "doc local" -- "$sim" run "$tmp/doc.qss" -o "$tmp/doc.png"
same "$tmp/doc.png" "$tmp/raw.png" "raw frames: the doc example"
# the example without its PRESENT: the node draws it but presents nothing, so no image
nop=00350223100201000111044001f00003120300000009131ba00000a00000ffff09c01200800200ff3b09600900600e00ff7709cb7edcb6CCCCCCCCCCCCCCCCCC
printf '(1.0) vcan0 606##1%s\n' "$nop" >"$tmp/raw0.log"
expect_rc 1 "replay raw frames, no PRESENT" -- "$sim" --candump "$tmp/raw0.log" -o "$tmp/raw0.png"
expect_out "1 messages applied, 0 refused, 0 transport errors, 0 presents, 1 triangles" "raw frames without PRESENT"
expect_err "raw0.log: no frame was presented" "raw frames without PRESENT: no image"
[ ! -e "$tmp/raw0.png" ] && ok || bad "raw frames without PRESENT wrote an image"
expect_rc 0 "replay raw frames, no PRESENT, no -o" -- "$sim" --candump "$tmp/raw0.log"

# 5. mesh upload over the virtual bus (BEGIN, DATA chunks, COMMIT in a later message)
if [ -x "$meshtool" ]; then
  expect_rc 0 "blob" -- "$meshtool" sphere:16:16 --blob "$tmp/s.qsm"
  expect_rc 0 "upload" -- "$can" upload --sim --node 5 "$tmp/s.qsm" --slot 1
  expect_out "in slot 1, committed" "upload committed"
  expect_rc 0 "upload fd" -- "$can" upload --sim --node 5 "$tmp/s.qsm" --fd
  expect_rc 0 "upload small messages" -- "$can" upload --sim --node 5 "$tmp/s.qsm" --msg-bytes 44
  expect_out "in slot 0, committed" "upload in 44-byte messages (31-byte chunks)"
  head -c 100 "$tmp/s.qsm" >"$tmp/cut.qsm"
  expect_rc 1 "upload cut blob" -- "$can" upload --sim --node 5 "$tmp/cut.qsm"
  expect_err "not a mesh blob" "a cut blob is refused before sending"
  # an upload draws no frame: --sim-out is refused (the image would be the blank frame)
  expect_rc 2 "upload --sim-out" -- "$can" upload --sim --node 5 "$tmp/s.qsm" --sim-out "$tmp/upl.png"
  expect_err "^qshade-can upload: --sim-out: an upload draws nothing" "upload --sim-out refused with a reason"
  [ ! -e "$tmp/upl.png" ] && ok || bad "upload --sim-out wrote an image"

  # 5b. draw: the blob uploaded, then one frame with MESH_DRAW; the node's frame equals what
  #     qshade-sim render draws for the same mesh, camera and transform (frame K of render =
  #     its last of --frames K+1), over every link mode; its recording replays to it too
  expect_rc 0 "render s.qsm" -- "$sim" render --mesh "$tmp/s.qsm" -o "$tmp/r0.png"
  expect_rc 0 "draw s.qsm" -- "$can" draw --sim --node 5 "$tmp/s.qsm" --sim-out "$tmp/d0.png" --log "$tmp/d0.log" --stats
  expect_out "a mesh of 480 triangles in slot 0 \(uploaded\), drawn 320x240 with gouraud-incr at frame 0, presented" "draw summary"
  nm=$(sed -nE 's/^qshade-can: ([0-9]+) messages.*/\1/p' "$tmp/out")
  expect_out "node stats: frames 1, .*applied $nm, refused 0" "draw stats: the upload's and the frame's $nm messages"
  same "$tmp/r0.png" "$tmp/d0.png" "draw != render"
  expect_rc 0 "replay draw" -- "$sim" --candump "$tmp/d0.log" -o "$tmp/d0.replay.png"
  same "$tmp/r0.png" "$tmp/d0.replay.png" "draw replayed != render"
  expect_rc 0 "torus blob" -- "$meshtool" torus:24:12:rgb --blob "$tmp/t.qsm"
  for mode in classic fd small; do
    extra=(); [ $mode = fd ] && extra=(--fd --brs); [ $mode = small ] && extra=(--msg-bytes 80)
    expect_rc 0 "render torus $mode" -- "$sim" render --mesh "$tmp/t.qsm" --method phong --size 200x150 \
      --format rgb565 --spin 10 --tilt 35 --shininess 80 --frames 4 -o "$tmp/rt.$mode.png"
    expect_rc 0 "draw torus $mode" -- "$can" draw --sim --node 9 "$tmp/t.qsm" --slot 3 --method phong --size 200x150 \
      --format rgb565 --spin 10 --tilt 35 --shininess 80 --frame 3 "${extra[@]}" --sim-out "$tmp/dt.$mode.png"
    same "$tmp/rt.$mode.png" "$tmp/dt.$mode.png" "draw torus $mode != render"
  done
  # not black where the mesh is: the centre pixel of the sphere is lit
  "$sim" render --mesh "$tmp/s.qsm" --size 64x48 -o "$tmp/c.ppm" >/dev/null
  expect_rc 0 "draw small" -- "$can" draw --sim --node 5 "$tmp/s.qsm" --size 64x48 --sim-out "$tmp/dc.ppm"
  same "$tmp/c.ppm" "$tmp/dc.ppm" "draw 64x48 != render"
  [ "$(tail -c $((64 * 48 * 3)) "$tmp/dc.ppm" | od -An -v -tu1 -j $(((24 * 64 + 32) * 3)) -N3 | tr -s ' ' | sed 's/^ //')" != "0 0 0" ] \
    && ok || bad "draw: the centre of the sphere is black"
  # --no-upload on a node without the blob: the draw is refused (slot not committed)
  expect_rc 1 "draw --no-upload" -- "$can" draw --sim --node 5 "$tmp/s.qsm" --no-upload --sim-out "$tmp/nu.png"
  expect_err "s.qsm: \(MESH_DRAW record\): MESH_DRAW refused by the node: SLOT_STATE" "draw --no-upload refusal named"
  [ ! -e "$tmp/nu.png" ] && ok || bad "a refused draw wrote an image"
  expect_rc 1 "draw cut blob" -- "$can" draw --sim --node 5 "$tmp/cut.qsm"
  expect_err "not a mesh blob" "draw: a cut blob is refused before sending"
  expect_rc 2 "draw --sim-out extension" -- "$can" draw --sim --node 5 "$tmp/s.qsm" --sim-out "$tmp/d.jpg"
  expect_err "--sim-out '.*d.jpg': want an image file name ending in .png or .ppm" "draw --sim-out extension named"
  expect_rc 2 "draw --method" -- "$can" draw --sim --node 5 "$tmp/s.qsm" --method nope
  expect_err "--method 'nope': unknown method; want one of:" "draw --method named"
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
expect_err "^qshade-can: unknown command 'frob' \(one of: send upload draw dump keygen; see qshade-can --help\)$" "unknown command named"
expect_rc 2 "unknown option" -- "$can" send --sim --node 5 --colour red sim/scenes/basic.qss
expect_err "^qshade-can send: unknown option '--colour' \(see qshade-can send --help\)$" "unknown option named"
expect_rc 2 "send without a script" -- "$can" send --sim --node 5
expect_err "missing the script" "missing script named"
expect_rc 2 "dump without a source" -- "$can" dump --node 5
expect_err "give one of --can IF and --log FILE.log" "dump source named"

echo "can-cli: $pass passed, $fail failed"
[ "$fail" = 0 ]
