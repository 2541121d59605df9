/* SPDX-License-Identifier: MIT */
/* hal/linux: time through clock_gettime / clock_nanosleep (qshade_linux.h). */
#define _POSIX_C_SOURCE 200809L
#include "qshade_linux.h"

#include <errno.h>
#include <string.h>
#include <time.h>

static void posix_delay_us(void *ctx, uint32_t us)
{
    (void)ctx;
    struct timespec ts = {(time_t)(us / 1000000u), (long)(us % 1000000u) * 1000L}, rem;
    while (clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, &rem) == EINTR) ts = rem;
}

static uint64_t posix_now_us(void *ctx)
{
    (void)ctx;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

void qs_linux_time_init(qs_hal_time *out)
{
    memset(out, 0, sizeof *out);
    out->delay_us = posix_delay_us;
    out->now_us = posix_now_us;
}
