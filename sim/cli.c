/* SPDX-License-Identifier: MIT */
/* Helpers shared by the command-line tools (see cli.h). */
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#include "cli.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "qshade/proto.h"
#include "qshade/version.h"

bool qsim_cli_version(int argc, char **argv, const char *tool)
{
    if (argc < 2 || strcmp(argv[1], "--version") != 0) return false;
    printf("%s qshade %s (CAN protocol %u)\n", tool, QS_VERSION_STRING, (unsigned)QS_PROTO_VERSION);
    return true;
}

bool qsim_parse_long(const char *s, int base, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, base);
    if (end == s || *end || errno || v < lo || v > hi) return false;
    *out = v;
    return true;
}

uint64_t qsim_mono_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}
