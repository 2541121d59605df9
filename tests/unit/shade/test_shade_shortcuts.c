/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_shade_shortcuts.c - the shortcuts that model only what a triangle
 * needs (docs/scene-cost.md) give exactly the pixels of the general path, for every method:
 *   - ks = 0: no N.H and no power (the diffuse kernels, the vertex lighting);
 *   - one colour: a Gouraud-family triangle whose three colours are equal is filled;
 *   - faceted: a triangle whose three normals are equal is lit once (filled, or its colour
 *     planes and the per-pixel sum).
 * Each random triangle set is drawn twice into twin targets, once with qs_shade_opts.general
 * (every triangle through its method's general path) and once without, through the batch
 * draw (phong-fd's table, auto's gate) and qs_draw_vtx, and the pixels, depths and write
 * counts must be equal, byte for byte, in every format (RGB888, RGB565 both orders, GRAY8,
 * RGB565 dithered), with and without a z-buffer, in bands. The light functions' diffuse
 * variants are compared with the general ones directly (they carry the vertex pass). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/light.h"
#include "qshade/raster.h"
#include "qshade/shade.h"
#include "qshade/specular.h"
#include "shade/phong/phong_base.h" /* qs_phong_planes: its colour planes without the fit */
#include "shade/kernel/fill.h"       /* the channels of a byte or an RGB565 level */
#include "fb/pack.h"
#define TEST_RNG_SEED 0x5ca1ab1e0ddba11u
#include "../test_rng.h"

#define W 72
#define H 56
#define TRIS 6 /* triangles per set, drawn in order into one target (overlapping, depth-tested) */

typedef struct {
    uint8_t px[W * H * 3];
    uint8_t wc[W * H];
    uint16_t z[W * H];
} twin;
static twin A, B;

/* The target kinds: format, dither, z-buffer, band (first row, rows). */
typedef struct {
    qs_format fmt;
    bool dither, zbuf;
    uint16_t y0, rows;
    const char *name;
} kind;
static const kind kinds[] = {
    {QS_FMT_RGB888, false, true, 0, H, "rgb888 z"},
    {QS_FMT_RGB888, false, false, 17, 23, "rgb888 band"},
    {QS_FMT_RGB565_LE, false, true, 0, H, "rgb565le z"},
    {QS_FMT_RGB565_BE, false, false, 0, H, "rgb565be"},
    {QS_FMT_RGB565_BE, false, true, 30, 26, "rgb565be z band"},
    {QS_FMT_GRAY8, false, true, 0, H, "gray8 z"},
    {QS_FMT_RGB565_LE, true, true, 0, H, "rgb565le dither z"},
    {QS_FMT_RGB565_BE, true, false, 5, 40, "rgb565be dither band"},
};
#define N_KINDS (sizeof kinds / sizeof kinds[0])

typedef struct {
    qs_light light;
    qs_material mat;
    qs_specular spec;
    uint16_t lut[256];
    qs_vtx v[TRIS][3];
} set;

static void twin_fb(twin *t, const kind *k, qs_fb *fb)
{
    memset(t, 0, sizeof *t);
    assert_int_equal(qs_fb_init(fb, t->px, sizeof t->px, k->fmt, W, H, k->y0, k->rows, 0), QS_OK);
    fb->dither = k->dither;
    fb->write_count = t->wc;
    /* a background that is no colour of the tests: a written pixel always shows */
    for (size_t i = 0; i < sizeof t->px; i++) t->px[i] = (uint8_t)(0x5Au + 7u * i);
}

/* Draw s with method m into t: the first half of the triangles through one batch, the rest
 * by qs_draw_vtx; general: qs_shade_opts.general. */
static void draw_set(twin *t, const kind *k, const set *s, qs_method m, bool general)
{
    qs_fb fb;
    twin_fb(t, k, &fb);
    qs_shade_opts o;
    memset(&o, 0, sizeof o);
    o.general = general;
    qs_target tg = {&fb, k->zbuf ? t->z : NULL, &o};
    qs_draw_batch b;
    assert_int_equal(qs_draw_batch_begin(&b, &tg, m, &s->light, &s->mat), QS_OK);
    for (int i = 0; i < TRIS; i++) {
        if (i < TRIS / 2) assert_true(qs_draw_batch_vtx(&b, s->v[i]));
        else assert_int_equal(qs_draw_vtx(&tg, m, &s->light, &s->mat, s->v[i]), QS_OK);
    }
}

static long written(const twin *t)
{
    long n = 0;
    for (size_t i = 0; i < sizeof t->wc; i++) n += t->wc[i] != 0;
    return n;
}

/* general vs shortcut, every kind; returns the pixels written (so the sets are not empty) */
static long check_set(const set *s, qs_method m, const char *what, int trial)
{
    long px = 0;
    for (size_t ki = 0; ki < N_KINDS; ki++) {
        draw_set(&A, &kinds[ki], s, m, true);
        draw_set(&B, &kinds[ki], s, m, false);
        if (memcmp(A.px, B.px, sizeof A.px) || memcmp(A.wc, B.wc, sizeof A.wc) || memcmp(A.z, B.z, sizeof A.z)) {
            for (size_t i = 0; i < sizeof A.px; i++)
                if (A.px[i] != B.px[i]) {
                    print_error("byte %zu: general %u, shortcut %u\n", i, A.px[i], B.px[i]);
                    break;
                }
            fail_msg("%s: method %s, %s, trial %d: the shortcut's pixels differ from the general path's", what,
                     qs_method_name(m), kinds[ki].name, trial);
        }
        px += written(&A);
    }
    return px;
}

/* ---- random scenes ---------------------------------------------------------------------- */

static void rand_light(qs_light *l)
{
    for (;;) {
        int32_t ld[3] = {rr(-65536, 65536), rr(-65536, 65536), rr(-20000, 65536)};
        int32_t vd[3] = {rr(-20000, 20000), rr(-20000, 20000), 65536};
        if (rnd() % 4 == 0) vd[0] = vd[1] = 0;
        if (qs_light_set(l, ld, vd) == QS_OK) return;
    }
}

static const qs_spec_method spec_methods[] = {QS_SPEC_LUT, QS_SPEC_SCHLICK, QS_SPEC_COSK2_SQRT, QS_SPEC_POLY3,
                                              QS_SPEC_SCHLICK_MOD, QS_SPEC_EXACT};

/* ks_mode: 0 = ks 0, 1 = any (0 in one set of eight) */
static void rand_material(set *s, int ks_mode)
{
    static const uint32_t ns[] = {1, 2, 5, 10, 11, 32, 100, 400, 1000};
    const uint8_t rgb[3] = {(uint8_t)rr(0, 255), (uint8_t)rr(0, 255), (uint8_t)rr(0, 255)};
    uint32_t n = rnd() % 3 ? ns[rnd() % (sizeof ns / sizeof ns[0])] : (uint32_t)rr(1, 1000);
    int32_t ks = ks_mode == 0 || rnd() % 8 == 0 ? 0 : rr(1, 65536);
    assert_int_equal(qs_material_set(&s->mat, rr(0, 26000), rr(0, 65536), ks, n, rgb), QS_OK);
    if (rnd() % 3 == 0) {
        qs_spec_method sm = spec_methods[rnd() % (sizeof spec_methods / sizeof spec_methods[0])];
        if (qs_specular_setup(&s->spec, sm, n, s->lut, 256) == QS_OK) s->mat.spec = &s->spec;
    }
}

/* A unit direction (z >= -0.3) times a length in [0.25, 1] of 2^29 (Q2.29), or zero. */
static void rand_normal(int32_t n[3], bool may_be_zero)
{
    if (may_be_zero && rnd() % 24 == 0) {
        n[0] = n[1] = n[2] = 0;
        return;
    }
    double x, y, z, l;
    do {
        x = rd(-1, 1), y = rd(-1, 1), z = rd(-0.3, 1);
        l = sqrt(x * x + y * y + z * z);
    } while (l < 0.05);
    double s = rd(0.25, 1.0) * 536870912.0 / l;
    n[0] = (int32_t)lround(x * s), n[1] = (int32_t)lround(y * s), n[2] = (int32_t)lround(z * s);
}

/* Random positions (some beyond the edges: clipped), depths and colours for triangle v. */
static void rand_tri(qs_vtx v[3])
{
    const int32_t cx = rr(-4, W + 4) * 16, cy = rr(-4, H + 4) * 16, r = rr(2, 40) * 16;
    for (int i = 0; i < 3; i++) {
        v[i].p.x_q4 = cx + rr(-r, r), v[i].p.y_q4 = cy + rr(-r, r);
        v[i].depth_q8 = (uint32_t)rr(1, (1 << 24) - 1);
        for (int k = 0; k < 3; k++) v[i].rgb_q16[k] = rnd() % 2 ? (uint32_t)rr(0, 255) << 16 : (uint32_t)rr(0, 255 << 16);
    }
}

static void same_colour(qs_vtx v[3])
{
    for (int i = 1; i < 3; i++)
        for (int k = 0; k < 3; k++) v[i].rgb_q16[k] = v[0].rgb_q16[k];
}

static void same_normal(qs_vtx v[3])
{
    for (int i = 1; i < 3; i++)
        for (int k = 0; k < 3; k++) v[i].n_q29[k] = v[0].n_q29[k];
}

/* One colour but for one channel of one vertex (a shortcut must not take it for one colour) */
static void near_colour(qs_vtx v[3])
{
    same_colour(v);
    uint32_t *c = &v[rr(0, 2)].rgb_q16[rr(0, 2)];
    *c = *c >= (1u << 16) ? *c - (uint32_t)rr(1, 1 << 16) : *c + (uint32_t)rr(1, 1 << 16);
}

/* Faceted but for one component of one vertex's normal */
static void near_normal(qs_vtx v[3])
{
    same_normal(v);
    int32_t *n = &v[rr(0, 2)].n_q29[rr(0, 2)];
    const int32_t d = rnd() % 2 ? rr(1, 64) : rr(1 << 20, 1 << 24); /* a last bit, or a visible turn */
    *n += *n > 0 ? -d : d;
}

static bool lights(qs_method m) { return (qs_method_flags(m) & QS_MF_NORMALS) != 0; }

/* ---- ks = 0 ------------------------------------------------------------------------------- */

/* Every method that lights from normals, with ks = 0 (the material's approximation set or
 * not): smooth and faceted triangles, per-vertex colours. */
static void test_ks0_every_method(void **state)
{
    (void)state;
    set s;
    long px = 0;
    int methods = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m) || !lights((qs_method)m)) continue;
        methods++;
        for (int trial = 0; trial < 30; trial++) {
            rand_light(&s.light);
            rand_material(&s, 0);
            for (int t = 0; t < TRIS; t++) {
                rand_tri(s.v[t]);
                for (int i = 0; i < 3; i++) rand_normal(s.v[t][i].n_q29, true);
                if (t == TRIS - 1) same_normal(s.v[t]);
                if (trial % 3 == 0) same_colour(s.v[t]);
            }
            px += check_set(&s, (qs_method)m, "ks = 0", trial);
        }
    }
    assert_true(methods >= 10);
    assert_true(px > 100000);
}

