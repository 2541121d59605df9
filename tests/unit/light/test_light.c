/* SPDX-License-Identifier: MIT */
/* firmware/light: Q1.30 vectors (normalize, dot) and Blinn-Phong lighting against double. */
/* Build: cc ... -Ifirmware/include -Ifirmware/config -Itests/unit (test_rng.h) ... -lcmocka -lm */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qshade/light.h"
#include "qshade/vec.h"
#include "ref.h"
#include "test_rng.h"

#define ONE ((double)QS_Q30_ONE)
#define PI 3.14159265358979323846

/* uniform in [-2^30, 2^30] (rr's span must fit int32) */
static int32_t rq(void) { return (int32_t)((int64_t)(rnd() % (2u * (uint64_t)QS_Q30_ONE + 1u)) - QS_Q30_ONE); }

static void unit_d(const double a[3], double u[3])
{
    double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    for (int k = 0; k < 3; k++) u[k] = a[k] / l;
}
static double dot_d(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void test_normalize_exact_and_limits(void **state)
{
    (void)state;
    qs_vec3_q30 o;
    /* axis vectors of any length and sign: exactly +-1 */
    const int32_t ks[] = {1, -1, 3, 7, 1000, -65536, (1 << 29) + 1, 1 << 30, (1 << 30) + 1,
                          INT32_MAX - 1, INT32_MAX, INT32_MIN + 1, INT32_MIN};
    for (size_t i = 0; i < sizeof ks / sizeof ks[0]; i++)
        for (int a = 0; a < 3; a++) {
            int32_t v[3] = {0, 0, 0};
            v[a] = ks[i];
            assert_int_equal(qs_vec3_normalize_q30(v[0], v[1], v[2], &o), QS_OK);
            const int32_t got[3] = {o.x, o.y, o.z};
            for (int k = 0; k < 3; k++) assert_int_equal(got[k], k != a ? 0 : ks[i] > 0 ? QS_Q30_ONE : -QS_Q30_ONE);
        }
    for (int i = 0; i < 100000; i++) {
        int32_t k = (int32_t)rnd();
        if (k == 0) continue;
        assert_int_equal(qs_vec3_normalize_q30(0, k, 0, &o), QS_OK);
        assert_int_equal(o.y, k > 0 ? QS_Q30_ONE : -QS_Q30_ONE);
    }
    /* the zero vector: QS_EDEGEN, out untouched */
    o.x = 11, o.y = 22, o.z = 33;
    assert_int_equal(qs_vec3_normalize_q30(0, 0, 0, &o), QS_EDEGEN);
    assert_true(o.x == 11 && o.y == 22 && o.z == 33);
    /* int32 limits: within 2^-28 of the exact direction (1/sqrt 3 = 619925131.13 in Q1.30) */
    const int32_t lim[][3] = {{INT32_MIN, INT32_MIN, INT32_MIN}, {INT32_MAX, INT32_MAX, INT32_MAX},
                              {INT32_MAX, INT32_MIN, INT32_MAX}, {INT32_MIN, INT32_MAX, 0},
                              {INT32_MIN, 1, -1}, {1, 1, 1}, {-1, 1, -1}};
    for (size_t i = 0; i < sizeof lim / sizeof lim[0]; i++) {
        assert_int_equal(qs_vec3_normalize_q30(lim[i][0], lim[i][1], lim[i][2], &o), QS_OK);
        double d[3] = {lim[i][0], lim[i][1], lim[i][2]}, u[3];
        unit_d(d, u);
        const int32_t got[3] = {o.x, o.y, o.z};
        for (int k = 0; k < 3; k++) assert_true(fabs(got[k] - u[k] * ONE) <= 4.0);
    }
}

/* random vectors of every magnitude: within 2^-28 per component of double; n and n << k
 * (both exact in int32, |n| < 2^29) give the same bits */
static void test_normalize_random(void **state)
{
    (void)state;
    double worst = 0;
    for (int i = 0; i < 300000; i++) {
        int sh = (int)(rnd() % 32);
        int32_t v[3];
        for (int k = 0; k < 3; k++) v[k] = (int32_t)((int64_t)(int32_t)rnd() >> sh);
        qs_vec3_q30 o;
        if (!v[0] && !v[1] && !v[2]) continue;
        assert_int_equal(qs_vec3_normalize_q30(v[0], v[1], v[2], &o), QS_OK);
        double d[3] = {v[0], v[1], v[2]}, u[3];
        unit_d(d, u);
        const int32_t got[3] = {o.x, o.y, o.z};
        for (int k = 0; k < 3; k++) worst = fmax(worst, fabs(got[k] - u[k] * ONE));
        if (sh < 3) continue;
        /* scale invariance */
        int32_t m = 0;
        for (int k = 0; k < 3; k++) v[k] >>= 2, m |= v[k] < 0 ? -v[k] : v[k];
        if (m == 0) continue;
        qs_vec3_normalize_q30(v[0], v[1], v[2], &o);
        for (int s = 1; s < 31 && ((int64_t)m << s) < ((int64_t)1 << 29); s++) {
            qs_vec3_q30 p;
            assert_int_equal(qs_vec3_normalize_q30(v[0] * (1 << s), v[1] * (1 << s), v[2] * (1 << s), &p), QS_OK);
            assert_true(p.x == o.x && p.y == o.y && p.z == o.z);
        }
    }
    assert_true(worst <= 4.0); /* measured 2.35 */
}

static void test_dot(void **state)
{
    (void)state;
    const qs_vec3_q30 x = {QS_Q30_ONE, 0, 0}, y = {0, QS_Q30_ONE, 0}, nx = {-QS_Q30_ONE, 0, 0};
    assert_int_equal(qs_vec3_dot_q30(&x, &x), QS_Q30_ONE);
    assert_int_equal(qs_vec3_dot_q30(&x, &y), 0);
    assert_int_equal(qs_vec3_dot_q30(&x, &nx), -QS_Q30_ONE);
    const qs_vec3_q30 h = {QS_Q30_ONE / 2, QS_Q30_ONE / 4, -QS_Q30_ONE / 8};
    assert_int_equal(qs_vec3_dot_q30(&h, &h), QS_Q30_ONE / 4 + QS_Q30_ONE / 16 + QS_Q30_ONE / 64);
    /* 1 * 2^-30 * 2^29: half an ulp rounds up */
    const qs_vec3_q30 tiny = {1, 0, 0}, half = {1 << 29, 0, 0}, less = {(1 << 29) - 1, 0, 0};
    assert_int_equal(qs_vec3_dot_q30(&tiny, &half), 1);
    assert_int_equal(qs_vec3_dot_q30(&tiny, &less), 0);
    /* |a|, |b| <= 2: results beyond int32 saturate */
    const qs_vec3_q30 big = {INT32_MAX, INT32_MAX, INT32_MAX}, nbig = {INT32_MIN, INT32_MIN, INT32_MIN};
    assert_int_equal(qs_vec3_dot_q30(&big, &big), INT32_MAX);
    assert_int_equal(qs_vec3_dot_q30(&nbig, &nbig), INT32_MAX);
    assert_int_equal(qs_vec3_dot_q30(&big, &nbig), INT32_MIN);
    for (int i = 0; i < 200000; i++) {
        qs_vec3_q30 a = {rq(), rq(), rq()}, b = {rq(), rq(), rq()};
        double exact = ((double)a.x * b.x + (double)a.y * b.y + (double)a.z * b.z) / ONE;
        double got = qs_vec3_dot_q30(&a, &b);
        if (exact > INT32_MAX) exact = INT32_MAX;
        if (exact < INT32_MIN) exact = INT32_MIN;
        assert_true(fabs(got - exact) <= 0.51);
        assert_int_equal(qs_vec3_dot_q30(&a, &b), qs_vec3_dot_q30(&b, &a));
    }
}

/* qs_vec3_triple_sign_i32 against __int128 (host only): the extremes (every component
 * INT32_MIN / INT32_MAX / 0 / +-1, where the terms reach 2^93), random vectors at every
 * scale, and near-coplanar triples whose product is a few units (the signs a cull relies on). */
static int triple_ref(const int32_t a[3], const int32_t b[3], const int32_t c[3])
{
    const __int128 t = (__int128)a[0] * ((__int128)b[1] * c[2] - (__int128)b[2] * c[1]) +
                       (__int128)a[1] * ((__int128)b[2] * c[0] - (__int128)b[0] * c[2]) +
                       (__int128)a[2] * ((__int128)b[0] * c[1] - (__int128)b[1] * c[0]);
    return t < 0 ? -1 : t > 0;
}

static void test_triple_sign(void **state)
{
    (void)state;
    static const int32_t ext[] = {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX};
    int32_t a[3], b[3], c[3];
    for (int i = 0; i < 200000; i++) {
        for (int k = 0; k < 3; k++) {
            a[k] = ext[rnd() % 7], b[k] = ext[rnd() % 7], c[k] = ext[rnd() % 7];
            if (i & 1) c[k] = (int32_t)rnd(); /* one vector random */
        }
        assert_int_equal(qs_vec3_triple_sign_i32(a, b, c), triple_ref(a, b, c));
    }
    int nonzero = 0;
    for (int i = 0; i < 200000; i++) {
        const int sh = (int)(rnd() % 32);
        for (int k = 0; k < 3; k++)
            a[k] = (int32_t)rnd() >> sh, b[k] = (int32_t)rnd() >> sh, c[k] = (int32_t)rnd() >> sh;
        if (i % 3 == 0) /* c = a + b + a small offset: nearly coplanar with the origin */
            for (int k = 0; k < 3; k++)
                c[k] = (int32_t)(((int64_t)a[k] + b[k]) / 2 + (int64_t)(rnd() % 3) - 1);
        const int r = triple_ref(a, b, c);
        nonzero += r != 0;
        assert_int_equal(qs_vec3_triple_sign_i32(a, b, c), r);
        assert_int_equal(qs_vec3_triple_sign_i32(b, c, a), r);  /* cyclic: the same */
        assert_int_equal(qs_vec3_triple_sign_i32(b, a, c), -r); /* odd: negated */
    }
    assert_true(nonzero > 100000);
    const int32_t x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1}, mz[3] = {0, 0, -1};
    assert_int_equal(qs_vec3_triple_sign_i32(x, y, z), 1);
    assert_int_equal(qs_vec3_triple_sign_i32(x, y, mz), -1);
    assert_int_equal(qs_vec3_triple_sign_i32(x, x, z), 0);
}

