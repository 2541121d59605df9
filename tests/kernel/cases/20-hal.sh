#!/bin/sh
# SPDX-License-Identifier: MIT
# hal/linux backends (spidev, libgpiod, time) against gpio-sim and the qshade_vspi recorder.
exec kt_hal
