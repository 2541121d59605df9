/* SPDX-License-Identifier: MIT */
/* sim/script.h - text scene scripts (.qss) -> qs_cmd arrays for the executor (exec.h).
 *
 * The parser only checks syntax and ranges and converts to fixed point; it executes nothing,
 * so the same executor serves scripts and CAN frames. One command per line, `#` comments,
 * tokens separated by spaces/tabs (a CR before the newline is ignored):
 *   viewport W H                         first command if present; 1..2048
 *   format rgb888|rgb565|rgb565be|gray8  rgb565 = QS_FMT_RGB565_LE
 *   clear R G B | color R G B            integers 0..255
 *   method NAME                          qs_method_parse() names (flat, gouraud, ...)
 *   light X Y Z | view X Y Z             nonzero; normalized, then Q16.16 (lround(v*65536))
 *   material KA KD KS N                  KA KD KS in [0,1] -> Q16.16; N integer 1..1000
 *   tri  (X Y R G B) x3                  X, Y: |v| <= 32767 px -> 28.4 by lround(v*16)
 *   ptri (X Y NX NY NZ) x3               normal: nonzero; normalized -> Q1.14 lround(v*16384)
 * Errors are reported as "FILE:LINE: message" and stop the parse. */
#ifndef QSIM_SCRIPT_H
#define QSIM_SCRIPT_H

#include <stddef.h>
#include "qshade/exec.h"

#define QSIM_SCRIPT_MAX_LINE 4096u          /* bytes per line, newline excluded */
#define QSIM_SCRIPT_MAX_FILE (64u << 20)    /* qsim_script_load refuses larger files */

/* A parsed script: cmds[i] came from source line lines[i] (1-based) of filename. */
typedef struct {
    qs_cmd *cmds;
    size_t *lines;
    size_t n;
    char *filename; /* copy of the name given to the parser ("<script>" if NULL) */
} qsim_script;

/* Parse len bytes of text (need not be NUL-terminated; NUL bytes are an error) into *out,
 * which must not hold a script. 0 on success; -1 with "FILE:LINE: message" in err (if err
 * and errlen > 0) and *out empty (all zero) on error. */
int qsim_script_parse(const char *text, size_t len, const char *filename, qsim_script *out,
                      char *err, size_t errlen);

/* Read the file at path and parse it with path as filename. -1 with "PATH: message" for an
 * unreadable or too large file, otherwise as qsim_script_parse. */
int qsim_script_load(const char *path, qsim_script *out, char *err, size_t errlen);

/* Free what a parse allocated and zero *s; NULL or an empty script is fine. */
void qsim_script_free(qsim_script *s);

/* Script keyword of a command type ("tri"), "?" for an invalid one. */
const char *qsim_cmd_name(qs_cmd_type t);

/* Format "FILE:LINE: message" for command i of s into err (e.g. an executor error); "FILE: "
 * only if i >= s->n. Returns -1 so callers can `return qsim_script_errorf(...)`. */
#if defined(__GNUC__)
__attribute__((format(printf, 5, 6)))
#endif
int qsim_script_errorf(const qsim_script *s, size_t i, char *err, size_t errlen,
                       const char *fmt, ...);

#endif