/* The selection itself: with any material (ks mostly not 0) and smooth normals no triangle
 * may take a shortcut that changes a pixel. */
static void test_any_material_every_method(void **state)
{
    (void)state;
    set s;
    long px = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m) || !lights((qs_method)m)) continue;
        for (int trial = 0; trial < 20; trial++) {
            rand_light(&s.light);
            rand_material(&s, 1);
            for (int t = 0; t < TRIS; t++) {
                rand_tri(s.v[t]);
                for (int i = 0; i < 3; i++) rand_normal(s.v[t][i].n_q29, true);
                if (t == 1) near_normal(s.v[t]); /* one component of one vertex off */
                if (t == 2) same_normal(s.v[t]), near_colour(s.v[t]);
                if (trial % 3 == 0 && t != 2) same_colour(s.v[t]);
            }
            px += check_set(&s, (qs_method)m, "any material", trial);
        }
    }
    assert_true(px > 100000);
}

/* The light functions: the diffuse factor of the diffuse variants is the general one's for
 * every material, and for ks = 0 the whole lighting (qs_light_normal, qs_light_from_dots:
 * the vertex pass, qs_draw_ptri, flat) is the general formula's. */
static void test_light_diffuse_variants(void **state)
{
    (void)state;
    set s;
    for (int i = 0; i < 40000; i++) {
        if (i % 64 == 0) rand_light(&s.light);
        rand_material(&s, (int)(rnd() % 2));
        int32_t n[3];
        rand_normal(n, true);
        if (rnd() % 8 == 0) n[0] = rr(-16384, 16384), n[1] = rr(-16384, 16384), n[2] = rr(-16384, 16384); /* Q1.14 */
        int32_t d0, s0, d1, s1;
        qs_light_normal_terms(&s.light, &s.mat, n[0], n[1], n[2], &d0, &s0);
        assert_int_equal(qs_light_normal_diffuse(&s.light, &s.mat, n[0], n[1], n[2]), d0);
        qs_light_normal_terms_diffuse(&s.light, &s.mat, n[0], n[1], n[2], &d1, &s1);
        assert_int_equal(d1, d0);
        assert_int_equal(s1, 0);
        const q1_30_t nl = rr(-(1 << 30) + 1, (1 << 30) - 1), nh = rr(-(1 << 30) + 1, (1 << 30) - 1);
        qs_light_terms(&s.mat, nl, nh, &d1, &s1);
        assert_int_equal(qs_light_diffuse(&s.mat, nl), d1);
        /* the general formula, then the functions with their ks = 0 path */
        uint32_t c[3] = {(uint32_t)s.mat.rgb[0] << 16, (uint32_t)s.mat.rgb[1] << 16, (uint32_t)s.mat.rgb[2] << 16};
        uint32_t g[3], o[3];
        qs_light_combine(c, d0, s0, g);
        qs_light_normal(&s.light, &s.mat, n[0], n[1], n[2], o);
        assert_memory_equal(g, o, sizeof g);
        qs_light_combine(c, d1, s1, g);
        qs_light_from_dots(&s.mat, nl, nh, o);
        assert_memory_equal(g, o, sizeof g);
        if (s.mat.ks == 0) assert_int_equal(s0, 0); /* why the ks = 0 path may drop the term */
    }
}

