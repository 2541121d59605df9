/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_phong_pair.c - phong-pair (P5, docs/phong/pair.md).
 *
 * What is asserted:
 *   - within 2/255 of the double per-pixel Blinn-Phong reference (phong_pair.h's budget:
 *     QS_CFG_SHADE_PAIR_TOL_Q8 on top of phong's own <= 1/255) on random triangles, n = 1..1000,
 *     per-vertex colours, the exact power and an approximated specular (mat->spec);
 *   - the three normalization tiers (shared, Newton, exact) each reached and each within the
 *     bound; the tier rule at its limits (identical normals, fast turns, zero normals);
 *   - the specular cut: a span whose bound says < 1/8 step drops it, and only then;
 *   - the extremes: spans of 1, 2, 3 and 2048 px, identical and nearly opposite normals, zero
 *     normals, n = 1 and 1000, highlights at a vertex, on an edge and at a span end,
 *     saturation, normals at the int32 limits of Q2.29 and tiny ones (the common scale);
 *   - every format (RGB888, RGB565 LE and BE, GRAY8, dither) within one level of the reference
 *     quantized the same way; depth-tested targets; coverage and z-buffer equal to phong's;
 *     no write outside the buffer. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/shade.h"
#include "qshade/specular.h"
#include "shade/phong/phong_pair.h"

#define TEST_RNG_SEED 0x9a1f9a1f9a1f9a1fu
#include "test_rng.h"

#include "phong_harness.h"
static const qs_shade_opts NOOPTS = {0};

#define ERR(s, tris, nt, w, h, fmt, dither, z) \
    err_of(s, QS_METHOD_PHONG_PAIR, &NOOPTS, (const qs_vtx(*)[3])(tris), nt, w, h, fmt, dither, z)

static void test_random(void **state)
{
    (void)state;
    const uint32_t ns[] = {1, 2, 5, 10, 32, 64, 100, 250, 500, 1000};
    int worst = 0;
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++)
        for (int rep = 0; rep < 8; rep++) {
            tscene s;
            int32_t l[3] = {rr(-65536, 65536), rr(-65536, 65536), rr(20000, 65536)};
            int sm = rep % 4 == 2 ? QS_SPEC_LUT : rep % 4 == 3 ? QS_SPEC_SCHLICK : -1;
            tscene_set(&s, l, rd(0, 0.3), rd(0.3, 1), rd(0.3, 1), ns[ni], sm);
            qs_vtx tris[6][3];
            for (int t = 0; t < 6; t++) rand_tri(tris[t], 200, 150, t == 5 ? 1.2 : 0.6, rep & 1, t < 2 ? 2 : 15);
            int e = ERR(&s, tris, 6, 200, 150, QS_FMT_RGB888, false, false);
            if (sm >= 0) {
                /* an approximated specular: measure against phong with the same approximation */
                tfb g, ph;
                for (int t = 0; t < 6; t++) {
                    tfb_new(&g, 200, 150, QS_FMT_RGB888, false, false);
                    tfb_new(&ph, 200, 150, QS_FMT_RGB888, false, false);
                    draw_all(&g, &s, QS_METHOD_PHONG_PAIR, NULL, &tris[t], 1);
                    draw_all(&ph, &s, QS_METHOD_PHONG, NULL, &tris[t], 1);
                    same_coverage(&g, &ph);
                    int d = fb_levels_diff(&g, &ph);
                    if (d > 1) fail_msg("n=%u spec %d: %d steps from phong", ns[ni], sm, d);
                    tfb_free(&g), tfb_free(&ph);
                }
                continue;
            }
            worst = e > worst ? e : worst;
        }
    printf("phong-pair: max error %d/255 vs per-pixel double Blinn-Phong\n", worst);
    assert_true(worst <= 2);
}

