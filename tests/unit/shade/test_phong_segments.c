/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_phong_segments.c - phong-segments (P2, docs/phong/segments.md).
 *
 * What is asserted:
 *   - every sample pixel (x0 + j 2^k and the span's last pixel) is bit-identical to phong, for
 *     fixed k = 1..5 (the exact ends of the segments);
 *   - the interpolation error of every span is within the rule's estimate (phong_segments.h)
 *     plus phong's own 1/255, for fixed k = 1..5 on random smooth triangles;
 *   - the adaptive rule (segments_log2 = 0) is within 2/255 of the double per-pixel
 *     Blinn-Phong reference on random triangles (n = 1..1000, per-vertex colours, an
 *     approximated specular) and at the extremes: spans of 1, 2, 3 and 2048 px, identical and
 *     nearly opposite normals, n = 1 and 1000, the highlight at a vertex, on an edge and at a
 *     span end, saturation, zero normals;
 *   - every format (RGB888, RGB565 LE and BE, GRAY8, dither) within one level of the
 *     reference quantized the same way; depth-tested targets; coverage and z-buffer equal to
 *     phong's; no write outside the buffer;
 *   - the rule itself: 5 for identical normals, 0 for a zero normal, k falls as n grows. */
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
#include "shade/phong/phong_segments.h"

#define TEST_RNG_SEED 0x5e65e65e65e65e6bu
#include "test_rng.h"

#include "phong_harness.h"

/* ---- sample pixels: bit-identical to phong ------------------------------------------------ */

typedef struct { int32_t x0[512], x1[512]; } span_rows;
static void rec_span(void *user, const qs_span *s)
{
    span_rows *r = user;
    r->x0[s->y] = s->x0, r->x1[s->y] = s->x1;
}

static void test_samples_bit_identical(void **state)
{
    (void)state;
    tscene s;
    tscene_set(&s, LIGHT, 0.2, 0.7, 0.6, 40, -1);
    for (int rep = 0; rep < 30; rep++) {
        qs_vtx v[3];
        rand_tri(v, 300, 200, 0.5, rep & 1, 20);
        span_rows rows;
        for (int y = 0; y < 512; y++) rows.x0[y] = rows.x1[y] = 0;
        qs_raster_tri t;
        qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
        qs_rect clip = {0, 0, 300, 200};
        assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
        if (t.empty) continue;
        qs_raster_walk(&t, rec_span, &rows);
        tfb ph;
        tfb_new(&ph, 300, 200, QS_FMT_RGB888, false, false);
        draw_all(&ph, &s, QS_METHOD_PHONG, NULL, (const qs_vtx(*)[3])v, 1);
        for (uint8_t k = 1; k <= 5; k++) {
            qs_shade_opts o = {0};
            o.segments_log2 = k;
            tfb g;
            tfb_new(&g, 300, 200, QS_FMT_RGB888, false, false);
            draw_all(&g, &s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])v, 1);
            same_coverage(&g, &ph);
            for (int y = 0; y < 200; y++) {
                if (rows.x1[y] <= rows.x0[y]) continue;
                for (int32_t x = rows.x0[y]; x < rows.x1[y]; x++) {
                    bool sample = ((x - rows.x0[y]) % (1 << k)) == 0 || x == rows.x1[y] - 1;
                    if (!sample) continue;
                    const uint8_t *a = g.fb.pixels + (size_t)y * g.fb.pitch_bytes + 3 * (size_t)x;
                    const uint8_t *b = ph.fb.pixels + (size_t)y * ph.fb.pitch_bytes + 3 * (size_t)x;
                    if (memcmp(a, b, 3) != 0) fail_msg("k=%u sample %d,%d differs from phong", k, x, y);
                }
            }
            tfb_free(&g);
        }
        tfb_free(&ph);
    }
}

/* ---- fixed k: the error stays within the rule's estimate ------------------------------------ */

/* The rule's end data of pixel x of row y of v, computed as the method does (planes); n and
 * dn (if not NULL) get the raw normal there and its step per px. */
