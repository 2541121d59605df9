/* SPDX-License-Identifier: MIT */
/* Internal: phong-segments' rule (P2), for the method and its tests.
 *
 * A span [x0, x1) is cut into segments of 2^k px from x0; the last segment ends at x1 - 1 and
 * has m <= 2^k steps. Segment ends are lit exactly (bit-identical to phong at those pixels),
 * the pixels inside are the linear interpolation of the two end colours (biased Q16.16; the
 * step is the difference shifted by k, or for m < 2^k multiplied by floor(2^24 / m) >> 24,
 * both truncated toward zero so that no value leaves the interval between the ends: a step
 * is off by < 2 units of 2^-16 of an 8-bit step, <= 62 units = 0.001 step after 31 steps).
 *
 * Error model (per span, of linear interpolation over a segment of S = 2^k px, in 8-bit
 * steps): the lit value I(x) = C (ka + kd N.L) + 255 ks (N.H)^n with N rotating by at most
 * theta rad per px has |I''| <= theta^2 A, A = kd Cmax + 255 n Ws, where Ws = min(5/4 ks,
 * f (1 + 2 ln(1/f))) and f = ks max(N.H)^n over the span (|d2/dg2 cos^n g| <= n g(1 + 2 ln
 * 1/g) for g = cos^n, increasing in g up to 0.61, <= 1.22 n). Linear interpolation then errs
 * by <= S^2 theta^2 A / 8. Where N.L (or N.H for n = 1) changes sign inside the span, the
 * clamp max(0, .) adds a kink: <= S theta kd Cmax / 4 (255 ks for N.H). theta bounds the
 * turn rate of N / |N| along the span, |N x dN| / |N|^2 <= |dN| / min |N| (qs_seg_theta2_q30:
 * the interpolated normal turns fastest where it is shortest, so the ends' angle alone would
 * miss it); max N.H is the largest of the ends and the interior peak t* of qs_peak_edge. The
 * rule picks the largest k in 0..5 (0: every pixel exact) whose estimate is <= QS_CFG_SHADE_SEGMENTS_TOL_Q8.
 * Not a proof (the colour's own gradient and higher terms are left out): the tests check the
 * pixels against it. */
#ifndef QSHADE_SRC_SHADE_PHONG_SEGMENTS_H
#define QSHADE_SRC_SHADE_PHONG_SEGMENTS_H

#include <stdint.h>
#include "qshade/light.h"
#include "qshade/config.h"
#include "qshade/vec.h"

#define QS_SEG_K_MAX 5u /* longest segment 32 px (opts->segments_log2 1..5; above: 5) */
/* The adaptive rule's error budget for the interpolation, 1/256 of an 8-bit step (0.375
 * step). Measured (docs/phong/segments.md): the estimate was above every pixel's error in the
 * fixed-k test (largest ratio 0.80), and 96 is the largest of 96 / 192 / 256 for which the
 * random and extreme tests stay within 2/255 (192 and 256: 3/255). */

/* Per-triangle inputs of the rule: kd * Cmax in 8-bit steps Q8 (<= 2^16), 255 * n (<= 255000),
 * ks (Q16.16), n. */
typedef struct {
    uint32_t kdc_q8;
    uint32_t n255;
    uint32_t ks_q16;
    uint32_t n;
} qs_seg_rule;

/* One span end: unit normal (valid when ok), cosines N.L, N.H (Q1.30) and the specular term
 * ks (N.H)^n (Q8.24, as qs_light_terms gives it). */
typedef struct {
    qs_vec3_q30 u;
    int32_t nl, nh, spec_q24;
    bool ok;
} qs_seg_end;

/* theta^2 (rad^2 per px^2, Q30, capped at 2^32) bounding the turn rate of the unit normal over
 * a span of len_px px whose (unnormalized, int32) normal starts at na and steps by dn per px:
 * |dn|^2 / min over the span of |N|^2 (min of the quadratic at the ends or its vertex), in
 * 2^16 units; UINT64_MAX when |N| comes near 0 (no bound). One 64-bit division at most.
 * Cannot fail. */
uint64_t qs_seg_theta2_q30(const int32_t na[3], const int32_t dn[3], int32_t len_px);

/* The rule's k (0..5) for a span between ends a and b with turn rate theta2 (above).
 * Cost: at most one qs_peak_edge (one 64-bit division) and one specular evaluation, a
 * 6-step loop of 64-bit compares. Cannot fail. */
uint32_t qs_seg_rule_k(const qs_seg_rule *r, const qs_light *light, const qs_material *mat,
                       const qs_seg_end *a, const qs_seg_end *b, uint64_t theta2_q30);

/* The rule's estimate for segment length 2^k (k 0..5), 1/256 of an 8-bit step (saturated at
 * 2^32 - 1); what qs_seg_rule_k compares with QS_CFG_SHADE_SEGMENTS_TOL_Q8 (tests: measured error <= it). */
uint32_t qs_seg_estimate_q8(const qs_seg_rule *r, const qs_light *light, const qs_material *mat,
                            const qs_seg_end *a, const qs_seg_end *b, uint64_t theta2_q30, uint32_t k);

#endif
