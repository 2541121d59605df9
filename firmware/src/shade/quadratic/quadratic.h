/* SPDX-License-Identifier: MIT */
/* Internal: quadratic (Q1), exposed for the tests (docs/phong/quadratic.md).
 *
 * Per channel I(u, v) = c0 + c1 u + c2 v + c3 u^2 + c4 u v + c5 v^2 on the unit right triangle
 * (u, v >= 0, u + v <= 1), through six samples: the vertices (0,0), (1,0), (0,1) and the edge
 * midpoints (1/2,0), (1/2,1/2), (0,1/2). The affine map (x, y) = P0 + u (P1 - P0) + v (P2 - P0)
 * is never inverted per pixel: u and v are exact planes (raster.h) and the span steps the
 * quadratic by forward differences in the signed Q10.22 format (one 8-bit step = 2^22):
 * F += d, d += dd, two 32-bit adds per pixel per channel. */
#ifndef QSHADE_SRC_SHADE_QUADRATIC_H
#define QSHADE_SRC_SHADE_QUADRATIC_H

#include <stdint.h>
#include "qshade/config.h"
#include "../kernel/span.h"

/* Stepping format: signed Q10.22 of an 8-bit step, modulo 2^32. Values at covered pixels stay
 * inside (-512, 512) steps (samples bound below), so the int32 reading is exact. */
#define QS_QUAD_FRAC 22
/* Spans longer than this restart from exact values: the rounding of dd (<= 2^-23 step)
 * grows as n (n - 1) / 2, i.e. <= 2^-8 step at n = 256 (2^-2 step it would be at 2048). */
#define QS_QUAD_PIECE_PX 256
/* Accepted sample range (Q16.16 steps). Lighting gives [0, 255]; the tests go beyond it.
 * The P2 interpolant's Lebesgue constant is 5/3, so the quadratic over the triangle stays in
 * [min - (max - min) / 3, max + (max - min) / 3] = [-192, 447] steps for these limits:
 * inside Q10.22. Coefficient bounds: |c1|, |c2|, |c3|, |c5| <= 4 * 383 steps < 2^11,
 * |c4| <= 8 * 383 < 2^12 (Q16: < 2^27, < 2^28). */
#define QS_QUAD_SAMPLE_MIN_Q16 (-64 * 65536)
#define QS_QUAD_SAMPLE_MAX_Q16 (319 * 65536)

/* Triangles of less than this area (px^2) are shaded as phong when it is compiled in
 * (QS_NEED_PHONG): six exact samples cost about 1100 instructions, as much as per-pixel Phong on
 * 2 to 3 pixels, and a sub-pixel triangle pays them for nothing (measured,
 * docs/phong/quadratic.md). 0: never. */

/* Coefficients c[0..5] (Q16.16 steps, exact: integer combinations of the samples) of the
 * quadratic through s[0..2] at the vertices (0,0), (1,0), (0,1) and s[3..5] at the midpoints
 * of the edges 01, 12, 20, i.e. (1/2,0), (1/2,1/2), (0,1/2). s in the range above. */
void qs_quad_fit(const int32_t s_q16[6], int32_t c_q16[6]);

/* true when the quadratic through the samples s (as qs_quad_fit) lies in [0, 255] steps over the
 * whole triangle because its six Bernstein-Bezier control points (the vertex samples, and
 * 2 s_mid - (s_a + s_b) / 2 per edge) do (sufficient, not necessary). */
bool qs_quad_in_range(const int32_t s_q16[6]);

/* Shade job's triangle (input vertices 0, 1, 2 are P0, P1, P2) with the quadratic through
 * s_q16[k][ch] (samples k = 0..5 as in qs_quad_fit, channels ch = 0..2, Q16.16 steps in the
 * range above), clamped to 0..255 per pixel where qs_quad_in_range fails. Every covered
 * pixel within 1/32 step of the exact quadratic before the packer's rounding (bound and test:
 * docs/phong/quadratic.md). */
void qs_quad_draw(const qs_tri_job *job, const int32_t s_q16[6][3]);

#endif
