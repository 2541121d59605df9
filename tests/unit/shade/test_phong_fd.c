/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_phong_fd.c - phong-fd (forward-differenced dot products and |N|^2,
 * Newton 1/|N| from the previous pixel, the specular term from a batch's table).
 *
 * What is asserted:
 *   - as close to the double per-pixel Blinn-Phong reference as phong itself: within 1/255 on
 *     random triangles (n = 1..1000, per-vertex colours, the exact power and approximations),
 *     and within one level of phong's own pixel everywhere, different in few pixels;
 *   - through a draw batch (the specular table): the same bound, the table's entries within
 *     1/512 step + rounding of 255 ks t^n, its start where ks t^n <= 2^-16, the interpolated
 *     term within its stated bound for n = 1..1000 over every N.H (ks = 1, the worst case);
 *   - the specular cut for every n = 1..1000 and ks from 2^-16 to 1: ks cut^n <= 2^-16, and
 *     not needlessly low (ks cut^n >= 2^-20 where the cut is above 0: the cubic bound of e^-y is
 *     loosest at small n);
 *   - the extremes: spans of 1, 2, 3 and 2048 px, the highlight at a vertex and along an edge,
 *     identical, nearly opposite (phong's fallback: pixels equal to phong's) and zero normals,
 *     normals at the int32 limits of Q2.29 and tiny ones, saturation, ks = 0, kd = 0;
 *   - every format and depth test: coverage and z-buffer equal to phong's, no write outside
 *     the buffer (guards), write counts. */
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
#include "shade/phong/phong_fd.h"

#define TEST_RNG_SEED 0x5eedfd5eedfd5eedu
#include "test_rng.h"

#include "phong_harness.h"

#define ERR(s, tris, nt, w, h, fmt, dither, z) \
    err_of(s, QS_METHOD_PHONG_FD, NULL, (const qs_vtx(*)[3])(tris), nt, w, h, fmt, dither, z)

/* Pixels (of the fb) that differ from b's, and the largest difference in levels. */
static int count_diff(const tfb *a, const tfb *b, int *worst)
{
    int n = 0;
    *worst = fb_levels_diff(a, b);
    const size_t bytes = a->bytes;
    const uint32_t bpp = qs_fb_bytes_per_px(a->fb.format);
    for (size_t i = 0; i < bytes; i += bpp)
        if (memcmp(a->fb.pixels + i, b->fb.pixels + i, bpp)) n++;
    return n;
}

/* Draw tris through one batch (the scene pipeline's path: the specular table). */
static void draw_batch(tfb *g, const tscene *s, qs_method m, const qs_vtx (*tris)[3], int nt)
{
    qs_target tg = {&g->fb, g->z, NULL};
    qs_draw_batch b;
    assert_int_equal(qs_draw_batch_begin(&b, &tg, m, &s->light, &s->mat), QS_OK);
    for (int t = 0; t < nt; t++) assert_true(qs_draw_batch_vtx(&b, tris[t]));
}

static void test_random(void **state)
{
    (void)state;
    const uint32_t ns[] = {1, 2, 5, 10, 32, 64, 100, 250, 500, 1000};
    int worst = 0, worst_b = 0, worst_ph = 0;
    long differ = 0, px = 0;
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++)
        for (int rep = 0; rep < 8; rep++) {
            tscene s;
            int32_t l[3] = {rr(-65536, 65536), rr(-65536, 65536), rr(20000, 65536)};
            int sm = rep % 4 == 2 ? QS_SPEC_LUT : rep % 4 == 3 ? QS_SPEC_SCHLICK : -1;
            tscene_set(&s, l, rd(0, 0.3), rd(0.3, 1), rd(0.3, 1), ns[ni], sm);
            qs_vtx tris[6][3];
            for (int t = 0; t < 6; t++) rand_tri(tris[t], 200, 150, t == 5 ? 1.0 : 0.5, rep & 1, t < 2 ? 2 : 15);
            for (int t = 0; t < 6; t++) {
                tfb g, ph, gb;
                tfb_new(&g, 200, 150, QS_FMT_RGB888, false, false);
                tfb_new(&ph, 200, 150, QS_FMT_RGB888, false, false);
                tfb_new(&gb, 200, 150, QS_FMT_RGB888, false, false);
                draw_all(&g, &s, QS_METHOD_PHONG_FD, NULL, &tris[t], 1);
                draw_all(&ph, &s, QS_METHOD_PHONG, NULL, &tris[t], 1);
                draw_batch(&gb, &s, QS_METHOD_PHONG_FD, &tris[t], 1);
                same_coverage(&g, &ph), same_coverage(&gb, &ph);
                int d;
                differ += count_diff(&g, &ph, &d);
                if (d > 1) fail_msg("n=%u spec %d: %d steps from phong", ns[ni], sm, d);
                for (size_t i = 0; i < (size_t)200 * 150; i++) px += g.wc[i] != 0;
                if (sm < 0) { /* the exact power: against the double reference */
                    int e = ref_diff(&s, &g, &tris[t], 1, false), eb = ref_diff(&s, &gb, &tris[t], 1, false);
                    int ep = ref_diff(&s, &ph, &tris[t], 1, false);
                    worst = e > worst ? e : worst, worst_b = eb > worst_b ? eb : worst_b;
                    worst_ph = ep > worst_ph ? ep : worst_ph;
                } else { /* an approximation (no table then): as phong with it */
                    int db;
                    (void)count_diff(&gb, &ph, &db);
                    if (db > 1) fail_msg("batch, n=%u spec %d: %d steps from phong", ns[ni], sm, db);
                }
                tfb_free(&g), tfb_free(&ph), tfb_free(&gb);
            }
        }
    printf("phong-fd: max error %d/255 (batch, table: %d; phong: %d), %ld of %ld px differ from phong\n", worst,
           worst_b, worst_ph, differ, px);
    assert_true(worst <= worst_ph && worst_b <= worst_ph);
    assert_true(worst_ph <= 1);
    assert_true(differ * 200 < px); /* < 0.5 % */
}

