#!/bin/sh
# SPDX-License-Identifier: MIT
# Smoke test of the CAN stack the CAN issue builds on: can-utils over vcan0, classic and FD
# frames through can-raw, and an ISO-TP message through can-isotp (isotpsend -> isotprecv).
. /lib/kt/lib.sh
dev=${KT_CAN:-vcan0}
rc=0

# classic + FD frames: candump (logfile format) must see exactly what cansend sent
n0=$(kt_rcv_count $dev)
candump -L -n 2 $dev >/tmp/candump.log 2>&1 &
pid=$!
if ! kt_wait_rcv $dev $((n0 + 1)); then kt_fail can-raw "candump never registered"; kill $pid; exit 1; fi
cansend $dev 123#DEADBEEF && cansend $dev 7FF##1112233445566778899AABBCC
wait $pid
got=$(sed -E 's/^\([0-9.]+\) //' /tmp/candump.log | tr '\n' ' ')
want="$dev 123#DEADBEEF $dev 7FF##5112233445566778899AABBCC " # FD flags: BRS|FDF = 5
if [ "$got" = "$want" ]; then kt_pass can-raw-classic-fd; else kt_fail can-raw-classic-fd "got '$got' want '$want'"; rc=1; fi

# ISO-TP: a 100-byte message (first frame + consecutive frames + flow control)
payload=$(i=0; while [ $i -lt 100 ]; do printf '%02X ' $((i * 7 & 255)); i=$((i + 1)); done)
n0=$(kt_rcv_count $dev)
isotprecv -s 7E8 -d 7E0 $dev >/tmp/isotp.out 2>&1 &
pid=$!
if ! kt_wait_rcv $dev $((n0 + 1)); then kt_fail can-isotp "isotprecv never registered"; kill $pid; exit 1; fi
echo "$payload" | isotpsend -s 7E0 -d 7E8 $dev
i=0; while [ ! -s /tmp/isotp.out ] && [ $i -lt 500 ]; do usleep 10000; i=$((i + 1)); done
kill $pid 2>/dev/null
got=$(tr -s ' \n' ' ' </tmp/isotp.out | sed 's/ *$//')
if [ "$got" = "$(echo $payload)" ]; then kt_pass can-isotp-100-bytes; else kt_fail can-isotp-100-bytes "got '$got'"; rc=1; fi
exit $rc
