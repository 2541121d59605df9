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
#include "../fb/pack.h"

#define QS_INLINE static inline __attribute__((always_inline))

typedef void (*qs_colour_fn)(void *run, uint32_t c[3]);
typedef void (*qs_advance_fn)(void *run);

/* uint32 plane value to int32 without implementation-defined conversion (compiles to nothing) */
QS_INLINE int32_t qs_u2s(uint32_t v)
{
    return v <= (uint32_t)INT32_MAX ? (int32_t)v : -(int32_t)(~v) - 1;
}

/* What every method's span function needs besides its own state. */
typedef struct {
    const qs_fb *fb;
    const qs_raster_tri *t;
    uint16_t *zbuf;   /* band z-buffer or NULL */
    qs_plane depth;   /* depth in Q16.8 when zbuf */
} qs_tri_job;

/* Depth state of one span: value (Q16.8, modulo 2^32), increment, row of the z-buffer. */
typedef struct {
    uint32_t d, dd;
    uint16_t *zrow;
} qs_depth_run;

QS_INLINE void qs_store_px(qs_format fmt, bool dither, uint8_t *p, uint32_t x, uint32_t y,
                           const uint32_t c[3])
{
    switch (fmt) {
    case QS_FMT_RGB888: qs_pack_888(p, c[0], c[1], c[2]); break;
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: {
        /* without dither the rounded fields cannot exceed 31/63 (pack.h): no clamp */
        uint32_t v = dither ? qs_pack_565(c[0], c[1], c[2], qs_bayer_half(x, y))
                            : qs_pack_565_round(c[0], c[1], c[2]);
        if (fmt == QS_FMT_RGB565_BE) qs_put16_be(p, v);
        else qs_put16_le(p, v);
        break;
    }
    default: *p = qs_pack_gray(c[0], c[1], c[2]); break;
    }
}

/* Pixels [x, x1) of row y starting at p. fmt, dither and depth != NULL are constants at each
 * call site, so every combination is its own short loop. wc: write counters or NULL. */
QS_INLINE void qs_span_loop(uint8_t *p, int32_t x, int32_t x1, uint32_t y, void *run,
                            qs_colour_fn colour, qs_advance_fn advance, qs_depth_run *depth,
                            uint8_t *wc, qs_format fmt, bool dither)
{
    const uint32_t bpp = fmt == QS_FMT_RGB888 ? 3u : fmt == QS_FMT_GRAY8 ? 1u : 2u;
    for (; x < x1; x++, p += bpp) {
        if (depth) {
            uint32_t z = depth->d >> 8; /* depth plane stays in [0, 2^24): 16-bit result */
            depth->d += depth->dd;
            if (z <= depth->zrow[x]) {
                advance(run);
                continue;
            }
            depth->zrow[x] = (uint16_t)z;
#if QS_CFG_WRITE_COUNT
            if (wc && wc[x] < 255u) wc[x]++;
#endif
        }
        uint32_t c[3];
        colour(run, c);
        advance(run);
        qs_store_px(fmt, dither, p, (uint32_t)x, y, c);
    }
    (void)wc;
}

QS_INLINE void qs_span_fmt(const qs_tri_job *job, const qs_span *s, void *run, qs_colour_fn colour,
                           qs_advance_fn advance, qs_depth_run *depth, uint8_t *wc)
{
    const qs_fb *fb = job->fb;
    uint8_t *p = fb->pixels + (size_t)(s->y - fb->band_y0) * fb->pitch_bytes;
    const uint32_t y = (uint32_t)s->y;
    const int32_t x = s->x0, x1 = s->x1;
    switch (fb->format) {
#if QS_CFG_FMT_RGB888
    case QS_FMT_RGB888:
        qs_span_loop(p + (size_t)x * 3u, x, x1, y, run, colour, advance, depth, wc, QS_FMT_RGB888, false);
        break;
#endif
#if QS_CFG_FMT_RGB565
    case QS_FMT_RGB565_LE:
        if (QS_CFG_DITHER && fb->dither)
            qs_span_loop(p + (size_t)x * 2u, x, x1, y, run, colour, advance, depth, wc, QS_FMT_RGB565_LE, true);
        else
            qs_span_loop(p + (size_t)x * 2u, x, x1, y, run, colour, advance, depth, wc, QS_FMT_RGB565_LE, false);
        break;
    case QS_FMT_RGB565_BE:
        if (QS_CFG_DITHER && fb->dither)
            qs_span_loop(p + (size_t)x * 2u, x, x1, y, run, colour, advance, depth, wc, QS_FMT_RGB565_BE, true);
        else
            qs_span_loop(p + (size_t)x * 2u, x, x1, y, run, colour, advance, depth, wc, QS_FMT_RGB565_BE, false);
        break;
#endif
#if QS_CFG_FMT_GRAY8
    case QS_FMT_GRAY8:
        qs_span_loop(p + (size_t)x, x, x1, y, run, colour, advance, depth, wc, QS_FMT_GRAY8, false);
        break;
#endif
    default: break;
    }
}

/* The one entry methods call per span. */
QS_INLINE void qs_span_emit(const qs_tri_job *job, const qs_span *s, void *run, qs_colour_fn colour,
                            qs_advance_fn advance)
{
    const qs_fb *fb = job->fb;
    uint8_t *wc = 0;
#if QS_CFG_WRITE_COUNT
    if (fb->write_count) wc = fb->write_count + (size_t)(s->y - fb->band_y0) * fb->width_px;
#endif
#if QS_CFG_ZBUF
    if (job->zbuf) {
        qs_depth_run dr = {qs_plane_at(&job->depth, s->x0, s->y), job->depth.dx,
                           job->zbuf + (size_t)(s->y - fb->band_y0) * fb->width_px};
        qs_span_fmt(job, s, run, colour, advance, &dr, wc);
        return;
    }
#endif
    qs_span_fmt(job, s, run, colour, advance, 0, 0);
#if QS_CFG_WRITE_COUNT
    if (wc) /* without depth test every pixel of the span is written */
        for (int32_t x = s->x0; x < s->x1; x++)
            if (wc[x] < 255u) wc[x]++;
#endif
}

/* Vertex value to the biased plane units: Q16.16 colour + bias so that V >> 8 is the biased,
 * rounded Q8.8 channel (QS_PACK_BIAS_Q8 << 8 for the bias, 2^7 for rn to Q8.8). */
#define QS_PLANE_BIAS_Q16 ((QS_PACK_BIAS_Q8 << 8) + 128u)

/* Per-method entry points (one file each), all with validated inputs and a non-empty t. */
void qs_shade_flat(const qs_tri_job *job, const uint32_t rgb_q16[3]);
void qs_shade_gouraud(const qs_tri_job *job, const uint32_t rgb_q16[3][3]);
void qs_shade_gouraud_incr(const qs_tri_job *job, const uint32_t rgb_q16[3][3]);
void qs_shade_phong(const qs_tri_job *job, const qs_light *light, const qs_material *mat,
                    const int32_t n_q29[3][3], const uint32_t rgb_q16[3][3]);

#endif
