#!/bin/sh
# SPDX-License-Identifier: MIT
# qshade-node and qshade-can over vcan: a script sent equals the same script run locally,
# pixel for pixel (library and kernel ISO-TP on either side, classic and FD, BS/STmin); a
# sustained stream of one-triangle messages, every one acknowledged, none lost; the ack
# latency (reported); raw cansend frames accepted or refused as docs/protocol.md says.
. /lib/kt/lib.sh
dev=${KT_CAN:-vcan0}
rc=0
kt_can gen-script 200 /tmp/s.qss 7 && kt_can render /tmp/s.qss /tmp/s.ppm || { kt_fail node-setup "gen/render"; exit 1; }

# run_pair NAME "NODE OPTIONS" "CLIENT OPTIONS" SCRIPT LOCAL.ppm [EXPECT-REGEX]
run_pair() {
  name=$1 nopts=$2 copts=$3 script=$4 img=$5 expect=${6:-}
  rm -f /tmp/node.ppm
  n0=$(kt_rcv_count $dev)
  qshade-node --can $dev --node 5 --sim /tmp/node.ppm $nopts >/tmp/node.out 2>&1 &
  pid=$!
  if ! kt_wait_rcv $dev $((n0 + 1)); then kt_fail "node-$name" "node never registered: $(cat /tmp/node.out)"; kill $pid; return 1; fi
  t0=$(cut -d' ' -f1 /proc/uptime)
  qshade-can send --can $dev --node 5 $script $copts --stats --timeout 3000 >/tmp/cl.out 2>&1; crc=$?
  t1=$(cut -d' ' -f1 /proc/uptime)
  kill -TERM $pid; wait $pid; nrc=$?
  sed 's/^/  | /' /tmp/cl.out /tmp/node.out
  kt_info "node-$name: $(grep -o '[0-9]* messages, [0-9]* bytes' /tmp/cl.out) in $(awk -v a=$t0 -v b=$t1 'BEGIN{printf "%.2f", b-a}') s; $(grep -o 'ack latency.*' /tmp/cl.out)"
  if [ $crc != 0 ] || ! grep -q "all acknowledged" /tmp/cl.out; then kt_fail "node-$name" "client exit $crc: $(tail -2 /tmp/cl.out)"; return 1; fi
  if [ $nrc != 0 ]; then kt_fail "node-$name" "node exit $nrc on SIGTERM: $(tail -2 /tmp/node.out)"; return 1; fi
  if [ -n "$expect" ] && ! grep -qE "$expect" /tmp/cl.out; then kt_fail "node-$name" "client output lacks /$expect/"; return 1; fi
  if cmp -s /tmp/node.ppm $img; then kt_pass "node-$name-pixel-equal"; else kt_fail "node-$name-pixel-equal" "node frame differs from the local run"; return 1; fi
}
clean="refused 0, transport errors 0"
run_pair classic "" "" /tmp/s.qss /tmp/s.ppm "$clean" || rc=1
run_pair fd "--fd" "--fd" /tmp/s.qss /tmp/s.ppm "$clean" || rc=1
run_pair fd-brs "--fd --brs" "--fd --brs" /tmp/s.qss /tmp/s.ppm "$clean" || rc=1
run_pair kernel-node "--isotp-kernel" "" /tmp/s.qss /tmp/s.ppm "$clean" || rc=1
run_pair kernel-client "" "--isotp-kernel" /tmp/s.qss /tmp/s.ppm "$clean" || rc=1
run_pair kernel-both-fd "--isotp-kernel --fd" "--isotp-kernel --fd" /tmp/s.qss /tmp/s.ppm "$clean" || rc=1
run_pair bs-stmin "--bs 4 --stmin 0xF1" "--bs 2 --stmin 1" /tmp/s.qss /tmp/s.ppm "$clean" || rc=1
run_pair small-msgs "" "--msg-bytes 100" /tmp/s.qss /tmp/s.ppm "$clean" || rc=1

# sustained stream: 3000 triangles, one per message (3004 messages with RESET/methods/PRESENT)
kt_can gen-script 3000 /tmp/big.qss 11 && kt_can render /tmp/big.qss /tmp/big.ppm
run_pair stream "" "--msg-bytes 44" /tmp/big.qss /tmp/big.ppm "^qshade-can: 3004 messages.*applied 3004, refused 0, transport errors 0|applied 3004, $clean" || rc=1
run_pair stream-kernel "--isotp-kernel" "--isotp-kernel --msg-bytes 44" /tmp/big.qss /tmp/big.ppm "applied 3004, $clean" || rc=1
run_pair stream-fd "--fd --brs" "--fd --brs --msg-bytes 44" /tmp/big.qss /tmp/big.ppm "applied 3004, $clean" || rc=1

