#!/bin/sh
# SPDX-License-Identifier: MIT
# The library's ISO-TP against the kernel's CAN_ISOTP socket (in kt_can, both directions,
# classic and FD, sizes 1..4095, BS/STmin variants) and against can-utils isotpsend/isotprecv.
. /lib/kt/lib.sh
dev=${KT_CAN:-vcan0}
rc=0
kt_can isotp-kernel $dev || rc=1

# can-utils: isotprecv <- library sender, library receiver <- isotpsend
# args: NAME SIZE FD(0/1) BS STMIN
tool_pair() {
  name=$1 size=$2 fd=$3 bs=$4 st=$5
  L=""; libfd=""; [ $fd = 1 ] && L="-L 72:64:1" && libfd=fd
  want=$(kt_can pattern $size)
  # library -> isotprecv (isotprecv's FC asks for BS/STmin)
  n0=$(kt_rcv_count $dev)
  isotprecv -s 701 -d 700 -b $bs -m $st $L $dev >/tmp/ir.out 2>&1 &
  pid=$!
  if ! kt_wait_rcv $dev $((n0 + 1)); then kt_fail "tools-lib-to-isotprecv-$name" "isotprecv never registered"; kill $pid; return 1; fi
  kt_can lib-send $dev 700 701 $size $libfd >/tmp/ls.out 2>&1
  # isotprecv exits after one PDU (it writes a long one in pieces: wait for the exit)
  i=0; while kill -0 $pid 2>/dev/null && [ $i -lt 300 ]; do usleep 10000; i=$((i + 1)); done
  kill $pid 2>/dev/null; wait $pid 2>/dev/null
  got=$(tr -s ' \n' ' ' </tmp/ir.out | sed 's/ *$//')
  if [ "$got" = "$want" ]; then kt_pass "tools-lib-to-isotprecv-$name"
  else kt_fail "tools-lib-to-isotprecv-$name" "$(head -c 200 /tmp/ir.out) $(cat /tmp/ls.out)"; return 1; fi
  # isotpsend -> library (the library's FC asks for BS/STmin)
  n0=$(kt_rcv_count $dev)
  kt_can lib-recv $dev 700 701 ${libfd:-classic} $bs $st >/tmp/lr.out 2>&1 &
  pid=$!
  if ! kt_wait_rcv $dev $((n0 + 1)); then kt_fail "tools-isotpsend-to-lib-$name" "lib-recv never registered"; kill $pid; return 1; fi
  echo "$want" | isotpsend -s 701 -d 700 -b $L $dev
  wait $pid
  got=$(tr -s ' \n' ' ' </tmp/lr.out | sed 's/ *$//')
  if [ "$got" = "$want" ]; then kt_pass "tools-isotpsend-to-lib-$name"
  else kt_fail "tools-isotpsend-to-lib-$name" "$(head -c 200 /tmp/lr.out)"; return 1; fi
}
for fd in 0 1; do
  for size in 1 7 8 62 63 64 100 1000 4095; do
    tool_pair "$( [ $fd = 1 ] && echo fd || echo classic)-$size" $size $fd 0 0 || rc=1
  done
  tool_pair "$( [ $fd = 1 ] && echo fd || echo classic)-2000-bs4-st1" 2000 $fd 4 1 || rc=1
  tool_pair "$( [ $fd = 1 ] && echo fd || echo classic)-500-bs1-st0" 500 $fd 1 0 || rc=1
done
exit $rc
