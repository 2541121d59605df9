#!/bin/sh
# SPDX-License-Identifier: MIT
# hal/linux's SocketCAN backend on vcan: filters, classic/FD frames, error frames and bus-off
# (injected through a raw socket), the error paths (missing, down, classic-MTU interface).
. /lib/kt/lib.sh
exec kt_can backend ${KT_CAN:-vcan0}
