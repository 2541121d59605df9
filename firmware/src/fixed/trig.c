/* SPDX-License-Identifier: MIT */
/* trig.c - sin, cos and acos on binary angles (2^32 = one turn), integer only.
 *
 * One table: sin(k * pi/128) for k = 0..64 (a quarter turn) in Q1.31, 260 bytes. Inside an
 * interval the angle offset delta < pi/128 is handled by Taylor polynomials (sin to delta^5,
 * cos to delta^4: dropped terms < 2^-41), so small angles are as accurate as large ones. */
#include "qshade/fixed.h"

#include <stdint.h>

/* round(sin(k * pi / 128) * 2^31), k = 0..64; generated with mpmath (200-bit) by a throwaway
 * script. cos(k * pi/128) = k_sin_q31[64 - k]. Entry error <= 2^-32. */
static const uint32_t k_sin_q31[65] = {
    0u, 52701887u, 105372028u, 157978697u, 210490206u, 262874923u,
    315101295u, 367137861u, 418953276u, 470516330u, 521795963u, 572761285u,
    623381598u, 673626408u, 723465451u, 772868706u, 821806413u, 870249095u,
    918167572u, 965532978u, 1012316784u, 1058490808u, 1104027237u, 1148898640u,
    1193077991u, 1236538675u, 1279254516u, 1321199781u, 1362349204u, 1402678000u,
    1442161874u, 1480777044u, 1518500250u, 1555308768u, 1591180426u, 1626093616u,
    1660027308u, 1692961062u, 1724875040u, 1755750017u, 1785567396u, 1814309216u,
    1841958164u, 1868497586u, 1893911494u, 1918184581u, 1941302225u, 1963250501u,
    1984016189u, 2003586779u, 2021950484u, 2039096241u, 2055013723u, 2069693342u,
    2083126254u, 2095304370u, 2106220352u, 2115867626u, 2124240380u, 2131333572u,
    2137142927u, 2141664948u, 2144896910u, 2146836866u, 2147483648u,
};

/* Reciprocal constants, round(2^32 / 6), round(2^32 / 24), round(2^32 / 120),
 * round(3 * 2^32 / 40). */
#define K_INV6_Q32 715827883u
#define K_INV24_Q32 178956971u
#define K_INV120_Q32 35791394u
#define K_3_40_Q32 322122547u
/* round(2 * pi * 2^37): radians per binary-angle unit, scaled by 2^69. < 2^40. */
#define K_TWOPI_Q37 863554413089u
/* round(2^34 / (2 * pi)): binary-angle units per radian, scaled by 2^2. < 2^32. */
#define K_INV_TWOPI_Q34 2734261102u

static uint64_t mag64(int64_t v)
{
    return v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
}

/* round(p / 2^s), ties away from zero, 1 <= s <= 62, without shifting a negative value. */
static int64_t shr_rn64(int64_t p, unsigned s)
{
    uint64_t m = (mag64(p) + ((uint64_t)1 << (s - 1u))) >> s;
    return p < 0 ? -(int64_t)m : (int64_t)m;
}

/* sin (want_cos == 0) or cos (want_cos != 0) of u / 2^30 quarter turns, u < 2^30, as Q1.30
 * in [0, 2^30]. theta = i * pi/128 + delta with i = u >> 24, delta = (u & 2^24-1) * 2pi/2^32. */
