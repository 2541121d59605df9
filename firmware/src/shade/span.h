/* Internal: the span loop every method composes with its colour source.
 *
 * A method provides two small inline functions over its own state:
 *   start(st, span)  - per span: set up the source at pixel (x0, y)
 *   next(st, c)      - per pixel: write the pixel's biased Q8.8 channels (fb/pack.h) to c
 * qs_span_emit() is force-inlined with those as constants, so gcc inlines both into one
 * loop per pixel format; the hot loop is the three lines inside each case. */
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

typedef void (*qs_src_start_fn)(void *st, const qs_span *s);
typedef void (*qs_src_next_fn)(void *st, uint32_t c[3]);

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

QS_INLINE void qs_span_emit(const qs_fb *fb, const qs_span *s, void *st, qs_src_start_fn start,
                            qs_src_next_fn next)
{
    uint8_t *p = fb->pixels + (size_t)(s->y - fb->band_y0) * fb->pitch_bytes;
    uint32_t c[3];
    int32_t x = s->x0;
    start(st, s);
    switch (fb->format) {
#if QS_CFG_FMT_RGB888
    case QS_FMT_RGB888:
        for (p += (size_t)x * 3u; x < s->x1; x++, p += 3) {
            next(st, c);
            qs_pack_888(p, c[0], c[1], c[2]);
        }
        break;
#endif
#if QS_CFG_FMT_RGB565
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: {
        bool be = fb->format == QS_FMT_RGB565_BE;
        for (p += (size_t)x * 2u; x < s->x1; x++, p += 2) {
            next(st, c);
#if QS_CFG_DITHER
            uint32_t half = fb->dither ? qs_bayer_half((uint32_t)x, (uint32_t)s->y) : (1u << 24);
#else
            uint32_t half = 1u << 24;
#endif
            uint32_t v = qs_pack_565(c[0], c[1], c[2], half);
            if (be) qs_put16_be(p, v);
            else qs_put16_le(p, v);
        }
        break;
    }
#endif
#if QS_CFG_FMT_GRAY8
    case QS_FMT_GRAY8:
        for (p += (size_t)x; x < s->x1; x++, p++) {
            next(st, c);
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
