#!/bin/sh
# SPDX-License-Identifier: MIT
# The panel driver through hal/linux: the frame as it crossed the kernel, decoded by the
# simulated panel, equals the library render; reset pulse, DC levels, backlight, chunking.
exec kt_panel
