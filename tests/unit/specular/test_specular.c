/* SPDX-License-Identifier: MIT */
/* test_spec.c - qshade/specular.h: every specular implementation against double t^n.
 *
 * Input format Q1.30: for n in {1, 2, 3, 10, 32, 100, 999, 1000} and every method (and "lut"
 * with the measured sizes 16..1024 plus unmeasured 100, 300 and 2000 entries), every
 * t = k << 14 (k = 0..65536, i.e. every Q1.16 value) plus 30000 random full-precision t
 * (fixed-seed splitmix64; half of them in the highlight [1 - 24/n, 1]):
 *   s(1) = 2^30 (also for t > 1), s(t <= 0) = 0, 0 <= s <= 2^30, non-decreasing in t on the
 *   grid (every method here is monotone as a formula), abs error <= the measured bound of
 *   qs_specular_bound (generated table); exact equals qs_powi_q30.
 * Also: the quotient helper's relative error, the table of "lut", setup errors (nothing
 * changed), names, and qs_specular_choose against a brute force over qs_specular_info. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qshade/specular.h"

#define ONE30 1073741824.0
#define NGRID 65537
#define NRAND 30000

static uint64_t g_rng;
static uint64_t rnd64(void)
{
    uint64_t z = (g_rng += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static const uint32_t k_ns[] = {1, 2, 3, 10, 32, 100, 999, 1000};
#define NN (sizeof k_ns / sizeof k_ns[0])

typedef struct {
    qs_spec_method m;
    uint32_t lut;
} cfg;

static const cfg k_cfgs[] = {
    {QS_SPEC_EXACT, 0},       {QS_SPEC_LUT, 16},         {QS_SPEC_LUT, 32},
    {QS_SPEC_LUT, 64},        {QS_SPEC_LUT, 100},        {QS_SPEC_LUT, 128},
    {QS_SPEC_LUT, 256},       {QS_SPEC_LUT, 300},        {QS_SPEC_LUT, 512},
    {QS_SPEC_LUT, 1024},      {QS_SPEC_LUT, 2000},       {QS_SPEC_COSK1_LIN, 0},
    {QS_SPEC_COSK2_LIN, 0},   {QS_SPEC_COSK3_LIN, 0},    {QS_SPEC_COSK4_LIN, 0},
    {QS_SPEC_COSK1_SQRT, 0},  {QS_SPEC_COSK2_SQRT, 0},   {QS_SPEC_COSK3_SQRT, 0},
    {QS_SPEC_COSK4_SQRT, 0},  {QS_SPEC_SCHLICK, 0},      {QS_SPEC_SCHLICK_MOD, 0},
    {QS_SPEC_POLY2, 0},       {QS_SPEC_POLY3, 0},        {QS_SPEC_POLY2_FIT, 0},
    {QS_SPEC_POLY3_FIT, 0},
};
#define NCFG (sizeof k_cfgs / sizeof k_cfgs[0])

static uint16_t g_lut[2000];
static double g_ref[NGRID];

static void test_exhaustive(void **state)
{
    (void)state;
    static int32_t rt[NRAND];
    static double rref[NRAND];
    for (size_t in = 0; in < NN; in++) {
        uint32_t n = k_ns[in];
        for (int k = 0; k < NGRID; k++) g_ref[k] = pow((double)((int64_t)k << 14) / ONE30, n);
        g_rng = 0x5bec0000u + n;
        int64_t wid = (int64_t)(24.0 * ONE30 / n);
        if (wid > (1 << 30)) wid = 1 << 30;
        for (int i = 0; i < NRAND; i++) {
            uint64_t r = rnd64();
            rt[i] = (i & 1) ? (int32_t)((1 << 30) - (int64_t)(r % (uint64_t)(wid + 1)))
                            : (int32_t)(r % ((1u << 30) + 1u));
            rref[i] = pow(rt[i] / ONE30, n);
        }
        for (size_t ic = 0; ic < NCFG; ic++) {
            const cfg *c = &k_cfgs[ic];
            qs_specular s;
            assert_int_equal(qs_specular_setup(&s, c->m, n, g_lut, c->lut), QS_OK);
            uint32_t bu;
            assert_int_equal(qs_specular_bound(c->m, n, c->lut, &bu), QS_OK);
            double bound = bu / (double)QS_SPEC_ERR_UNIT;
            /* fixed points */
            assert_int_equal(qs_specular_eval(&s, QS_Q30_ONE), QS_Q30_ONE);
            assert_int_equal(qs_specular_eval(&s, QS_Q30_ONE + 1), QS_Q30_ONE);
            assert_int_equal(qs_specular_eval(&s, INT32_MAX), QS_Q30_ONE);
            assert_int_equal(qs_specular_eval(&s, 0), 0);
            assert_int_equal(qs_specular_eval(&s, -1), 0);
            assert_int_equal(qs_specular_eval(&s, -QS_Q30_ONE), 0);
            assert_int_equal(qs_specular_eval(&s, INT32_MIN), 0);
            double emax = 0;
            q1_30_t prev = 0;
            for (int k = 0; k < NGRID; k++) {
                q1_30_t t = (q1_30_t)(k << 14);
                q1_30_t v = qs_specular_eval(&s, t);
                if (v < 0 || v > QS_Q30_ONE || v < prev) {
                    fail_msg("%s n=%u t=%d: s=%d (previous %d)", qs_specular_name(c->m), n,
                             t, v, prev);
                }
                prev = v;
                if (c->m == QS_SPEC_EXACT && v != qs_powi_q30(t, n))
                    fail_msg("exact n=%u t=%d differs from qs_powi_q30", n, t);
                double e = fabs(v / ONE30 - g_ref[k]);
                if (e > emax) emax = e;
                if (e > bound)
                    fail_msg("%s(%u) n=%u t=k<<14, k=%d: error %.6g/255 > bound %.6g/255",
                             qs_specular_name(c->m), c->lut, n, k, e * 255, bound * 255);
            }
            for (int i = 0; i < NRAND; i++) {
                q1_30_t v = qs_specular_eval(&s, rt[i]);
                double e = fabs(v / ONE30 - rref[i]);
                if (v < 0 || v > QS_Q30_ONE || e > bound)
                    fail_msg("%s(%u) n=%u t=%d: s=%d error %.6g/255 > bound %.6g/255",
                             qs_specular_name(c->m), c->lut, n, rt[i], v, e * 255, bound * 255);
                if (e > emax) emax = e;
            }
            if (n == 1000 || n == 10)
                printf("  %-12s %5u n=%-4u max abs error %9.5f/255 (bound %9.5f/255)\n",
                       qs_specular_name(c->m), c->lut, n, emax * 255, bound * 255);
        }
    }
}

