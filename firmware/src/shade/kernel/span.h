/* SPDX-License-Identifier: MIT */
/* Internal: the span loop every method composes with its colour source.
 *
 * Per span, a method fills a small LOCAL run state (start values, increments) and calls
 * qs_span_emit() with two inline functions over it:
 *   colour(run, c)  the current pixel's biased Q8.8 channels (fb/pack.h) into c
 *   advance(run)    step to the next pixel
 * emit is force-inlined with them as constants and dispatches once per span to one loop per
 * (format, dither, depth test), so gcc inlines everything into short loops and keeps the run
 * in registers (a run inside the method's triangle state would be reloaded per pixel: the
 * pixel stores through uint8_t * may alias it). With a z-buffer, a pixel that fails the depth
 * test only advances (Phong pays its per-pixel work only for visible pixels). */
#ifndef QSHADE_SRC_SHADE_SPAN_H
#define QSHADE_SRC_SHADE_SPAN_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/config.h"
#include "qshade/fb.h"
#include "qshade/light.h"
#include "qshade/raster.h"
#include "qshade/shade.h"
#include "../../fb/pack.h"
#include "job.h"

#define QS_INLINE static inline __attribute__((always_inline))
/* fully unroll a loop over a constant, small count (gcc keeps short arrays in memory otherwise) */
#if defined(__GNUC__) && !defined(__clang__)
#define QS_UNROLL _Pragma("GCC unroll 8")
#else
#define QS_UNROLL
#endif

typedef void (*qs_colour_fn)(void *run, uint32_t c[3]);
typedef void (*qs_advance_fn)(void *run);
typedef void (*qs_start_fn)(void *run);

/* uint32 plane value to int32 without implementation-defined conversion (compiles to nothing) */
QS_INLINE int32_t qs_u2s(uint32_t v)
{
    return v <= (uint32_t)INT32_MAX ? (int32_t)v : -(int32_t)(~v) - 1;
}

/* Depth state of one span: value (Q16.8, modulo 2^32), increment, row of the z-buffer. */
typedef struct {
    uint32_t d, dd;
    uint16_t *zrow;
} qs_depth_run;

/* One pixel of channels c (biased Q8.8) into p in fmt. raw (the G3 kernels): c holds the
 * finished values, bytes for RGB888, the 16-bit pixel in c[0] for RGB565. */
QS_INLINE void qs_store_px(qs_format fmt, bool dither, bool raw, uint8_t *p, uint32_t x, uint32_t y,
                           const uint32_t c[3])
{
    switch (fmt) {
    case QS_FMT_RGB888:
        if (raw) p[0] = (uint8_t)c[0], p[1] = (uint8_t)c[1], p[2] = (uint8_t)c[2];
        else qs_pack_888(p, c[0], c[1], c[2]);
        break;
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: {
        /* without dither the rounded fields cannot exceed 31/63 (pack.h): no clamp */
        uint32_t v = raw ? c[0]
                   : dither ? qs_pack_565(c[0], c[1], c[2], qs_bayer_half(x, y))
                            : qs_pack_565_round(c[0], c[1], c[2]);
        if (fmt == QS_FMT_RGB565_BE) qs_put16_be(p, v);
        else qs_put16_le(p, v);
        break;
    }
    default: *p = qs_pack_gray(c[0], c[1], c[2]); break;
    }
}

/* Whole-word stores of finished RGB565 pixels: one pixel to a 2-byte aligned p, two (x in
 * the low half) to a 4-byte aligned p. One store on little-endian gcc/clang targets
 * (Cortex-M, x86), byte stores otherwise. */
#if defined(__GNUC__) && defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
typedef uint32_t qs_word_alias __attribute__((may_alias));
typedef uint16_t qs_half_alias __attribute__((may_alias));
QS_INLINE void qs_put_pair565(qs_format fmt, uint8_t *p, uint32_t w)
{
    if (fmt == QS_FMT_RGB565_BE) w = ((w >> 8) & 0x00FF00FFu) | ((w & 0x00FF00FFu) << 8);
    *(qs_word_alias *)(void *)p = w;
}
QS_INLINE void qs_put_px565(qs_format fmt, uint8_t *p, uint32_t v)
{
    if (fmt == QS_FMT_RGB565_BE) v = (v >> 8) | (v << 8);
    *(qs_half_alias *)(void *)p = (uint16_t)v;
}
#else
QS_INLINE void qs_put_pair565(qs_format fmt, uint8_t *p, uint32_t w)
{
    if (fmt == QS_FMT_RGB565_BE) qs_put16_be(p, w & 0xFFFFu), qs_put16_be(p + 2, w >> 16);
    else qs_put16_le(p, w & 0xFFFFu), qs_put16_le(p + 2, w >> 16);
}
QS_INLINE void qs_put_px565(qs_format fmt, uint8_t *p, uint32_t v)
{
    if (fmt == QS_FMT_RGB565_BE) qs_put16_be(p, v);
    else qs_put16_le(p, v);
}
#endif

