/* SPDX-License-Identifier: MIT */
/* fixed.c - Q16.16 / Q1.30 arithmetic, integer square roots, rsqrt and powi.
 * Freestanding, integer only. Every bound on an intermediate is stated next to the code. */
#include "qshade/fixed.h"

#include "divlu.h"

#include <limits.h>
#include <stddef.h>
#include <stdint.h>

/* |v| as uint64; exact also for INT64_MIN (2^63). */
static uint64_t mag64(int64_t v)
{
    return v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
}

/* round(p / 2^s), ties away from zero, 1 <= s <= 62. Works on the magnitude, so it needs no
 * shift of a negative value (implementation-defined / UB). mag <= 2^63, + 2^(s-1) < 2^64;
 * after >> s (s >= 1) the magnitude is < 2^63, so the cast back to int64 is exact. */
static int64_t shr_rn64(int64_t p, unsigned s)
{
    uint64_t m = (mag64(p) + ((uint64_t)1 << (s - 1u))) >> s;
    return p < 0 ? -(int64_t)m : (int64_t)m;
}

static int32_t sat32(int64_t v)
{
    if (v > INT32_MAX) {
        return INT32_MAX;
    }
    if (v < INT32_MIN) {
        return INT32_MIN;
    }
    return (int32_t)v;
}

q16_16_t qs_mul_q16(q16_16_t a, q16_16_t b)
{
    /* |a*b| <= 2^62 (INT32_MIN^2): exact in int64. */
    return sat32(shr_rn64((int64_t)a * (int64_t)b, 16u));
}

q1_30_t qs_mul_q30(q1_30_t a, q1_30_t b)
{
    /* |a*b| <= 2^62: exact in int64. */
    return sat32(shr_rn64((int64_t)a * (int64_t)b, 30u));
}

q16_16_t qs_div_q16(q16_16_t a, q16_16_t b)
{
    if (b == 0) {
        return a > 0 ? INT32_MAX : (a < 0 ? INT32_MIN : 0);
    }
    int neg = (a < 0) != (b < 0);
    uint64_t ua = mag64(a); /* <= 2^31 */
    uint64_t ub = mag64(b); /* 1 .. 2^31 */
    /* round(ua * 2^16 / ub), ties away from zero, = floor((2 * ua * 2^16 + ub) / (2 * ub)).
     * 2 * ua * 2^16 <= 2^48 and 2 * ub <= 2^32: no overflow. q <= 2^47. */
    uint64_t q = ((ua << 17) + ub) / (ub << 1);
    if (neg) {
        /* -2^31 is representable: saturate only beyond it. */
        return q >= ((uint64_t)1 << 31) ? INT32_MIN : (int32_t)(-(int64_t)q);
    }
    return q > (uint64_t)INT32_MAX ? INT32_MAX : (int32_t)q;
}

q16_16_t qs_recip_q16(q16_16_t x)
{
    /* qs_div_q16(1.0, 0) already gives INT32_MAX. */
    return qs_div_q16(QS_Q16_ONE, x);
}

/* Bit-by-bit square root (two bits of x per step): 16 steps, no multiply, no divide. Kept
 * apart from qs_isqrt64 on purpose: 32-bit operations only, cheap on Cortex-M0+.
 * Invariant: res + bit <= 2^17 and op <= x, so nothing overflows. */
uint16_t qs_isqrt32(uint32_t x)
{
    uint32_t op = x;
    uint32_t res = 0;
    uint32_t bit = (uint32_t)1 << 30;
    while (bit > op) {
        bit >>= 2;
    }
    while (bit != 0u) {
        if (op >= res + bit) {
            op -= res + bit;
            res = (res >> 1) + bit;
        } else {
            res >>= 1;
        }
        bit >>= 2;
    }
    return (uint16_t)res; /* floor(sqrt(2^32 - 1)) = 65535 */
}

/* Same algorithm on 64 bits: 32 steps. res + bit <= 2^33, op <= x. */
uint32_t qs_isqrt64(uint64_t x)
{
    uint64_t op = x;
    uint64_t res = 0;
    uint64_t bit = (uint64_t)1 << 62;
    while (bit > op) {
        bit >>= 2;
    }
    while (bit != 0u) {
        if (op >= res + bit) {
            op -= res + bit;
            res = (res >> 1) + bit;
        } else {
            res >>= 1;
        }
        bit >>= 2;
    }
    return (uint32_t)res; /* <= 2^32 - 1 */
}