/* random pairs t1 < t2 at full precision: s(t1) <= s(t2) for the methods whose every step is
 * monotone in integers (exact, lut, poly); cosk and schlick(-mod) within 2^-24 */
static void test_monotone_random(void **state)
{
    (void)state;
    g_rng = 77;
    for (size_t ic = 0; ic < NCFG; ic++) {
        const cfg *c = &k_cfgs[ic];
        int strict = c->m == QS_SPEC_EXACT || c->m == QS_SPEC_LUT ||
                     (c->m >= QS_SPEC_POLY2 && c->m <= QS_SPEC_POLY3_FIT);
        for (size_t in = 0; in < NN; in++) {
            qs_specular s;
            uint32_t n = k_ns[in];
            assert_int_equal(qs_specular_setup(&s, c->m, n, g_lut, c->lut), QS_OK);
            int64_t wid = (int64_t)(24.0 * ONE30 / n);
            if (wid > (1 << 30)) wid = 1 << 30;
            for (int i = 0; i < 4000; i++) {
                uint64_t r = rnd64();
                int32_t t1 = (int32_t)((1 << 30) - (int64_t)(r % (uint64_t)(wid + 1)));
                int32_t t2 = t1 + 1 + (int32_t)((r >> 40) & 0xFF);
                if (t2 > (1 << 30)) t2 = 1 << 30;
                q1_30_t a = qs_specular_eval(&s, t1), b = qs_specular_eval(&s, t2);
                if (b < a - (strict ? 0 : 64))
                    fail_msg("%s n=%u: s(%d) = %d > s(%d) = %d", qs_specular_name(c->m), n, t1,
                             a, t2, b);
            }
        }
    }
}