/* Counts one write of each pixel of [x0, x1) in the row of write counters wc (saturating). */
QS_INLINE void qs_count_span(uint8_t *wc, int32_t x0, int32_t x1)
{
    for (int32_t x = x0; x < x1; x++)
        if (wc[x] < 255u) wc[x]++;
}

/* Depth test of pixel x: advances the depth, stores and counts the pixel when it passes. */
QS_INLINE bool qs_depth_pass(qs_depth_run *depth, int32_t x, uint8_t *wc)
{
    uint32_t z = depth->d >> 8; /* depth plane stays in [0, 2^24): 16-bit result */
    depth->d += depth->dd;
    if (z <= depth->zrow[x]) return false;
    depth->zrow[x] = (uint16_t)z;
#if QS_CFG_SHADE_WRITE_COUNT
    if (wc && wc[x] < 255u) wc[x]++;
#endif
    (void)wc;
    return true;
}

/* Pixels [x, x1) of row y starting at p. fmt, dither, raw, group, align and depth != NULL
 * are constants at each call site, so every combination is its own short loop. wc: write
 * counters or NULL. group 1: colour() gives one pixel, advance() steps one; a pixel failing
 * the depth test skips colour(). group 2 (G3): colour() gives the pixels x and x + 1 (c[0..2]
 * and c[3..5]; raw RGB565: both in the word c[0], x in the low half), advance() steps two;
 * an odd last pixel uses the first half. align (raw RGB565 only): p is 2- or 4-byte aligned,
 * so a pixel takes one 16-bit store and (4, no depth test) a pair one 32-bit store; 0: bytes. */
QS_INLINE void qs_span_loop(uint8_t *p, int32_t x, int32_t x1, uint32_t y, void *run,
                            qs_colour_fn colour, qs_advance_fn advance, qs_depth_run *depth,
                            uint8_t *wc, qs_format fmt, bool dither, bool raw, int group,
                            int align)
{
    const uint32_t bpp = fmt == QS_FMT_RGB888 ? 3u : fmt == QS_FMT_GRAY8 ? 1u : 2u;
    if (group == 1) {
        for (; x < x1; x++, p += bpp) {
            if (depth && !qs_depth_pass(depth, x, wc)) {
                advance(run);
                continue;
            }
            uint32_t c[3];
            colour(run, c);
            advance(run);
            if (raw && bpp == 2u && align) qs_put_px565(fmt, p, c[0]);
            else qs_store_px(fmt, dither, raw, p, (uint32_t)x, y, c);
        }
        return;
    }
    const bool word = raw && bpp == 2u;
    for (; x < x1; x += 2, p += 2 * bpp) {
        uint32_t c[6];
        colour(run, c);
        advance(run);
        if (word && align == 4 && !depth && x + 1 < x1) {
            qs_put_pair565(fmt, p, c[0]);
            continue;
        }
        if (word && align) {
            if (!depth || qs_depth_pass(depth, x, wc)) qs_put_px565(fmt, p, c[0] & 0xFFFFu);
            if (x + 1 < x1 && (!depth || qs_depth_pass(depth, x + 1, wc))) qs_put_px565(fmt, p + 2, c[0] >> 16);
            continue;
        }
        if (word) c[3] = c[0] >> 16, c[0] &= 0xFFFFu;
        if (!depth || qs_depth_pass(depth, x, wc)) qs_store_px(fmt, dither, raw, p, (uint32_t)x, y, c);
        if (x + 1 < x1 && (!depth || qs_depth_pass(depth, x + 1, wc)))
            qs_store_px(fmt, dither, raw, p + bpp, (uint32_t)x + 1u, y, c + 3);
    }
}

/* Which formats a call site instantiates loops for: all compiled in, or only the one the
 * caller has checked (raw kernels are format-specific; unused loops would only take flash). */
typedef enum { QS_ONLY_ANY = 0, QS_ONLY_888 = 1, QS_ONLY_565 = 2 } qs_fmt_only;

/* The span loop of fb's format (raw: RGB888 and the two RGB565 orders, no dither: the caller
 * checks qs_span_raw_class and passes it as `only`). */
