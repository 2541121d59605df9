/* SPDX-License-Identifier: MIT */
/* Internal: phong-pair (P5), its formats and error budget, for the method and
 * its tests.
 *
 * Per triangle the vertex normals get one common power-of-two scale (the largest component
 * in [2^26, 2^27): |N| < 2^28 anywhere inside, the direction of every interpolated normal
 * unchanged). Per span, with N(j) = Na + j dN (j = px from x0, int32, dN exact from the
 * planes when the span has >= 2 px):
 *   N.L and N.H   exact int64 forward differences (Q27 x Q1.30, |.| < 2^58), one add per px;
 *   Q = |N|^2     exact int64 forward differences of the quadratic (< 2^59 also one pixel
 *                 past the span), two adds per px.
 * Two pixels per step (j, j + 1): one rsqrt at the pair's midpoint, 4 |N(j + 1/2)|^2 =
 * 2 (Q(j) + Q(j + 1)) - |dN|^2 (exact), then r(j) = r_m (1 + d), r(j + 1) = r_m (1 - d),
 * d = (Q(j + 1) - Q(j)) / (4 Q_m) (first order; relative error eps <= |dN|^2 / (2 Qmin),
 * Qmin = min of Q over the span, from |r''| / 8). Diffuse and specular per pixel with the
 * lighting formula of qs_light_terms / qs_light_combine (mat->spec honoured).
 *
 * The midpoint's r itself comes from the previous pair's by two Newton steps (one rsqrt at
 * the span start, or when the midpoints' m4 >> e leaves [2^29, 2^31)): error <= 216 eps^2.
 *
 * Error in 8-bit steps: <= W eps + 2^-26 W, W = kd Cmax + 255 ks n (an error eps in N.H moves
 * ks t^n by <= n eps). Per span a tier keeps it under QS_CFG_SHADE_PAIR_TOL_Q8 (tol):
 *   SHARED   the pair's r as above, when 216 W eps^2 <= tol / 4 and W eps <= 3/4 tol;
 *   NEWTON   plus one Newton step per pixel (eps -> 3/2 eps^2), when 3/2 W eps^2 <= 3/4 tol;
 *   EXACT    one rsqrt per pixel (spans near a zero normal, eps > 1/16, fast turns).
 * A span whose specular term is below QS_CFG_SHADE_PAIR_SPEC_CUT_Q8 everywhere drops it (bound below).
 * With phong's own error (<= 1/255 measured), the method is within 2/255 of the per-pixel
 * double reference (tested). */
#ifndef QSHADE_SRC_SHADE_PHONG_PAIR_H
#define QSHADE_SRC_SHADE_PHONG_PAIR_H

#include <stdbool.h>
#include <stdint.h>
#include "qshade/light.h"

#include "qshade/config.h" /* QS_CFG_SHADE_PAIR_TOL_Q8, QS_CFG_SHADE_PAIR_SPEC_CUT_Q8 */

enum { QS_PAIR_SHARED = 0, QS_PAIR_NEWTON = 1, QS_PAIR_EXACT = 2 };

/* The tier of a span: na = N(x0), dn = per px step (scaled as above), len_px >= 1, w_q8 = W
 * in 8-bit steps Q8 (< 2^27); *qmin_out = a lower bound of |N|^2 over the span (scale of
 * na squared). Cost: about 20 64-bit multiplies, at most two 64-bit divisions. Cannot fail. */
uint32_t qs_pair_tier(const int32_t na[3], const int32_t dn[3], int32_t len_px, uint32_t w_q8,
                      uint64_t *qmin_out);

/* false when ks max(N.H / |N|)^n * 255 over the span, bounded by max(N.H at the ends) /
 * sqrt(qmin), is below QS_CFG_SHADE_PAIR_SPEC_CUT_Q8 (the span drops its specular term); dh0, dh1 =
 * N.H at the span's ends (Q27 x Q30 units). One power. Cannot fail. (For ks = 0 the method
 * drops the term without asking: it is 0 at every pixel.) */
bool qs_pair_has_spec(const qs_material *mat, int64_t dh0, int64_t dh1, uint64_t qmin);

#endif