static void test_quotient(void **state)
{
    (void)state;
    g_rng = 5;
    double worst = 0;
    for (int i = 0; i < 2000000; i++) {
        uint64_t r = rnd64();
        uint64_t d = (rnd64() >> (22 + (r & 63) % 42)) | 1u; /* 1 .. < 2^42, all lengths */
        if (d >= ((uint64_t)1 << 42)) d >>= 1;
        uint32_t u = d <= (1u << 30) ? (uint32_t)(r % (d + 1)) : (uint32_t)(r % ((1u << 30) + 1u));
        uint32_t q = qs_spec_quot_(u, d);
        double exact = (double)u / (double)d * ONE30;
        double err = fabs(q - exact);
        assert_true(q <= (1u << 30));
        double rel = err > 2.0 ? (err - 2.0) / exact : 0.0; /* beyond 2 ulp of rounding */
        if (rel > worst) worst = rel;
        if (rel > ldexp(1.0, -25))
            fail_msg("quot(%u, %llu) = %u, exact %.3f", u, (unsigned long long)d, q, exact);
    }
    assert_int_equal(qs_spec_quot_(1u << 30, 1u << 30), 1u << 30);
    assert_int_equal(qs_spec_quot_(0, 12345), 0);
    printf("  quotient: max relative error beyond 2 ulp %.3g (2^%.1f)\n", worst,
           worst > 0 ? log2(worst) : -99.0);
}

static void test_lut_table(void **state)
{
    (void)state;
    for (size_t in = 0; in < NN; in++) {
        uint32_t n = k_ns[in];
        static const uint32_t sizes[] = {2, 3, 16, 255, 1024, 2000};
        for (size_t is = 0; is < sizeof sizes / sizeof sizes[0]; is++) {
            qs_specular s;
            assert_int_equal(qs_specular_setup(&s, QS_SPEC_LUT, n, g_lut, sizes[is]), QS_OK);
            assert_int_equal(s.last, sizes[is] - 1);
            assert_int_equal(g_lut[s.last], 1 << 15);
            for (uint32_t i = 1; i <= s.last; i++) assert_true(g_lut[i] >= g_lut[i - 1]);
            assert_true(s.t_lo > 0);
            assert_true(qs_powi_q30(s.t_lo, n) <= QS_SPEC_LUT_CUT_Q30);
            assert_true(qs_powi_q30(s.t_lo + 1, n) > QS_SPEC_LUT_CUT_Q30);
            assert_int_equal(qs_specular_eval(&s, s.t_lo), 0);
            assert_true(qs_specular_eval(&s, s.t_lo + 1) > 0);
        }
    }
    /* the largest table: 65536 entries, index arithmetic at its limits */
    static uint16_t big[QS_SPEC_LUT_MAX];
    qs_specular s;
    assert_int_equal(qs_specular_setup(&s, QS_SPEC_LUT, 1000, big, QS_SPEC_LUT_MAX), QS_OK);
    q1_30_t top = qs_specular_eval(&s, QS_Q30_ONE - 1); /* last interval, f < 1 */
    assert_true(top >= (q1_30_t)big[QS_SPEC_LUT_MAX - 2] << 15 && top <= QS_Q30_ONE);
    for (int32_t t = QS_Q30_ONE - 100000; t < QS_Q30_ONE; t += 7) {
        double e = fabs(qs_specular_eval(&s, t) / ONE30 - pow(t / ONE30, 1000));
        assert_true(e < 0.02 / 255);
    }
}