static q1_30_t quarter(uint32_t u, int want_cos)
{
    uint32_t i = u >> 24;             /* 0 .. 63 */
    uint32_t frac = u & 0xFFFFFFu;    /* < 2^24 */
    /* delta in Q37: delta < pi/128 = 0.02455, so d <= 3.374e9 < 2^32.
     * frac * K < 2^24 * 2^40 = 2^64 (in fact <= 2^63.65). */
    uint32_t d = (uint32_t)(((uint64_t)frac * K_TWOPI_Q37 + ((uint64_t)1 << 31)) >> 32);
    /* delta^2 in Q42: d^2 <= 1.14e19 < 2^64 - 2^31; q <= 6.03e-4 * 2^42 = 2.65e9 < 2^32. */
    uint32_t q = (uint32_t)(((uint64_t)d * d + ((uint64_t)1 << 31)) >> 32);
    /* delta^4 in Q52: q^2 < 2^64; <= 3.64e-7 * 2^52 = 1.64e9. delta^4/24 in Q43: (Q52 * Q32) >> 41. */
    uint32_t q4 = (uint32_t)(((uint64_t)q * q + ((uint64_t)1 << 31)) >> 32);
    uint32_t t4 = (uint32_t)(((uint64_t)q4 * K_INV24_Q32 + ((uint64_t)1 << 40)) >> 41);
    /* 1 - cos(delta) = delta^2/2 - delta^4/24 in Q43 (delta^2/2 in Q43 is q itself). */
    uint32_t cm1 = q - t4;
    /* delta^3 in Q47: d * q <= 8.95e18 < 2^64; <= 1.48e-5 * 2^47 = 2.08e9 < 2^32. */
    uint32_t c3 = (uint32_t)(((uint64_t)d * q + ((uint64_t)1 << 31)) >> 32);
    /* delta^3/6 in Q37: (Q47 * Q32) >> 42, product <= 1.5e18. */
    uint32_t t3 = (uint32_t)(((uint64_t)c3 * K_INV6_Q32 + ((uint64_t)1 << 41)) >> 42);
    /* delta^5 in Q57: c3 * q <= 5.5e18; <= 8.9e-9 * 2^57 = 1.29e9. /120 in Q37: >> 52. */
    uint32_t c5 = (uint32_t)(((uint64_t)c3 * q + ((uint64_t)1 << 31)) >> 32);
    uint32_t t5 = (uint32_t)(((uint64_t)c5 * K_INV120_Q32 + ((uint64_t)1 << 51)) >> 52);
    /* sin(delta) = delta - delta^3/6 + delta^5/120 in Q37, 0 <= sd < 2^32. */
    uint32_t sd = d - t3 + t5;

    uint32_t s_i = k_sin_q31[i];       /* Q31, <= 2^31 */
    uint32_t c_i = k_sin_q31[64u - i];
    uint32_t main_v = want_cos ? c_i : s_i;
    uint32_t other = want_cos ? s_i : c_i;
    /* sin(a + d) = S - S (1 - cos d) + C sin d;  cos(a + d) = C - C (1 - cos d) - S sin d.
     * other * sd: Q31 * Q37 = Q68, <= 2^31 * 3.37e9 = 7.3e18 < 2^63.
     * main * cm1: Q31 * Q43 = Q74, <= 2^31 * 2.65e9 = 5.7e18; >> 6 to Q68. */
    int64_t rot = (int64_t)((uint64_t)other * sd);
    int64_t shrink = (int64_t)(((uint64_t)main_v * cm1 + 32u) >> 6);
    int64_t corr68 = want_cos ? -rot - shrink : rot - shrink;   /* |corr68| <= 2^63 - 2^62 */
    /* Sum in Q36: main * 2^5 <= 2^36, |corr| / 2^32 <= 2^31; then round to Q30. */
    int64_t v36 = (int64_t)main_v * 32 + shr_rn64(corr68, 32u);
    int64_t v30 = shr_rn64(v36, 6u);
    if (v30 < 0) {
        v30 = 0;
    } else if (v30 > QS_Q30_ONE) {
        v30 = QS_Q30_ONE;
    }
    return (q1_30_t)v30;
}

q1_30_t qs_sin_q30(qs_bangle_t a)
{
    uint32_t u = a & 0x3FFFFFFFu;
    switch (a >> 30) {
    case 0u:
        return quarter(u, 0);
    case 1u:
        return quarter(u, 1);  /* sin(pi/2 + u) = cos(u) */
    case 2u:
        return -quarter(u, 0); /* sin(pi + u) = -sin(u) */
    default:
        return -quarter(u, 1); /* sin(3pi/2 + u) = -cos(u) */
    }
}