static void test_spec_cut(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255};
    const double kss[] = {1.0 / 65536, 0.001, 0.1, 0.25, 0.5, 0.51, 0.99, 1.0};
    for (uint32_t n = 1; n <= 1000; n++)
        for (size_t i = 0; i < sizeof kss / sizeof kss[0]; i++) {
            qs_material m;
            q16_16_t ks = (q16_16_t)lround(kss[i] * 65536);
            assert_int_equal(qs_material_set(&m, 13107, 52429, ks, n, w), QS_OK);
            int32_t cut = qs_phong_fd_spec_cut(&m);
            assert_true(cut >= 0 && cut <= (1 << 30));
            double c = cut / 1073741824.0, v = ks / 65536.0 * pow(c, n);
            if (v > ldexp(1, -16) * (1 + 1e-9)) fail_msg("n=%u ks=%d: ks cut^n = %g > 2^-16", n, ks, v);
            if (cut > 0 && v < ldexp(1, -20)) fail_msg("n=%u ks=%d: cut %g too low (%g)", n, ks, c, v);
        }
    qs_material m;
    assert_int_equal(qs_material_set(&m, 13107, 52429, 0, 32, w), QS_OK);
    assert_int_equal(qs_phong_fd_spec_cut(&m), INT32_MAX); /* ks = 0: never */
