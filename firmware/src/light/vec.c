/* SPDX-License-Identifier: MIT */
/* Q1.30 3-vectors (see qshade/vec.h). */
#include <stdbool.h>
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

/* ---- exact triple product ---------------------------------------------------------------- */

/* A signed 128-bit value in two's complement, four 32-bit limbs, least significant first. */
typedef struct { uint32_t w[4]; } i128_limbs;

static void i128_from_i64(i128_limbs *r, int64_t v)
{
    const uint64_t u = (uint64_t)v, ext = v < 0 ? 0xFFFFFFFFu : 0u;
    r->w[0] = (uint32_t)u, r->w[1] = (uint32_t)(u >> 32), r->w[2] = (uint32_t)ext, r->w[3] = (uint32_t)ext;
}

static void i128_add(i128_limbs *r, const i128_limbs *a)
{
    uint64_t carry = 0;
    for (int k = 0; k < 4; k++) {
        const uint64_t s = (uint64_t)r->w[k] + a->w[k] + carry;
        r->w[k] = (uint32_t)s, carry = s >> 32;
    }
}

static void i128_neg(i128_limbs *r)
{
    uint64_t carry = 1;
    for (int k = 0; k < 4; k++) {
        const uint64_t s = (uint64_t)(uint32_t)~r->w[k] + carry;
        r->w[k] = (uint32_t)s, carry = s >> 32;
    }
}

/* r = x * y * z, |x|, |y|, |z| <= 2^31: |r| <= 2^93 */
static void i128_mul3(i128_limbs *r, int32_t x, int32_t y, int32_t z)
{
    const int64_t xy = (int64_t)x * y; /* |xy| <= 2^62 */
    const bool neg = (xy < 0) != (z < 0);
    const uint64_t m = xy < 0 ? (uint64_t)0 - (uint64_t)xy : (uint64_t)xy;
    const uint32_t n = z < 0 ? (uint32_t)0 - (uint32_t)z : (uint32_t)z;
    const uint64_t lo = (uint64_t)(uint32_t)m * n, hi = (m >> 32) * n; /* hi < 2^63 */
    const uint64_t mid = (lo >> 32) + (uint32_t)hi;
    r->w[0] = (uint32_t)lo, r->w[1] = (uint32_t)mid;
    const uint64_t top = (hi >> 32) + (mid >> 32);
    r->w[2] = (uint32_t)top, r->w[3] = (uint32_t)(top >> 32);
    if (neg) i128_neg(r);
}

int qs_vec3_triple_sign_i32(const int32_t a[3], const int32_t b[3], const int32_t c[3])
{
    /* a . (b x c) = sum over the six permutations: |sum| <= 6 * 2^93 < 2^127 */
    static const uint8_t perm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {1, 0, 2}, {2, 1, 0}};
    i128_limbs acc, t;
    i128_from_i64(&acc, 0);
    for (int k = 0; k < 6; k++) {
        i128_mul3(&t, a[perm[k][0]], b[perm[k][1]], c[perm[k][2]]);
        if (k >= 3) i128_neg(&t); /* odd permutations */
        i128_add(&acc, &t);
    }
    if (acc.w[3] & 0x80000000u) return -1;
    return (acc.w[0] | acc.w[1] | acc.w[2] | acc.w[3]) ? 1 : 0;
}