/* ---- one colour ------------------------------------------------------------------------- */

/* Every method drawing lit colours (flat and the Gouraud family; the lighting methods take
 * normals here too, their TRI path is gouraud-incr's), three equal colours per triangle. */
static void test_one_colour_every_method(void **state)
{
    (void)state;
    set s;
    long px = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m) || lights((qs_method)m)) continue;
        for (int trial = 0; trial < 30; trial++) {
            rand_light(&s.light);
            rand_material(&s, 1);
            for (int t = 0; t < TRIS; t++) {
                rand_tri(s.v[t]);
                if (t == 3) near_colour(s.v[t]); /* one channel of one vertex off */
                else if (t != 2) same_colour(s.v[t]); /* one of several colours among them */
                for (int i = 0; i < 3; i++) s.v[t][i].n_q29[0] = s.v[t][i].n_q29[1] = s.v[t][i].n_q29[2] = 0;
            }
            px += check_set(&s, (qs_method)m, "one colour", trial);
        }
    }
    assert_true(px > 50000);
}

/* qs_draw_tri's colours (TRI records, 0..255) for every method that draws them: the same
 * pixels as gouraud-incr's general path (the lighting methods) or the method's own. */
static void test_one_colour_tri_records(void **state)
{
    (void)state;
    long px = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m) || qs_method_is_phong_family((qs_method)m)) continue;
        const qs_method g = lights((qs_method)m) ? QS_METHOD_GOURAUD_INCR : (qs_method)m;
        if (!qs_method_available(g)) continue;
        for (int trial = 0; trial < 40; trial++) {
            const kind *k = &kinds[(size_t)trial % N_KINDS];
            qs_vtx v[3];
            rand_tri(v);
            qs_cvtx c[3];
            for (int i = 0; i < 3; i++) {
                c[i].p = v[i].p;
                for (int ch = 0; ch < 3; ch++) c[i].rgb[ch] = (uint8_t)(v[0].rgb_q16[ch] >> 16);
                for (int ch = 0; ch < 3; ch++) v[i].rgb_q16[ch] = (uint32_t)c[i].rgb[ch] << 16;
            }
            qs_fb fa, fb;
            twin_fb(&A, k, &fa);
            twin_fb(&B, k, &fb);
            qs_shade_opts o;
            memset(&o, 0, sizeof o);
            o.general = 1;
            qs_target ta = {&fa, NULL, &o};
            assert_int_equal(qs_draw_vtx(&ta, g, NULL, NULL, v), QS_OK);
            assert_int_equal(qs_draw_tri(&fb, (qs_method)m, c), QS_OK);
            assert_memory_equal(A.px, B.px, sizeof A.px);
            assert_memory_equal(A.wc, B.wc, sizeof A.wc);
            px += written(&A);
        }
    }
    assert_true(px > 10000);
}