#if QS_CFG_SHADE_FD_LUT_ENTRIES
    qs_fd_spec_table t;
    assert_false(qs_phong_fd_spec_table(&t, &m));
    /* ks = 2^-16, the smallest nonzero: the cut is 1, no table either (and no division by
     * its zero width), for every n */
    for (uint32_t n = 1; n <= 1000; n += 333) {
        assert_int_equal(qs_material_set(&m, 13107, 52429, 1, n, w), QS_OK);
        assert_int_equal(qs_phong_fd_spec_cut(&m), 1 << 30);
        assert_false(qs_phong_fd_spec_table(&t, &m));
    }
    const uint32_t tn[] = {1, 3, 12, 32, 100, 1000};
    for (size_t i = 0; i < sizeof tn / sizeof tn[0]; i++) {
        assert_int_equal(qs_material_set(&m, 0, 0, 45000, tn[i], w), QS_OK);
        assert_true(qs_phong_fd_spec_table(&t, &m));
        assert_int_equal(t.t_base_q30, qs_phong_fd_spec_cut(&m));
        const uint32_t ne = QS_CFG_SHADE_FD_LUT_ENTRIES;
        double width = (1073741824.0 - t.t_base_q30);
        for (uint32_t e = 0; e <= ne; e++) {
            double ti = (t.t_base_q30 + floor(e * width / ne)) / 1073741824.0;
            double want = 255 * (45000 / 65536.0) * pow(ti, tn[i]) * 256;
            if (fabs(t.spec_q8[e] - want) > 0.5 + 0.01) fail_msg("n=%u entry %u: %u vs %g", tn[i], e, t.spec_q8[e], want);
            if (e && t.spec_q8[e] < t.spec_q8[e - 1]) fail_msg("table not monotone");
        }
        assert_int_equal(t.spec_q8[ne + 1], t.spec_q8[ne]);
    }
    /* the interpolated term against the exact one: within config.h's bound, 255 ks 15.4 /
     * entries^2 + 3/512 steps (+ 1/256 step below the cut, where it is dropped), over all of
     * [0, 1] and above it; ks = 1, the bound's worst case, and n from 1 to 1000 */
    double worst = 0;
    const uint32_t bn[] = {1, 2, 5, 11, 12, 32, 100, 333, 999, 1000};
    for (size_t i = 0; i < sizeof bn / sizeof bn[0]; i++)
        for (int kk = 0; kk < 2; kk++) {
            const double ksd = kk ? 0.5 : 1.0;
            assert_int_equal(qs_material_set(&m, 0, 0, (q16_16_t)(ksd * 65536), bn[i], w), QS_OK);
            assert_true(qs_phong_fd_spec_table(&t, &m));
            const double ne = QS_CFG_SHADE_FD_LUT_ENTRIES, bound = 255 * ksd * 15.4 / (ne * ne) + 3.0 / 512;
            for (int32_t nh = -(1 << 20); nh <= (1 << 30) + (1 << 20); nh += 997) {
                const double tt = nh <= 0 ? 0 : nh >= (1 << 30) ? 1 : nh / 1073741824.0;
                const double exact = 255 * ksd * pow(tt, bn[i]);
                const double e = fabs(qs_phong_fd_spec_q16(&t, nh) / 65536.0 - exact);
                const double allowed = nh <= t.t_base_q30 ? 1.0 / 256 : bound;
                if (e > allowed) fail_msg("n=%u ks=%g nh=%d: table term off by %g > %g steps", bn[i], ksd, nh, e, allowed);
                if (nh > t.t_base_q30 && e / bound > worst) worst = e / bound;
            }
        }
    printf("specular table: worst error %.3f of its bound\n", worst);
