/* SPDX-License-Identifier: MIT */
/* Span-level exactness image of the fused walker's SIMD head (QS_SPAN_SIMD_RGB3,
 * kernel/span_simd.h; Helium on the M55 with MVE, target m55mve) against the portable span loop,
 * span by span, as tests/arm64/simd_exact.c does for NEON: RGB888 (bytes V >> 16), RGB565
 * little- and big-endian (V >> 8 through qs_pack_565_round), with and without the depth test,
 * spans of 1..64 px starting at x = 0..7 in rows at byte offsets 0..3 (odd and even pixel
 * addresses), each with FWT_SIMD_CASES random plane states (even cases: full 32-bit values and
 * steps; odd: values in the quantizers' range, small steps), random framebuffer bytes and z.
 * The head takes what it takes (Helium: the whole span, its last block tail-predicated) and the
 * portable loop the rest, as qs_walk_rows does; the portable loop alone is the reference. Every byte of the row (and 16 guard bytes
 * each side), every z value and the run's final plane and depth values must be equal. One
 * check line per (format, depth): "ok   simd-exact FORMAT depth D SPANS FAILED" (run.sh's
 * self set); a build without a SIMD head fails (nothing would be tested). */
#include <string.h>
#include "fwt.h"
#include "span_simd.h"

#define MAX_PX 64
#define GUARD 16
#ifndef FWT_SIMD_CASES
#define FWT_SIMD_CASES 40
#endif

QS_INLINE void bytes_w(void *run, uint32_t c[3])
{
    const qs_prun *u = run;
    c[0] = u->v[0] >> 16, c[1] = u->v[1] >> 16, c[2] = u->v[2] >> 16;
}
QS_INLINE void colour_w(void *run, uint32_t c[3])
{
    const qs_prun *u = run;
    c[0] = u->v[0] >> 8, c[1] = u->v[1] >> 8, c[2] = u->v[2] >> 8;
}
QS_INLINE void advance_w(void *run)
{
    qs_prun *u = run;
    u->v[0] += u->d[0], u->v[1] += u->d[1], u->v[2] += u->d[2];
}

static uint32_t rng = 0x9E3779B9u;
static uint32_t rnd(void)
{
    rng ^= rng << 13, rng ^= rng >> 17, rng ^= rng << 5;
    return rng;
}

typedef struct {
    uint8_t px[GUARD + (MAX_PX + 8) * 3 + 4 + GUARD];
    uint16_t z[MAX_PX + 8];
    qs_prun run;
    qs_depth_run dr;
} span_case;

#if defined(QS_SPAN_HELIUM) || defined(QS_SPAN_NEON)
/* One span [x, x1) of fmt (a constant per instantiation), the head first when head. */
QS_INLINE void draw(span_case *c, size_t off, int32_t x, int32_t x1, bool depth, qs_format fmt, bool head)
{
    const uint32_t bpp = fmt == QS_FMT_RGB888 ? 3u : 2u;
    uint8_t *row = c->px + GUARD + off;
    c->dr.zrow = c->z;
    int32_t xs = x;
    if (head) xs = QS_SPAN_SIMD_RGB3(row + (size_t)x * bpp, x, x1, &c->run, depth ? &c->dr : 0, fmt);
    if (fmt == QS_FMT_RGB888)
        qs_span_loop(row + (size_t)xs * bpp, xs, x1, 0, &c->run, bytes_w, advance_w, depth ? &c->dr : 0, 0, fmt,
                     false, true, 1, 0);
    else
        qs_span_loop(row + (size_t)xs * bpp, xs, x1, 0, &c->run, colour_w, advance_w, depth ? &c->dr : 0, 0, fmt,
                     false, false, 1, 0);
}

static __attribute__((noinline)) void draw_fmt(span_case *c, size_t off, int32_t x, int32_t x1, bool depth,
                                               qs_format fmt, bool head)
{
    switch (fmt) {
    case QS_FMT_RGB888: draw(c, off, x, x1, depth, QS_FMT_RGB888, head); break;
    case QS_FMT_RGB565_LE: draw(c, off, x, x1, depth, QS_FMT_RGB565_LE, head); break;
    default: draw(c, off, x, x1, depth, QS_FMT_RGB565_BE, head); break;
    }
}
#endif

int main(void)
{
#if !(defined(QS_SPAN_HELIUM) || defined(QS_SPAN_NEON))
    fwt_check(false, "simd-exact: this build has no SIMD head (QS_SPAN_SIMD_RGB3 is NULL)", 0, 0);
#else
    static const qs_format fmts[3] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE};
    static const char *const names[6] = {"simd-exact RGB888 depth 0",    "simd-exact RGB888 depth 1",
                                         "simd-exact RGB565-LE depth 0", "simd-exact RGB565-LE depth 1",
                                         "simd-exact RGB565-BE depth 0", "simd-exact RGB565-BE depth 1"};
    static span_case a, b;
    for (int f = 0; f < 3; f++)
        for (int depth = 0; depth < 2; depth++) {
            uint32_t spans = 0, bad = 0;
            for (int32_t len = 1; len <= MAX_PX; len++)
                for (int32_t x = 0; x < 8; x++)
                    for (size_t off = 0; off < 4; off++)
                        for (int t = 0; t < FWT_SIMD_CASES; t++) {
                            for (size_t i = 0; i < sizeof a.px; i++) a.px[i] = (uint8_t)rnd();
                            for (size_t i = 0; i < MAX_PX + 8; i++) a.z[i] = (uint16_t)rnd();
                            memset(&a.run, 0, sizeof a.run);
                            for (int k = 0; k < 3; k++) {
                                a.run.v[k] = t & 1 ? rnd() % (256u << 16) : rnd();
                                a.run.d[k] = t & 1 ? (uint32_t)((int32_t)(rnd() % 8192u) - 4096) : rnd();
                            }
                            a.dr.d = t & 2 ? rnd() & 0xFFFFFFu : rnd();
                            a.dr.dd = t & 2 ? (uint32_t)((int32_t)(rnd() % 65536u) - 32768) : rnd();
                            b = a;
                            draw_fmt(&a, off, x, x + len, depth, fmts[f], false);
                            draw_fmt(&b, off, x, x + len, depth, fmts[f], true);
                            spans++;
                            if (memcmp(a.px, b.px, sizeof a.px) || memcmp(a.z, b.z, sizeof a.z) ||
                                memcmp(a.run.v, b.run.v, sizeof a.run.v) || a.dr.d != b.dr.d) {
                                if (!bad) {
                                    fwt_line l;
                                    fwt_line_start(&l, "info first difference: ");
                                    fwt_line_str(&l, names[2 * f + depth]);
                                    fwt_line_str(&l, " x0 "), fwt_line_dec(&l, (uint32_t)x);
                                    fwt_line_str(&l, " len "), fwt_line_dec(&l, (uint32_t)len);
                                    fwt_line_str(&l, " off "), fwt_line_dec(&l, (uint32_t)off);
                                    fwt_line_emit(&l);
                                }
                                bad++;
                            }
                        }
            fwt_check(bad == 0, names[2 * f + depth], spans, bad);
        }
#endif
    return fwt_check_end();
}
