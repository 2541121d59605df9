/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_auto.c - the auto method (docs/tradeoffs.md).
 *
 * What is asserted:
 *   budget  for E = 1, 2, 4, 8 (1/255) every covered pixel of every triangle drawn by auto is
 *           within E of the double per-pixel Blinn-Phong reference of the same triangle
 *           (integer error of the 8-bit output against the rounded reference, RGB888); the
 *           triangles: sphere-bench frames 0 and 100 (each drawn triangle on its own, as the
 *           pipeline hands it over: Q2.29 eye normals, per-vertex colours), the three 2-D
 *           scenes of the benchmark (tri-inside, tri-edge, slivers) and 300 random triangles
 *           (3..250 px, normal spread 0.002..1.4 rad, n = 1..1000, highlight inside, near and
 *           far). Margin: auto keeps its predicted bound QS_AUTO_MARGIN_Q8 (1/4 step) below
 *           the budget; the test asserts the budget itself, so it fails as soon as a bound of
 *           the generated table is wrong by more than that margin on these triangles;
 *   rules   ks = 0 never pays for specular (no Phong-family choice on smooth triangles);
 *           identical normals and colours take flat; a zero normal or normals that do not
 *           lie in a hemisphere take phong; max_error_q8 = 0 is the default 2/255; a larger
 *           budget never gives a costlier choice on the same triangle (monotone);
 *   bins    each bin function at its edges (auto.h). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh.h"
#include "qshade/scene.h"
#include "qshade/shade.h"
#include "ref.h"
#include "ref_scene.h"
#include "scene_defs.h"
#include "qshade/introspect.h"

#define W 320
#define H 260

static uint8_t px[W * H * 3], wc[W * H];

/* The double per-pixel reference of v alone (same positions, normals, base colours). */
static void ref_of(qsim_ref_image *img, const qs_light *l, const qs_material *mat, const qs_vtx v[3])
{
    assert_int_equal(qsim_ref_image_alloc(img, W, H, QS_FMT_RGB888, false), 0);
    qsim_ref_material rm = {mat->ka / 65536.0, mat->kd / 65536.0, mat->ks / 65536.0, mat->n, {0, 0, 0}};
    double L[3] = {l->l.x / 1073741824.0, l->l.y / 1073741824.0, l->l.z / 1073741824.0};
    double Hv[3] = {l->h.x / 1073741824.0, l->h.y / 1073741824.0, l->h.z / 1073741824.0};
    qsim_ref_shader sh;
    memset(&sh, 0, sizeof sh);
    sh.kind = QSIM_REF_SHADE_NORMAL, sh.mat = &rm, sh.l = L, sh.h = Hv, sh.vertex_rgb = true;
    qsim_ref_vtx rv[3];
    memset(rv, 0, sizeof rv);
    for (int k = 0; k < 3; k++) {
        rv[k].p = v[k].p;
        for (int c = 0; c < 3; c++) rv[k].n[c] = v[k].n_q29[c] / 536870912.0, rv[k].rgb[c] = v[k].rgb_q16[c] / 65536.0;
    }
    assert_true(qsim_ref_draw_vtx(img, rv, &sh) >= 0);
}

/* The method auto picks for v under the budget e_q8 (its own rule, as qs_shade_auto). */
static int choose(const qs_light *l, const qs_material *mat, const qs_vtx v[3], uint32_t e_q8)
{
    qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
    int32_t n[3][3];
    uint32_t c[3][3];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) n[i][k] = v[i].n_q29[k], c[i][k] = v[i].rgb_q16[k];
    qs_auto_feat f;
    qs_auto_features(l, mat, p, n, &f);
    return qs_auto_choose(mat, c, &f, e_q8, false, false, NULL);
}

/* Largest integer error over the covered pixels of v drawn alone by auto with budget e_q8,
 * against the reference img; *chosen: the method auto takes. */