#endif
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
        assert_true(e <= 1);
    }
    tscene_set(&s, LIGHT, 0.3, 0.7, 0.9, 50, -1);
    const uint8_t c0[3] = {0, 128, 255}, c1[3] = {255, 0, 30}, c2[3] = {60, 255, 0};
    qs_vtx same[3]; /* identical normals, per-vertex colours */
    tvtx(&same[0], 3, 2, 0.1, 0.2, 1, 536870912.0, c0, 1000);
    tvtx(&same[1], 317, 60, 0.1, 0.2, 1, 536870912.0, c1, 1000);
    tvtx(&same[2], 40, 237, 0.1, 0.2, 1, 536870912.0, c2, 1000);
    assert_true(ERR(&s, same, 1, 320, 240, QS_FMT_RGB888, false, false) <= 1);
    /* nearly opposite normals (|N| through ~0: phong draws it) and zero normals (ambient):
     * pixels equal to phong's */
    qs_vtx opp[3], zero[3];
    tvtx(&opp[0], 10, 10, 0.3, 0.2, 1, 536870912.0, w, 1000);
    tvtx(&opp[1], 190, 20, -0.3, -0.2, -0.999, 536870912.0, w, 1000);
    tvtx(&opp[2], 60, 140, 0.31, 0.2, 0.98, 536870912.0, w, 1000);
    for (int i = 0; i < 3; i++) tvtx(&zero[i], i == 1 ? 150 : 5, i == 2 ? 140 : 5, 0, 0, 0, 0, tint, 1000);
    const qs_vtx *fall[2] = {opp, zero};
    for (int f = 0; f < 2; f++) {
        tfb g, ph;
        tfb_new(&g, 200, 150, QS_FMT_RGB888, false, false);
        tfb_new(&ph, 200, 150, QS_FMT_RGB888, false, false);
        draw_all(&g, &s, QS_METHOD_PHONG_FD, NULL, (const qs_vtx(*)[3])fall[f], 1);
        draw_all(&ph, &s, QS_METHOD_PHONG, NULL, (const qs_vtx(*)[3])fall[f], 1);
        assert_memory_equal(g.raw, ph.raw, g.bytes + 2 * GUARD);
        tfb_free(&g), tfb_free(&ph);
    }
    /* the scale at its limits: Q2.29 components near +-2^31 and tiny normals */
    qs_vtx big[3], tiny[3];
    tvtx(&big[0], 5, 5, 0.577, 0.577, 0.577, 2147483000.0 * 1.7, w, 1000);
    tvtx(&big[1], 190, 15, -0.2, 0.1, 1, 2147483000.0, w, 1000);
    tvtx(&big[2], 40, 140, 0.5, -0.5, 0.7, 2147483000.0 * 1.4, w, 1000);
    big[0].n_q29[0] = INT32_MAX, big[0].n_q29[1] = INT32_MAX / 2; /* any length */
    assert_true(ERR(&s, big, 1, 200, 150, QS_FMT_RGB888, false, false) <= 1);
    tvtx(&tiny[0], 5, 5, 0.2, 0.3, 1, 300, w, 1000);
    tvtx(&tiny[1], 190, 15, -0.2, 0.1, 1, 200, w, 1000);
    tvtx(&tiny[2], 40, 140, 0.5, -0.5, 0.7, 300, w, 1000);
    assert_true(ERR(&s, tiny, 1, 200, 150, QS_FMT_RGB888, false, false) <= 1);
    /* saturation, ks = 0, kd = 0 */
    const double mats[3][3] = {{1.0, 1.0, 1.0}, {0.2, 0.8, 0.0}, {0.0, 0.0, 1.0}};
    for (int k = 0; k < 3; k++) {
        tscene_set(&s, LIGHT, mats[k][0], mats[k][1], mats[k][2], 3 + 40 * k, -1);
        qs_vtx sat[3];
        tvtx(&sat[0], 5, 5, -0.9, 0.5, 0.4, 536870912.0, w, 1000);
        tvtx(&sat[1], 195, 25, 0.9, 0.6, 0.5, 536870912.0, tint, 1000);
        tvtx(&sat[2], 30, 145, 0.1, -0.9, 0.6, 536870912.0, w, 1000);
        assert_true(ERR(&s, sat, 1, 200, 150, QS_FMT_RGB888, false, false) <= 1);
        tfb g;
        tfb_new(&g, 200, 150, QS_FMT_RGB888, false, false);
        draw_batch(&g, &s, QS_METHOD_PHONG_FD, (const qs_vtx(*)[3])sat, 1);
        assert_true(ref_diff(&s, &g, (const qs_vtx(*)[3])sat, 1, false) <= 1);
        tfb_free(&g);
    }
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
        tfb g;
        tfb_new(&g, 2048, 8, QS_FMT_RGB888, false, false);
        draw_batch(&g, &s, QS_METHOD_PHONG_FD, (const qs_vtx(*)[3])v, 1);
        int eb = ref_diff(&s, &g, (const qs_vtx(*)[3])v, 1, false);
        tfb_free(&g);
        printf("2048 px spans n=%u: max error %d (batch %d)\n", s.mat.n, e, eb);
        assert_true(e <= 1 && eb <= 1);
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
            int bound = fmts[f] == QS_FMT_RGB888 ? 1 : fmts[f] == QS_FMT_GRAY8 ? 2 : 1;
            if (e > bound) fail_msg("format %d dither %d z %d: error %d > %d", (int)fmts[f], dither, z, e, bound);
            /* the batch path in the same target kind: within one level of phong's */
            tfb g, ph;
            tfb_new(&g, 160, 120, fmts[f], dither, z);
            tfb_new(&ph, 160, 120, fmts[f], dither, z);
            draw_batch(&g, &s, QS_METHOD_PHONG_FD, (const qs_vtx(*)[3])tris, 4);
            draw_all(&ph, &s, QS_METHOD_PHONG, NULL, (const qs_vtx(*)[3])tris, 4);
            same_coverage(&g, &ph);
            int d;
            (void)count_diff(&g, &ph, &d);
            if (d > 1) fail_msg("batch, format %d dither %d z %d: %d levels from phong", (int)fmts[f], dither, z, d);
            tfb_free(&g), tfb_free(&ph);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spec_cut),
        cmocka_unit_test(test_random),
        cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_long_spans),
        cmocka_unit_test(test_formats_and_depth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
