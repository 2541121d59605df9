#!/bin/sh
# hal/linux backends (spidev, libgpiod, time) against gpio-sim and the qshade_vspi recorder.
exec kt_hal
