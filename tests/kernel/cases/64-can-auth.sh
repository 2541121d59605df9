#!/bin/sh
# SPDX-License-Identifier: MIT
# Authenticated mode on the real kernel (vcan, docs/protocol-auth.md): qshade-node --key-file,
# the authorised sender qshade-can --key-file, and kt_canattack, a second sender without the
# key on the same bus. The attacker replays the sender's recorded messages (at once, after a
# node restart, after the freshness crossed 2^32), flips and cuts their tags, sends their
# records as plain messages, forges random ones, sends messages sealed for another node, and
# floods the node while the sender draws. Checked: the node applies none of the attacker's
# messages (kt_canattack sees no ACK) and presents only the sender's frames, whole (present
# log: CRC-32 of the pixels against the local rendering); the sender resynchronises after a
# restart from the node's refusal; the node answers throughout; a key file others may read is
# refused; the node's counters name each refusal.
. /lib/kt/lib.sh
dev=${KT_CAN:-vcan0}
d=/tmp/auth
rm -rf $d && mkdir -p $d
rc=0
qshade-can keygen $d/node.key >/dev/null && qshade-can keygen $d/other.key >/dev/null ||
  { kt_fail auth-setup "keygen"; exit 1; }
for k in 1 2 3 4; do
  kt_can gen-script 8 $d/f$k.qss $((k * 13 + 5)) >/dev/null &&
    kt_can render $d/f$k.qss $d/f$k.ppm | sed -n 's/^crc32 //p' >$d/f$k.crc || { kt_fail auth-setup "gen/render $k"; exit 1; }
done
: >$d/present.log

start_node() {
  n0=$(kt_rcv_count $dev)
  qshade-node --can $dev --node 5 --sim $d/node.ppm --present-log $d/present.log --key-file $d/node.key \
    --reserve 16 "$@" >$d/node.out 2>&1 &
  npid=$!
  kt_wait_rcv $dev $((n0 + 1)) && return 0
  kt_fail auth-node "node never registered: $(cat $d/node.out)"; kill $npid; return 1
}
stop_node() {
  kill -TERM $npid; wait $npid; _r=$?
  sed 's/^/  | node: /' $d/node.out; cat $d/node.out >>$d/node.all
  [ $_r = 0 ] && return 0
  kt_fail auth-node "node exit $_r: $(tail -2 $d/node.out)"; rc=1; return 1
}
presents() { grep -c '^present' $d/present.log; }
# send NAME K [OPTIONS]: the authorised sender draws frame K, recorded in $d/fK.log
send() {
  name=$1 k=$2; shift 2
  p0=$(presents)
  if qshade-can send --can $dev --node 5 --key-file $d/node.key $d/f$k.qss --msg-bytes 60 --timeout 400 --retries 40 \
       --log $d/f$k.log "$@" >$d/cl.out 2>&1; then :; else
    kt_fail "$name" "sender: $(tail -2 $d/cl.out)"; rc=1; return 1
  fi
  sed 's/^/  | sender: /' $d/cl.out
  want=$(cat $d/f$k.crc)
  last=$(grep '^present' $d/present.log | tail -1)
  if [ "$(presents)" -gt "$p0" ] && [ "${last%crc32 $want}" != "$last" ]; then kt_pass "$name"
  else kt_fail "$name" "after the sender's frame $k: $last (want crc32 $want)"; rc=1; return 1; fi
}
# attack NAME EXPECT-REGEX ARGS...: kt_canattack; nothing applied, nothing presented
attack() {
  name=$1 expect=$2; shift 2
  p0=$(presents)
  kt_canattack "$@" >$d/at.out 2>&1; arc=$?
  cat $d/at.out
  if [ $arc != 0 ]; then kt_fail "$name" "exit $arc: $(tail -1 $d/at.out)"; rc=1; return 1; fi
  if [ "$(presents)" != "$p0" ]; then kt_fail "$name" "the node presented a frame during the attack"; rc=1; return 1; fi
  if [ -n "$expect" ] && ! grep -qE "$expect" $d/at.out; then kt_fail "$name" "output lacks /$expect/"; rc=1; return 1; fi
  kt_pass "$name"
}