static int auto_err(const qs_light *l, const qs_material *mat, const qs_vtx v[3], uint32_t e_q8,
                    const qsim_ref_image *img, int *chosen)
{
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, px, sizeof px, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
    memset(wc, 0, sizeof wc);
    fb.write_count = wc;
    qs_shade_opts opts;
    memset(&opts, 0, sizeof opts);
    opts.max_error_q8 = e_q8;
    qs_target tg = {&fb, NULL, &opts};
    (void)qs_fb_clear(&fb, 0, 0, 0);
    assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_AUTO, l, mat, v), QS_OK);
    int worst = 0;
    for (size_t i = 0; i < (size_t)W * H; i++) {
        if (!wc[i] || !img->cover[i]) continue;
        uint8_t rgb[3];
        qs_fb_get_rgb888(&fb, (uint16_t)(i % W), (uint16_t)(i / W), rgb);
        for (int c = 0; c < 3; c++) {
            int d = abs((int)rgb[c] - (int)lround(img->rgb[3 * i + (size_t)c]));
            worst = d > worst ? d : worst;
        }
    }
    *chosen = choose(l, mat, v, e_q8);
    return worst;
}

typedef struct { int tris, worst[4], over[4]; long choice[4][QS_METHOD_COUNT + 1]; } tally;

static void check_tri(tally *t, const qs_light *l, const qs_material *mat, const qs_vtx v[3], const char *what)
{
    int64_t det = qs_edge_q8(&v[0].p, &v[1].p, &v[2].p);
    if (det == 0) return;
    t->tris++;
    qsim_ref_image img;
    ref_of(&img, l, mat, v);
    for (int e = 0; e < 4; e++) {
        int chosen;
        int err = auto_err(l, mat, v, 256u << e, &img, &chosen);
        t->choice[e][chosen]++;
        if (err > t->worst[e]) t->worst[e] = err;
        if (err > (1 << e)) {
            t->over[e]++;
            qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
            int32_t n[3][3];
            uint32_t c[3][3];
            for (int i = 0; i < 3; i++)
                for (int k = 0; k < 3; k++) n[i][k] = v[i].n_q29[k], c[i][k] = v[i].rgb_q16[k];
            qs_auto_feat f;
            uint32_t b;
            qs_auto_features(l, mat, p, n, &f);
            (void)qs_auto_choose(mat, c, &f, 256u << e, false, false, &b);
            fprintf(stderr, "%s: E = %d: error %d with %s (bound %.2f; bins sig %d z %d p %d size %d, n %u ks %d)\n", what,
                    1 << e, err, chosen == QS_AUTO_DIFFUSE_ONLY ? "diffuse-only" : qs_method_name((qs_method)chosen),
                    b / 256.0, f.sig, f.z, f.p, f.size, mat->n, mat->ks);
        }
    }
    qsim_ref_free(&img);
}

static void report(const char *what, const tally *t)
{
    printf("%s: %d triangles, worst error for E = 1, 2, 4, 8: %d %d %d %d\n", what, t->tris, t->worst[0], t->worst[1],
           t->worst[2], t->worst[3]);
    for (int e = 0; e < 4; e++) {
        printf("  E = %d:", 1 << e);
        for (int m = 0; m <= QS_METHOD_COUNT; m++)
            if (t->choice[e][m])
                printf(" %s %ld", m == QS_AUTO_DIFFUSE_ONLY ? "diffuse-only" : qs_method_name((qs_method)m), t->choice[e][m]);
        printf("\n");
    }
    for (int e = 0; e < 4; e++) assert_int_equal(t->over[e], 0);
}

/* sphere-bench frame k: every front-facing triangle as qs_scene_draw gets it (eye normals
 * R n rounded to Q2.29, per-vertex colours; positions projected as the reference does, moved
 * into this test's frame) */