static void test_setup_errors(void **state)
{
    (void)state;
    qs_specular s, before;
    memset(&s, 0xA5, sizeof s);
    before = s;
    uint16_t lut[4] = {1, 2, 3, 4};
    assert_int_equal(qs_specular_setup(NULL, QS_SPEC_EXACT, 10, NULL, 0), QS_EINVAL);
    assert_int_equal(qs_specular_setup(&s, QS_SPEC_METHOD_COUNT, 10, NULL, 0), QS_EINVAL);
    assert_int_equal(qs_specular_setup(&s, (qs_spec_method)-1, 10, NULL, 0), QS_EINVAL);
    assert_int_equal(qs_specular_setup(&s, QS_SPEC_EXACT, 0, NULL, 0), QS_ERANGE);
    assert_int_equal(qs_specular_setup(&s, QS_SPEC_EXACT, 1001, NULL, 0), QS_ERANGE);
    assert_int_equal(qs_specular_setup(&s, QS_SPEC_LUT, 10, NULL, 16), QS_EINVAL);
    assert_int_equal(qs_specular_setup(&s, QS_SPEC_LUT, 10, lut, 1), QS_ERANGE);
    assert_int_equal(qs_specular_setup(&s, QS_SPEC_LUT, 10, lut, QS_SPEC_LUT_MAX + 1), QS_ERANGE);
    assert_int_equal(qs_specular_setup(&s, QS_SPEC_LUT, 0, lut, 4), QS_ERANGE);
    assert_memory_equal(&s, &before, sizeof s);
    assert_int_equal(lut[0], 1);
    assert_int_equal(lut[3], 4);
    /* every method at the ends of the n range */
    for (int m = 0; m < QS_SPEC_METHOD_COUNT; m++) {
        assert_int_equal(qs_specular_setup(&s, (qs_spec_method)m, 1, g_lut, 64), QS_OK);
        assert_int_equal(qs_specular_setup(&s, (qs_spec_method)m, 1000, g_lut, 64), QS_OK);
    }
}

static void test_names(void **state)
{
    (void)state;
    for (int m = 0; m < QS_SPEC_METHOD_COUNT; m++) {
        qs_spec_method p;
        const char *nm = qs_specular_name((qs_spec_method)m);
        assert_int_equal(qs_specular_parse(nm, &p), QS_OK);
        assert_int_equal(p, m);
    }
    qs_spec_method p = QS_SPEC_EXACT;
    assert_string_equal(qs_specular_name(QS_SPEC_METHOD_COUNT), "?");
    assert_string_equal(qs_specular_name(QS_SPEC_COSK3_SQRT), "cosk3-sqrt");
    assert_int_equal(qs_specular_parse("cosk3", &p), QS_EINVAL);
    assert_int_equal(qs_specular_parse("exactly", &p), QS_EINVAL);
    assert_int_equal(qs_specular_parse("", &p), QS_EINVAL);
    assert_int_equal(qs_specular_parse(NULL, &p), QS_EINVAL);
    assert_int_equal(qs_specular_parse("lut", NULL), QS_EINVAL);
    assert_int_equal(p, QS_SPEC_EXACT);
}

/* brute force: the cheapest (by the model's key) of every method and measured lut size */
static int brute_choose(uint32_t n, uint32_t max_err, qs_spec_cost model, qs_spec_choice *out)
{
    static const uint32_t sizes[] = {16, 32, 64, 128, 256, 512, 1024};
    int found = 0;
    uint32_t bk[3] = {0, 0, 0};
    for (int m = 0; m < QS_SPEC_METHOD_COUNT; m++) {
        for (size_t is = 0; is < (m == QS_SPEC_LUT ? 7u : 1u); is++) {
            qs_spec_choice c;
            assert_int_equal(qs_specular_info((qs_spec_method)m, n, sizes[is], &c), QS_OK);
            if (c.bound > max_err) continue;
            uint32_t key[3] = {model == QS_SPEC_COST_X86_LIT   ? c.cost_lit_x10
                               : model == QS_SPEC_COST_X86_ALL ? c.cost_all_x10
                                                               : c.lut_bytes,
                               model == QS_SPEC_COST_MEMORY ? c.cost_lit_x10 : c.lut_bytes,
                               c.bound};
            if (!found || key[0] < bk[0] || (key[0] == bk[0] && key[1] < bk[1]) ||
                (key[0] == bk[0] && key[1] == bk[1] && key[2] < bk[2])) {
                found = 1;
                memcpy(bk, key, sizeof bk);
                *out = c;
            }
        }
    }
    return found;
}

