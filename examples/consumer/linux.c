/* SPDX-License-Identifier: MIT */
/* An outside project using the installed Linux HAL (qshade::linux, or pkg-config qshade_linux):
 * the POSIX clock, and the spidev backend refusing a missing device with its one-line reason.
 * tests/consumer/check.sh builds it both ways; it needs no SPI, GPIO or CAN hardware. */
#include <stdio.h>
#include <string.h>

#include "qshade_linux.h"

int main(void)
{
    qs_hal_time t;
    qs_linux_time_init(&t);
    uint64_t t0 = t.now_us(t.ctx);
    t.delay_us(t.ctx, 2000);
    uint64_t dt = t.now_us(t.ctx) - t0;
    if (dt < 2000 || dt > 2000000) return 1;
    qs_linux_spi spi;
    qs_hal_spi hal;
    char why[QS_LINUX_WHY_LEN] = "";
    if (qs_linux_spi_open(&spi, "/nonexistent/spidev0.0", 1000000, &hal, why) != QS_EIO || !strstr(why, "/nonexistent/spidev0.0"))
        return 2;
    printf("consumer-linux: delay 2000 us took %llu us; spidev: %s\n", (unsigned long long)dt, why);
    return 0;
}