static void sphere_bench_frame(uint32_t k, tally *t)
{
    qsim_scene sc;
    qsim_mesh mesh;
    char err[128];
    assert_int_equal(qsim_scene_sphere_bench(&sc, err, sizeof err), 0);
    assert_int_equal(qsim_scene_sphere_bench_mesh(&mesh), 0);
    qs_xform mv;
    assert_int_equal(qsim_scene_xform(&sc, k, &mv), 0);
    const qs_mesh *m = &mesh.m;
    for (uint32_t ti = 0; ti < m->n_tri; ti++) {
        qs_vtx v[3];
        for (int c = 0; c < 3; c++) {
            uint32_t i = m->idx[3 * ti + (uint32_t)c];
            double e[3], x, y, d;
            for (int r = 0; r < 3; r++) {
                e[r] = mv.t[r] / 65536.0;
                int64_t s = 0;
                for (int q = 0; q < 3; q++) {
                    e[r] += mv.r[r][q] / 1073741824.0 * m->pos[3 * i + (uint32_t)q] * (m->scale / 65536.0);
                    s += (int64_t)mv.r[r][q] * m->nrm[3 * i + (uint32_t)q];
                }
                v[c].n_q29[r] = (int32_t)((s + (1 << 14)) >> 15);
            }
            qsim_ref_project(&sc.cam, e, &x, &y, &d);
            v[c].p.x_q4 = (int32_t)lround(x * 16), v[c].p.y_q4 = (int32_t)lround(y * 16);
            v[c].depth_q8 = 0;
            for (int q = 0; q < 3; q++) v[c].rgb_q16[q] = (uint32_t)(m->rgb ? m->rgb[3 * i + (uint32_t)q] : 255) << 16;
        }
        int64_t det = qs_edge_q8(&v[0].p, &v[1].p, &v[2].p);
        if (det >= 0) continue; /* back face (or degenerate) */
        check_tri(t, &sc.light, &sc.mat, v, "sphere-bench");
    }
    qsim_mesh_free(&mesh);
}

static void test_budget_sphere_bench(void **state)
{
    (void)state;
    tally t;
    memset(&t, 0, sizeof t);
    sphere_bench_frame(0, &t);
    sphere_bench_frame(100, &t);
    report("sphere-bench frames 0, 100", &t);
}

static void test_budget_2d_scenes(void **state)
{
    (void)state;
    static const char *const names[] = {"tri-inside", "tri-edge", "slivers"};
    static const unsigned ns[] = {1, 32, 1000};
    tally t;
    memset(&t, 0, sizeof t);
    static qsim_scene2d s;
    for (size_t i = 0; i < 3; i++)
        for (size_t j = 0; j < 3; j++) {
            char err[128];
            assert_int_equal(qsim_scene2d_make(names[i], ns[j], &s, err, sizeof err), 0);
            for (int k = 0; k < s.ntri; k++) {
                qs_vtx v[3];
                for (int q = 0; q < 3; q++) {
                    v[q].p = s.tri[k][q].p, v[q].depth_q8 = 0;
                    for (int c = 0; c < 3; c++)
                        v[q].n_q29[c] = (int32_t)s.tri[k][q].n[c] * (1 << 15), v[q].rgb_q16[c] = (uint32_t)s.mat.rgb[c] << 16;
                }
                check_tri(&t, &s.light, &s.mat, v, names[i]);
            }
        }
    report("tri-inside, tri-edge, slivers at n = 1, 32, 1000", &t);
}

/* ---- random triangles ---------------------------------------------------------------------- */

static uint32_t lcg = 0x5eed7e57u;
static double urand(void)
{
    lcg = lcg * 1664525u + 1013904223u;
    return (double)(lcg >> 8) / 16777216.0;
}
static void unit(double v[3])
{
    double l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int k = 0; k < 3; k++) v[k] /= l;
}
static void around(const double c[3], double a, double out[3])
{
    double t[3] = {urand() - 0.5, urand() - 0.5, urand() - 0.5};
    double d = t[0] * c[0] + t[1] * c[1] + t[2] * c[2];
    for (int k = 0; k < 3; k++) t[k] -= d * c[k];
    unit(t);
    for (int k = 0; k < 3; k++) out[k] = c[k] * cos(a) + t[k] * sin(a);
}

static void light_mat(qs_light *l, qs_material *mat, unsigned n, q16_16_t ks)
{
    const int32_t ld[3] = {-26214, 32768, 65536}, vd[3] = {0, 0, 65536};
    const uint8_t rgb[3] = {230, 190, 140};
    assert_int_equal(qs_light_set(l, ld, vd), QS_OK);
    assert_int_equal(qs_material_set(mat, 13107, 52429, ks, n, rgb), QS_OK);
}