static void test_light_set(void **state)
{
    (void)state;
    qs_light L;
    const int32_t z[3] = {0, 0, 5}, x[3] = {123, 0, 0}, zero[3] = {0, 0, 0}, nz[3] = {0, 0, -1};
    assert_int_equal(qs_light_set(&L, z, z), QS_OK);
    assert_true(L.l.z == QS_Q30_ONE && L.v.z == QS_Q30_ONE && L.h.z == QS_Q30_ONE);
    assert_true(L.l.x == 0 && L.l.y == 0 && L.h.x == 0 && L.h.y == 0);
    assert_int_equal(qs_light_set(&L, x, z), QS_OK);
    assert_int_equal(L.l.x, QS_Q30_ONE);
    assert_int_equal(L.v.z, QS_Q30_ONE);
    assert_int_equal(L.h.y, 0);
    assert_in_range(L.h.x, 759250125 - 4, 759250125 + 4); /* 2^30 / sqrt 2 = 759250124.99 */
    assert_in_range(L.h.z, 759250125 - 4, 759250125 + 4);
    /* refusals leave the light as it was (l opposite v in general: test_opposite_exact) */
    qs_light keep = L;
    assert_int_equal(qs_light_set(&L, zero, z), QS_EDEGEN);
    assert_int_equal(qs_light_set(&L, z, zero), QS_EDEGEN);
    assert_int_equal(qs_light_set(&L, nz, z), QS_EDEGEN);
    assert_int_equal(qs_light_set(&L, z, nz), QS_EDEGEN);
    assert_memory_equal(&keep, &L, sizeof L);
    assert_int_equal(qs_light_set(NULL, z, z), QS_EINVAL);
    assert_int_equal(qs_light_set(&L, NULL, z), QS_EINVAL);
    assert_int_equal(qs_light_set(&L, z, NULL), QS_EINVAL);
    /* random, any scale: l and v within 2^-28 of double, h within (1 + 2 / |l + v|) 2^-28
     * (measured: error * |l + v| <= 5.1 units) */
    for (int i = 0; i < 50000; i++) {
        int32_t l[3], v[3];
        int sl = (int)(rnd() % 20), sv = (int)(rnd() % 20);
        for (int k = 0; k < 3; k++) l[k] = (int32_t)rnd() >> sl, v[k] = (int32_t)rnd() >> sv;
        if (!(l[0] | l[1] | l[2]) || !(v[0] | v[1] | v[2])) continue;
        double ld[3] = {l[0], l[1], l[2]}, vd[3] = {v[0], v[1], v[2]}, lu[3], vu[3], hs[3], hu[3];
        unit_d(ld, lu), unit_d(vd, vu);
        for (int k = 0; k < 3; k++) hs[k] = lu[k] + vu[k];
        if (dot_d(hs, hs) < 1e-4) continue; /* near l = -v: test_opposite_exact */
        assert_int_equal(qs_light_set(&L, l, v), QS_OK);
        unit_d(hs, hu);
        /* h = (l + v) / |l + v| from the rounded l and v: its error grows as 1 / |l + v| */
        const qs_vec3_q30 *g[3] = {&L.l, &L.v, &L.h};
        const double *w[3] = {lu, vu, hu}, tol[3] = {4.0, 4.0, 4.0 + 8.0 / sqrt(dot_d(hs, hs))};
        for (int j = 0; j < 3; j++) {
            double e = fmax(fabs(g[j]->x - w[j][0] * ONE), fmax(fabs(g[j]->y - w[j][1] * ONE), fabs(g[j]->z - w[j][2] * ONE)));
            assert_true(e <= tol[j]);
        }
    }
}