QS_INLINE void qs_span_fmt(const qs_tri_job *job, const qs_span *s, void *run, qs_colour_fn colour,
                           qs_advance_fn advance, qs_depth_run *depth, uint8_t *wc, bool raw,
                           int group, qs_fmt_only only)
{
    const qs_fb *fb = job->fb;
    uint8_t *p = fb->pixels + (size_t)(s->y - fb->band_y0) * fb->pitch_bytes;
    const uint32_t y = (uint32_t)s->y;
    const int32_t x = s->x0, x1 = s->x1;
    const bool any = only == QS_ONLY_ANY, f888 = any || only == QS_ONLY_888, f565 = any || only == QS_ONLY_565;
    (void)f888, (void)f565; /* a format compiled out leaves one unused */
#define QS_LOOP(F, D, BPP, A) \
    qs_span_loop(p + (size_t)x * (BPP), x, x1, y, run, colour, advance, depth, wc, F, D, raw, group, A)
    switch (fb->format) {
#if QS_CFG_FB_RGB888
    case QS_FMT_RGB888:
        if (f888) QS_LOOP(QS_FMT_RGB888, false, 3u, 0);
        break;
#endif
#if QS_CFG_FB_RGB565
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: {
        if (!f565) break;
        const bool be = fb->format == QS_FMT_RGB565_BE;
        if (raw) { /* whole-word stores: a loop per alignment of the span's first pixel */
            uintptr_t a = ((uintptr_t)p + (size_t)x * 2u) & 3u;
            int align = a == 0 && group == 2 ? 4 : (a & 1u) == 0 ? 2 : 0;
            if (be && align == 4) QS_LOOP(QS_FMT_RGB565_BE, false, 2u, 4);
            else if (be && align == 2) QS_LOOP(QS_FMT_RGB565_BE, false, 2u, 2);
            else if (be) QS_LOOP(QS_FMT_RGB565_BE, false, 2u, 0);
            else if (align == 4) QS_LOOP(QS_FMT_RGB565_LE, false, 2u, 4);
            else if (align == 2) QS_LOOP(QS_FMT_RGB565_LE, false, 2u, 2);
            else QS_LOOP(QS_FMT_RGB565_LE, false, 2u, 0);
        } else if (QS_CFG_FB_DITHER && fb->dither) {
            if (be) QS_LOOP(QS_FMT_RGB565_BE, true, 2u, 0);
            else QS_LOOP(QS_FMT_RGB565_LE, true, 2u, 0);
        } else {
            if (be) QS_LOOP(QS_FMT_RGB565_BE, false, 2u, 0);
            else QS_LOOP(QS_FMT_RGB565_LE, false, 2u, 0);
        }
        break;
    }
#endif
#if QS_CFG_FB_GRAY8
    case QS_FMT_GRAY8:
        if (any && !raw) QS_LOOP(QS_FMT_GRAY8, false, 1u, 0);
        break;
#endif
    default: break;
    }
#undef QS_LOOP
}

/* Depth row and write counters of the span, then the loop. */
QS_INLINE void qs_span_run(const qs_tri_job *job, const qs_span *s, void *run, qs_colour_fn colour,
                           qs_advance_fn advance, bool raw, int group, qs_fmt_only only)
{
    const qs_fb *fb = job->fb;
    uint8_t *wc = 0;
#if QS_CFG_SHADE_WRITE_COUNT
    if (fb->write_count) wc = fb->write_count + (size_t)(s->y - fb->band_y0) * fb->width_px;
#endif
#if QS_CFG_SHADE_ZBUF
    if (job->zbuf) {
        qs_depth_run dr = {qs_plane_at(&job->depth, s->x0, s->y), job->depth.dx,
                           job->zbuf + (size_t)(s->y - fb->band_y0) * fb->width_px};
        qs_span_fmt(job, s, run, colour, advance, &dr, wc, raw, group, only);
        return;
    }
#endif
    qs_span_fmt(job, s, run, colour, advance, 0, 0, raw, group, only);
#if QS_CFG_SHADE_WRITE_COUNT
    if (wc) qs_count_span(wc, s->x0, s->x1); /* without depth test every pixel is written */
#endif
}

/* The one entry methods call per span (one pixel per colour/advance, biased Q8.8 channels). */
QS_INLINE void qs_span_emit(const qs_tri_job *job, const qs_span *s, void *run, qs_colour_fn colour,
                            qs_advance_fn advance)
{
    qs_span_run(job, s, run, colour, advance, false, 1, QS_ONLY_ANY);
}

/* Finished values (see qs_store_px raw) for group 1 or 2 pixels per colour/advance, into an
 * fb of the class `only` (QS_ONLY_888 or QS_ONLY_565, from qs_span_raw_class). */
QS_INLINE void qs_span_emit_raw(const qs_tri_job *job, const qs_span *s, void *run,
                                qs_colour_fn colour, qs_advance_fn advance, int group,
                                qs_fmt_only only)
{
    qs_span_run(job, s, run, colour, advance, true, group, only);
}

/* Hand s to piece() in pieces of at most n px, left to right (kernels whose error grows with
 * the distance from a span's start restart there). */
