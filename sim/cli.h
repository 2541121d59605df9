/* SPDX-License-Identifier: MIT */
/* sim/cli.h - small helpers the command-line tools (sim/tools/) share. */
#ifndef QSHADE_SIM_CLI_H
#define QSHADE_SIM_CLI_H

#include <stdbool.h>
#include <stdint.h>

/* Parse all of s as a long in base (0: C prefixes, 10: decimal) within [lo, hi] into *out;
 * false (out unchanged) for an empty string, trailing characters, overflow or a value outside. */
bool qsim_parse_long(const char *s, int base, long lo, long hi, long *out);

/* `TOOL --version` (argv[1] only): prints "TOOL qshade X.Y.Z (CAN protocol N)" to stdout and
 * returns true (the caller exits 0); false otherwise. */
bool qsim_cli_version(int argc, char **argv, const char *tool);

/* CLOCK_MONOTONIC in microseconds. */
uint64_t qsim_mono_us(void);

#endif