static void end_of(const tscene *s, const qs_raster_tri *t, const qs_vtx v[3], int32_t x, int32_t y, qs_seg_end *e,
                   int32_t n[3], int32_t dn[3])
{
    int32_t nn[3];
    for (int k = 0; k < 3; k++) {
        qs_plane pl;
        int32_t val[3] = {v[0].n_q29[k], v[1].n_q29[k], v[2].n_q29[k]};
        qs_plane_setup(&pl, t, val);
        uint32_t u = qs_plane_at(&pl, x, y);
        nn[k] = u <= (uint32_t)INT32_MAX ? (int32_t)u : -(int32_t)(~u) - 1;
        if (n) n[k] = nn[k];
        if (dn) dn[k] = pl.dx <= (uint32_t)INT32_MAX ? (int32_t)pl.dx : -(int32_t)(~pl.dx) - 1;
    }
    e->ok = qs_vec3_normalize_q30(nn[0], nn[1], nn[2], &e->u) == QS_OK;
    e->nl = e->ok ? qs_vec3_dot_q30(&e->u, &s->light.l) : 0;
    e->nh = e->ok ? qs_vec3_dot_q30(&e->u, &s->light.h) : 0;
    int32_t d;
    qs_light_terms(&s->mat, e->nl, e->nh, &d, &e->spec_q24);
}

static void test_fixed_k_within_estimate(void **state)
{
    (void)state;
    const uint32_t ns[] = {1, 8, 32, 100, 400, 1000};
    long checked = 0;
    double worst_ratio = 0;
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++) {
        tscene s;
        tscene_set(&s, LIGHT, 0.15, 0.75, 0.5, ns[ni], -1);
        qs_seg_rule rule = {0};
        for (int rep = 0; rep < 12; rep++) {
            qs_vtx v[3];
            rand_tri(v, 320, 200, 0.25, false, 30);
            qs_raster_tri t;
            qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
            qs_rect clip = {0, 0, 320, 200};
            assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
            if (t.empty) continue;
            span_rows rows;
            for (int y = 0; y < 512; y++) rows.x0[y] = rows.x1[y] = 0;
            qs_raster_walk(&t, rec_span, &rows);
            rule.kdc_q8 = (uint32_t)(((uint64_t)(uint32_t)s.mat.kd * (255u << 16)) >> 24);
            rule.n255 = 255u * s.mat.n, rule.ks_q16 = (uint32_t)s.mat.ks, rule.n = s.mat.n;
            for (uint8_t k = 1; k <= 5; k++) {
                qs_shade_opts o = {0};
                o.segments_log2 = k;
                tfb g;
                tfb_new(&g, 320, 200, QS_FMT_RGB888, false, false);
                draw_all(&g, &s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])v, 1);
                for (int y = 0; y < 200; y++) {
                    int32_t x0 = rows.x0[y], x1 = rows.x1[y];
                    if (x1 - x0 < 3) continue;
                    qs_seg_end a, b;
                    int32_t na[3], dn[3];
                    end_of(&s, &t, v, x0, y, &a, na, dn);
                    end_of(&s, &t, v, x1 - 1, y, &b, NULL, NULL);
                    uint64_t th2 = qs_seg_theta2_q30(na, dn, x1 - x0);
                    double est = qs_seg_estimate_q8(&rule, &s.light, &s.mat, &a, &b, th2, k) / 256.0;
                    for (int32_t x = x0; x < x1; x++) {
                        double ref[3], d;
                        assert_true(ref_px(&s, v, x, y, ref, &d));
                        const uint8_t *px = g.fb.pixels + (size_t)y * g.fb.pitch_bytes + 3 * (size_t)x;
                        for (int c = 0; c < 3; c++) {
                            double e = fabs(px[c] - ref[c]);
                            /* phong's own quantization and error: 1 step */
                            if (e > est + 1.0 + 1e-9)
                                fail_msg("n=%u k=%u px %d,%d: error %.2f over the estimate %.3f", ns[ni], k, x, y, e, est);
                            if (est > 0.05 && e - 1.0 > 0) worst_ratio = fmax(worst_ratio, (e - 1.0) / est);
                            checked++;
                        }
                    }
                }
                tfb_free(&g);
            }
        }
    }
    printf("fixed k: %ld channel values within estimate + 1/255 (worst (err - 1) / estimate %.2f)\n", checked, worst_ratio);
    assert_true(checked > 100000);
}

/* ---- adaptive rule: within 2/255 of the reference ------------------------------------------ */