start_node || exit 1
send auth-sender-frame 1 || true
attack auth-replay-at-once ", 0 applied, [0-9]+ refused \[STALE [0-9]+\], 0 without" replay $dev 5 $d/f1.log
attack auth-mangled ", 0 applied, .*AUTH_REQUIRED [0-9]+, AUTH [0-9]+\], 0 without" mangle $dev 5 $d/f1.log
attack auth-forged "0 applied, 200 refused \[AUTH 200\]" forge $dev 5 200
# sealed for node 6 with the same key, offered to node 5
qshade-can send --sim --node 6 --key-file $d/node.key $d/f2.qss --msg-bytes 60 --log $d/n6.log >/dev/null 2>&1
attack auth-other-node ", 0 applied, [0-9]+ refused \[AUTH [0-9]+\], 0 without" replay $dev 5 $d/n6.log 6
# the wrong key, and no key: refused, the sender says why
p0=$(presents)
qshade-can send --can $dev --node 5 --key-file $d/other.key $d/f2.qss --timeout 300 --retries 1 >$d/o.out 2>&1
orc=$?
qshade-can send --can $dev --node 5 $d/f2.qss --timeout 300 --retries 1 >$d/p.out 2>&1
prc=$?
sed 's/^/  | /' $d/o.out $d/p.out
if [ $orc = 1 ] && grep -q "none verifies" $d/o.out && [ $prc = 1 ] &&
   grep -q "the node is in authenticated mode" $d/p.out && [ "$(presents)" = "$p0" ]; then kt_pass auth-wrong-or-no-key
else kt_fail auth-wrong-or-no-key "exits $orc $prc: $(tail -1 $d/o.out) / $(tail -1 $d/p.out)"; rc=1; fi

# a restart: every recorded message is stale; the sender (counter from 1) resynchronises
stop_node; start_node || exit 1
attack auth-replay-after-restart ", 0 applied, [0-9]+ refused \[STALE [0-9]+\], 0 without" replay $dev 5 $d/f1.log
send auth-sender-resyncs 2 --verbose || true
grep -q "the node's floor is" $d/cl.out && kt_pass auth-resync-from-refusal ||
  { kt_fail auth-resync-from-refusal "the sender did not resynchronise: $(grep authenticated $d/cl.out)"; rc=1; }

# the freshness crosses 2^32 while the sender draws; replays stay refused, also after a restart
stop_node
echo 4294967290 >$d/node.key.fresh
start_node || exit 1
send auth-sender-across-2^32 3 || true
# (the log's first message, sealed with freshness 1 and refused then as behind the floor, now
# lies more than 2^32 below it: indistinguishable from a forgery, AUTH; the others are STALE)
wrap_ok=", 0 applied, [0-9]+ refused \[(AUTH 1, )?STALE [0-9]+\], 0 without"
attack auth-replay-after-wrap "$wrap_ok" replay $dev 5 $d/f3.log
stop_node
floor=$(sed -n 's/.*; floor \([0-9]*\),.*/\1/p' $d/node.out | tail -1)
if [ "${floor:-0}" -gt 4294967296 ]; then kt_pass auth-floor-past-2^32; else kt_fail auth-floor-past-2^32 "floor $floor"; rc=1; fi
start_node || exit 1
attack auth-replay-after-wrap-and-restart "$wrap_ok" replay $dev 5 $d/f3.log

# a flood of forgeries while the sender draws: its frame arrives whole, the node stays responsive
kt_canattack flood $dev 5 6 150 >$d/fl.out 2>&1 &
fpid=$!
usleep 300000
send auth-sender-under-flood 4 --stats || true
wait $fpid
cat $d/fl.out
stop_node
forged=$(sed -n 's/.*auth: [0-9]* accepted, \([0-9]*\) forged.*/\1/p' $d/node.out)
kt_info "auth flood: the node verified ${forged:-?} forgeries while the sender's frame went through; $(grep -o 'sent again.*' $d/cl.out)"

# the node on the kernel's CAN_ISOTP socket: the same mode (the sender resynchronises first)
start_node --isotp-kernel || exit 1
send auth-kernel-isotp-node 1 || true
attack auth-kernel-isotp-replay "$wrap_ok" replay $dev 5 $d/f1.log
stop_node

# the node refuses a key file others may read
cp $d/node.key $d/open.key && chmod 644 $d/open.key
qshade-node --can $dev --node 5 --sim $d/x.ppm --key-file $d/open.key >$d/k.out 2>&1
if [ $? = 1 ] && grep -q "readable by others" $d/k.out; then kt_pass auth-key-permissions
else kt_fail auth-key-permissions "$(cat $d/k.out)"; rc=1; fi

# every present was one of the sender's frames, whole
bad=0
while read -r line; do
  c=${line##*crc32 }
  grep -qx "$c" $d/f1.crc $d/f2.crc $d/f3.crc $d/f4.crc 2>/dev/null || { kt_fail auth-presents-whole "$line"; bad=1; }
done <<EOF
$(grep '^present' $d/present.log)
EOF
[ $bad = 0 ] && kt_pass auth-presents-whole || rc=1
kt_info "auth: $(presents) presents, all the sender's; node totals: $(grep -o 'auth: .*' $d/node.all | tr '\n' ';')"
exit $rc
