/* SPDX-License-Identifier: MIT */
/* sim/cli.h - small helpers the command-line tools (sim/tools/) share. */
#ifndef QSHADE_SIM_CLI_H
#define QSHADE_SIM_CLI_H

#include <stdbool.h>
#include <stdint.h>

/* Parse all of s as a long in base (0: C prefixes, 10: decimal) within [lo, hi] into *out;
 * false (out unchanged) for an empty string, trailing characters, overflow or a value outside. */
bool qsim_parse_long(const char *s, int base, long lo, long hi, long *out);

/* CLOCK_MONOTONIC in microseconds. */
uint64_t qsim_mono_us(void);

#endif