static void test_choose(void **state)
{
    (void)state;
    static const uint32_t errs[] = {1, 2, 3, 16, 64, 128, 256, 512, 1024, 2560, 5120, 12800,
                                    25600, 65280};
    for (uint32_t n = 1; n <= 1000; n += (n < 40 ? 1 : 37)) {
        for (size_t ie = 0; ie < sizeof errs / sizeof errs[0]; ie++) {
            for (int model = 0; model < QS_SPEC_COST_COUNT; model++) {
                qs_spec_choice got, want;
                memset(&got, 0, sizeof got);
                int ok = brute_choose(n, errs[ie], (qs_spec_cost)model, &want);
                qs_err e = qs_specular_choose(n, errs[ie], (qs_spec_cost)model, &got);
                if (!ok) {
                    assert_int_equal(e, QS_ERANGE);
                    continue;
                }
                assert_int_equal(e, QS_OK);
                assert_true(got.bound <= errs[ie]);
                assert_int_equal(got.method, want.method);
                assert_int_equal(got.lut_entries, want.lut_entries);
                /* the choice really meets the request when set up */
                qs_specular s;
                assert_int_equal(qs_specular_setup(&s, got.method, n, g_lut, got.lut_entries),
                                 QS_OK);
            }
        }
    }
    qs_spec_choice c;
    /* anything goes: on x86 the cheapest eval; exact is never needed at 1/255 */
    assert_int_equal(qs_specular_choose(1000, 65280, QS_SPEC_COST_X86_LIT, &c), QS_OK);
    assert_true(c.method != QS_SPEC_EXACT);
    assert_int_equal(qs_specular_choose(1000, 256, QS_SPEC_COST_MEMORY, &c), QS_OK);
    assert_int_equal(c.lut_bytes, 0); /* no table: exact (or a table-free method) */
    /* only exact meets 2/65280 */
    assert_int_equal(qs_specular_choose(500, 2, QS_SPEC_COST_X86_LIT, &c), QS_OK);
    assert_int_equal(c.method, QS_SPEC_EXACT);
    /* impossible or malformed requests: out unchanged */
    memset(&c, 0x5A, sizeof c);
    qs_spec_choice before = c;
    assert_int_equal(qs_specular_choose(100, 0, QS_SPEC_COST_X86_LIT, &c), QS_ERANGE);
    assert_int_equal(qs_specular_choose(0, 256, QS_SPEC_COST_X86_LIT, &c), QS_ERANGE);
    assert_int_equal(qs_specular_choose(1001, 256, QS_SPEC_COST_X86_LIT, &c), QS_ERANGE);
    assert_int_equal(qs_specular_choose(100, 256, QS_SPEC_COST_COUNT, &c), QS_EINVAL);
    assert_int_equal(qs_specular_choose(100, 256, QS_SPEC_COST_X86_LIT, NULL), QS_EINVAL);
    assert_memory_equal(&c, &before, sizeof c);
    uint32_t b;
    assert_int_equal(qs_specular_bound(QS_SPEC_LUT, 10, 15, &b), QS_ERANGE); /* < 16 */
    assert_int_equal(qs_specular_bound(QS_SPEC_LUT, 10, 100, &b), QS_OK);
    uint32_t b64;
    assert_int_equal(qs_specular_bound(QS_SPEC_LUT, 10, 64, &b64), QS_OK);
    assert_int_equal(b, b64); /* 100 entries: the bound of the 64-entry table */
    assert_int_equal(qs_specular_bound(QS_SPEC_METHOD_COUNT, 10, 0, &b), QS_EINVAL);
    assert_int_equal(qs_specular_bound(QS_SPEC_EXACT, 10, 0, NULL), QS_EINVAL);
    assert_int_equal(qs_specular_bound(QS_SPEC_EXACT, 1001, 0, &b), QS_ERANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_setup_errors), cmocka_unit_test(test_names),
        cmocka_unit_test(test_quotient),     cmocka_unit_test(test_lut_table),
        cmocka_unit_test(test_monotone_random), cmocka_unit_test(test_choose),
        cmocka_unit_test(test_exhaustive),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