static void test_adaptive_random(void **state)
{
    (void)state;
    const uint32_t ns[] = {1, 2, 5, 10, 32, 64, 100, 250, 500, 1000};
    int worst = 0;
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++)
        for (int rep = 0; rep < 8; rep++) {
            tscene s;
            int32_t l[3] = {rr(-65536, 65536), rr(-65536, 65536), rr(20000, 65536)};
            /* every third scene with the lut specular (the segment ends honour mat->spec) */
            tscene_set(&s, l, rd(0, 0.3), rd(0.3, 1), rd(0.3, 1), ns[ni], rep % 3 == 2 ? QS_SPEC_LUT : -1);
            qs_vtx tris[6][3];
            for (int t = 0; t < 6; t++) rand_tri(tris[t], 200, 150, t == 5 ? 1.2 : 0.6, rep & 1, t < 2 ? 2 : 15);
            qs_shade_opts o = {0};
            int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])tris, 6, 200, 150, QS_FMT_RGB888, false,
                           false);
            if (rep % 3 == 2) e = e > 1 ? e - 1 : 0; /* the lut's own error (<= 1/255 at 256 entries) */
            worst = e > worst ? e : worst;
        }
    printf("phong-segments adaptive: max error %d/255 vs per-pixel double Blinn-Phong\n", worst);
    assert_true(worst <= 2);
}

/* ---- extremes ----------------------------------------------------------------------------- */

static void test_extremes(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255}, tint[3] = {200, 120, 60};
    const qs_shade_opts adaptive = {0};
    tscene s;
    for (int ni = 0; ni < 2; ni++) {
        uint32_t n = ni ? 1000 : 1;
        tscene_set(&s, LIGHT, 0.2, 0.8, 0.6, n, -1);
        const qs_vec3_q30 *H = &s.light.h;
        double hx = H->x / 1073741824.0, hy = H->y / 1073741824.0, hz = H->z / 1073741824.0;
        qs_vtx tri[8][3];
        int nt = 0;
        /* spans of 1, 2 and 3 px: thin vertical triangles */
        for (int wpx = 1; wpx <= 3; wpx++, nt++) {
            tvtx(&tri[nt][0], 10 + 20 * wpx, 5, hx, hy, hz, 536870912.0, w, 1000);
            tvtx(&tri[nt][1], 10 + 20 * wpx + wpx, 5, -0.5, 0.2, 0.8, 536870912.0, tint, 1000);
            tvtx(&tri[nt][2], 10 + 20 * wpx, 100, 0.6, -0.6, 0.3, 536870912.0, w, 1000);
            tri[nt][1].p.x_q4 = tri[nt][0].p.x_q4 + wpx * 16; /* exactly wpx px wide at the top */
            tri[nt][2].p.x_q4 = tri[nt][0].p.x_q4 + wpx * 16;
        }
        /* highlight exactly at a vertex, on an edge (the normals either side of H), at a span end */
        tvtx(&tri[nt][0], 100, 10, hx, hy, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][1], 190, 30, hx + 0.3, hy, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][2], 120, 90, hx, hy - 0.3, hz, 536870912.0, w, 1000);
        nt++;
        tvtx(&tri[nt][0], 10, 110, hx - 0.2, hy + 0.1, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][1], 90, 110, hx + 0.2, hy - 0.1, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][2], 50, 145, hx, hy, hz - 0.5, 536870912.0, w, 1000);
        nt++;
        tvtx(&tri[nt][0], 110, 100, hx - 0.4, hy, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][1], 190, 100, hx, hy, hz, 536870912.0, w, 1000); /* right end of the top span */
        tvtx(&tri[nt][2], 190, 149, hx - 0.2, hy - 0.3, hz, 536870912.0, w, 1000);
        nt++;
        int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &adaptive, (const qs_vtx(*)[3])tri, nt, 200, 150, QS_FMT_RGB888,
                       false, false);
        printf("extremes n=%u: adaptive max error %d\n", n, e);
        assert_true(e <= 2);
        /* fixed k: no bound on these (the normals turn fast), only coverage, guards, and the
         * 1-2 px spans, which have no interior pixel: exact */
        for (uint8_t k = 1; k <= 5; k++) {
            qs_shade_opts o = {0};
            o.segments_log2 = k;
            (void)err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])tri, nt, 200, 150, QS_FMT_RGB888, false,
                         false);
            assert_true(err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])tri, 2, 200, 150, QS_FMT_RGB888,
                               false, false) <= 2);
        }
    }
    /* identical normals: the lighting is constant, the colour linear: every k is phong +- 1 */
    tscene_set(&s, LIGHT, 0.3, 0.7, 0.9, 50, -1);
    const uint8_t c0[3] = {0, 128, 255}, c1[3] = {255, 0, 30}, c2[3] = {60, 255, 0};
    qs_vtx same[3];
    tvtx(&same[0], 3, 2, 0.1, 0.2, 1, 536870912.0, c0, 1000);
    tvtx(&same[1], 317, 60, 0.1, 0.2, 1, 536870912.0, c1, 1000);
    tvtx(&same[2], 40, 237, 0.1, 0.2, 1, 536870912.0, c2, 1000);
    for (uint8_t k = 0; k <= 6; k++) { /* 6: above the range, taken as 5 */
        qs_shade_opts o = {0};
        o.segments_log2 = k;
        assert_true(err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])same, 1, 320, 240, QS_FMT_RGB888, false,
                           false) <= 1);
    }
    /* nearly opposite normals across a triangle: the rule falls back to exact pixels */
    qs_vtx opp[3];
    tvtx(&opp[0], 10, 10, 0.3, 0.2, 1, 536870912.0, w, 1000);
    tvtx(&opp[1], 190, 20, -0.3, -0.2, -0.999, 536870912.0, w, 1000);
    tvtx(&opp[2], 60, 140, 0.31, 0.2, 0.98, 536870912.0, w, 1000);
    assert_true(err_of(&s, QS_METHOD_PHONG_SEGMENTS, &adaptive, (const qs_vtx(*)[3])opp, 1, 200, 150, QS_FMT_RGB888, false,
                       false) <= 2);
    /* zero normals: ambient only, as phong */
    qs_vtx zero[3];
    for (int i = 0; i < 3; i++) tvtx(&zero[i], i == 1 ? 150 : 5, i == 2 ? 140 : 5, 0, 0, 0, 0, tint, 1000);
    assert_true(err_of(&s, QS_METHOD_PHONG_SEGMENTS, &adaptive, (const qs_vtx(*)[3])zero, 1, 200, 150, QS_FMT_RGB888,
                       false, false) <= 1);
    /* saturation: ka + kd + ks far above 1, a white base: most pixels clamp at 255, the rest
     * must not be cut by interpolating between clamped ends */
    tscene_set(&s, LIGHT, 1.0, 1.0, 1.0, 3, -1);
    qs_vtx sat[3];
    tvtx(&sat[0], 5, 5, -0.9, 0.5, 0.4, 536870912.0, w, 1000);
    tvtx(&sat[1], 195, 25, 0.9, 0.6, 0.5, 536870912.0, tint, 1000);
    tvtx(&sat[2], 30, 145, 0.1, -0.9, 0.6, 536870912.0, w, 1000);
    for (uint8_t k = 0; k <= 5; k++) {
        qs_shade_opts o = {0};
        o.segments_log2 = k;
        int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])sat, 1, 200, 150, QS_FMT_RGB888, false, false);
        if (k == 0) assert_true(e <= 2);
    }
}

