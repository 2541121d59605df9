/* SPDX-License-Identifier: MIT */
/* The cases of the SIMD head's span-level exactness checks, shared by the aarch64 program
 * (tests/arm64/simd_exact.c, NEON) and the firmware image (tests/firmware/image_simd_exact.c,
 * Helium): one span drawn by the portable loop alone (the reference) and by the head with the
 * portable loop after it (as qs_walk_rows draws), for RGB888 (bytes V >> 16) and RGB565 LE/BE
 * (V >> 8 through qs_pack_565_round), with or without the depth test, into a row with 16 guard
 * bytes each side at a byte offset 0..3; random plane states (case t even: any value and step
 * modulo 2^32; odd: the quantizers' range, small steps), framebuffer bytes and z values. Needs
 * span_simd.h's QS_SPAN_SIMD_RGB3 and a build with a head (QS_SPAN_NEON or QS_SPAN_HELIUM). */
#ifndef QSHADE_TESTS_SIMD_EXACT_H
#define QSHADE_TESTS_SIMD_EXACT_H

#include <stdbool.h>
#include <string.h>
#include "span_simd.h"

#define SIMD_MAX_PX 64 /* longest span */
#define SIMD_GUARD 16  /* bytes each side of the row */

QS_INLINE void simd_bytes_w(void *run, uint32_t c[3])
{
    const qs_prun *u = run;
    c[0] = u->v[0] >> 16, c[1] = u->v[1] >> 16, c[2] = u->v[2] >> 16;
}
QS_INLINE void simd_colour_w(void *run, uint32_t c[3])
{
    const qs_prun *u = run;
    c[0] = u->v[0] >> 8, c[1] = u->v[1] >> 8, c[2] = u->v[2] >> 8;
}
QS_INLINE void simd_advance_w(void *run)
{
    qs_prun *u = run;
    u->v[0] += u->d[0], u->v[1] += u->d[1], u->v[2] += u->d[2];
}

static uint32_t simd_rng = 0x9E3779B9u;
static inline uint32_t simd_rnd(void)
{
    simd_rng ^= simd_rng << 13, simd_rng ^= simd_rng >> 17, simd_rng ^= simd_rng << 5;
    return simd_rng;
}

typedef struct {
    uint8_t px[SIMD_GUARD + (SIMD_MAX_PX + 8) * 3 + 4 + SIMD_GUARD];
    uint16_t z[SIMD_MAX_PX + 8];
    qs_prun run;
    qs_depth_run dr;
} simd_case;

/* Random bytes, z values and plane and depth states for case number t. */
static inline void simd_case_fill(simd_case *a, int t)
{
    for (size_t i = 0; i < sizeof a->px; i++) a->px[i] = (uint8_t)simd_rnd();
    for (size_t i = 0; i < SIMD_MAX_PX + 8; i++) a->z[i] = (uint16_t)simd_rnd();
    memset(&a->run, 0, sizeof a->run);
    for (int k = 0; k < 3; k++) {
        a->run.v[k] = t & 1 ? simd_rnd() % (256u << 16) : simd_rnd();
        a->run.d[k] = t & 1 ? (uint32_t)((int32_t)(simd_rnd() % 8192u) - 4096) : simd_rnd();
    }
    /* depth: anything, or the 24-bit plane range with small steps */
    a->dr.d = t & 2 ? simd_rnd() & 0xFFFFFFu : simd_rnd();
    a->dr.dd = t & 2 ? (uint32_t)((int32_t)(simd_rnd() % 65536u) - 32768) : simd_rnd();
}

/* Every byte (guards too), every z and the run's final plane and depth values equal. */
static inline bool simd_case_equal(const simd_case *a, const simd_case *b)
{
    return !memcmp(a->px, b->px, sizeof a->px) && !memcmp(a->z, b->z, sizeof a->z) &&
           !memcmp(a->run.v, b->run.v, sizeof a->run.v) && a->dr.d == b->dr.d;
}

#if defined(QS_SPAN_HELIUM) || defined(QS_SPAN_NEON)
/* One span [x, x1) of fmt (a constant per instantiation), the head first when head. */
QS_INLINE void simd_draw(simd_case *c, size_t off, int32_t x, int32_t x1, bool depth, qs_format fmt, bool head)
{
    const uint32_t bpp = fmt == QS_FMT_RGB888 ? 3u : 2u;
    uint8_t *row = c->px + SIMD_GUARD + off;
    c->dr.zrow = c->z;
    int32_t xs = x;
    if (head) xs = QS_SPAN_SIMD_RGB3(row + (size_t)x * bpp, x, x1, &c->run, depth ? &c->dr : 0, fmt);
    if (fmt == QS_FMT_RGB888)
        qs_span_loop(row + (size_t)xs * bpp, xs, x1, 0, &c->run, simd_bytes_w, simd_advance_w, depth ? &c->dr : 0, 0,
                     fmt, false, true, 1, 0);
    else
        qs_span_loop(row + (size_t)xs * bpp, xs, x1, 0, &c->run, simd_colour_w, simd_advance_w, depth ? &c->dr : 0, 0,
                     fmt, false, false, 1, 0);
}

/* Case a drawn by the portable loop and its copy b by the head + loop: equal? */
static __attribute__((noinline)) bool simd_span_equal(simd_case *a, simd_case *b, size_t off, int32_t x,
                                                      int32_t x1, bool depth, qs_format fmt)
{
    *b = *a;
    switch (fmt) {
    case QS_FMT_RGB888:
        simd_draw(a, off, x, x1, depth, QS_FMT_RGB888, false), simd_draw(b, off, x, x1, depth, QS_FMT_RGB888, true);
        break;
    case QS_FMT_RGB565_LE:
        simd_draw(a, off, x, x1, depth, QS_FMT_RGB565_LE, false), simd_draw(b, off, x, x1, depth, QS_FMT_RGB565_LE, true);
        break;
    default:
        simd_draw(a, off, x, x1, depth, QS_FMT_RGB565_BE, false), simd_draw(b, off, x, x1, depth, QS_FMT_RGB565_BE, true);
        break;
    }
    return simd_case_equal(a, b);
}
#endif

#endif
