/* SPDX-License-Identifier: MIT */
/* qshade/vec.h - 3-vectors in Q1.30 (unit vectors, cosines).
 * All integer, no division; 64-bit products. Cannot fail unless returning qs_err. */
#ifndef QSHADE_VEC_H
#define QSHADE_VEC_H

#include <stdint.h>
#include "qshade/err.h"
#include "qshade/fixed.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct { q1_30_t x, y, z; } qs_vec3_q30;

/* a.b for |a|, |b| <= 2 (Q1.30 components), result Q1.30, rn, saturated to int32. */
q1_30_t qs_vec3_dot_q30(const qs_vec3_q30 *a, const qs_vec3_q30 *b);

/* out = in / |in| in Q1.30 for any int32 vector (any common scale: only the direction counts).
 * Direction error <= 2^-28 rad per component, |out| = 1 +- 2^-28.
 * QS_EDEGEN for the zero vector (out untouched). */
qs_err qs_vec3_normalize_q30(int32_t x, int32_t y, int32_t z, qs_vec3_q30 *out);

/* Sign of the triple product a . (b x c) (-1, 0, 1) for any int32 components, exact: the
 * terms reach 3 * 2^93, summed in 128 bits of 32-bit limbs (no 128-bit type needed). It is
 * the orientation of the triangle (a, b, c) seen from the origin: < 0 when a, b, c run
 * counter-clockwise as seen from the origin. Cannot fail. */
int qs_vec3_triple_sign_i32(const int32_t a[3], const int32_t b[3], const int32_t c[3]);

#ifdef __cplusplus
}
#endif

#endif
