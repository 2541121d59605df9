/* SPDX-License-Identifier: MIT */
/* sim/cli.h - the command-line conventions every tool in sim/tools/ follows, in one place
 * (docs/tools.md): options parsed by getopt_long (`--opt value` and `--opt=value`, unique
 * prefixes of long options, options and operands in any order, `--` ends the options),
 * `-h`/`--help` per command (usage to stdout, exit 0), `--version`, and one-line errors on
 * stderr:
 *   TOOL CMD: unknown option '--colour' (see TOOL CMD --help)          usage errors, exit 2
 *   TOOL CMD: --size '0x10': want WxH with W, H in 1..2048             a bad value, exit 2
 * Exit status of every tool: QSIM_EXIT_OK, QSIM_EXIT_FAIL, QSIM_EXIT_USAGE. */
#ifndef QSHADE_SIM_CLI_H
#define QSHADE_SIM_CLI_H

#include <getopt.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "qshade/fb.h"
#include "qshade/panel.h"
#include "qshade/shade.h"
#include "qshade/specular.h"

#define QSIM_EXIT_OK 0    /* done */
#define QSIM_EXIT_FAIL 1  /* runtime error: a file, a device, a refusal, a failed check */
#define QSIM_EXIT_USAGE 2 /* usage error: unknown option, bad or missing value or operand */

/* Values of long-only options start here (above every character a short option can be). */
#define QSIM_OPT_LONG 0x100
#define QSIM_OPT_VERSION 0xff
/* --help and --version: the last rows of every option table, before the zero row */
#define QSIM_CLI_STD_OPTIONS {"help", no_argument, NULL, 'h'}, {"version", no_argument, NULL, QSIM_OPT_VERSION}

#define QSIM_CLI_END (-1)  /* qsim_cli_next: no more options (operands from optind on) */
#define QSIM_CLI_STOP (-2) /* qsim_cli_next: stop, exit with status (--help, --version, an error) */

/* One command line being parsed: who speaks in messages and what --help prints. */
typedef struct {
    const char *tool;              /* "qshade-can" */
    const char *cmd;               /* "send", or NULL for a tool without commands */
    void (*usage)(FILE *f);        /* this command's usage text (with its exit statuses) */
    const char *shortopts;         /* getopt's short options, without the leading ':' and 'h' */
    const struct option *longopts; /* ends with QSIM_CLI_STD_OPTIONS and a zero row */
    /* set by qsim_cli_next */
    const char *arg;               /* the value of the option returned (NULL: none) */
    char name[48];                 /* the option as the messages name it: "--size", "-o" */
    int status;                    /* after QSIM_CLI_STOP or a refused value: the exit status */
    char prefix[64];               /* "qshade-can send" */
    char short_buf[64];
    bool started;
} qsim_cli;

void qsim_cli_init(qsim_cli *c, const char *tool, const char *cmd, void (*usage)(FILE *),
                   const char *shortopts, const struct option *longopts);

/* Next option of argv[0..argc) (argv[0] is the command's own name): its value (val of the
 * option table, or the short option's character) with c->arg and c->name set; QSIM_CLI_END
 * after the last (operands are argv[optind..argc), getopt having moved them there); or
 * QSIM_CLI_STOP with c->status: 0 after --help (c->usage to stdout) or --version (printed as
 * qsim_cli_print_version), QSIM_EXIT_USAGE after a one-line error on stderr naming an unknown
 * or ambiguous option, a missing value, or a value given to an option that takes none.
 * Restarts getopt on its first call for c (optind = 0), so one process may parse twice. */
int qsim_cli_next(qsim_cli *c, int argc, char **argv);