/* "l opposite v" (light.h) decided the same way by the firmware and the double reference
 * (sim/ref.c, an independent 128-bit test) on every case: the reported ones, every pair of
 * small vectors, the int32 limits and random pairs near the boundary at every scale; where
 * both accept, h within 2^-18 rad of the reference's. */
static int light_case(const int32_t l[3], const int32_t v[3], double *h_err)
{
    qs_light L;
    double lu[3], vu[3], hu[3];
    const qs_err e = qs_light_set(&L, l, v);
    const int r = qsim_ref_dirs(l, v, lu, vu, hu);
    if ((e == QS_OK) != (r == 0))
        fail_msg("l (%d %d %d) v (%d %d %d): firmware %d, reference %d", l[0], l[1], l[2], v[0], v[1], v[2], (int)e, r);
    if (e != QS_OK) {
        assert_int_equal(e, QS_EDEGEN);
        return 0;
    }
    const double g[3] = {L.h.x / ONE, L.h.y / ONE, L.h.z / ONE};
    const double c[3] = {g[1] * hu[2] - g[2] * hu[1], g[2] * hu[0] - g[0] * hu[2], g[0] * hu[1] - g[1] * hu[0]};
    const double err = sqrt(dot_d(c, c)) + fabs(sqrt(dot_d(g, g)) - 1.0);
    if (err > *h_err) *h_err = err;
    return 1;
}

