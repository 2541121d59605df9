/* SPDX-License-Identifier: MIT */
/* test_fixed.c - qshade/fixed.h against exact integer and double references.
 *
 * Exhaustive over 16-bit domains, dense (fixed-seed splitmix64) over 32-bit ones. Every test
 * asserts the bound stated in fixed.h and prints the max error it measured. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <inttypes.h>
#include <math.h>
#include <stdio.h>

#include "qshade/err.h"
#include "qshade/fixed.h"
#include "fixed/divlu.h" /* the 32-bit targets' algorithm, run here too */

#define TWO_PI 6.283185307179586476925286766559
#define ULP30 (1.0 / 1073741824.0) /* 2^-30 */

/* ---- fixed-seed PRNG ------------------------------------------------------------------ */
static uint64_t g_rng;

static uint64_t rnd64(void)
{
    uint64_t z = (g_rng += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static uint32_t rnd32(void)
{
    return (uint32_t)(rnd64() >> 32);
}

/* A random int32 whose magnitude is spread over all bit lengths (small values too). */
static int32_t rnd_i32_spread(void)
{
    uint64_t r = rnd64();
    unsigned sh = (unsigned)(r & 31u);
    uint32_t v = (uint32_t)(r >> 32) >> sh;
    return (r & 32u) ? (int32_t)(0u - v) : (int32_t)v;
}

static void seed(uint64_t s)
{
    g_rng = s;
}

static const int32_t k_limits[] = {
    INT32_MIN, INT32_MIN + 1, -1073741825, -1073741824, -1073741823, -65537, -65536, -65535,
    -46341, -46340, -32769, -32768, -3, -2, -1, 0, 1, 2, 3, 32767, 32768, 46340, 46341, 65535,
    65536, 65537, 1073741823, 1073741824, 1073741825, INT32_MAX - 1, INT32_MAX,
};
#define N_LIMITS (sizeof k_limits / sizeof k_limits[0])

static int32_t sat_ref(int64_t v)
{
    return v > INT32_MAX ? INT32_MAX : (v < INT32_MIN ? INT32_MIN : (int32_t)v);
}

/* round(num / 2^s) ties away from zero by C division (a different algorithm from fixed.c). */
static int64_t ref_shift_rn(int64_t num, int s)
{
    int64_t d = (int64_t)1 << s;
    int64_t q = num / d, r = num % d;
    if (2 * (r < 0 ? -r : r) >= d) {
        q += num < 0 ? -1 : 1;
    }
    return q;
}

/* ---- mul ------------------------------------------------------------------------------ */
static long double g_mul_err[2];

static void check_mul(int32_t a, int32_t b, int which)
{
    int s = which ? 30 : 16;
    int64_t p = (int64_t)a * b;
    int32_t want = sat_ref(ref_shift_rn(p, s));
    int32_t got = which ? qs_mul_q30(a, b) : qs_mul_q16(a, b);
    if (got != want) {
        fail_msg("qs_mul_q%d(%" PRId32 ", %" PRId32 ") = %" PRId32 ", want %" PRId32, s, a, b,
                 got, want);
    }
    long double exact = (long double)p / (long double)((int64_t)1 << s); /* 64-bit mantissa */
    if (exact > INT32_MIN && exact < INT32_MAX) {
        long double e = fabsl((long double)got - exact);
        assert_true(e <= 0.5L);
        if (e > g_mul_err[which]) {
            g_mul_err[which] = e;
        }
    }
}

static void test_mul(void **state)
{
    (void)state;
    for (int w = 0; w < 2; w++) {
        g_mul_err[w] = 0;
        for (size_t i = 0; i < N_LIMITS; i++) {
            for (size_t j = 0; j < N_LIMITS; j++) {
                check_mul(k_limits[i], k_limits[j], w);
            }
        }
        seed(0x1234u + (uint64_t)w);
        for (int k = 0; k < 12000000; k++) {
            check_mul(rnd_i32_spread(), rnd_i32_spread(), w);
        }
        for (int k = 0; k < 4000000; k++) {
            check_mul((int32_t)rnd32(), (int32_t)rnd32(), w);
        }
    }
    /* saturation */
    assert_int_equal(qs_mul_q16(INT32_MIN, INT32_MIN), INT32_MAX);
    assert_int_equal(qs_mul_q16(INT32_MIN, INT32_MAX), INT32_MIN);
    assert_int_equal(qs_mul_q30(INT32_MIN, INT32_MIN), INT32_MAX);
    assert_int_equal(qs_mul_q30(QS_Q30_ONE, -QS_Q30_ONE), -QS_Q30_ONE);
    assert_int_equal(qs_mul_q16(-1, 32768), -1); /* -0.5 ulp: tie away from zero */
    assert_int_equal(qs_mul_q16(1, 32768), 1);
    assert_int_equal(qs_mul_q16(1, 32767), 0);
    printf("qs_mul_q16: max err %.6Lf ulp (exact rn)\n", g_mul_err[0]);
    printf("qs_mul_q30: max err %.6Lf ulp (exact rn)\n", g_mul_err[1]);
}

/* ---- div / recip ---------------------------------------------------------------------- */
static long double g_div_err, g_recip_err;

static int32_t ref_div(int32_t a, int32_t b)
{
    if (b == 0) {
        return a > 0 ? INT32_MAX : (a < 0 ? INT32_MIN : 0);
    }
    int64_t num = (int64_t)a * 65536;
    int64_t q = num / b, r = num % b;
    int64_t ar = r < 0 ? -r : r, ab = b < 0 ? -(int64_t)b : b;
    if (2 * ar >= ab) {
        q += ((num < 0) != (b < 0)) ? -1 : 1;
    }
    return sat_ref(q);
}

static void check_div(int32_t a, int32_t b, int recip)
{
    int32_t got = recip ? qs_recip_q16(b) : qs_div_q16(a, b);
    int32_t want = ref_div(recip ? 65536 : a, b);
    if (got != want) {
        fail_msg("div(%" PRId32 ", %" PRId32 ") = %" PRId32 ", want %" PRId32, recip ? 65536 : a,
                 b, got, want);
    }
    if (b != 0) {
        long double exact = (long double)(recip ? 65536 : a) * 65536.0L / (long double)b;
        if (exact > INT32_MIN && exact < INT32_MAX) {
            long double e = fabsl((long double)got - exact);
            assert_true(e <= 0.5L);
            long double *m = recip ? &g_recip_err : &g_div_err;
            if (e > *m) {
                *m = e;
            }
        }
    }
}

static void test_div_recip(void **state)
{
    (void)state;
    for (size_t i = 0; i < N_LIMITS; i++) {
        for (size_t j = 0; j < N_LIMITS; j++) {
            check_div(k_limits[i], k_limits[j], 0);
        }
        check_div(0, k_limits[i], 1);
    }
    assert_int_equal(qs_div_q16(5, 0), INT32_MAX);
    assert_int_equal(qs_div_q16(-5, 0), INT32_MIN);
    assert_int_equal(qs_div_q16(0, 0), 0);
    assert_int_equal(qs_recip_q16(0), INT32_MAX);
    assert_int_equal(qs_div_q16(INT32_MIN, 65536), INT32_MIN); /* exact, not saturated */
    assert_int_equal(qs_div_q16(-32768, 1), INT32_MIN);
    assert_int_equal(qs_div_q16(32768, 1), INT32_MAX);
    assert_int_equal(qs_recip_q16(1), INT32_MAX);
    assert_int_equal(qs_recip_q16(-1), INT32_MIN);
    assert_int_equal(qs_recip_q16(2), INT32_MAX);    /* 2^31 saturates */
    assert_int_equal(qs_recip_q16(-2), INT32_MIN);   /* -2^31 is exact */
    assert_int_equal(qs_recip_q16(131072), 32768);
    seed(0xD1u);
    for (int k = 0; k < 12000000; k++) {
        check_div(rnd_i32_spread(), rnd_i32_spread(), 0);
    }
    for (int k = 0; k < 4000000; k++) {
        check_div((int32_t)rnd32(), (int32_t)rnd32(), 0);
    }
    for (int32_t x = -(1 << 20); x <= (1 << 20); x++) {
        check_div(0, x, 1);
    }
    for (int k = 0; k < 4000000; k++) {
        check_div(0, rnd_i32_spread(), 1);
    }
    printf("qs_div_q16: max err %.6Lf ulp (exact rn)\n", g_div_err);
    printf("qs_recip_q16: max err %.6Lf ulp (exact rn)\n", g_recip_err);
}

/* ---- isqrt ---------------------------------------------------------------------------- */
static void check_isqrt32(uint32_t x)
{
    uint64_t r = qs_isqrt32(x);
    if (r * r > x || (r + 1) * (r + 1) <= x) {
        fail_msg("qs_isqrt32(%" PRIu32 ") = %" PRIu64, x, r);
    }
}

static void check_isqrt64(uint64_t x)
{
    unsigned __int128 r = qs_isqrt64(x);
    if (r * r > x || (r + 1) * (r + 1) <= x) {
        fail_msg("qs_isqrt64(%" PRIu64 ") = %" PRIu64, x, (uint64_t)r);
    }
}

static void test_isqrt(void **state)
{
    (void)state;
    /* Exhaustive over 2^32 takes ~55 s under ASan+UBSan (it was run once: exact). Here: every
     * 16-bit input, every perfect square +-1, the top of the range and 10 M random. */
    for (uint32_t x = 0; x <= 0xFFFFu; x++) {
        check_isqrt32(x);
    }
    for (uint32_t r = 1; r <= 0xFFFFu; r++) {
        check_isqrt32(r * r - 1u);
        check_isqrt32(r * r);
        check_isqrt32(r * r + 1u);
    }
    for (uint32_t x = 0xFFFFFFFFu - 0xFFFFu; x != 0; x++) {
        check_isqrt32(x);
    }
    seed(0x5157u);
    for (int k = 0; k < 10000000; k++) {
        check_isqrt32(k & 1 ? rnd32() : rnd32() >> (rnd32() & 31u));
    }
    assert_int_equal(qs_isqrt32(0xFFFFFFFFu), 0xFFFF);

    for (uint64_t x = 0; x <= 0xFFFFu; x++) {
        check_isqrt64(x);
    }
    check_isqrt64(UINT64_MAX);
    check_isqrt64(UINT64_MAX - 1u);
    for (int k = 0; k < 1000000; k++) {
        uint64_t r = rnd32() >> (rnd32() & 31u);
        uint64_t sq = r * r;
        check_isqrt64(sq);
        check_isqrt64(sq + 1u);
        if (sq != 0) {
            check_isqrt64(sq - 1u);
        }
        check_isqrt64(rnd64() >> (rnd32() & 63u));
    }
    for (uint64_t r = 0xFFFFFFFFu - 1000u; r <= 0xFFFFFFFFu; r++) {
        check_isqrt64(r * r);
        check_isqrt64(r * r - 1u);
        check_isqrt64(r * r + 2u * r); /* (r+1)^2 - 1 */
    }
    assert_int_equal(qs_isqrt64(UINT64_MAX), 0xFFFFFFFFu);
    printf("qs_isqrt32/qs_isqrt64: exact (0 errors)\n");
}

/* ---- rsqrt ---------------------------------------------------------------------------- */
#define RSQRT_BOUND_ULP 0.51
static double g_rsqrt_err;

static void check_rsqrt(uint32_t x)
{
    uint32_t got = qs_rsqrt_q30(x);
    double want = 35184372088832.0 / sqrt((double)x); /* 2^45 / sqrt(x) */
    double e = fabs((double)got - want);
    if (e > RSQRT_BOUND_ULP) {
        fail_msg("qs_rsqrt_q30(%" PRIu32 ") = %" PRIu32 ", want %.4f (%.4f ulp)", x, got, want, e);
    }
    if (e > g_rsqrt_err) {
        g_rsqrt_err = e;
    }
}

static void test_rsqrt(void **state)
{
    (void)state;
    g_rsqrt_err = 0;
    for (uint32_t k = 1u << 12; k <= 0xFFFFu; k++) {
        check_rsqrt(k << 16);
        check_rsqrt((k << 16) | 0xFFFFu);
    }
    seed(0x7253u);
    for (int k = 0; k < 30000000; k++) {
        uint32_t x = rnd32();
        if (x >= (1u << 28)) {
            check_rsqrt(x);
        }
    }
    /* each table interval edge +-1 */
    for (uint32_t i = 64; i < 256; i++) {
        for (uint32_t dx = 0; dx < 4; dx++) {
            check_rsqrt((i << 24) + dx);
            check_rsqrt((i << 24) - 1u - dx);
            check_rsqrt(((i << 24) >> 2) + dx);
        }
    }
    check_rsqrt(0xFFFFFFFFu);
    assert_int_equal(qs_rsqrt_q30(1u << 28), 1u << 31);
    assert_int_equal(qs_rsqrt_q30(1u << 30), 1u << 30);
    assert_int_equal(qs_rsqrt_q30(0), 1u << 31);
    assert_int_equal(qs_rsqrt_q30((1u << 28) - 1u), 1u << 31);
    printf("qs_rsqrt_q30: max err %.4f ulp (2^%.2f abs; relative <= 2^%.2f)\n", g_rsqrt_err,
           log2(g_rsqrt_err * ULP30), log2(g_rsqrt_err / 536870912.0));
}

/* ---- sin / cos ------------------------------------------------------------------------ */
#define TRIG_BOUND_ULP 1.0
static double g_sin_err, g_cos_err, g_cos_small_err;

static void check_trig(uint32_t a)
{
    double th = (double)a * (TWO_PI / 4294967296.0);
    double s = (double)qs_sin_q30(a) - sin(th) * 1073741824.0;
    double c = (double)qs_cos_q30(a) - cos(th) * 1073741824.0;
    s = fabs(s);
    c = fabs(c);
    if (s > TRIG_BOUND_ULP || c > TRIG_BOUND_ULP) {
        fail_msg("angle %" PRIu32 ": sin err %.4f ulp, cos err %.4f ulp", a, s, c);
    }
    if (s > g_sin_err) {
        g_sin_err = s;
    }
    if (c > g_cos_err) {
        g_cos_err = c;
    }
}

static void test_sin_cos(void **state)
{
    (void)state;
    for (uint32_t k = 0; k <= 0xFFFFu; k++) {
        check_trig(k << 16);
    }
    seed(0x5C05u);
    for (int k = 0; k < 16000000; k++) {
        check_trig(rnd32());
    }
    /* tiny angles (|a| < 2^20 units = 1.5e-3 rad), both signs: cos must be right in absolute
     * terms (slerp coefficients). */
    for (uint32_t a = 0; a < (1u << 20); a++) {
        check_trig(a);
        check_trig(0u - a);
        double th = (double)a * (TWO_PI / 4294967296.0);
        double e = fabs((double)qs_cos_q30(a) - cos(th) * 1073741824.0);
        if (e > g_cos_small_err) {
            g_cos_small_err = e;
        }
    }
    /* table knots +-1 unit */
    for (uint32_t i = 0; i < 256; i++) {
        check_trig((i << 24) - 1u);
        check_trig((i << 24) + 1u);
    }
    assert_int_equal(qs_sin_q30(0), 0);
    assert_int_equal(qs_cos_q30(0), QS_Q30_ONE);
    assert_int_equal(qs_sin_q30(1u << 30), QS_Q30_ONE);
    assert_int_equal(qs_sin_q30(3u << 30), -QS_Q30_ONE);
    assert_int_equal(qs_cos_q30(1u << 31), -QS_Q30_ONE);
    assert_int_equal(qs_sin_q30(1u << 31), 0);
    printf("qs_sin_q30: max abs err %.4f ulp (2^%.2f)\n", g_sin_err, log2(g_sin_err * ULP30));
    printf("qs_cos_q30: max abs err %.4f ulp (2^%.2f); |angle| < 1.5e-3 rad: %.4f ulp\n",
           g_cos_err, log2(g_cos_err * ULP30), g_cos_small_err);
}

/* ---- acos ----------------------------------------------------------------------------- */
#define ACOS_BOUND_RAD 2.0e-9 /* < 1.4 units of the binary angle (2pi / 2^32 = 1.46e-9 rad) */
static double g_acos_err;

static uint32_t check_acos(int32_t x)
{
    uint32_t got = qs_acos_q30(x);
    double xd = (double)x / 1073741824.0;
    xd = xd > 1.0 ? 1.0 : (xd < -1.0 ? -1.0 : xd);
    double e = fabs((double)got * (TWO_PI / 4294967296.0) - acos(xd));
    if (e > ACOS_BOUND_RAD || got > (1u << 31)) {
        fail_msg("qs_acos_q30(%" PRId32 ") = %" PRIu32 ", err %.3g rad", x, got, e);
    }
    if (e > g_acos_err) {
        g_acos_err = e;
    }
    return got;
}

static void test_acos(void **state)
{
    (void)state;
    g_acos_err = 0;
    uint32_t prev = 0xFFFFFFFFu;
    for (int32_t k = -16384; k <= 16384; k++) {
        uint32_t a = check_acos(k * 65536);
        assert_true(a <= prev); /* non-increasing */
        prev = a;
    }
    seed(0xAC05u);
    for (int k = 0; k < 12000000; k++) {
        check_acos((int32_t)(rnd32() >> 1) - (1 << 30)); /* [-2^30, 2^30) */
    }
    /* dense next to +-1 where d acos / dx is large; monotone there too */
    uint32_t up = 0, dn = 1u << 31;
    for (int32_t j = 0; j < (1 << 19); j++) {
        uint32_t a = check_acos((1 << 30) - j);
        uint32_t b = check_acos(-(1 << 30) + j);
        assert_true(a >= up && b <= dn);
        up = a;
        dn = b;
    }
    for (int32_t j = -4096; j <= 4096; j++) {
        check_acos(j);
    }
    assert_int_equal(qs_acos_q30(QS_Q30_ONE), 0);
    assert_int_equal(qs_acos_q30(-QS_Q30_ONE), 1u << 31);
    assert_int_equal(qs_acos_q30(0), 1u << 30);
    assert_int_equal(qs_acos_q30(INT32_MAX), 0);
    assert_int_equal(qs_acos_q30(INT32_MIN), 1u << 31);
    check_acos(INT32_MAX);
    check_acos(INT32_MIN);
    printf("qs_acos_q30: max abs err %.3g rad (%.3f binary-angle units)\n", g_acos_err,
           g_acos_err / (TWO_PI / 4294967296.0));
}

/* ---- powi ----------------------------------------------------------------------------- */
static double g_pow_err, g_pow_err_n[1001];

static double pow_bound_ulp(uint32_t n)
{
    return n == 0 ? 0.0 : (double)(n - 1u) / 8.0 + 0.5;
}

static void check_powi(int32_t t, uint32_t n)
{
    int32_t got = qs_powi_q30(t, n);
    double td = (double)t / 1073741824.0;
    td = td < 0 ? 0 : (td > 1 ? 1 : td);
    double want = (n == 0 ? 1.0 : pow(td, (double)n)) * 1073741824.0;
    double e = fabs((double)got - want);
    if (e > pow_bound_ulp(n) + 1e-6) {
        fail_msg("qs_powi_q30(%" PRId32 ", %" PRIu32 ") = %" PRId32 ", want %.3f", t, n, got, want);
    }
    if (e > g_pow_err) {
        g_pow_err = e;
    }
    if (n <= 1000 && e > g_pow_err_n[n]) {
        g_pow_err_n[n] = e;
    }
}

static void test_powi(void **state)
{
    (void)state;
    static const uint32_t ns[] = {0, 1, 2, 3, 7, 8, 31, 32, 100, 255, 256, 999, 1000};
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        for (int32_t k = 0; k <= 65536; k++) {
            check_powi(k << 14, ns[i]);
        }
    }
    seed(0x9041u);
    for (int k = 0; k < 6000000; k++) {
        uint32_t n = 1u + rnd32() % 1000u;
        int32_t t = (int32_t)(rnd32() >> 2); /* [0, 2^30) */
        if (k & 1) {
            t = (1 << 30) - (int32_t)(rnd32() >> (12 + (rnd32() & 15u))); /* near 1 */
        }
        check_powi(t, n);
    }
    /* out-of-range t, 0^0, large n */
    assert_int_equal(qs_powi_q30(0, 0), QS_Q30_ONE);
    assert_int_equal(qs_powi_q30(-5, 0), QS_Q30_ONE);
    assert_int_equal(qs_powi_q30(-5, 3), 0);
    assert_int_equal(qs_powi_q30(INT32_MIN, 3), 0);
    assert_int_equal(qs_powi_q30(INT32_MAX, 1000), QS_Q30_ONE);
    assert_int_equal(qs_powi_q30(QS_Q30_ONE, 0xFFFFFFFFu), QS_Q30_ONE);
    check_powi(QS_Q30_ONE - 1, 0xFFFFFFFFu); /* (1 - 2^-30)^(2^32-1) = e^-4 */
    check_powi(QS_Q30_ONE - 1, 65535);
    check_powi(QS_Q30_ONE - 100, 65535);
    double worst1000 = 0;
    for (int n = 1; n <= 1000; n++) {
        if (g_pow_err_n[n] > worst1000) {
            worst1000 = g_pow_err_n[n];
        }
    }
    printf("qs_powi_q30: max abs err %.3f ulp (%.3g abs) over n <= 1000; n = 1000: %.3f ulp, "
           "n = 100: %.3f ulp, n = 8: %.3f ulp\n",
           worst1000, worst1000 * ULP30, g_pow_err_n[1000], g_pow_err_n[100], g_pow_err_n[8]);
}

/* ---- err names ------------------------------------------------------------------------ */
static void test_err_name(void **state)
{
    (void)state;
    assert_string_equal(qs_err_name(QS_OK), "QS_OK");
    assert_string_equal(qs_err_name(QS_EINVAL), "QS_EINVAL");
    assert_string_equal(qs_err_name(QS_ERANGE), "QS_ERANGE");
    assert_string_equal(qs_err_name(QS_ENOSPC), "QS_ENOSPC");
    assert_string_equal(qs_err_name(QS_EPROTO), "QS_EPROTO");
    assert_string_equal(qs_err_name(QS_EIO), "QS_EIO");
    assert_string_equal(qs_err_name(QS_ENOTSUP), "QS_ENOTSUP");
    assert_string_equal(qs_err_name(QS_EDEGEN), "QS_EDEGEN");
    assert_string_equal(qs_err_name(QS_EAUTH), "QS_EAUTH");
    assert_non_null(qs_err_name((qs_err)99));
}

/* qs_udiv64_32 and the 32-bit targets' divlu against the native 64-bit division: the edges
 * of the domain (hi = d - 1, d = 1, d = 2^32 - 1, powers of two, low words 0 and ~0) and 4M
 * random operands with d of every bit length. */
static void check_udiv(uint32_t hi, uint32_t lo, uint32_t d)
{
    uint64_t n = ((uint64_t)hi << 32) | lo;
    uint32_t q_ref = (uint32_t)(n / d), r_ref = (uint32_t)(n % d), r1, r2;
    uint32_t q1 = qs_divlu(hi, lo, d, &r1), q2 = qs_udiv64_32(hi, lo, d, &r2);
    if (q1 != q_ref || r1 != r_ref || q2 != q_ref || r2 != r_ref)
        fail_msg("udiv64_32(%08" PRIx32 "%08" PRIx32 ", %" PRIu32 "): %" PRIu32 " r %" PRIu32
                 " / %" PRIu32 " r %" PRIu32 ", expected %" PRIu32 " r %" PRIu32,
                 hi, lo, d, q1, r1, q2, r2, q_ref, r_ref);
}

static void test_udiv64_32(void **state)
{
    (void)state;
    static const uint32_t lows[] = {0u, 1u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFEu, 0xFFFFFFFFu};
    for (int b = 0; b < 32; b++) {
        uint32_t ds[3] = {1u << b, (1u << b) + 1u, b ? (1u << b) - 1u : 3u};
        for (int k = 0; k < 3; k++) {
            uint32_t d = ds[k] ? ds[k] : 1u;
            for (size_t j = 0; j < sizeof lows / sizeof lows[0]; j++) {
                check_udiv(0, lows[j], d);
                check_udiv(d - 1u, lows[j], d);
                check_udiv((d - 1u) / 2u, lows[j], d);
            }
        }
    }
    check_udiv(0xFFFFFFFEu, 0xFFFFFFFFu, 0xFFFFFFFFu);
    uint64_t x = 0x9E3779B97F4A7C15u;
    for (long i = 0; i < 4000000; i++) {
        x += 0x9E3779B97F4A7C15u; /* splitmix64 */
        uint64_t z = x;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
        z ^= z >> 31;
        uint32_t d = (uint32_t)z >> (uint32_t)(z >> 59); /* every bit length */
        if (d == 0) d = 1;
        uint32_t hi = (uint32_t)(z >> 32) % d;
        check_udiv(hi, (uint32_t)(z * 0x2545F4914F6CDD1Du >> 32), d);
    }
    qs_udiv64_32(1u, 2u, 3u, NULL); /* rem may be NULL */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mul),    cmocka_unit_test(test_div_recip),
        cmocka_unit_test(test_isqrt),  cmocka_unit_test(test_rsqrt),
        cmocka_unit_test(test_sin_cos), cmocka_unit_test(test_acos),
        cmocka_unit_test(test_powi),   cmocka_unit_test(test_err_name),
        cmocka_unit_test(test_udiv64_32),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
