/* SPDX-License-Identifier: MIT */
/* tests/fuzz/fuzz_util.h - what the fuzz targets share: check() (a failed check names its file,
 * line and condition on stderr and aborts, the crash report's first line) and a reader that
 * takes little-endian integers from the input, missing bytes read as zero. */
#ifndef QSHADE_FUZZ_UTIL_H
#define QSHADE_FUZZ_UTIL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

static inline void fuzz_fail(const char *file, int line, const char *what)
{
    fprintf(stderr, "%s:%d: check failed: %s\n", file, line, what);
    abort();
}
#define check(c) ((c) ? (void)0 : fuzz_fail(__FILE__, __LINE__, #c))

typedef struct {
    const uint8_t *p;
    size_t n;
} rd;

/* the next `bytes` (0..4) bytes as a little-endian integer */
static inline uint32_t take(rd *r, unsigned bytes)
{
    uint32_t v = 0;
    for (unsigned k = 0; k < bytes && r->n; k++, r->p++, r->n--) v |= (uint32_t)*r->p << (8 * k);
    return v; /* missing bytes read as zero */
}

#endif
