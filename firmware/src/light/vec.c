/* SPDX-License-Identifier: MIT */
/* Q1.30 3-vectors (see qshade/vec.h). */
#include "qshade/vec.h"

q1_30_t qs_vec3_dot_q30(const qs_vec3_q30 *a, const qs_vec3_q30 *b)
{
    /* |components| <= 2^31 -> each product <= 2^62, the sum of three needs care: accumulate
     * the Q60 terms pre-shifted by 2 (Q58), |sum| <= 3 * 2^60 < 2^63 */
    int64_t s = ((int64_t)a->x * b->x >> 2) + ((int64_t)a->y * b->y >> 2) +
                ((int64_t)a->z * b->z >> 2);
    s = (s + ((int64_t)1 << 27)) >> 28; /* Q58 -> Q30, rn (ties up) */
    if (s > INT32_MAX) return INT32_MAX;
    if (s < INT32_MIN) return INT32_MIN;
    return (q1_30_t)s;
}

static uint32_t uabs32(int32_t v) { return v < 0 ? 0u - (uint32_t)v : (uint32_t)v; }

qs_err qs_vec3_normalize_q30(int32_t x, int32_t y, int32_t z, qs_vec3_q30 *out)
{
    uint32_t m = uabs32(x) | uabs32(y) | uabs32(z); /* same leading bit position as the max */
    if (m == 0) return QS_EDEGEN;
    /* scale so the largest component has its top bit at 29: |c| < 2^30, and the squared length
     * lands in [2^58, 3 * 2^60), i.e. [0.25, 3) in Q60, inside qs_rsqrt_q30's domain */
    int shift = __builtin_clz(m) - 2;
    int64_t c[3] = {x, y, z};
    for (int k = 0; k < 3; k++) c[k] = shift >= 0 ? c[k] * ((int64_t)1 << shift) : c[k] >> -shift;
    uint64_t s = (uint64_t)(c[0] * c[0]) + (uint64_t)(c[1] * c[1]) + (uint64_t)(c[2] * c[2]);
    if (s < ((uint64_t)1 << 58)) {
        /* possible only after a right shift truncated the max below 2^29: rescale by 2 */
        for (int k = 0; k < 3; k++) c[k] *= 2;
        s *= 4;
    }
    uint32_t r = qs_rsqrt_q30((uint32_t)(s >> 30)); /* Q2.30, in (0.57, 2] */
    int64_t o[3];
    for (int k = 0; k < 3; k++) {
        /* |c| < 2^30, r <= 2^31: product < 2^61 */
        o[k] = (c[k] * (int64_t)r + ((int64_t)1 << 29)) >> 30;
        if (o[k] > QS_Q30_ONE) o[k] = QS_Q30_ONE;
        if (o[k] < -QS_Q30_ONE) o[k] = -QS_Q30_ONE;
    }
    out->x = (q1_30_t)o[0];
    out->y = (q1_30_t)o[1];
    out->z = (q1_30_t)o[2];
    return QS_OK;
}
