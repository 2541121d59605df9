#!/bin/sh
# SPDX-License-Identifier: MIT
# CAN fault soak on the real kernel: qshade-can on vcan0, qshade-node on vcan1, and between
# them kt_canfault, which drops, duplicates, reorders or bit-flips each CAN frame (both
# directions) with probability 0.1 %, 1 % and 5 %. Each frame is its own script (distinct
# triangles, so a frame mixed with another shows), sent as messages of at most 44 bytes (56 authenticated); the
# client sends refused frames and unanswered messages again. Checked per frame: the client
# ends with every message acknowledged, and every frame the node presents while it is being
# sent (qshade-node --present-log: id, messages, CRC-32 of the pixels) is this frame, whole,
# as the local rendering. Every tenth frame the node restarts while the frame is on the bus
# (its frame state is lost: the client must send the frame again from its start). A fourth run
# repeats 1 % in authenticated mode (both ends --key-file; the node's floor survives its
# restarts in the freshness file, and the client resynchronises from the node's refusals).
# KT_SOAK_FRAMES frames per rate (default 30); the table is printed as "kt: INFO soak ..." lines.
. /lib/kt/lib.sh
near=${KT_CAN:-vcan0}
far=${KT_CAN_FAR:-vcan1}
frames=${KT_SOAK_FRAMES:-30}
rc=0
mkdir -p /tmp/soak
k=1
while [ $k -le $frames ]; do
  kt_can gen-script 8 /tmp/soak/f$k.qss $((k * 7 + 3)) >/dev/null &&
    kt_can render /tmp/soak/f$k.qss /tmp/soak/f$k.ppm | sed -n 's/^crc32 //p' >/tmp/soak/f$k.crc ||
    { kt_fail soak-setup "frame $k: gen/render"; exit 1; }
  k=$((k + 1))
done

# the node on the far side; its output is kept in node.all across restarts
start_node() {
  f0=$(kt_rcv_count $far)
  qshade-node --can $far --node 7 --sim /tmp/soak/node.ppm --present-log /tmp/soak/present.log --quiet $auth \
    >/tmp/soak/node.out 2>&1 &
  npid=$!
  kt_wait_rcv $far $((f0 + 1)) && return 0
  kt_fail "$name" "node never registered: $(cat /tmp/soak/node.out)"; kill $npid; return 1
}
stop_node() {
  kill -TERM $npid; wait $npid; _nrc=$?
  cat /tmp/soak/node.out >>/tmp/soak/node.all
  [ $_nrc = 0 ] && return 0
  kt_fail "$name-node" "node exit $_nrc: $(tail -2 /tmp/soak/node.out)"; return 1
}

rm -f /tmp/soak/k.key /tmp/soak/k.key.fresh
qshade-can keygen /tmp/soak/k.key >/dev/null || { kt_fail soak-setup "keygen"; exit 1; }
for run in ${KT_SOAK_RUNS:-1000 10000 50000 auth-10000}; do
  ppm=${run#auth-} auth= name=soak-p$ppm mb=44
  # (authenticated: the same records per message, 12 bytes of freshness and tag more)
  [ "$run" != "$ppm" ] && auth="--key-file /tmp/soak/k.key" name=soak-auth-p$ppm mb=56
  n0=$(kt_rcv_count $near); f0=$(kt_rcv_count $far)
  kt_canfault $near $far $ppm $ppm >/tmp/cf.out 2>&1 &
  fpid=$!
  if ! kt_wait_rcv $near $((n0 + 1)) || ! kt_wait_rcv $far $((f0 + 1)); then
    kt_fail "$name" "relay never registered: $(cat /tmp/cf.out)"; kill $fpid; rc=1; continue
  fi
  rm -f /tmp/soak/present.log /tmp/soak/node.ppm /tmp/soak/node.all; : >/tmp/soak/present.log
  start_node || { rc=1; kill $fpid; continue; }
  t0=$(cut -d' ' -f1 /proc/uptime)
  bad=0 presented=0 msgs=0 mres=0 fres=0 restarts=0 k=1
  while [ $k -le $frames ]; do
    before=$(wc -l </tmp/soak/present.log)
    qshade-can send --can $near --node 7 /tmp/soak/f$k.qss --msg-bytes $mb --timeout 150 --retries 60 $auth \
      >/tmp/soak/cl.out 2>/tmp/soak/cl.err &
    cpid=$!
    if [ $((k % 10)) = 5 ]; then # a restart while the frame is on the bus
      usleep $(( (k * 7919) % 40000 + 5000 ))
      stop_node || bad=1
      start_node || { bad=1; wait $cpid; break; }
      restarts=$((restarts + 1))
    fi
    if ! wait $cpid; then kt_fail "$name-frame-$k" "client: $(tail -2 /tmp/soak/cl.err)"; bad=1; break; fi
    want=$(cat /tmp/soak/f$k.crc)
    new=$(tail -n +$((before + 1)) /tmp/soak/present.log)
    got=$(echo "$new" | grep -c present)
    if [ "$got" -lt 1 ]; then kt_fail "$name-frame-$k" "acknowledged but never presented"; bad=1; break; fi
    if echo "$new" | grep present | grep -v "crc32 $want\$" | grep -q .; then
      kt_fail "$name-frame-$k" "presented something else: $(echo "$new" | grep -v "crc32 $want\$" | head -1) (want $want)"
      bad=1; break
    fi
    presented=$((presented + got))
    msgs=$((msgs + $(sed -n 's/^qshade-can: \([0-9]*\) messages.*/\1/p' /tmp/soak/cl.out)))
    m=$(sed -n 's/.*sent again: \([0-9]*\) messages.*/\1/p' /tmp/soak/cl.out); mres=$((mres + ${m:-0}))
    m=$(sed -n 's/.*messages (no or a bad reply), \([0-9]*\) frames.*/\1/p' /tmp/soak/cl.out); fres=$((fres + ${m:-0}))
    k=$((k + 1))
  done
  t1=$(cut -d' ' -f1 /proc/uptime)
  stop_node || bad=1
  kill -TERM $fpid; wait $fpid
  nstat=$(grep -o '[0-9]* messages applied, [0-9]* refused, [0-9]* transport errors' /tmp/soak/node.all |
          awk '{a += $1; r += $4; t += $6} END {printf "%d applied, %d refused, %d transport errors", a, r, t}')
  kt_info "soak${auth:+ (authenticated)} p=$ppm ppm: $((k - 1)) of $frames frames, $msgs messages acknowledged, $presented presents (every one whole)," \
    "$fres frames and $mres messages sent again, $restarts node restarts, node: ${nstat:-?}," \
    "$(awk -v a=$t0 -v b=$t1 'BEGIN{printf "%.1f", b-a}') s; $(sed -n 's/^kt: INFO canfault [^:]*: //p' /tmp/cf.out)"
  if [ $bad = 0 ]; then kt_pass "$name"; else rc=1; fi
done
exit $rc