static void test_opposite_exact(void **state)
{
    (void)state;
    double h_err = 0;
    long accepted = 0, refused = 0, n = 0;
    /* the reported cases: odd components after normalization used to pass */
    const int32_t rep[5][2][3] = {{{1, 1, 1}, {-1, -1, -1}},
                                 {{3, 5, 7}, {-3, -5, -7}},
                                 {{2, 3, 6}, {-2, -3, -6}},
                                 {{1, 1, 0}, {-1, -1, 0}},
                                 {{INT32_MIN, INT32_MIN, INT32_MIN}, {INT32_MAX, INT32_MAX, INT32_MAX}}};
    qs_light L;
    for (int i = 0; i < 5; i++) {
        assert_int_equal(qs_light_set(&L, rep[i][0], rep[i][1]), QS_EDEGEN);
        assert_int_equal(qs_light_set(&L, rep[i][1], rep[i][0]), QS_EDEGEN);
    }
    /* every pair of vectors with components in [-3, 3] */
    for (int a = 0; a < 343; a++)
        for (int b = 0; b < 343; b++) {
            const int32_t l[3] = {a % 7 - 3, a / 7 % 7 - 3, a / 49 - 3}, v[3] = {b % 7 - 3, b / 7 % 7 - 3, b / 49 - 3};
            int ok = light_case(l, v, &h_err);
            accepted += ok, refused += !ok, n++;
        }
    /* the int32 limits: components from {INT32_MIN, -INT32_MAX, -1, 0, 1, INT32_MAX} */
    const int32_t lim[6] = {INT32_MIN, -INT32_MAX, -1, 0, 1, INT32_MAX};
    for (int a = 0; a < 216; a++)
        for (int b = 0; b < 216; b++) {
            const int32_t l[3] = {lim[a % 6], lim[a / 6 % 6], lim[a / 36]}, v[3] = {lim[b % 6], lim[b / 6 % 6], lim[b / 36]};
            int ok = light_case(l, v, &h_err);
            accepted += ok, refused += !ok, n++;
        }
    /* random pairs near v = -l: v = -s l + a perturbation of relative size 2^-12 .. 2^-4 */
    for (int i = 0; i < 200000; i++) {
        int32_t l[3], v[3];
        const int sh = (int)(rnd() % 28);
        for (int k = 0; k < 3; k++) l[k] = (int32_t)rnd() >> sh;
        if (!(l[0] | l[1] | l[2])) continue;
        const int pe = 4 + (int)(rnd() % 9);
        for (int k = 0; k < 3; k++) {
            int64_t p = ((int64_t)(int32_t)rnd() >> (sh + pe));
            int64_t w = -(int64_t)l[k] + p;
            v[k] = (int32_t)(w > INT32_MAX ? INT32_MAX : w < INT32_MIN ? INT32_MIN : w);
        }
        int ok = light_case(l, v, &h_err);
        accepted += ok, refused += !ok, n++;
    }
    printf("light: %ld pairs, %ld refused as opposite, %ld accepted, h within %.3g rad of the reference\n", n, refused,
           accepted, h_err);
    assert_true(refused > 1000 && accepted > 100000); /* both sides of the boundary exercised */
    assert_true(h_err <= 1.0 / (1 << 18));
}

