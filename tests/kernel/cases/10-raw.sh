#!/bin/sh
# SPDX-License-Identifier: MIT
# Baseline: the simulated hardware through raw spidev ioctls and libgpiod (no qshade code).
exec kt_raw