/* ---- faceted normals ------------------------------------------------------------------- */

/* Every method that lights from normals, three equal normals per triangle (any length, zero
 * at times), one colour or several, any ks and specular approximation. */
/* Faceted normals perpendicular to L and H (N.L = N.H = 0 at every length), lengths random:
 * about 1 % of the lengths make phong-fd's Newton chain from r2 move on (or oscillate) while
 * the cosines it checks stay 0, so its faceted shortcut follows the chain to its end or to
 * its step limit. Every method that lights, against the general path. */
static void test_faceted_perpendicular_light(void **state)
{
    (void)state;
    set s;
    long px = 0;
    const int32_t ld[3] = {65536, 0, 0}, vd[3] = {0, 65536, 0};
    assert_int_equal(qs_light_set(&s.light, ld, vd), QS_OK);
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m) || !lights((qs_method)m)) continue;
        const int trials = m == QS_METHOD_PHONG_FD ? 300 : 5;
        for (int trial = 0; trial < trials; trial++) {
            rand_material(&s, 1);
            for (int t = 0; t < TRIS; t++) {
                rand_tri(s.v[t]);
                s.v[t][0].n_q29[0] = s.v[t][0].n_q29[1] = 0;
                s.v[t][0].n_q29[2] = rr(1 << 20, INT32_MAX) * (rnd() % 2 ? 1 : -1);
                same_normal(s.v[t]);
            }
            px += check_set(&s, (qs_method)m, "faceted, N perpendicular to L and H", trial);
        }
    }
    assert_true(px > 10000);
}