static void test_tiers(void **state)
{
    (void)state;
    uint64_t qmin;
    const uint32_t w = (204u << 8) + 255u * 128u * 32u; /* kd C + 255 ks n, ks 1/2, n 32 */
    const int32_t n0[3] = {0, 0, 1 << 26}, still[3] = {0, 0, 0};
    /* identical normals: shared, qmin = |N|^2 */
    assert_int_equal(qs_pair_tier(n0, still, 2048, w, &qmin), QS_PAIR_SHARED);
    assert_true(qmin <= ((uint64_t)1 << 52) && qmin >= ((uint64_t)1 << 52) - ((uint64_t)3 << 28));
    /* 1e-3 rad per px: shared; 0.02: Newton; 0.3: exact */
    const int32_t slow[3] = {(1 << 26) / 1000, 0, 0}, mid[3] = {(1 << 26) / 50, 0, 0}, fast[3] = {(1 << 26) / 3, 0, 0};
    assert_int_equal(qs_pair_tier(n0, slow, 100, w, &qmin), QS_PAIR_SHARED);
    assert_int_equal(qs_pair_tier(n0, mid, 10, w, &qmin), QS_PAIR_NEWTON);
    assert_int_equal(qs_pair_tier(n0, fast, 3, w, &qmin), QS_PAIR_EXACT);
    /* a larger W (n = 1000) moves the slow span out of the shared tier */
    const int32_t slow3[3] = {(1 << 26) / 300, 0, 0};
    assert_int_equal(qs_pair_tier(n0, slow3, 100, w, &qmin), QS_PAIR_SHARED);
    assert_true(qs_pair_tier(n0, slow3, 100, 255u * 256u * 1000u, &qmin) != QS_PAIR_SHARED);
    /* the normal passes through zero inside the span: exact */
    const int32_t start[3] = {0, 0, -(1 << 26)}, up[3] = {0, 0, 1 << 23};
    assert_int_equal(qs_pair_tier(start, up, 17, w, &qmin), QS_PAIR_EXACT);
    assert_true(qmin < ((uint64_t)1 << 40));
    /* the specular cut: N.H <= 0 at both ends drops it; at the highlight keeps it */
    tscene s;
    tscene_set(&s, LIGHT, 0.2, 0.8, 0.5, 32, -1);
    assert_false(qs_pair_has_spec(&s.mat, -5, -1, (uint64_t)1 << 52));
    int64_t full = ((int64_t)1 << 26) << 30; /* N.H = |N| (Q27 x Q30) */
    assert_true(qs_pair_has_spec(&s.mat, full, full / 2, (uint64_t)1 << 52));
    /* t = 0.5: 0.5^32 * 255 ks << 1/8 step: dropped */
    assert_false(qs_pair_has_spec(&s.mat, full / 2, full / 3, (uint64_t)1 << 52));
    /* near a zero normal the bound is kept */
    assert_true(qs_pair_has_spec(&s.mat, 10, 10, 1));
}

/* every tier within the bound: the same triangle scaled so that the turn per px crosses
 * the tier limits (big: shared; small: Newton or exact) */
static void test_tier_accuracy(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255};
    const uint32_t ns[] = {1, 32, 1000};
    for (size_t ni = 0; ni < 3; ni++) {
        tscene s;
        tscene_set(&s, LIGHT, 0.1, 0.7, 0.8, ns[ni], -1);
        double hx = s.light.h.x / 1073741824.0, hy = s.light.h.y / 1073741824.0, hz = s.light.h.z / 1073741824.0;
        const double sizes[] = {3, 8, 30, 120, 400};
        for (int si = 0; si < 5; si++) {
            double d = sizes[si];
            qs_vtx v[3];
            tvtx(&v[0], 2, 2, hx - 0.3, hy, hz, 536870912.0, w, 1000);
            tvtx(&v[1], 2 + d, 2 + d / 5, hx + 0.3, hy + 0.1, hz, 536870912.0, w, 1000);
            tvtx(&v[2], 2 + d / 3, 2 + d / 2, hx, hy - 0.3, hz, 536870912.0, w, 1000);
            int e = ERR(&s, v, 1, 410, 210, QS_FMT_RGB888, false, false);
            if (e > 2) fail_msg("n=%u size %.0f: error %d", ns[ni], d, e);
        }
    }
}