/* Seed for 1/sqrt(M), M = 1 + i/64 (i = 0..192, M in [1, 4]), Q0.16: round(2^16 / sqrt(M)),
 * entry 0 lowered from 65536 to 65535 so that every seed (and its square) fits 16 (32) bits.
 * Generated with mpmath (200-bit) by a throwaway script. Consecutive entries differ by <= 512. */
static const uint16_t k_rsqrt_seed_q16[193] = {
    65535u, 65030u, 64535u, 64052u, 63579u, 63117u, 62664u, 62222u, 61788u, 61363u, 60947u, 60540u,
    60140u, 59748u, 59364u, 58987u, 58617u, 58254u, 57898u, 57548u, 57205u, 56867u, 56535u, 56210u,
    55889u, 55574u, 55265u, 54960u, 54661u, 54366u, 54076u, 53791u, 53510u, 53233u, 52961u, 52693u,
    52429u, 52169u, 51912u, 51660u, 51411u, 51165u, 50923u, 50685u, 50450u, 50218u, 49989u, 49763u,
    49541u, 49321u, 49104u, 48890u, 48679u, 48470u, 48265u, 48061u, 47861u, 47663u, 47467u, 47273u,
    47082u, 46894u, 46707u, 46523u, 46341u, 46161u, 45983u, 45807u, 45633u, 45462u, 45292u, 45124u,
    44957u, 44793u, 44630u, 44470u, 44310u, 44153u, 43997u, 43843u, 43691u, 43540u, 43390u, 43243u,
    43096u, 42951u, 42808u, 42666u, 42525u, 42386u, 42248u, 42112u, 41977u, 41843u, 41710u, 41579u,
    41449u, 41320u, 41192u, 41065u, 40940u, 40816u, 40693u, 40571u, 40450u, 40330u, 40211u, 40093u,
    39977u, 39861u, 39746u, 39632u, 39520u, 39408u, 39297u, 39187u, 39078u, 38970u, 38863u, 38756u,
    38651u, 38546u, 38443u, 38340u, 38238u, 38136u, 38036u, 37936u, 37837u, 37739u, 37642u, 37545u,
    37449u, 37354u, 37260u, 37166u, 37073u, 36980u, 36889u, 36798u, 36708u, 36618u, 36529u, 36441u,
    36353u, 36266u, 36179u, 36093u, 36008u, 35924u, 35840u, 35756u, 35673u, 35591u, 35509u, 35428u,
    35347u, 35267u, 35188u, 35109u, 35030u, 34953u, 34875u, 34798u, 34722u, 34646u, 34571u, 34496u,
    34421u, 34347u, 34274u, 34201u, 34128u, 34056u, 33985u, 33913u, 33843u, 33772u, 33703u, 33633u,
    33564u, 33496u, 33427u, 33360u, 33292u, 33225u, 33159u, 33093u, 33027u, 32962u, 32897u, 32832u,
    32768u,
};