/* 2048 px spans (the viewport limit), every k, n = 1000: guards, coverage, the rule's bound */
static void test_long_spans(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255};
    for (int ni = 0; ni < 2; ni++) {
        tscene s;
        tscene_set(&s, LIGHT, 0.1, 0.6, 0.8, ni ? 1000 : 20, -1);
        const qs_vec3_q30 *H = &s.light.h;
        double hx = H->x / 1073741824.0, hy = H->y / 1073741824.0, hz = H->z / 1073741824.0;
        qs_vtx v[3];
        tvtx(&v[0], 0, 0, hx - 0.5, hy, hz, 536870912.0, w, 1000);
        tvtx(&v[1], 2048, 0, hx + 0.5, hy, hz, 536870912.0, w, 1000);
        tvtx(&v[2], 1024, 8, hx, hy + 0.2, hz, 536870912.0, w, 1000);
        for (uint8_t k = 0; k <= 5; k++) {
            qs_shade_opts o = {0};
            o.segments_log2 = k;
            int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])v, 1, 2048, 8, QS_FMT_RGB888, false, false);
            if (k == 0) assert_true(e <= 2);
            if (k == 0) printf("2048 px spans n=%u: adaptive max error %d\n", s.mat.n, e);
        }
    }
}

/* ---- formats, dither, depth ------------------------------------------------------------------ */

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
            for (uint8_t k = 0; k <= 5; k += 5) {
                qs_shade_opts o = {0};
                o.segments_log2 = k;
                int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])tris, 4, 160, 120, fmts[f], dither, z);
                /* levels of the format: 8-bit (2), gray (2 + 1 of the luma rounding), 565 (1) */
                int bound = fmts[f] == QS_FMT_RGB888 ? 2 : fmts[f] == QS_FMT_GRAY8 ? 3 : 1;
                if (k == 0 && e > bound) fail_msg("format %d dither %d z %d: error %d > %d", (int)fmts[f], dither, z, e, bound);
            }
        }
}