static void test_faceted_every_method(void **state)
{
    (void)state;
    set s;
    long px = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m) || !lights((qs_method)m)) continue;
        for (int trial = 0; trial < 40; trial++) {
            rand_light(&s.light);
            rand_material(&s, 1);
            for (int t = 0; t < TRIS; t++) {
                rand_tri(s.v[t]);
                rand_normal(s.v[t][0].n_q29, true);
                same_normal(s.v[t]);
                if (trial % 2 == 0 || t < 2) same_colour(s.v[t]);
            }
            px += check_set(&s, (qs_method)m, "faceted", trial);
        }
    }
    assert_true(px > 100000);
}

/* A faceted triangle near the specular peak (H as the normal): the power at its largest,
 * where a one-step error in the lit value shows in every format. */
static void test_faceted_at_the_highlight(void **state)
{
    (void)state;
    set s;
    long px = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m) || !lights((qs_method)m)) continue;
        for (int trial = 0; trial < 20; trial++) {
            rand_light(&s.light);
            rand_material(&s, 1);
            if (s.mat.ks == 0) s.mat.ks = 40000;
            for (int t = 0; t < TRIS; t++) {
                rand_tri(s.v[t]);
                const double sc = rd(0.3, 1.0) * 0.5; /* H is Q1.30: Q2.29 at half, times the length */
                const int32_t j = rr(-2000, 2000);
                s.v[t][0].n_q29[0] = (int32_t)(s.light.h.x * sc) + j;
                s.v[t][0].n_q29[1] = (int32_t)(s.light.h.y * sc) - j;
                s.v[t][0].n_q29[2] = (int32_t)(s.light.h.z * sc);
                same_normal(s.v[t]);
                if (t % 2) same_colour(s.v[t]);
            }
            px += check_set(&s, (qs_method)m, "faceted highlight", trial);
        }
    }
    assert_true(px > 50000);
}