static void test_material_set(void **state)
{
    (void)state;
    qs_material m;
    const uint8_t c[3] = {1, 2, 3};
    static const qs_specular dummy;
    assert_int_equal(qs_material_set(&m, 0, 65536, 0, 1, c), QS_OK);
    assert_true(m.ka == 0 && m.kd == 65536 && m.ks == 0 && m.n == 1);
    assert_memory_equal(m.rgb, c, 3);
    m.spec = &dummy;
    assert_int_equal(qs_material_set(&m, 65536, 0, 65536, 1000, c), QS_OK);
    assert_true(m.ka == 65536 && m.kd == 0 && m.ks == 65536 && m.n == 1000);
    assert_null(m.spec); /* reset */
    qs_material keep = m;
    const int32_t bad[][4] = {{-1, 0, 0, 1}, {65537, 0, 0, 1}, {0, -1, 0, 1}, {0, 65537, 0, 1},
                              {0, 0, -1, 1}, {0, 0, 65537, 1}, {INT32_MIN, 0, 0, 1},
                              {0, 0, INT32_MAX, 1}, {0, 0, 0, 0}, {0, 0, 0, 1001}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(qs_material_set(&m, bad[i][0], bad[i][1], bad[i][2], (uint32_t)bad[i][3], c), QS_ERANGE);
        assert_memory_equal(&keep, &m, sizeof m);
    }
    assert_int_equal(qs_material_set(&m, 0, 0, 0, 65536u + 32u, c), QS_ERANGE); /* not n mod 2^16 */
    assert_int_equal(qs_material_set(&m, 0, 0, 0, UINT32_MAX, c), QS_ERANGE);
    assert_int_equal(qs_material_set(&m, 0, 0, 0, 1, NULL), QS_EINVAL);
    assert_int_equal(qs_material_set(NULL, 0, 0, 0, 1, c), QS_EINVAL);
    assert_memory_equal(&keep, &m, sizeof m);
}