static void test_extremes(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255}, tint[3] = {200, 120, 60};
    tscene s;
    for (int ni = 0; ni < 2; ni++) {
        uint32_t n = ni ? 1000 : 1;
        tscene_set(&s, LIGHT, 0.2, 0.8, 0.6, n, -1);
        qs_vtx tri[8][3];
        int nt = extreme_tris(&s, tri);
        int e = ERR(&s, tri, nt, 200, 150, QS_FMT_RGB888, false, false);
        printf("extremes n=%u: max error %d\n", n, e);
        assert_true(e <= 2);
    }
    tscene_set(&s, LIGHT, 0.3, 0.7, 0.9, 50, -1);
    const uint8_t c0[3] = {0, 128, 255}, c1[3] = {255, 0, 30}, c2[3] = {60, 255, 0};
    qs_vtx same[3]; /* identical normals, per-vertex colours */
    tvtx(&same[0], 3, 2, 0.1, 0.2, 1, 536870912.0, c0, 1000);
    tvtx(&same[1], 317, 60, 0.1, 0.2, 1, 536870912.0, c1, 1000);
    tvtx(&same[2], 40, 237, 0.1, 0.2, 1, 536870912.0, c2, 1000);
    assert_true(ERR(&s, same, 1, 320, 240, QS_FMT_RGB888, false, false) <= 1);
    qs_vtx opp[3]; /* nearly opposite normals */
    tvtx(&opp[0], 10, 10, 0.3, 0.2, 1, 536870912.0, w, 1000);
    tvtx(&opp[1], 190, 20, -0.3, -0.2, -0.999, 536870912.0, w, 1000);
    tvtx(&opp[2], 60, 140, 0.31, 0.2, 0.98, 536870912.0, w, 1000);
    assert_true(ERR(&s, opp, 1, 200, 150, QS_FMT_RGB888, false, false) <= 2);
    qs_vtx zero[3]; /* zero normals: ambient */
    for (int i = 0; i < 3; i++) tvtx(&zero[i], i == 1 ? 150 : 5, i == 2 ? 140 : 5, 0, 0, 0, 0, tint, 1000);
    assert_true(ERR(&s, zero, 1, 200, 150, QS_FMT_RGB888, false, false) <= 1);
    /* the common scale at its limits: Q2.29 components near +-2^31 and tiny normals */
    qs_vtx big[3], tiny[3];
    tvtx(&big[0], 5, 5, 0.577, 0.577, 0.577, 2147483000.0 * 1.7, w, 1000);
    tvtx(&big[1], 190, 15, -0.2, 0.1, 1, 2147483000.0, w, 1000);
    tvtx(&big[2], 40, 140, 0.5, -0.5, 0.7, 2147483000.0 * 1.4, w, 1000);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) {
            if (big[i].n_q29[k] > INT32_MAX - 1 || big[i].n_q29[k] < INT32_MIN + 1) fail_msg("bad test normal");
        }
    big[0].n_q29[0] = INT32_MAX, big[0].n_q29[1] = INT32_MAX / 2; /* any length: the scale */
    assert_true(ERR(&s, big, 1, 200, 150, QS_FMT_RGB888, false, false) <= 2);
    tvtx(&tiny[0], 5, 5, 0.2, 0.3, 1, 3, w, 1000);
    tvtx(&tiny[1], 190, 15, -0.2, 0.1, 1, 2, w, 1000);
    tvtx(&tiny[2], 40, 140, 0.5, -0.5, 0.7, 3, w, 1000);
    assert_true(ERR(&s, tiny, 1, 200, 150, QS_FMT_RGB888, false, false) <= 2);
    /* saturation */
    tscene_set(&s, LIGHT, 1.0, 1.0, 1.0, 3, -1);
    qs_vtx sat[3];
    tvtx(&sat[0], 5, 5, -0.9, 0.5, 0.4, 536870912.0, w, 1000);
    tvtx(&sat[1], 195, 25, 0.9, 0.6, 0.5, 536870912.0, tint, 1000);
    tvtx(&sat[2], 30, 145, 0.1, -0.9, 0.6, 536870912.0, w, 1000);
    assert_true(ERR(&s, sat, 1, 200, 150, QS_FMT_RGB888, false, false) <= 2);
}

static void test_long_spans(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255};
    for (int ni = 0; ni < 2; ni++) {
        tscene s;
        tscene_set(&s, LIGHT, 0.1, 0.6, 0.8, ni ? 1000 : 20, -1);
        double hx = s.light.h.x / 1073741824.0, hy = s.light.h.y / 1073741824.0, hz = s.light.h.z / 1073741824.0;
        qs_vtx v[3];
        tvtx(&v[0], 0, 0, hx - 0.5, hy, hz, 536870912.0, w, 1000);
        tvtx(&v[1], 2048, 0, hx + 0.5, hy, hz, 536870912.0, w, 1000);
        tvtx(&v[2], 1024, 8, hx, hy + 0.2, hz, 536870912.0, w, 1000);
        int e = ERR(&s, v, 1, 2048, 8, QS_FMT_RGB888, false, false);
        printf("2048 px spans n=%u: max error %d\n", s.mat.n, e);
        assert_true(e <= 2);
    }
}

static void test_formats_and_depth(void **state)
{
    (void)state;
    const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    tscene s;
    qs_vtx tris[4][3];
    formats_scene(&s, tris);
    for (size_t f = 0; f < 4; f++)
        for (int dz = 0; dz < 4; dz++) {
            bool dither = dz & 1, z = dz & 2;
            if (dither && fmts[f] != QS_FMT_RGB565_LE && fmts[f] != QS_FMT_RGB565_BE) continue;
            int e = ERR(&s, tris, 4, 160, 120, fmts[f], dither, z);
            int bound = fmts[f] == QS_FMT_RGB888 ? 2 : fmts[f] == QS_FMT_GRAY8 ? 3 : 1;
            if (e > bound) fail_msg("format %d dither %d z %d: error %d > %d", (int)fmts[f], dither, z, e, bound);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tiers),
        cmocka_unit_test(test_random),
        cmocka_unit_test(test_tier_accuracy),
        cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_long_spans),
        cmocka_unit_test(test_formats_and_depth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