/* The Phong family's colour planes: a channel equal at the three vertices is set without
 * qs_plane_fit; it must be the plane qs_plane_fit gives (every field), whatever the triangle. */
static void test_constant_colour_planes(void **state)
{
    (void)state;
    const qs_rect clip = {0, 0, 2048, 2048};
    int fitted = 0;
    for (int i = 0; i < 20000; i++) {
        qs_vtx v[3];
        rand_tri(v);
        if (rnd() % 4 == 0) /* huge and far triangles too (the plane's slow path) */
            for (int j = 0; j < 3; j++) v[j].p.x_q4 = rr(-30000, 30000) * 16, v[j].p.y_q4 = rr(-30000, 30000) * 16;
        qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
        qs_raster_tri t;
        if (qs_raster_setup(&t, p, &clip) != QS_OK || t.empty) continue;
        qs_plane_basis b;
        qs_plane_basis_init(&b, &t);
        uint32_t rgb[3][3];
        int32_t n[3][3];
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++) rgb[j][k] = v[rnd() % 2 ? 0 : j].rgb_q16[k], n[j][k] = rr(-(1 << 29), 1 << 29);
        if (rnd() % 2) same_colour(v), rgb[1][1] = rgb[2][1] = rgb[0][1];
        qs_plane pl[3], col[3];
        qs_phong_planes(pl, col, &b, (const int32_t(*)[3])n, (const uint32_t(*)[3])rgb, 0);
        for (int k = 0; k < 3; k++) {
            const int32_t c[3] = {(int32_t)rgb[0][k], (int32_t)rgb[1][k], (int32_t)rgb[2][k]};
            qs_plane f;
            qs_plane_fit(&f, &b, c);
            assert_int_equal(col[k].v_ref, f.v_ref);
            assert_int_equal(col[k].dx, f.dx);
            assert_int_equal(col[k].dy, f.dy);
            assert_int_equal(col[k].ref_x, f.ref_x);
            assert_int_equal(col[k].ref_y, f.ref_y);
            fitted += c[0] == c[1] && c[0] == c[2];
        }
    }
    assert_true(fitted > 5000);
}

/* Every RGB888 byte and RGB565 level has the fill channel the stores turn into it (quadratic's
 * raw pixels filled through the packer). */
static void test_fill_channels_of_raw_values(void **state)
{
    (void)state;
    for (uint32_t b = 0; b < 256; b++) assert_int_equal(qs_pack_c8(qs_fill_c8_of_byte(b)), b);
    for (uint32_t l = 0; l < 64; l++) {
        const uint32_t g = qs_fill_c8_of_level(l, 63), rb = qs_fill_c8_of_level(l & 31u, 31);
        assert_int_equal(qs_pack_565_round(rb, g, rb), ((l & 31u) << 11) | (l << 5) | (l & 31u));
        assert_true(g <= 255u * 256u + QS_PACK_BIAS_Q8); /* inside the packer's input range */
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_light_diffuse_variants),
        cmocka_unit_test(test_constant_colour_planes),
        cmocka_unit_test(test_fill_channels_of_raw_values),
        cmocka_unit_test(test_ks0_every_method),
        cmocka_unit_test(test_any_material_every_method),
        cmocka_unit_test(test_one_colour_every_method),
        cmocka_unit_test(test_one_colour_tri_records),
        cmocka_unit_test(test_faceted_every_method),
        cmocka_unit_test(test_faceted_perpendicular_light),
        cmocka_unit_test(test_faceted_at_the_highlight),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