# the node presenting to a panel: the simulated glass (no protocol error), and the real
# driver path through spidev (qshade_vspi) and gpio-sim: a PRESENT streams the whole frame
run_panel() {
  name=$1; shift
  n0=$(kt_rcv_count $dev)
  qshade-node --can $dev --node 5 "$@" >/tmp/pn.out 2>&1 &
  pid=$!
  if ! kt_wait_rcv $dev $((n0 + 1)); then kt_fail "node-panel-$name" "node never registered: $(cat /tmp/pn.out)"; kill $pid; return 1; fi
  qshade-can send --can $dev --node 5 /tmp/s.qss --timeout 5000 >/tmp/pc.out 2>&1; crc=$?
  kill -TERM $pid; wait $pid; nrc=$?
  sed 's/^/  | /' /tmp/pc.out /tmp/pn.out
  if [ $crc = 0 ] && [ $nrc = 0 ] && grep -q "1 frames presented (0 failed)" /tmp/pn.out; then kt_pass "node-panel-$name"
  else kt_fail "node-panel-$name" "client $crc node $nrc: $(tail -1 /tmp/pn.out)"; return 1; fi
}
run_panel glass --panel st7789:240x320 --sim /tmp/glass.ppm || rc=1
if [ -n "${KT_SPIDEV:-}" ] && [ -n "${KT_GPIOCHIP:-}" ]; then
  echo 1 >$KT_VSPI/clear
  if run_panel spidev --panel st7789:240x320 --spi $KT_SPIDEV --gpiochip $KT_GPIOCHIP --dc $KT_DC --reset $KT_RESET \
       --backlight $KT_BACKLIGHT --hz 40000000; then
    b=$(grep '^bytes ' $KT_VSPI/stats | cut -d' ' -f2)
    # init (62 bytes) + one whole frame (CASET/RASET/RAMWR + 240 x 320 x 2)
    if [ "${b:-0}" -ge 153611 ]; then kt_pass node-panel-spidev-frame-streamed; else kt_fail node-panel-spidev-frame-streamed "$b bytes"; rc=1; fi
    kt_info "node-panel-spidev: $b bytes through spidev for init + 1 frame"
  else rc=1; fi
fi

# raw frames from cansend to an FD node (its replies are single frames candump catches whole)
printf 'viewport 320 240\nclear 0 0 0\ntri 10 10 255 255 9  300 40 255 59 9  150 230 255 119 9\n' >/tmp/doc.qss
kt_can render /tmp/doc.qss /tmp/doc.ppm
# one at a time: a socket of an earlier process may still be leaving the receive lists
usleep 200000
n0=$(kt_rcv_count $dev)
candump -L $dev,686:7FF >/tmp/r6.log 2>&1 &
cpid=$!
if ! kt_wait_rcv $dev $((n0 + 1)); then kt_fail cansend-setup "candump never registered"; kill $cpid; exit 1; fi
n0=$(kt_rcv_count $dev)
qshade-node --can $dev --node 6 --fd --sim /tmp/n6.ppm >/tmp/n6.out 2>&1 &
npid=$!
if ! kt_wait_rcv $dev $((n0 + 1)); then kt_fail cansend-setup "node never registered"; kill $npid $cpid; exit 1; fi
usleep 100000
doc=003C0223100201000111044001f0000312030000000913 # SF escape, 60 bytes: FRAME, VIEWPORT, CLEAR,
doc=${doc}1ba00000a00000ffff09c01200800200ff3b09600900600e00ff7709 # TRI,
doc=${doc}2014040100010055729f15CCCC  # PRESENT, CRC; padded to 64 bytes
cansend $dev 606##1$doc; usleep 100000     # applied: ACK first_seq 0x10, 5 records
cansend $dev 606##1$doc; usleep 100000     # the same again: SEQ_DUP, next_seq 0x15
cansend $dev 606#2100; usleep 50000        # a CF with no FF: isotp:CF_UNEXP
cansend $dev 606#4000; usleep 50000        # N_PCI 4: isotp:PCI
cansend $dev 606#0101; usleep 50000        # a 1-byte message: VERSION
cansend $dev 606#00; usleep 50000          # SF_DL 0: isotp:SF_DL
cansend $dev 606#; usleep 100000           # an empty frame: isotp:DLC
kill -TERM $npid; wait $npid; kill $cpid; wait $cpid 2>/dev/null
qshade-can dump --log /tmp/r6.log --node 6 >/tmp/d6.out 2>&1
sed 's/^/  | /' /tmp/d6.out
for w in "ack|ACK seq 0x.. len 3 first_seq 0x10 records 5" "seq-dup|reason SEQ_DUP next_seq 0x15" \
         "cf-unexp|reason isotp:CF_UNEXP" "pci|reason isotp:PCI" "version|reason VERSION" \
         "sf-dl|reason isotp:SF_DL" "dlc|reason isotp:DLC"; do
  if grep -qE "${w#*|}" /tmp/d6.out; then kt_pass "cansend-${w%%|*}"
  else kt_fail "cansend-${w%%|*}" "no /${w#*|}/ among the node's replies"; rc=1; fi
done
if cmp -s /tmp/n6.ppm /tmp/doc.ppm; then kt_pass cansend-doc-example-pixel-equal; else kt_fail cansend-doc-example-pixel-equal "differs"; rc=1; fi
exit $rc