QS_INLINE void qs_span_pieces(const qs_span *s, int32_t n, qs_span_fn piece, void *user)
{
    qs_span sub;
    sub.y = s->y;
    for (int32_t x = s->x0; x < s->x1; x += n) {
        sub.x0 = x;
        sub.x1 = s->x1 - x > n ? x + n : s->x1;
        piece(user, &sub);
    }
}

/* qs_span_pieces for a per-class body (QS_SPAN_CLASSES): piece(user, sub, only), inline. */
typedef void (*qs_piece_fn)(void *user, const qs_span *s, qs_fmt_only only);
QS_INLINE void qs_span_pieces_cls(const qs_span *s, int32_t n, qs_piece_fn piece, void *user, qs_fmt_only only)
{
    if (s->x1 - s->x0 <= n) { /* most spans: one piece, no copy */
        piece(user, s, only);
        return;
    }
    qs_span sub;
    sub.y = s->y;
    for (int32_t x = s->x0; x < s->x1; x += n) {
        sub.x0 = x;
        sub.x1 = s->x1 - x > n ? x + n : s->x1;
        piece(user, &sub, only);
    }
}

/* The raw class of fb: RGB888, RGB565 without dither, or QS_ONLY_ANY (none: GRAY8, dither). */
QS_INLINE qs_fmt_only qs_span_raw_class(const qs_fb *fb)
{
    if (QS_CFG_FB_RGB888 && fb->format == QS_FMT_RGB888) return QS_ONLY_888;
    if (QS_CFG_FB_RGB565 && (fb->format == QS_FMT_RGB565_LE || fb->format == QS_FMT_RGB565_BE) &&
        !(QS_CFG_FB_DITHER && fb->dither))
        return QS_ONLY_565;
    return QS_ONLY_ANY;
}

/* ---- per-class span callbacks for qs_raster_walk, from one inline body ---------------------
 * A kernel that walks with qs_raster_walk writes one inline body BODY(user, s, only) and
 * gets from QS_SPAN_CLASSES(NAME, BODY) a callback per raw class, `only` a constant in each:
 * NAME_888 (RGB888 bytes), NAME_565 (RGB565 without dither) and NAME_any (every format
 * through the packer), each compiled only with its formats, and NAME_for(cls) returning the
 * one for a class of qs_span_raw_class. */
#if QS_CFG_FB_RGB888
#define QS_SPAN_CLASS_888(NAME, BODY) \
    static void NAME##_888(void *user, const qs_span *s) { BODY(user, s, QS_ONLY_888); }
#define QS_SPAN_PICK_888(NAME) cls == QS_ONLY_888 ? NAME##_888 :
#else
#define QS_SPAN_CLASS_888(NAME, BODY)
#define QS_SPAN_PICK_888(NAME)
#endif
#if QS_CFG_FB_RGB565
#define QS_SPAN_CLASS_565(NAME, BODY) \
    static void NAME##_565(void *user, const qs_span *s) { BODY(user, s, QS_ONLY_565); }
#define QS_SPAN_PICK_565(NAME) cls == QS_ONLY_565 ? NAME##_565 :
#else
#define QS_SPAN_CLASS_565(NAME, BODY)
#define QS_SPAN_PICK_565(NAME)
#endif
#define QS_SPAN_CLASSES(NAME, BODY)                                                             \
    QS_SPAN_CLASS_888(NAME, BODY)                                                               \
    QS_SPAN_CLASS_565(NAME, BODY)                                                               \
    static void NAME##_any(void *user, const qs_span *s) { BODY(user, s, QS_ONLY_ANY); }        \
    static inline qs_span_fn NAME##_for(qs_fmt_only cls)                                        \
    {                                                                                           \
        return QS_SPAN_PICK_888(NAME) QS_SPAN_PICK_565(NAME) NAME##_any;                        \
    }

/* ---- per-format span functions, each in a frame of its own ---------------------------------
 * For a kernel whose loops, inlined together, spill (each loop holds a call):
 * QS_SPAN_FORMATS(NAME, BODY, ARG) makes one noinline function per format (RGB565: byte order
 * and dither) calling BODY(job, s, arg), arg a const ARG *, under the promise of that format (gcc keeps only its
 * loops in qs_span_run), and NAME(job, s, arg) calling the one of job's fb (nothing for a
 * format compiled out). */
#define QS_SPAN_ASSUME(c) ((c) ? (void)0 : __builtin_unreachable())
#define QS_SPAN_FORMAT_FN(NAME, COND, BODY, ARG)                                                \
    static __attribute__((noinline)) void NAME(const qs_tri_job *job, const qs_span *s, const ARG *arg) \
    {                                                                                           \
        const qs_fb *fb = job->fb;                                                              \
        (void)fb;                                                                               \
        QS_SPAN_ASSUME(COND);                                                                   \
        BODY(job, s, arg);                                                                      \
    }