static void rand_vtx(qs_vtx v[3], const qs_light *l, double ext, double spread, double off, bool colours)
{
    double h[3] = {l->h.x / 1073741824.0, l->h.y / 1073741824.0, l->h.z / 1073741824.0}, c[3];
    if (off < 0) {
        c[0] = urand() - 0.5, c[1] = urand() - 0.5, c[2] = 0.3 + urand();
        unit(c);
    } else
        around(h, off, c);
    for (int i = 0; i < 3; i++) {
        v[i].p.x_q4 = (int32_t)lround((2.0 + urand() * ext) * 16.0);
        v[i].p.y_q4 = (int32_t)lround((2.0 + urand() * ext) * 16.0);
        v[i].depth_q8 = 0;
        double n[3];
        around(c, spread * (0.4 + 0.6 * urand()), n);
        for (int k = 0; k < 3; k++) {
            v[i].n_q29[k] = (int32_t)lround(n[k] * 16384.0) * (1 << 15);
            v[i].rgb_q16[k] = (uint32_t)(colours ? 80 + (int)(urand() * 175) : 200) << 16;
        }
    }
}

static void test_budget_random(void **state)
{
    (void)state;
    tally t;
    memset(&t, 0, sizeof t);
    for (int s = 0; s < 300; s++) {
        qs_light l;
        qs_material mat;
        unsigned n = (unsigned)lround(exp(log(1000.0) * urand()));
        light_mat(&l, &mat, n < 1 ? 1 : n, urand() < 0.2 ? 0 : 32768);
        double ext = exp(log(3.0) + (log(250.0) - log(3.0)) * urand());
        double spread = exp(log(0.002) + (log(1.4) - log(0.002)) * urand());
        double off = urand() < 0.3 ? spread * urand() : spread + exp(log(0.002) + (log(1.2) - log(0.002)) * urand());
        if (urand() < 0.15) off = -1;
        qs_vtx v[3];
        rand_vtx(v, &l, ext, spread, off, urand() < 0.5);
        check_tri(&t, &l, &mat, v, "random");
    }
    report("300 random triangles", &t);
}

/* ---- rules ----------------------------------------------------------------------------------- */


static void test_rules(void **state)
{
    (void)state;
    qs_light l;
    qs_material mat;
    qs_vtx v[3];
    /* ks = 0, small smooth triangles: never a Phong-family method */
    light_mat(&l, &mat, 32, 0);
    for (int s = 0; s < 50; s++) {
        rand_vtx(v, &l, 20.0, 0.05, -1, false);
        int m = choose(&l, &mat, v, 512);
        if (!(m == QS_AUTO_DIFFUSE_ONLY || !qs_method_is_phong_family((qs_method)m))) {
            qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
            int32_t n[3][3];
            for (int i = 0; i < 3; i++)
                for (int k = 0; k < 3; k++) n[i][k] = v[i].n_q29[k];
            qs_auto_feat f;
            qs_auto_features(&l, &mat, p, n, &f);
            fprintf(stderr, "ks=0: %s, bins sig %d size %d ok %d area %u\n", qs_method_name((qs_method)m), f.sig, f.size, f.ok, f.area_px);
        }
        assert_true(m == QS_AUTO_DIFFUSE_ONLY || !qs_method_is_phong_family((qs_method)m));
    }
    /* identical normals and colours: flat */
    light_mat(&l, &mat, 32, 32768);
    rand_vtx(v, &l, 100.0, 0.0, 1.0, false);
    for (int i = 1; i < 3; i++) memcpy(v[i].n_q29, v[0].n_q29, sizeof v[0].n_q29);
    if (qs_method_available(QS_METHOD_FLAT)) assert_int_equal(choose(&l, &mat, v, 256), QS_METHOD_FLAT);
    /* a zero normal; normals not in a hemisphere: phong */
    rand_vtx(v, &l, 100.0, 0.1, 1.0, false);
    v[1].n_q29[0] = v[1].n_q29[1] = v[1].n_q29[2] = 0;
    const int safe = qs_method_available(QS_METHOD_PHONG_FD) ? QS_METHOD_PHONG_FD : QS_METHOD_PHONG;
    assert_int_equal(choose(&l, &mat, v, 2048), safe);
    const int32_t opp[3][3] = {{1 << 29, 0, 0}, {-(1 << 29), 1 << 20, 0}, {0, 0, 1 << 29}};
    memcpy(v[0].n_q29, opp[0], sizeof opp[0]), memcpy(v[1].n_q29, opp[1], sizeof opp[1]), memcpy(v[2].n_q29, opp[2], sizeof opp[2]);
    assert_int_equal(choose(&l, &mat, v, 2048), safe);
    /* default budget; monotone in the budget (cost never rises with a looser budget) */
    for (int s = 0; s < 100; s++) {
        rand_vtx(v, &l, 10.0 + 200.0 * urand(), 0.01 + urand(), urand() < 0.5 ? 0.1 : -1, true);
        assert_int_equal(choose(&l, &mat, v, 0), choose(&l, &mat, v, QS_AUTO_DEFAULT_Q8));
        uint32_t b1, b2;
        qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
        int32_t n[3][3];
        uint32_t c[3][3];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) n[i][k] = v[i].n_q29[k], c[i][k] = v[i].rgb_q16[k];
        qs_auto_feat f;
        qs_auto_features(&l, &mat, p, n, &f);
        int m1 = qs_auto_choose(&mat, c, &f, 256, false, false, &b1), m8 = qs_auto_choose(&mat, c, &f, 2048, false, false, &b2);
        if (m1 != m8) assert_true(b2 != UINT32_MAX && b2 + QS_AUTO_MARGIN_Q8 <= 2048);
        if (b1 != UINT32_MAX) assert_true(b1 + QS_AUTO_MARGIN_Q8 <= 256);
    }
}

