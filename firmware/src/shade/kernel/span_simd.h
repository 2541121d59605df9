/* SPDX-License-Identifier: MIT */
/* Internal: the SIMD heads of the fused walker's span loops (qs_span_simd_fn, span.h), one
 * folder per ISA (neon/, helium/), chosen at compile time. Each ISA header defines the heads it has;
 * a head it does not define is NULL here, so the walker keeps the portable loop, which stays
 * the reference (an ISA head draws bit-identical pixels and depth values).
 *   QS_SPAN_SIMD_RGB3  three planes to RGB888 or RGB565 without dither (gouraud-incr's
 *                      colour sources: bytes V >> 16 for RGB888 (raw), biased Q8.8 V >> 8
 *                      through qs_pack_565_round for RGB565), with or without the depth test
 * QS_CFG_SHADE_SIMD 0 (qshade/config.h) leaves every head NULL. */
#ifndef QSHADE_SRC_SHADE_SPAN_SIMD_H
#define QSHADE_SRC_SHADE_SPAN_SIMD_H

#include "span.h"
#include "neon/span_neon.h"
#include "helium/span_helium.h"

#ifndef QS_SPAN_SIMD_RGB3
#define QS_SPAN_SIMD_RGB3 0
#endif

/* qs_tri_walk_k with the QS_SPAN_SIMD_RGB3 head (without one: the same code as qs_tri_walk_k). */
QS_INLINE void qs_tri_walk_rgb3(const qs_tri_job *job, const qs_plane *pl, int n, const void *k,
                                qs_start_fn start, qs_colour_fn colour, qs_advance_fn advance, unsigned mask,
                                unsigned fast, bool raw)
{
    qs_tri_walk_body(job, pl, n, k, start, colour, advance, QS_SPAN_SIMD_RGB3, mask, fast, raw);
}

#endif