/* exact values of the terms, the combination and its clamp */
static void test_terms_exact(void **state)
{
    (void)state;
    qs_material m;
    const uint8_t white[3] = {255, 255, 255}, c[3] = {200, 100, 0};
    int32_t d, s;
    assert_int_equal(qs_material_set(&m, 13107, 52429, 65536, 2, white), QS_OK);
    qs_light_terms(&m, QS_Q30_ONE, QS_Q30_ONE, &d, &s);
    assert_int_equal(d, 1 << 24); /* 0.2 + 0.8 = 13107 + 52429 = 65536 */
    assert_int_equal(s, 1 << 24);
    qs_light_terms(&m, QS_Q30_ONE / 2, QS_Q30_ONE / 2, &d, &s);
    assert_int_equal(d, 13107 * 256 + 52429 * 128);
    assert_int_equal(s, 1 << 22); /* 0.5^2 */
    qs_light_terms(&m, -QS_Q30_ONE, -5, &d, &s); /* back-facing: ambient, no highlight */
    assert_int_equal(d, 13107 * 256);
    assert_int_equal(s, 0);
    uint32_t out[3];
    const uint32_t wq[3] = {255u << 16, 255u << 16, 255u << 16}, cq[3] = {200u << 16, 100u << 16, 0};
    qs_light_combine(wq, 1 << 24, 0, out);
    assert_true(out[0] == 255u << 16 && out[1] == 255u << 16 && out[2] == 255u << 16);
    qs_light_combine(wq, 1 << 25, 1 << 24, out); /* 510 + 255: clamped */
    assert_int_equal(out[0], 255u << 16);
    qs_light_combine(cq, 1 << 23, 0, out);
    assert_true(out[0] == 100u << 16 && out[1] == 50u << 16 && out[2] == 0);
    qs_light_combine(cq, 0, 1 << 22, out); /* 255 / 4 everywhere */
    assert_true(out[0] == 4177920u && out[1] == 4177920u && out[2] == 4177920u);
    /* a zero normal is ambient only: 200 * 0.2 = 39.9998 */
    qs_light L;
    const int32_t zd[3] = {0, 0, 1};
    assert_int_equal(qs_light_set(&L, zd, zd), QS_OK);
    assert_int_equal(qs_material_set(&m, 13107, 52429, 65536, 2, c), QS_OK);
    qs_light_normal(&L, &m, 0, 0, 0, out);
    assert_true(out[0] == 200u * 13107u && out[1] == 100u * 13107u && out[2] == 0);
    qs_light_normal_terms(&L, &m, 0, 0, 0, &d, &s);
    assert_true(d == 13107 * 256 && s == 0);
    /* facing light and viewer: C + 255 clamped; any scale of the normal */
    qs_light_normal(&L, &m, 0, 0, 3, out);
    assert_true(out[0] == 255u << 16 && out[2] == 255u << 16);
    qs_light_normal_terms(&L, &m, 0, 0, INT32_MAX, &d, &s);
    assert_true(d == 1 << 24 && s == 1 << 24);
}

/* qs_light_normal and _terms against double Blinn-Phong: random lights, materials (n up to
 * 1000) and normals, half of them close to H (highlights). Tolerance: 2^-6 of an 8-bit step
 * unrounded (measured 0.0006), 1 step after rounding; terms within 2^-16 (Q8.24). */
static void test_against_double(void **state)
{
    (void)state;
    double worst = 0;
    for (int it = 0; it < 100000; it++) {
        int32_t l[3], v[3], nn[3];
        for (int k = 0; k < 3; k++) l[k] = rr(-100000, 100000), v[k] = rr(-100000, 100000);
        l[2] = rr(1, 100000), v[2] = rr(1, 100000);
        qs_light L;
        qs_material m;
        assert_int_equal(qs_light_set(&L, l, v), QS_OK);
        const uint8_t c[3] = {(uint8_t)rr(0, 255), (uint8_t)rr(0, 255), (uint8_t)rr(0, 255)};
        uint32_t n = it % 4 == 0 ? 1000u : (uint32_t)rr(1, 1000);
        assert_int_equal(qs_material_set(&m, rr(0, 65536), rr(0, 65536), rr(0, 65536), n, c), QS_OK);
        double ld[3] = {l[0], l[1], l[2]}, vd[3] = {v[0], v[1], v[2]}, lu[3], vu[3], hs[3], hu[3];
        unit_d(ld, lu), unit_d(vd, vu);
        for (int k = 0; k < 3; k++) hs[k] = lu[k] + vu[k];
        unit_d(hs, hu);
        double sc = rd(500, 16000);
        for (int k = 0; k < 3; k++)
            nn[k] = it % 2 ? rr(-16384, 16384) : (int32_t)lround((hu[k] + rd(-0.02, 0.02)) * sc);
        if (!nn[0] && !nn[1] && !nn[2]) continue;
        double nd[3] = {nn[0], nn[1], nn[2]}, nu[3];
        unit_d(nd, nu);
        double nl = fmax(0, dot_d(nu, lu)), nh = fmax(0, dot_d(nu, hu));
        double ka = m.ka / 65536.0, kd = m.kd / 65536.0, ks = m.ks / 65536.0;
        uint32_t out[3];
        int32_t dq, sq;
        qs_light_normal(&L, &m, nn[0], nn[1], nn[2], out);
        qs_light_normal_terms(&L, &m, nn[0], nn[1], nn[2], &dq, &sq);
        assert_true(fabs(dq - (ka + kd * nl) * 16777216.0) <= 256.0);
        assert_true(fabs(sq - ks * pow(nh, n) * 16777216.0) <= 256.0);
        for (int k = 0; k < 3; k++) {
            double ref = fmin(fmax(c[k] / 255.0 * (ka + kd * nl) + ks * pow(nh, n), 0), 1) * 255;
            double got = out[k] / 65536.0;
            worst = fmax(worst, fabs(got - ref));
            long r = (long)((out[k] + 32768u) >> 16) - lround(ref);
            assert_true(r >= -1 && r <= 1);
        }
    }
    assert_true(worst <= 1.0 / 64);
}