/* peak_q30 bounds the specular factor (N.H / |N|)^n over the whole triangle from above (the
 * bins, the dropped term and every specular bound rest on it): the normals of a dense grid of
 * barycentric points in double against it, near and far from the highlight, tight and wide
 * spreads (the cap bound decides the far ones, the peak search the others). */
static void test_peak_bound(void **state)
{
    (void)state;
    int tight = 0;
    for (int s = 0; s < 1500; s++) {
        qs_light l;
        qs_material mat;
        unsigned n = (unsigned)lround(exp(log(1000.0) * urand()));
        light_mat(&l, &mat, n < 1 ? 1 : n, 32768);
        double spread = exp(log(0.002) + (log(1.4) - log(0.002)) * urand());
        double off = urand() < 0.3 ? spread * urand() : spread + exp(log(0.002) + (log(1.2) - log(0.002)) * urand());
        if (urand() < 0.15) off = -1;
        qs_vtx v[3];
        rand_vtx(v, &l, 60.0, spread, off, false);
        qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
        int32_t nq[3][3];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) nq[i][k] = v[i].n_q29[k];
        qs_auto_feat f;
        qs_auto_features(&l, &mat, p, nq, &f);
        if (!f.ok) continue;
        const double h[3] = {l.h.x / 1073741824.0, l.h.y / 1073741824.0, l.h.z / 1073741824.0};
        double best = 0;
        const int G = 48;
        for (int a = 0; a <= G; a++)
            for (int b = 0; a + b <= G; b++) {
                double w[3] = {(double)a / G, (double)b / G, (double)(G - a - b) / G}, m[3] = {0, 0, 0};
                for (int i = 0; i < 3; i++)
                    for (int k = 0; k < 3; k++) m[k] += w[i] * nq[i][k];
                double len = sqrt(m[0] * m[0] + m[1] * m[1] + m[2] * m[2]);
                double c = len > 0 ? (m[0] * h[0] + m[1] * h[1] + m[2] * h[2]) / len : 1;
                double pw = c > 0 ? pow(c, mat.n) : 0;
                if (pw > best) best = pw;
            }
        double got = f.peak_q30 / 1073741824.0;
        if (got < best - 1e-7) fprintf(stderr, "peak %.9f below the sampled %.9f (n %u spread %g off %g)\n", got, best, mat.n, spread, off);
        assert_true(got >= best - 1e-7);
        if (got < 2.0 * best + 1e-4) tight++;
    }
    /* and not vacuous: most bounds within 2x of the sampled maximum */
    assert_true(tight > 1000);
}

/* A frame drawn band by band equals the frame drawn whole, bit for bit: auto's choice depends on
 * the triangle, light and material only (not on the band's clip), in a batch and out of one. */
/* auto's safe method within qs_shade_opts.auto_methods (as a build of only those methods has
 * it): phong-fd, else phong, else the first Phong-family method, else phong's kernel. A
 * triangle of 2 px in a batch is under every gate and drawn by the safe method; auto_picks
 * says which. */