q1_30_t qs_cos_q30(qs_bangle_t a)
{
    return qs_sin_q30(a + ((uint32_t)1 << 30)); /* cos(a) = sin(a + pi/2); wraps mod 2^32 */
}

qs_bangle_t qs_acos_q30(q1_30_t x)
{
    if (x > QS_Q30_ONE) {
        x = QS_Q30_ONE;
    } else if (x < -QS_Q30_ONE) {
        x = -QS_Q30_ONE;
    }
    /* theta' = acos(|x|) in [0, pi/2] from the unit vector (c, s) = (|x|, sqrt(1 - x^2)). */
    uint32_t c = (uint32_t)(x < 0 ? -x : x);                    /* Q30, <= 2^30 */
    uint64_t n62 = (((uint64_t)1 << 60) - (uint64_t)c * c) << 2; /* (1 - c^2) in Q62, exact */
    uint32_t s = qs_isqrt64(n62);                              /* floor, Q31, <= 2^31 */
    if (n62 - (uint64_t)s * s > s) {
        s++; /* round to nearest: sqrt(n) >= s + 1/2 <=> n >= s^2 + s + 1 (n integer) */
    }
    uint32_t c31 = c << 1; /* Q31, <= 2^31 */
    /* Largest i in 0..63 with i*pi/128 <= theta', i.e. sin_i * c <= cos_i * s (tan monotone).
     * Products <= 2^62. i = 0 always qualifies. */
    uint32_t lo = 0;
    uint32_t hi = 63;
    while (lo < hi) {
        uint32_t mid = (lo + hi + 1u) >> 1;
        if ((uint64_t)k_sin_q31[mid] * c31 <= (uint64_t)k_sin_q31[64u - mid] * s) {
            lo = mid;
        } else {
            hi = mid - 1u;
        }
    }
    /* sin(delta) = s cos_i - c sin_i in Q62, delta = theta' - i*pi/128 in [0, pi/128] up to the
     * table rounding; each product <= 2^62, difference >= 0 and <= 0.0246 * 2^62. */
    int64_t sd62 = (int64_t)((uint64_t)s * k_sin_q31[64u - lo]) -
                   (int64_t)((uint64_t)c31 * k_sin_q31[lo]);
    /* asin(z) = z + z^3/6 + 3/40 z^5 (+ 5/112 z^7 < 2^-42 dropped), z in Q36: |z| < 1.7e9. */
    int64_t z = shr_rn64(sd62, 26u);
    int64_t z2 = shr_rn64(z * z, 36u);       /* z^2 < 2.9e18; z2 <= 4.2e7 */
    int64_t z3 = shr_rn64(z * z2, 36u);      /* < 7.1e16; z3 <= 1.0e6 */
    int64_t z5 = shr_rn64(z3 * z2, 36u);     /* < 4.3e13; z5 <= 610 */
    int64_t delta36 = z + shr_rn64(z3 * (int64_t)K_INV6_Q32, 32u) +
                      shr_rn64(z5 * (int64_t)K_3_40_Q32, 32u); /* <= 1.7e9 */
    /* radians (Q36) -> binary angle: delta36 * K / 2^38 with K = 2^34/(2pi); product < 4.7e18. */
    int64_t db = shr_rn64(delta36 * (int64_t)K_INV_TWOPI_Q34, 38u);
    int64_t th = (int64_t)lo * ((int64_t)1 << 24) + db;
    if (th < 0) {
        th = 0;
    } else if (th > ((int64_t)1 << 30)) {
        th = (int64_t)1 << 30;
    }
    /* acos(-v) = pi - acos(v) */
    return x < 0 ? ((uint32_t)1 << 31) - (uint32_t)th : (uint32_t)th;
}