#if QS_CFG_FB_RGB888
#define QS_SPAN_FORMATS_888(NAME, BODY, ARG) QS_SPAN_FORMAT_FN(NAME##_888, fb->format == QS_FMT_RGB888, BODY, ARG)
#define QS_SPAN_CASE_888(NAME) case QS_FMT_RGB888: NAME##_888(job, s, arg); break;
#else
#define QS_SPAN_FORMATS_888(NAME, BODY, ARG)
#define QS_SPAN_CASE_888(NAME)
#endif
#if QS_CFG_FB_RGB565
#define QS_SPAN_FORMATS_565(NAME, BODY, ARG)                                                                  \
    QS_SPAN_FORMAT_FN(NAME##_565le, fb->format == QS_FMT_RGB565_LE && !(QS_CFG_FB_DITHER && fb->dither), BODY, ARG) \
    QS_SPAN_FORMAT_FN(NAME##_565be, fb->format == QS_FMT_RGB565_BE && !(QS_CFG_FB_DITHER && fb->dither), BODY, ARG)
#if QS_CFG_FB_DITHER
#define QS_SPAN_FORMATS_565D(NAME, BODY, ARG)                                                   \
    QS_SPAN_FORMAT_FN(NAME##_565le_d, fb->format == QS_FMT_RGB565_LE && fb->dither, BODY, ARG) \
    QS_SPAN_FORMAT_FN(NAME##_565be_d, fb->format == QS_FMT_RGB565_BE && fb->dither, BODY, ARG)
#define QS_SPAN_CASE_565(NAME)                                                                        \
    case QS_FMT_RGB565_LE: job->fb->dither ? NAME##_565le_d(job, s, arg) : NAME##_565le(job, s, arg); break; \
    case QS_FMT_RGB565_BE: job->fb->dither ? NAME##_565be_d(job, s, arg) : NAME##_565be(job, s, arg); break;
#else
#define QS_SPAN_FORMATS_565D(NAME, BODY, ARG)
#define QS_SPAN_CASE_565(NAME)                                  \
    case QS_FMT_RGB565_LE: NAME##_565le(job, s, arg); break; \
    case QS_FMT_RGB565_BE: NAME##_565be(job, s, arg); break;
#endif
#else
#define QS_SPAN_FORMATS_565(NAME, BODY, ARG)
#define QS_SPAN_FORMATS_565D(NAME, BODY, ARG)
#define QS_SPAN_CASE_565(NAME)
#endif
#if QS_CFG_FB_GRAY8
#define QS_SPAN_FORMATS_GRAY(NAME, BODY, ARG) QS_SPAN_FORMAT_FN(NAME##_gray, fb->format == QS_FMT_GRAY8, BODY, ARG)
#define QS_SPAN_CASE_GRAY(NAME) case QS_FMT_GRAY8: NAME##_gray(job, s, arg); break;
#else
#define QS_SPAN_FORMATS_GRAY(NAME, BODY, ARG)
#define QS_SPAN_CASE_GRAY(NAME)
#endif
#define QS_SPAN_FORMATS(NAME, BODY, ARG)                                      \
    QS_SPAN_FORMATS_888(NAME, BODY, ARG)                                      \
    QS_SPAN_FORMATS_565(NAME, BODY, ARG)                                      \
    QS_SPAN_FORMATS_565D(NAME, BODY, ARG)                                     \
    QS_SPAN_FORMATS_GRAY(NAME, BODY, ARG)                                     \
    static void NAME(const qs_tri_job *job, const qs_span *s, const ARG *arg) \
    {                                                                         \
        switch (job->fb->format) {                                            \
            QS_SPAN_CASE_888(NAME)                                            \
            QS_SPAN_CASE_565(NAME)                                            \
            QS_SPAN_CASE_GRAY(NAME)                                           \
        default: (void)arg; break;                                            \
        }                                                                     \
    }

/* ---- the fused walker: edges, carried plane values and the span loop, inline -------------
 * A plane-based kernel keeps its per-pixel state in a qs_prun: the values of up to
 * QS_PRUN_MAX planes at the current pixel, their per-pixel steps and the kernel's constants k;
 * its colour() reads the run, its advance() adds d to v. qs_tri_walk carries every plane's
 * value down the left edge by adds - exact, planes being modulo 2^32: value(px + s, j + 1) =
 * value(px, j) + dy + s dx - so a span starts without a multiply (unless clipped on the left).
 * The loop is chosen once per triangle (no call or dispatch per span): the formats of
 * QS_WALK_FAST get their own loop per depth test; the dither and the write counter share one
 * that chooses per pixel. Pixels equal qs_raster_walk + qs_span_emit's.
 * A kernel whose per-pixel values are not the planes themselves (phong-fd: dot products and
 * |N|^2 by forward differences) derives them in start(), called at each span's first pixel
 * with v at that pixel; w and s are its own: w is set by start() for each span, s persists
 * from span to span of one part of the triangle (zero before the first), so a span may start
 * from the previous one's state. */
#define QS_PRUN_MAX 6
#define QS_PRUN_WIDE 7

typedef struct {
    uint32_t v[QS_PRUN_MAX];  /* plane values at the current pixel (the kernel's units) */
    uint32_t d[QS_PRUN_MAX];  /* their per-pixel steps */
    const void *k;            /* the kernel's constants */
    uint64_t w[QS_PRUN_WIDE]; /* start()'s kernels: their own values (modulo 2^64), per span */
    uint32_t s[2];            /* and scalars, kept from span to span */
} qs_prun;

/* A SIMD head (kernel/span_simd.h): draws the pixels of [x, x1) from x on that it takes (its
 * whole blocks, or the whole span with a tail-predicated last block), p at x, fmt a constant, depth NULL without a depth test; advances run's v and
 * depth's d past them and returns the first pixel it left to the portable loop (x: none). The
 * fused walker's own loops (a format, no dither, no write counter) call it at each span's start
 * when a kernel gives one (NULL: the portable loop draws the whole span). */
typedef int32_t (*qs_span_simd_fn)(uint8_t *p, int32_t x, int32_t x1, qs_prun *run, qs_depth_run *depth,
                                   qs_format fmt);

/* start() of the kernels that use only v and d. */
QS_INLINE void qs_prun_start_none(void *run)
{
    (void)run;
}

QS_INLINE void qs_edge_get(qs_edge_dda *d, const qs_edge_dda *s)
{
    d->px = s->px, d->err = s->err, d->step_px = s->step_px, d->step_err = s->step_err, d->den = s->den;
}

/* Rows [ja, jb) between edges l and r (local copies: the pixel stores may alias memory, not
 * registers). n planes pl (+ the depth plane when depth), constants of one instantiation. */
QS_INLINE void qs_walk_rows(const qs_tri_job *job, const qs_plane *pl, int n, const void *k,
                            qs_start_fn start, qs_colour_fn colour, qs_advance_fn advance,
                            qs_span_simd_fn simd, qs_edge_dda *l,
                            qs_edge_dda *r,
                            int32_t ja, int32_t jb, bool depth, bool wcount, qs_format fmt, bool dither,
                            bool raw)
{
    const qs_fb *fb = job->fb;
    const int32_t cx0 = job->t->clip.x0, cx1 = job->t->clip.x1;
    const uint32_t bpp = fmt == QS_FMT_RGB888 ? 3u : fmt == QS_FMT_GRAY8 ? 1u : 2u;
    uint32_t lv[QS_PRUN_MAX], lo[QS_PRUN_MAX], hi[QS_PRUN_MAX], dx[QS_PRUN_MAX];
    QS_UNROLL
    for (int i = 0; i < n; i++) {
        lv[i] = qs_plane_at(&pl[i], l->px, ja); /* the value at the left edge's pixel */
        dx[i] = pl[i].dx;
        lo[i] = pl[i].dy + pl[i].dx * (uint32_t)l->step_px; /* per row; hi when the edge wraps */
        hi[i] = lo[i] + pl[i].dx;
    }
    /* the depth plane likewise (unused without a depth test) */
    uint32_t zv = 0, zdx = 0, zlo = 0, zhi = 0;
    if (depth) {
        zv = qs_plane_at(&job->depth, l->px, ja), zdx = job->depth.dx;
        zlo = job->depth.dy + zdx * (uint32_t)l->step_px, zhi = zlo + zdx;
    }
    qs_edge_dda L, R;
    qs_edge_get(&L, l), qs_edge_get(&R, r);
    const size_t row0 = (size_t)(ja - fb->band_y0);
    uint8_t *row = fb->pixels + row0 * fb->pitch_bytes;
    uint16_t *zrow = depth ? job->zbuf + row0 * fb->width_px : 0;
    uint8_t *wrow = 0;
#if QS_CFG_SHADE_WRITE_COUNT
    if (wcount) wrow = fb->write_count + row0 * fb->width_px;
#endif
    (void)wcount;
    uint32_t keep_s[2] = {0, 0}; /* run.s from span to span (dead for kernels without start()) */
    for (int32_t j = ja; j < jb; j++) {
        int32_t x0 = L.px < cx0 ? cx0 : L.px, x1 = R.px > cx1 ? cx1 : R.px;
        if (x0 < x1) {
            /* a run per span: one that outlives the row loop costs the plane kernels registers */
            qs_prun run;
            run.k = k;
            run.s[0] = keep_s[0], run.s[1] = keep_s[1];
            const uint32_t off = (uint32_t)(x0 - L.px); /* > 0 only where clipped on the left */
            QS_UNROLL
            for (int i = 0; i < n; i++) run.v[i] = lv[i], run.d[i] = dx[i];
            qs_depth_run dr = {zv, zdx, zrow};
            if (off) {
                QS_UNROLL
                for (int i = 0; i < n; i++) run.v[i] += dx[i] * off;
                dr.d += zdx * off;
            }
            start(&run);
            /* the SIMD head's blocks first (only in the loops of one format), the loop the rest */
            const int32_t xs = simd && !dither && !wcount
                                   ? simd(row + (size_t)x0 * bpp, x0, x1, &run, depth ? &dr : 0, fmt) : x0;
            qs_span_loop(row + (size_t)xs * bpp, xs, x1, (uint32_t)j, &run, colour, advance,
                         depth ? &dr : 0, wrow, fmt, dither, raw, 1, 0); /* any alignment */
            keep_s[0] = run.s[0], keep_s[1] = run.s[1];
#if QS_CFG_SHADE_WRITE_COUNT
            if (wcount && !depth) qs_count_span(wrow, x0, x1); /* every pixel is written */
#endif
        }
        const bool wrap = qs_edge_step(&L);
        (void)qs_edge_step(&R);
        const uint32_t *st = wrap ? hi : lo;
        QS_UNROLL
        for (int i = 0; i < n; i++) lv[i] += st[i];
        if (depth) zv += wrap ? zhi : zlo;
        row += fb->pitch_bytes;
        if (depth) zrow += fb->width_px;
#if QS_CFG_SHADE_WRITE_COUNT
        if (wcount) wrow += fb->width_px;
#endif
    }
    qs_edge_get(l, &L), qs_edge_get(r, &R); /* the long edge goes on below the middle row */
}

/* Both parts of the triangle through one instantiation. */
QS_INLINE void qs_walk_parts(const qs_tri_job *job, const qs_plane *pl, int n, const void *k,
                             qs_start_fn start, qs_colour_fn colour, qs_advance_fn advance,
                             qs_span_simd_fn simd, qs_raster_edges *e,
                             bool depth,
                             bool wcount, qs_format fmt, bool dither, bool raw)
{
    for (int part = 0; part < 2; part++) {
        const int32_t ja = part ? e->jm : e->j0, jb = part ? e->j1 : e->jm;
        if (ja >= jb) continue;
        qs_edge_dda *s = part ? &e->bot : &e->top;
        qs_walk_rows(job, pl, n, k, start, colour, advance, simd, e->long_left ? &e->lng : s, e->long_left ? s : &e->lng,
                     ja, jb, depth, wcount, fmt, dither, raw);
    }
}

/* The loop of one format (constant) for job's depth test. */
QS_INLINE void qs_walk_fmt(const qs_tri_job *job, const qs_plane *pl, int n, const void *k,
                           qs_start_fn start, qs_colour_fn colour, qs_advance_fn advance,
                           qs_span_simd_fn simd, qs_raster_edges *e, qs_format fmt, bool raw)
{
    if (QS_CFG_SHADE_ZBUF && job->zbuf)
        qs_walk_parts(job, pl, n, k, start, colour, advance, simd, e, true, false, fmt, false, raw);
    else qs_walk_parts(job, pl, n, k, start, colour, advance, simd, e, false, false, fmt, false, raw);
}

/* Format classes of a qs_tri_walk call site: which formats it draws (mask) and which of them
 * get loops of their own (fast); the others, the dither and the write counter share one
 * loop that chooses format, depth test and counter per pixel. A kernel whose pixel is cheap
 * takes QS_WALK_FAST; one dominated by its own per-pixel work (phong's lighting) takes 0. */
#define QS_WALK_888 1u        /* RGB888 */
#define QS_WALK_565 2u        /* RGB565, both byte orders, no dither */
#define QS_WALK_565_DITHER 4u /* RGB565 with the ordered dither */
#define QS_WALK_GRAY 8u       /* GRAY8 */
#define QS_WALK_ALL 15u
/* own loops per format and depth test for RGB888, RGB565 and GRAY8 (QS_CFG_SHADE_FUSED_LOOPS) */
#define QS_WALK_FAST (QS_CFG_SHADE_FUSED_LOOPS ? QS_WALK_888 | QS_WALK_565 | QS_WALK_GRAY : 0u)

/* The qs_walk_* class of fb (which of the masks above its format and dither fall in). */
QS_INLINE unsigned qs_walk_class(const qs_fb *fb)
{
    switch (fb->format) {
    case QS_FMT_RGB888: return QS_WALK_888;
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: return QS_CFG_FB_DITHER && fb->dither ? QS_WALK_565_DITHER : QS_WALK_565;
    case QS_FMT_GRAY8: return QS_WALK_GRAY;
    default: return 0;
    }
}

/* Draw job's triangle with a plane-based kernel: n (<= QS_PRUN_MAX) planes pl over the
 * triangle, constants k, start(), colour() and advance() over a qs_prun, for the formats of mask, the
 * classes of fast with loops of their own (both constants; an fb of another class draws
 * nothing). colour() gives biased Q8.8 channels (qs_span_emit's), or, raw, the finished
 * values of qs_store_px (bytes for RGB888, the pixel in c[0] for RGB565: raw needs a mask
 * without the dither and GRAY8). simd: the kernel's SIMD head (qs_span_simd_fn) for its own
 * loops of one format, or NULL; a constant in its caller's body (span_simd.h's wrappers: a head
 * passed on as a parameter is folded only after inlining, and gcc lays out the loops differently). */
QS_INLINE void qs_tri_walk_body(const qs_tri_job *job, const qs_plane *pl, int n, const void *k,
                             qs_start_fn start, qs_colour_fn colour, qs_advance_fn advance,
                             qs_span_simd_fn simd, unsigned mask, unsigned fast, bool raw)
{
    const qs_fb *fb = job->fb;
    if (mask != QS_WALK_ALL && !(qs_walk_class(fb) & mask)) return;
    qs_raster_edges e;
    qs_raster_edges_start(job->t, &e);
    const bool wc = QS_CFG_SHADE_WRITE_COUNT && fb->write_count;
    if (fast && !wc && (qs_walk_class(fb) & fast & mask)) {
        switch (fb->format) {
#if QS_CFG_FB_RGB888
        case QS_FMT_RGB888: qs_walk_fmt(job, pl, n, k, start, colour, advance, simd, &e, QS_FMT_RGB888, raw); return;
#endif
#if QS_CFG_FB_RGB565
        case QS_FMT_RGB565_LE: qs_walk_fmt(job, pl, n, k, start, colour, advance, simd, &e, QS_FMT_RGB565_LE, raw); return;
        case QS_FMT_RGB565_BE: qs_walk_fmt(job, pl, n, k, start, colour, advance, simd, &e, QS_FMT_RGB565_BE, raw); return;
#endif
#if QS_CFG_FB_GRAY8
        case QS_FMT_GRAY8: qs_walk_fmt(job, pl, n, k, start, colour, advance, simd, &e, QS_FMT_GRAY8, false); return;
#endif
        default: return;
        }
    }
    /* the shared loop: format, dither, depth test and write counter per pixel */
    qs_walk_parts(job, pl, n, k, start, colour, advance, 0, &e, QS_CFG_SHADE_ZBUF && job->zbuf, wc, fb->format,
                  QS_CFG_FB_DITHER && fb->dither, raw);
}

/* qs_tri_walk_body without a SIMD head: the portable loops alone. */
QS_INLINE void qs_tri_walk_k(const qs_tri_job *job, const qs_plane *pl, int n, const void *k,
                             qs_start_fn start, qs_colour_fn colour, qs_advance_fn advance, unsigned mask,
                             unsigned fast, bool raw)
{
    qs_tri_walk_body(job, pl, n, k, start, colour, advance, 0, mask, fast, raw);
}

/* qs_tri_walk_k for the kernels of v and d alone (no start()). */
QS_INLINE void qs_tri_walk_raw(const qs_tri_job *job, const qs_plane *pl, int n, const void *k,
                               qs_colour_fn colour, qs_advance_fn advance, unsigned mask, unsigned fast,
                               bool raw)
{
    qs_tri_walk_k(job, pl, n, k, qs_prun_start_none, colour, advance, mask, fast, raw);
}

/* qs_tri_walk_raw for every format, biased Q8.8 channels, own loops for QS_WALK_FAST. */
QS_INLINE void qs_tri_walk(const qs_tri_job *job, const qs_plane *pl, int n, const void *k,
                           qs_colour_fn colour, qs_advance_fn advance)
{
    qs_tri_walk_raw(job, pl, n, k, colour, advance, QS_WALK_ALL, QS_WALK_FAST, false);
}

/* Vertex value to the biased plane units: Q16.16 colour + bias so that V >> 8 is the biased,
 * rounded Q8.8 channel (QS_PACK_BIAS_Q8 << 8 for the bias, 2^7 for rn to Q8.8). */
#define QS_PLANE_BIAS_Q16 ((QS_PACK_BIAS_Q8 << 8) + 128u)

#endif