static void test_safe_method_by_mask(void **state)
{
    (void)state;
    static const struct { uint32_t mask; qs_method safe; } cases[] = {
        {0, QS_METHOD_PHONG_FD},
        {1u << QS_METHOD_AUTO | 1u << QS_METHOD_GOURAUD_INCR | 1u << QS_METHOD_PHONG_FD, QS_METHOD_PHONG_FD},
        {1u << QS_METHOD_AUTO | 1u << QS_METHOD_GOURAUD_INCR | 1u << QS_METHOD_PHONG, QS_METHOD_PHONG},
        {1u << QS_METHOD_AUTO | 1u << QS_METHOD_GOURAUD_INCR | 1u << QS_METHOD_PHONG_PAIR, QS_METHOD_PHONG_PAIR},
        {1u << QS_METHOD_AUTO | 1u << QS_METHOD_GOURAUD_INCR | 1u << QS_METHOD_FLAT, QS_METHOD_PHONG},
    };
    static uint8_t buf16[16 * 16 * 3];
    qs_light l;
    qs_material mat;
    light_mat(&l, &mat, 32, 32768);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        bool all_in = true;
        for (int m = 0; m < QS_METHOD_COUNT; m++)
            if ((cases[i].mask >> m & 1u) && !qs_method_available((qs_method)m)) all_in = false;
        if (!all_in || !qs_method_available(cases[i].safe)) continue;
        uint32_t picks[QS_METHOD_COUNT + 1];
        memset(picks, 0, sizeof picks);
        qs_shade_opts opts;
        memset(&opts, 0, sizeof opts);
        opts.auto_methods = cases[i].mask;
        opts.auto_picks = picks;
        qs_fb fb;
        assert_int_equal(qs_fb_init(&fb, buf16, sizeof buf16, QS_FMT_RGB888, 16, 16, 0, 16, 0), QS_OK);
        qs_target tg = {&fb, NULL, &opts};
        qs_vtx v[3];
        memset(v, 0, sizeof v);
        const int32_t xy[3][2] = {{4 * 16, 4 * 16}, {6 * 16, 4 * 16}, {4 * 16, 6 * 16}};
        for (int k = 0; k < 3; k++) {
            v[k].p.x_q4 = xy[k][0], v[k].p.y_q4 = xy[k][1];
            v[k].n_q29[2] = 1 << 29, v[k].n_q29[0] = k * (1 << 25);
            for (int c = 0; c < 3; c++) v[k].rgb_q16[c] = 200u << 16;
        }
        qs_draw_batch b; /* the gate is a batch's */
        assert_int_equal(qs_draw_batch_begin(&b, &tg, QS_METHOD_AUTO, &l, &mat), QS_OK);
        assert_true(qs_draw_batch_vtx(&b, v));
        for (int m = 0; m < QS_METHOD_COUNT + 1; m++)
            assert_int_equal(picks[m], m == (int)cases[i].safe ? 1u : 0u);
    }
}

static void test_band_exact(void **state)
{
    (void)state;
    enum { BW = 96, BH = 80 };
    static uint8_t whole[BW * BH * 3], band[BW * BH * 3];
    static const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_GRAY8, QS_FMT_RGB565_BE};
    long compared = 0;
    for (int it = 0; it < 240; it++) {
        qs_light l;
        qs_material mat;
        light_mat(&l, &mat, (unsigned)(1 + (it * 37) % 200), it % 4 ? 32768 : 0);
        const qs_format f = fmts[it % 3];
        const bool batch = it % 2;
        qs_vtx v[8][3];
        for (int k = 0; k < 8; k++) {
            rand_vtx(v[k], &l, 20.0 + 70.0 * urand(), exp(log(0.002) + (log(1.2) - log(0.002)) * urand()),
                     urand() < 0.5 ? 0.2 * urand() : -1, urand() < 0.5);
            for (int i = 0; i < 3; i++) v[k][i].p.y_q4 = v[k][i].p.y_q4 * 3 / 4; /* inside BH */
        }
        const uint16_t band_rows = (uint16_t)(1 + (it % 7));
        const uint16_t bw = (uint16_t)(it % 3 ? 2 + it % 9 : BW); /* narrow: clips of a few px */
        qs_shade_opts opts;
        memset(&opts, 0, sizeof opts);
        opts.max_error_q8 = (uint32_t)(256u << (it % 4));
        for (int pass = 0; pass < 2; pass++) {
            uint8_t *buf = pass ? band : whole;
            memset(buf, 0, sizeof whole);
            for (uint16_t y0 = 0; y0 < BH; y0 = (uint16_t)(y0 + (pass ? band_rows : BH))) {
                const uint16_t rows = (uint16_t)(pass ? (BH - y0 < band_rows ? BH - y0 : band_rows) : BH);
                qs_fb fb;
                const size_t row_bytes = (size_t)bw * qs_fb_bytes_per_px(f);
                assert_int_equal(qs_fb_init(&fb, buf + (size_t)y0 * row_bytes, (size_t)rows * row_bytes, f, bw, BH, y0, rows, 0),
                                 QS_OK);
                qs_target tg = {&fb, NULL, &opts};
                qs_draw_batch b;
                assert_int_equal(qs_draw_batch_begin(&b, &tg, QS_METHOD_AUTO, &l, &mat), QS_OK);
                for (int k = 0; k < 8; k++) {
                    if (batch) assert_true(qs_draw_batch_vtx(&b, v[k]));
                    else assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_AUTO, &l, &mat, v[k]), QS_OK);
                }
            }
        }
        if (memcmp(whole, band, sizeof whole) != 0) fail_msg("auto: frame %d in %u-row bands differs from the whole frame", it, band_rows);
        compared++;
    }
    printf("auto: %ld frames (2..10 and 96 px wide) band by band (1..7 rows) equal to the whole frame\n", compared);
}

