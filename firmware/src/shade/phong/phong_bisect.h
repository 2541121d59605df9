/* SPDX-License-Identifier: MIT */
/* Internal: phong-bisect (P3) planning, exposed for tests/unit/test_phong_bisect.c.
 *
 * A span's unit end normals Na, Nb (angle psi) are bisected L times with the z recurrence
 *   z_0 = 2 cos psi,  z_(l+1) = sqrt(2 + z_l) = 2 cos(psi / 2^(l+1)),
 *   midpoint of two level-l points P, Q = (P + Q) / z_(l+1)   (exact unit vectors),
 * and the 2^L sub-intervals are interpolated linearly. Only N.L and N.H are carried (a dot
 * product is linear, so the dots of (P + Q) / z are (P.L + Q.L) / z): two multiplies per
 * subdivision point, one qs_rsqrt_q30 per level (1 / z, and z = (2 + z_prev) / z), none per
 * pixel. The linear interpolation between two unit points at angle a has length >= cos(a/2),
 * a relative error E_L = 1 - cos(psi / 2^(L+1)) ~ psi^2 / (8 * 4^L): the plan stops at the
 * first L with E_L < tol, tested without computing z_(L+1) through the exact identity
 *   E_L = E_(L-1) / (2 + z_(L+1)) <= E_(L-1) / (2 + z_L),   E_(-1) = 1 - cos psi,
 * i.e. "E_(L-1) < tol (2 + z_L)" (multiplies only). */
#ifndef QSHADE_SRC_SHADE_PHONG_BISECT_H
#define QSHADE_SRC_SHADE_PHONG_BISECT_H

#include <stdint.h>
#include "qshade/light.h"

/* Deepest subdivision: 2^11 = 2048 sub-intervals, the longest span (QS_FB_MAX_DIM). */
#define QS_BISECT_LMAX 11
/* Plan results besides a level 0..QS_BISECT_LMAX: exact per-pixel normalization instead. */
#define QS_BISECT_FALLBACK (-1)
/* 2 (1 + cos psi) below this (Q2.30: 0.25, qs_rsqrt_q30's domain, psi > 151.0 deg): nearly
 * opposite normals, z_1 -> 0; the span is normalized per pixel (no division by ~0). */
#define QS_BISECT_Z1SQ_MIN_Q30 (1u << 28)
/* The default tolerance (opts->bisect_tol_q30 == 0) is chosen per span so that the length
 * error moves the lighting by at most this many 8-bit steps (Q24.8: 64 = 1/4 step):
 *   tol = B / (255 (kd + ks n tmax^n)),   tmax >= the largest N.H on the span,
 * from  d(diffuse) <= kd E,  d(specular) = ks t^n (1 - (1 - E)^n) <= ks n E tmax^n. */
#define QS_BISECT_BUDGET_Q8 64u
/* Largest tolerance used (Q2.30: 2.0; E_(-1) <= 2, so this never subdivides). */
#define QS_BISECT_TOL_MAX_Q30 (1u << 31)

/* The direction test. The plan's points are equally spaced in ANGLE (slerp) while Phong's
 * normal, the reference's, is the normalized screen-linear one (nlerp) of ends whose lengths
 * differ by a ratio rho: the two directions differ by at most
 *   dtheta <= psi (psi^2 / 36 + 0.3 delta),  delta = |rho - 1| / min(1, rho)
 * (psi <= 1.41 rad, tested), and subdividing does not reduce it. A direction error moves the
 * lighting by at most 255 S dtheta 8-bit steps, S = kd + ks min(sqrt n, n tmax^(n-1)) (the
 * largest slope of kd cos and ks cos^n per radian). A span with 255 S dtheta > 1/2 step, or
 * psi > 1.41 rad, is normalized per pixel instead. With the default tolerance's 1/4 step, the
 * specular cull's 1/64 and the final rounding's 1/2, a pixel is within 1.27 steps of the
 * reference (+ the fixed-point rounding of the dots, < 2^-18 of a step). */

/* 1 if a span with unit end normals at cos_psi (Q1.30), largest N.H <= tmax_q30 and length
 * mismatch delta_q30 (Q2.30) passes the direction test above (m->n, kd, ks), 0 if it takes exact
 * per-pixel normalization. Cannot fail. */
int qs_bisect_direction_ok(const qs_material *m, q1_30_t cos_psi, q1_30_t tmax_q30, uint32_t delta_q30);

/* The plan of one span: L levels and 1 / z_l (Q2.30, l = 1..L; [0] unused). */
typedef struct {
    int levels; /* 0..QS_BISECT_LMAX or QS_BISECT_FALLBACK */
    uint32_t invz_q30[QS_BISECT_LMAX + 1];
} qs_bisect_plan;

/* Levels for unit end normals with cosine cos_psi (Q1.30, clamped to [-1, 1]) on a span whose
 * end pixel centres are d_px px apart (0..2047): the first L with E_L < tol_q30 (Q2.30,
 * clamped to QS_BISECT_TOL_MAX_Q30) and 2^L <= d_px, else QS_BISECT_FALLBACK (also for
 * 2 (1 + cos psi) < QS_BISECT_Z1SQ_MIN_Q30 when L >= 1 is needed). d_px <= 1: level 0 (no
 * interior pixel). Cost: one qs_rsqrt_q30 per level. Cannot fail. */
void qs_bisect_plan_levels(q1_30_t cos_psi, uint32_t tol_q30, int32_t d_px, qs_bisect_plan *plan);

/* The default tolerance (Q2.30) for a span whose largest N.H is at most tmax_q30 (Q1.30):
 * QS_BISECT_BUDGET_Q8 / (255 (kd + ks n P)), rounded down, at most QS_BISECT_TOL_MAX_Q30,
 * with P = e^-floor(n (1 - tmax)) >= tmax^n (a 17-entry table, no power per span).
 * With m->spec the kernel passes tmax = 1: n is then the bound of the approximation's slope
 * s'(t) (spec.h keeps s'(1) = n, its maximum). Cannot fail. */
uint32_t qs_bisect_default_tol_q30(const qs_material *m, q1_30_t tmax_q30);

/* Per pixel of a span of w_px (1..2048) px whose unit end normals have the dots (Q1.30)
 * nl[0], nh[0] (first pixel) and nl[1], nh[1] (last pixel) and the plan p (levels >= 0): the
 * N.L and N.H the kernel lights pixel k with, into out_nl[k], out_nh[k] (w_px entries each).
 * For tests (the span kernel walks the same sub-intervals). Cannot fail. */
void qs_bisect_span_dots(const q1_30_t nl[2], const q1_30_t nh[2], int32_t w_px,
                         const qs_bisect_plan *p, q1_30_t *out_nl, q1_30_t *out_nh);

/* The kernel's t^n (Q1.30, n >= 0), as an entry for tests: equal to qs_powi_q30(t, n)
 * for every input. Cannot fail. */
q1_30_t qs_bisect_pow_q30(q1_30_t t, uint32_t n);

#endif