/* "PREFIX: MESSAGE (see PREFIX --help)" on stderr; returns QSIM_EXIT_USAGE (also in c->status). */
int qsim_cli_usage_error(qsim_cli *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* "PREFIX: NAME 'VALUE': WANT" on stderr (a bad value: what was given and what is wanted);
 * returns QSIM_EXIT_USAGE (also in c->status). */
int qsim_cli_bad(qsim_cli *c, const char *name, const char *value, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* qsim_cli_bad of the option qsim_cli_next returned last. */
int qsim_cli_bad_value(qsim_cli *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Values of the option returned last (c->arg). Each returns true with *out set, or reports
 * the value with qsim_cli_bad_value and returns false (c->status = QSIM_EXIT_USAGE). */
bool qsim_cli_long(qsim_cli *c, int base, long lo, long hi, long *out); /* base as strtol */
bool qsim_cli_double(qsim_cli *c, double *out);                        /* any finite number */
bool qsim_cli_size(qsim_cli *c, int lo, int hi, int *w, int *h);      /* "WxH", each lo..hi */
bool qsim_cli_method(qsim_cli *c, qs_method *out);          /* a compiled-in qs_method name */
bool qsim_cli_specular(qsim_cli *c, qs_spec_method *out);   /* a compiled-in --specular name */
/* A format name: rgb888, rgb565 (= rgb565le), rgb565le, rgb565be, gray8, those whose format
 * has its bit (1u << qs_format) in allowed. */
bool qsim_cli_format(qsim_cli *c, unsigned allowed, qs_format *out);
/* One of n names (*index set): else "unknown WHAT; want one of: a b c". */
bool qsim_cli_pick(qsim_cli *c, const char *what, const char *const *names, size_t n, int *index);
/* An image file name to write, checked before any work: gray = false: .png or .ppm (as
 * qsim_image_write_rgb8 takes), true: .pgm or .png (qsim_image_write_gray8). The name and
 * value are given (an option checked after the loop). */
bool qsim_cli_image_out(qsim_cli *c, const char *name, const char *path, bool gray);

/* The names the parsers above take, space-separated, into buf (cut short with "..." past
 * cap bytes): compiled-in methods, compiled-in specular terms. Return buf. */
const char *qsim_cli_method_names(char *buf, size_t cap);
const char *qsim_cli_specular_names(char *buf, size_t cap);

/* "TOOL qshade X.Y.Z (CAN protocol N)" on stdout. */
void qsim_cli_print_version(const char *tool);
/* The exit-status line every usage text ends with; fail: what status 1 means for the tool. */
void qsim_cli_exit_help(FILE *f, const char *fail);

/* A tool's commands: argv[1] names one; it runs with argv + 1 (its argv[0] = its name). */
typedef struct {
    const char *name;                  /* "send", or an option-like command: "--candump" */
    int (*run)(int argc, char **argv);
} qsim_cli_cmd;

/* Run the command argv[1] names. `TOOL -h|--help`: usage to stdout, 0; `TOOL --version`;
 * a command spelled "--name" also as "--name=VALUE" (VALUE then its first operand); no
 * command, an unknown one or an option before it: one line naming it, QSIM_EXIT_USAGE.
 * dflt (may be NULL) runs with the whole argv when argv[1] is no command (and not --help /
 * --version): a tool whose plain invocation is a mode of its own. */
int qsim_cli_dispatch(int argc, char **argv, const char *tool, void (*usage)(FILE *),
                      const qsim_cli_cmd *cmds, size_t n_cmds, int (*dflt)(int argc, char **argv));

/* Parse all of s as a long in base (0: C prefixes, 10: decimal) within [lo, hi] into *out;
 * false (out unchanged) for an empty string, trailing characters, overflow or a value outside. */
bool qsim_parse_long(const char *s, int base, long lo, long hi, long *out);

/* CLOCK_MONOTONIC in microseconds. */
uint64_t qsim_mono_us(void);

/* --panel NAME (c->arg): *pm = the module (qs_panel_module_find), else false with "unknown
 * panel; want one of: ..." (the compiled-in modules) reported as for qsim_cli_pick. */
bool qsim_cli_panel(qsim_cli *c, const qs_panel_module **pm);

/* The compiled-in panel modules' names, each after a space (for a usage text). */
void qsim_cli_print_panels(FILE *f);

#endif