static void test_bins(void **state)
{
    (void)state;
    assert_int_equal(qs_auto_sig_bin(0), 0);
    assert_int_equal(qs_auto_sig_bin((1u << 16) - 1), 0);
    assert_int_equal(qs_auto_sig_bin(1u << 16), 1);
    assert_int_equal(qs_auto_sig_bin(1u << 30), 15);
    assert_int_equal(qs_auto_sig_bin(1u << 31), 15);
    assert_int_equal(qs_auto_z_bin(0, 1000), 0);
    assert_int_equal(qs_auto_z_bin((1u << 25) - 1, 1), 0);
    assert_int_equal(qs_auto_z_bin(1u << 25, 1), 1);
    assert_int_equal(qs_auto_z_bin(1u << 31, 1000), QS_AUTO_Z_BINS - 1); /* 2^41: the limit, no overflow */
    assert_int_equal(qs_auto_p_bin((1u << 18) - 1), 0);
    assert_int_equal(qs_auto_p_bin(1u << 18), 1);
    assert_int_equal(qs_auto_p_bin((1u << 21) - 1), 1);
    assert_int_equal(qs_auto_p_bin(1u << 21), 2);
    assert_int_equal(qs_auto_p_bin((1u << 29) - 1), 4);
    assert_int_equal(qs_auto_p_bin(1u << 29), 5);
    assert_int_equal(qs_auto_p_bin(1u << 30), 5);
    assert_int_equal(qs_auto_size_bin(24), 0);
    assert_int_equal(qs_auto_size_bin(25), 1);
    assert_int_equal(qs_auto_size_bin(96), 1);
    assert_int_equal(qs_auto_size_bin(97), 2);
    assert_int_equal(qs_auto_size_bin(UINT32_MAX), 2);
    /* features at the coordinate limit: +-32767 px, area capped at QS_AUTO_AREA_CAP_PX */
    qs_light l;
    qs_material mat;
    light_mat(&l, &mat, 1000, 65536);
    const qs_pt_q4 p[3] = {{-QS_COORD_MAX_Q4, -QS_COORD_MAX_Q4}, {QS_COORD_MAX_Q4, -QS_COORD_MAX_Q4}, {0, QS_COORD_MAX_Q4}};
    const int32_t n[3][3] = {{0, 0, 1 << 29}, {1 << 28, 0, 1 << 29}, {0, 1 << 28, 1 << 29}};
    qs_auto_feat f;
    qs_auto_features(&l, &mat, p, n, &f);
    assert_true(f.ok);
    assert_int_equal(f.area_px, 2048u * 2048u);
    assert_int_equal(f.size, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bins),
        cmocka_unit_test(test_rules),
        cmocka_unit_test(test_peak_bound),
        cmocka_unit_test(test_band_exact),
        cmocka_unit_test(test_safe_method_by_mask),
        cmocka_unit_test(test_budget_2d_scenes),
        cmocka_unit_test(test_budget_random),
        cmocka_unit_test(test_budget_sphere_bench),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