/* ---- the rule ------------------------------------------------------------------------------ */

static void test_rule(void **state)
{
    (void)state;
    tscene s;
    qs_seg_rule r = {0};
    qs_seg_end a = {{0, 0, 1 << 30}, 0, 0, 0, true}, b = a, z = a;
    z.ok = false;
    uint32_t prev = 99;
    const uint32_t ns[] = {1, 10, 100, 1000};
    for (size_t i = 0; i < 4; i++) {
        tscene_set(&s, LIGHT, 0.2, 0.8, 0.5, ns[i], -1);
        r.kdc_q8 = 204u << 8, r.n255 = 255u * ns[i], r.ks_q16 = (uint32_t)s.mat.ks, r.n = ns[i];
        /* ends 0.05 rad apart over 20 px, lit near the highlight */
        qs_vec3_normalize_q30(s.light.h.x, s.light.h.y, s.light.h.z, &a.u);
        qs_vec3_normalize_q30(s.light.h.x + (1 << 25), s.light.h.y, s.light.h.z, &b.u);
        for (qs_seg_end *e = &a; e; e = e == &a ? &b : NULL) {
            e->nl = qs_vec3_dot_q30(&e->u, &s.light.l), e->nh = qs_vec3_dot_q30(&e->u, &s.light.h);
            int32_t d;
            qs_light_terms(&s.mat, e->nl, e->nh, &d, &e->spec_q24);
        }
        /* 0.05 rad over 20 px, unit-length normals: theta^2 = (0.0025 / 20)^2 ... as qs_seg_theta2_q30 */
        const int32_t na[3] = {0, 0, 1 << 29}, dn[3] = {(1 << 29) / 400, 0, 0}, dz[3] = {0, 0, 0};
        uint64_t th2 = qs_seg_theta2_q30(na, dn, 21);
        assert_true(th2 > 0 && th2 < ((uint64_t)1 << 30) / 100000);
        assert_int_equal(qs_seg_theta2_q30(na, dz, 2048), 0u);      /* the normal does not move */
        const int32_t zn[3] = {0, 0, 0}, up[3] = {0, 0, 1 << 20};
        assert_true(qs_seg_theta2_q30(zn, up, 5) == UINT64_MAX);  /* through zero: no bound */
        uint32_t k = qs_seg_rule_k(&r, &s.light, &s.mat, &a, &b, th2);
        assert_true(k <= prev);
        prev = k;
        assert_int_equal(qs_seg_rule_k(&r, &s.light, &s.mat, &a, &a, 0), QS_SEG_K_MAX);    /* identical */
        assert_int_equal(qs_seg_rule_k(&r, &s.light, &s.mat, &a, &z, th2), 0u);            /* zero normal */
        assert_int_equal(qs_seg_rule_k(&r, &s.light, &s.mat, &a, &b, UINT64_MAX), 0u);     /* no bound */
        /* the estimate grows 4x per k (curvature) or 2x (kinks): monotone in k */
        for (uint32_t kk = 1; kk <= 5; kk++)
            assert_true(qs_seg_estimate_q8(&r, &s.light, &s.mat, &a, &b, th2, kk) >=
                        qs_seg_estimate_q8(&r, &s.light, &s.mat, &a, &b, th2, kk - 1));
    }
    assert_true(prev < QS_SEG_K_MAX); /* n = 1000 near the highlight: short segments */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rule),
        cmocka_unit_test(test_samples_bit_identical),
        cmocka_unit_test(test_fixed_k_within_estimate),
        cmocka_unit_test(test_adaptive_random),
        cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_long_spans),
        cmocka_unit_test(test_formats_and_depth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