/* turning the normal away from L (diffuse only) or from H (specular only) never brightens;
 * more kd or ks never darkens, a larger n never widens the highlight */
static void test_monotonic(void **state)
{
    (void)state;
    qs_light L;
    qs_material dm, sm;
    const int32_t l[3] = {-26214, 32768, 65536}, v[3] = {0, 0, 65536};
    const uint8_t c[3] = {230, 190, 140};
    assert_int_equal(qs_light_set(&L, l, v), QS_OK);
    assert_int_equal(qs_material_set(&dm, 6554, 58982, 0, 1, c), QS_OK);
    assert_int_equal(qs_material_set(&sm, 0, 0, 65536, 50, c), QS_OK);
    const qs_vec3_q30 *axis[2] = {&L.l, &L.h};
    const qs_material *mats[2] = {&dm, &sm};
    for (int a = 0; a < 2; a++) {
        /* a unit vector p perpendicular to the axis u, then n(t) = cos t u + sin t p */
        double u[3] = {axis[a]->x / ONE, axis[a]->y / ONE, axis[a]->z / ONE}, q[3] = {1, 0, 0}, p[3];
        double d = dot_d(u, q);
        for (int k = 0; k < 3; k++) p[k] = q[k] - d * u[k];
        unit_d(p, p);
        uint32_t prev[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX};
        for (int deg = 0; deg <= 180; deg++) {
            double t = deg * PI / 180;
            int32_t n[3];
            for (int k = 0; k < 3; k++) n[k] = (int32_t)lround((cos(t) * u[k] + sin(t) * p[k]) * 16384);
            uint32_t out[3];
            qs_light_normal(&L, mats[a], n[0], n[1], n[2], out);
            for (int k = 0; k < 3; k++) assert_true(out[k] <= prev[k]), prev[k] = out[k];
        }
        assert_int_equal(prev[0], a == 0 ? 230u * 6554u : 0u); /* at 180 deg: ambient only */
    }
    /* in the coefficients and the cosines */
    for (int i = 0; i < 20000; i++) {
        q1_30_t nl = rq(), nh = rr(0, QS_Q30_ONE - 1);
        q16_16_t k1 = rr(0, 65536), k2 = rr(k1, 65536);
        uint32_t n1 = (uint32_t)rr(1, 999), n2 = (uint32_t)rr((int32_t)n1 + 1, 1000);
        qs_material a, b;
        int32_t da, sa, db, sb;
        qs_material_set(&a, k1, k1, k1, n1, c), qs_material_set(&b, k1, k2, k2, n2, c);
        qs_light_terms(&a, nl, nh, &da, &sa);
        qs_light_terms(&b, nl, nh, &db, &sb);
        assert_true(db >= da);
        qs_material_set(&b, k1, k1, k1, n2, c);
        qs_light_terms(&b, nl, nh, &db, &sb);
        assert_true(sb <= sa);
        q1_30_t nl2 = nl + rr(0, QS_Q30_ONE - (nl > 0 ? nl : 0)), nh2 = nh + rr(0, QS_Q30_ONE - nh);
        qs_light_terms(&a, nl2, nh2, &db, &sb);
        assert_true(db >= da && sb >= sa);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_normalize_exact_and_limits),
        cmocka_unit_test(test_normalize_random),
        cmocka_unit_test(test_dot),
        cmocka_unit_test(test_triple_sign),
        cmocka_unit_test(test_light_set),
        cmocka_unit_test(test_opposite_exact),
        cmocka_unit_test(test_material_set),
        cmocka_unit_test(test_terms_exact),
        cmocka_unit_test(test_against_double),
        cmocka_unit_test(test_monotonic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