uint32_t qs_rsqrt_q30(uint32_t x_q30)
{
    if (x_q30 < ((uint32_t)1 << 28)) {
        return (uint32_t)1 << 31;
    }
    /* Reduce to m in [2^30, 2^32) (M = m / 2^30 in [1, 4)) by an even shift:
     * x >= 2^30: 1/sqrt(x) = y;  x < 2^30: m = 4x, 1/sqrt(x) = 2y, with y = 1/sqrt(M) in (0.5, 1]. */
    int low = x_q30 < ((uint32_t)1 << 30);
    uint32_t m = low ? x_q30 << 2 : x_q30;
    uint32_t i = (m >> 24) - 64u;   /* 0 .. 191 */
    uint32_t f = (m >> 8) & 0xFFFFu; /* position inside the table interval, Q0.16 */
    uint32_t t0 = k_rsqrt_seed_q16[i];
    uint32_t d = t0 - k_rsqrt_seed_q16[i + 1u]; /* 0 .. 512: table is decreasing */
    /* Linear interpolation; d * f <= 2^25. y0 <= t0 <= 65535, so y0^2 < 2^32. */
    uint32_t y0 = t0 - ((d * f + 0x8000u) >> 16);
    uint32_t y0sq = y0 * y0;                    /* Q0.32 */
    /* Residual r = 1 - M * y0^2. The throwaway script checked |r| <= 6.2e-5 (2^-13.98) over
     * all seeds, so M * y0^2 in Q62 is < 2^62 * 1.0001 < 2^63 and |r62| <= 2^48.1. */
    uint64_t p = (uint64_t)m * y0sq;            /* Q30 * Q32 = Q62 */
    int64_t r62 = (int64_t)((uint64_t)1 << 62) - (int64_t)p;
    int32_t r29 = (int32_t)shr_rn64(r62, 33u);  /* |r29| <= 33116 < 46340 */
    int32_t rsq = r29 * r29;                    /* Q58, < 2^31 by the bound above */
    /* y = y0 * (1 - r)^-1/2 = y0 * (1 + r/2 + 3/8 r^2 + 5/16 r^3 ...); the dropped r^3 term is
     * <= 2^-43 relative. 3/8 r^2 in Q62 = 3/8 * 16 * rsq = 6 * rsq. |c62| <= 2^47.2. */
    int64_t c62 = shr_rn64(r62, 1u) + 6 * (int64_t)rsq;
    int64_t c46 = shr_rn64(c62, 16u);           /* |c46| <= 2^31.2, error 2^-47 */
    /* y in Q62: y0 * 2^46 <= 2^62, |y0 * c46| <= 2^47.2; the sum is <= 2^62 * (1 + 2^-30). */
    int64_t y62 = (int64_t)y0 * ((int64_t)1 << 46) + (int64_t)y0 * c46;
    uint64_t y = (uint64_t)y62;                 /* y62 > 2^61: positive */
    uint64_t res = low ? (y + ((uint64_t)1 << 30)) >> 31 : (y + ((uint64_t)1 << 31)) >> 32;
    /* Clamp to the exact range bound (2^31 at x = 2^28) against a last-bit overshoot. */
    return res > ((uint64_t)1 << 31) ? (uint32_t)1 << 31 : (uint32_t)res;
}

/* round(a * b / 2^32) for Q0.32 values: a, b <= 2^32 - 1, so a * b + 2^31 < 2^64 and the
 * result is <= 2^32 - 2 (no overflow, stays in Q0.32). */
static uint32_t mul_q32(uint32_t a, uint32_t b)
{
    return (uint32_t)(((uint64_t)a * b + ((uint64_t)1 << 31)) >> 32);
}

q1_30_t qs_powi_q30(q1_30_t t, uint32_t n)
{
    if (n == 0u) {
        return QS_Q30_ONE; /* includes 0^0 */
    }
    if (t <= 0) {
        return 0;
    }
    if (t >= QS_Q30_ONE) {
        return QS_Q30_ONE;
    }
    /* 0 < t < 1: work in Q0.32 (t << 2 < 2^32 exactly). Each product adds <= 2^-33 of
     * rounding error and, as every factor is <= 1, errors of the factors add: a product tree
     * for t^n has absolute error <= (n - 1) * 2^-33 (i.e. (n-1)/8 ulp of Q1.30). */
    uint32_t b = (uint32_t)t << 2;
    uint32_t acc = 0;
    int have = 0;
    for (;;) {
        if ((n & 1u) != 0u) {
            acc = have ? mul_q32(acc, b) : b;
            have = 1;
        }
        n >>= 1;
        if (n == 0u) {
            break;
        }
        b = mul_q32(b, b);
        if (b == 0u) {
            return 0; /* a later factor is b^(2^k) == 0: the product is 0 */
        }
    }
    /* Q0.32 -> Q1.30, round half up: acc <= 2^32 - 1 so the result is <= 2^30. */
    return (q1_30_t)((acc >> 2) + ((acc >> 1) & 1u));
}

uint32_t qs_udiv64_32(uint32_t hi, uint32_t lo, uint32_t d, uint32_t *rem)
{
    uint32_t r;
#if UINTPTR_MAX <= 0xFFFFFFFFu
    uint32_t q = qs_divlu(hi, lo, d, &r);
#else
    uint64_t n = ((uint64_t)hi << 32) | lo;
    uint32_t q = (uint32_t)(n / d);
    r = (uint32_t)(n % d);
#endif
    if (rem) *rem = r;
    return q;
}
