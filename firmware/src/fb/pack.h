/* SPDX-License-Identifier: MIT */
/* Internal: the one pixel quantizer, inlined into every span kernel.
 *
 * Input channels are "biased Q8.8": c = round(v * 256) + QS_PACK_BIAS_Q8 for a channel value v
 * in [0, 255]. The bias (1/16 of an 8-bit step) absorbs the <= 1/32-step undershoot that the
 * Gouraud planes may have (raster.h error bound), so no kernel needs a clamp; precondition
 * c <= 255.4 * 256 + QS_PACK_BIAS_Q8 (kernels that can exceed it clamp first). */
#ifndef QSHADE_SRC_FB_PACK_H
#define QSHADE_SRC_FB_PACK_H

#include <stdint.h>
#include "qshade/config.h"
#include "qshade/fb.h"

#define QS_PACK_BIAS_Q8 16u

/* 31/255 and 63/255 in Q17: products stay below 2^31 for c < 2^16 + bias */
#define QS_K5_Q17 15934u
#define QS_K6_Q17 32380u

static inline uint32_t qs_pack_c8(uint32_t c) { return (c + 128u - QS_PACK_BIAS_Q8) >> 8; }

/* rn(v * 31/255) from biased Q8.8; `half` = 2^24 for rounding, or a Bayer threshold */
static inline uint32_t qs_pack_c5(uint32_t c, uint32_t half)
{
    uint32_t r = (c * QS_K5_Q17 + half - QS_PACK_BIAS_Q8 * QS_K5_Q17) >> 25;
    return r > 31u ? 31u : r;
}
static inline uint32_t qs_pack_c6(uint32_t c, uint32_t half)
{
    uint32_t r = (c * QS_K6_Q17 + half - QS_PACK_BIAS_Q8 * QS_K6_Q17) >> 25;
    return r > 63u ? 63u : r;
}

/* 4x4 Bayer thresholds (k + 0.5) / 16 of one quantization step, in 2^25 units */
static inline uint32_t qs_bayer_half(uint32_t x, uint32_t y)
{
    static const uint8_t bayer[16] = {0, 8, 2, 10, 12, 4, 14, 6, 3, 11, 1, 9, 15, 7, 13, 5};
    return ((uint32_t)bayer[((y & 3u) << 2) | (x & 3u)] * 2u + 1u) << 20;
}

static inline void qs_pack_888(uint8_t *p, uint32_t r, uint32_t g, uint32_t b)
{
    p[0] = (uint8_t)qs_pack_c8(r);
    p[1] = (uint8_t)qs_pack_c8(g);
    p[2] = (uint8_t)qs_pack_c8(b);
}

static inline uint32_t qs_pack_565(uint32_t r, uint32_t g, uint32_t b, uint32_t half)
{
    return (qs_pack_c5(r, half) << 11) | (qs_pack_c6(g, half) << 5) | qs_pack_c5(b, half);
}

/* As qs_pack_565 with the rounding threshold: c <= 255.4 * 256 + bias gives r <= 31.55 and
 * g <= 63.6, so the floor never exceeds the field and no clamp is needed. */
static inline uint32_t qs_pack_565_round(uint32_t r, uint32_t g, uint32_t b)
{
    const uint32_t k5 = (1u << 24) - QS_PACK_BIAS_Q8 * QS_K5_Q17, k6 = (1u << 24) - QS_PACK_BIAS_Q8 * QS_K6_Q17;
    return (((r * QS_K5_Q17 + k5) >> 25) << 11) | (((g * QS_K6_Q17 + k6) >> 25) << 5) |
           ((b * QS_K5_Q17 + k5) >> 25);
}

static inline void qs_put16_le(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}
static inline void qs_put16_be(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 8);
    p[1] = (uint8_t)v;
}

static inline uint8_t qs_pack_gray(uint32_t r, uint32_t g, uint32_t b)
{
    /* weights sum to 256, so the bias passes through unchanged */
    uint32_t y = (77u * r + 150u * g + 29u * b) >> 8;
    return (uint8_t)qs_pack_c8(y);
}

#endif
