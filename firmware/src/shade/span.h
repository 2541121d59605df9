/* Internal: the span loop every method composes with its colour source.
 *
 * Per span, a method fills a small LOCAL run state (start values, increments) and calls
 * qs_span_emit() with an inline `next(run, c)` that writes the pixel's biased Q8.8 channels
 * (fb/pack.h) to c and steps the run. emit is force-inlined with `next` as a constant, so gcc
 * inlines both into one loop per pixel format and keeps the local run in registers (a run
 * inside the method's triangle state would be reloaded per pixel: the pixel stores through
 * uint8_t * may alias it). The hot loop is the two lines inside each case. */
#ifndef QSHADE_SRC_SHADE_SPAN_H
#define QSHADE_SRC_SHADE_SPAN_H

#include <stddef.h>
#include <stdint.h>
#include "qshade/config.h"
#include "qshade/fb.h"
#include "qshade/raster.h"
#include "qshade/light.h"
#include "../fb/pack.h"

#define QS_INLINE static inline __attribute__((always_inline))

typedef void (*qs_src_next_fn)(void *run, uint32_t c[3]);

/* uint32 plane value to int32 without implementation-defined conversion (compiles to nothing) */
QS_INLINE int32_t qs_u2s(uint32_t v)
{
    return v <= (uint32_t)INT32_MAX ? (int32_t)v : -(int32_t)(~v) - 1;
}

QS_INLINE void qs_count_writes(const qs_fb *fb, const qs_span *s)
{
#if QS_CFG_WRITE_COUNT
    if (fb->write_count) {
        uint8_t *w = fb->write_count + (size_t)(s->y - fb->band_y0) * fb->width_px + s->x0;
        for (int32_t x = s->x0; x < s->x1; x++, w++)
            if (*w < 255u) (*w)++;
    }
#else
    (void)fb;
    (void)s;
#endif
}

/* RGB565 pixels [x, x1) of row y; be and dither are constants at every call site. Without
 * dither the rounded 5/6-bit values cannot exceed 31/63 (pack.h precondition): no clamp. */
QS_INLINE void qs_span_565(uint8_t *p, int32_t x, int32_t x1, uint32_t y, void *run,
                           qs_src_next_fn next, bool be, bool dither)
{
    uint32_t c[3];
    for (; x < x1; x++, p += 2) {
        next(run, c);
        uint32_t v = dither ? qs_pack_565(c[0], c[1], c[2], qs_bayer_half((uint32_t)x, y))
                            : qs_pack_565_round(c[0], c[1], c[2]);
        if (be) qs_put16_be(p, v);
        else qs_put16_le(p, v);
    }
}

QS_INLINE void qs_span_emit(const qs_fb *fb, const qs_span *s, void *run, qs_src_next_fn next)
{
    uint8_t *p = fb->pixels + (size_t)(s->y - fb->band_y0) * fb->pitch_bytes;
    int32_t x = s->x0;
    const int32_t x1 = s->x1;
    switch (fb->format) {
#if QS_CFG_FMT_RGB888
    case QS_FMT_RGB888:
        for (p += (size_t)x * 3u; x < x1; x++, p += 3) {
            uint32_t c[3];
            next(run, c);
            qs_pack_888(p, c[0], c[1], c[2]);
        }
        break;
#endif
#if QS_CFG_FMT_RGB565
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: {
        /* four loops with constant flags, so each has no per-pixel test */
        const bool be = fb->format == QS_FMT_RGB565_BE;
        p += (size_t)x * 2u;
        if (QS_CFG_DITHER && fb->dither) {
            if (be) qs_span_565(p, x, x1, (uint32_t)s->y, run, next, true, true);
            else qs_span_565(p, x, x1, (uint32_t)s->y, run, next, false, true);
        } else {
            if (be) qs_span_565(p, x, x1, 0, run, next, true, false);
            else qs_span_565(p, x, x1, 0, run, next, false, false);
        }
        break;
    }
#endif
#if QS_CFG_FMT_GRAY8
    case QS_FMT_GRAY8:
        for (p += (size_t)x; x < x1; x++, p++) {
            uint32_t c[3];
            next(run, c);
            *p = qs_pack_gray(c[0], c[1], c[2]);
        }
        break;
#endif
    default:
        break;
    }
    qs_count_writes(fb, s);
}

/* Vertex value to the biased plane units: Q16.16 colour + bias so that V >> 8 is the biased,
 * rounded Q8.8 channel (QS_PACK_BIAS_Q8 << 8 for the bias, 2^7 for rn to Q8.8). */
#define QS_PLANE_BIAS_Q16 ((QS_PACK_BIAS_Q8 << 8) + 128u)

/* Per-method entry points (one file each), all with validated inputs and a non-empty t. */
typedef struct {
    const qs_fb *fb;
    const qs_raster_tri *t;
} qs_tri_job;

void qs_shade_flat(const qs_tri_job *job, const uint32_t rgb_q16[3]);
void qs_shade_gouraud(const qs_tri_job *job, const uint32_t rgb_q16[3][3]);
void qs_shade_gouraud_incr(const qs_tri_job *job, const uint32_t rgb_q16[3][3]);
void qs_shade_phong(const qs_tri_job *job, const qs_light *light, const qs_material *mat,
                    const int32_t n_q29[3][3]);

#endif
