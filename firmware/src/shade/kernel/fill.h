/* SPDX-License-Identifier: MIT */
/* Internal: one colour over a triangle (flat's kernel), and the shortcut it makes for the
 * Gouraud and Phong families when a triangle needs no more (docs/scene-cost.md).
 *
 * Why the shortcut is exact: a plane fitted through three equal values is that value at every
 * pixel (qs_plane_fit: the gradients' numerators are 0, so v_ref = v0 and dx = dy = 0 exactly),
 * so a plane kernel whose three vertex values agree computes the same channels at every pixel;
 * the fill hands those channels to the same stores (quantizer, dither, depth test, write
 * counter), pixel by pixel. */
#ifndef QSHADE_SRC_SHADE_KERNEL_FILL_H
#define QSHADE_SRC_SHADE_KERNEL_FILL_H

#include <stdbool.h>
#include <stdint.h>
#include "job.h"
#include "span.h" /* QS_PLANE_BIAS_Q16 */

/* Every pixel of job's triangle from the biased Q8.8 channels c_q8 (fb/pack.h, each <= 255.4 *
 * 256 + QS_PACK_BIAS_Q8), through the fused walker without a plane. Cannot fail. */
void qs_fill_q8(const qs_tri_job *job, const uint32_t c_q8[3]);

/* The fill of a triangle whose three lit colours are rgb_q16 (Q16.16, <= 255 << 16): the
 * channels (rgb + QS_PLANE_BIAS_Q16) >> 8 that gouraud-incr's planes have at every pixel then
 * (and flat's mean, (3 rgb + 1) / 3 = rgb). Cannot fail. */
static inline void qs_fill_q16(const qs_tri_job *job, const uint32_t rgb_q16[3])
{
    uint32_t f[3];
    for (int k = 0; k < 3; k++) f[k] = (rgb_q16[k] + QS_PLANE_BIAS_Q16) >> 8; /* < 2^17 */
    qs_fill_q8(job, f);
}

/* The biased Q8.8 channel that the stores turn into RGB888 byte b (qs_pack_c8: (c + 128 - bias)
 * >> 8 = b) and into RGB565 level l of max = 31 or 63 without dither (qs_pack_565_round: the
 * level's centre to 1/512 of an 8-bit step, which rounds to l: tested for every level), for a
 * kernel whose raw pixels are given as bytes or levels. */
static inline uint32_t qs_fill_c8_of_byte(uint32_t b)
{
    return (b << 8) + QS_PACK_BIAS_Q8;
}
static inline uint32_t qs_fill_c8_of_level(uint32_t l, uint32_t max)
{
    return (l * 255u * 256u + max / 2u) / max + QS_PACK_BIAS_Q8;
}

/* The three vertex colours equal, channel by channel (9 compares). */
static inline bool qs_rgb3_equal(const uint32_t rgb_q16[3][3])
{
    for (int k = 0; k < 3; k++)
        if (rgb_q16[0][k] != rgb_q16[1][k] || rgb_q16[0][k] != rgb_q16[2][k]) return false;
    return true;
}

/* The three vertex normals equal, component by component (a faceted triangle). */
static inline bool qs_n3_equal(const int32_t n_q29[3][3])
{
    for (int k = 0; k < 3; k++)
        if (n_q29[0][k] != n_q29[1][k] || n_q29[0][k] != n_q29[2][k]) return false;
    return true;
}

/* gouraud-family shortcut: compiled in (QS_CFG_SHADE_ONE_COLOUR_FILL), job may take it and the
 * three lit colours are one; then filled, true. */
static inline bool qs_fill_if_one_colour(const qs_tri_job *job, const uint32_t rgb_q16[3][3])
{
    if (!QS_CFG_SHADE_ONE_COLOUR_FILL || !qs_job_shortcuts(job) || !qs_rgb3_equal(rgb_q16)) return false;
    qs_fill_q16(job, rgb_q16[0]);
    return true;
}

#endif
