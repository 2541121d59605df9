/* SPDX-License-Identifier: MIT */
/* tests/unit/scene/test_scene_nodepth.c - a closed convex mesh drawn with back faces culled
 * needs no depth test (qs_scene_depth_free): without a z-buffer (qs_target.zbuf NULL)
 * qs_scene_draw writes the pixels it writes with one, for every method and format, full frame
 * and bands. Meshes: the convex procedural sphere at several resolutions (exactly convex in
 * its integer positions), the cube, and random convex hulls built here in integer
 * coordinates, each analysed by qs_mesh_analyze. The hulls and the cube must match exactly; on
 * the spheres projection rounding can fold a silhouette sliver over a front face (a pixel the
 * z-buffer gives the sliver on a depth tie): their differing pixels are counted and bounded
 * by the figure docs/scene-cost.md gives. Controls that show the test can fail: the sphere
 * drawn in mesh order (no sliver pass), a torus (closed, not convex: refused, and it differs
 * in mesh order), a far plane beyond 4096 near (refused: depths round to 0). */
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

#ifndef W /* -DW=320 -DH=240 -DSPHERE_VIEWS=... for the figure of docs/scene-cost.md */
#define W 96
#define H 72
#endif
#ifndef HULLS
#define HULLS 30
#endif
#ifndef SPHERE_VIEWS
#define SPHERE_VIEWS 12
#endif
#define DEG(d) ((qs_bangle_t)((d) / 360.0 * 4294967296.0))

static uint64_t rng = 0x9e3779b97f4a7c15u;
static uint32_t rnd(void)
{
    rng = rng * 6364136223846793005u + 1442695040888963407u;
    return (uint32_t)(rng >> 33);
}

static uint8_t scratch[8192 * QS_SCENE_VTX_BYTES] __attribute__((aligned(8)));
static uint8_t with_z[W * H * 3], without_z[W * H * 3];
static uint16_t zbuf[W * H];

/* Every vertex on or behind every face plane, in the integer positions (the property relied
 * on), checked here independently of qs_mesh_analyze. */
static bool exactly_convex(const qs_mesh *m)
{
    for (unsigned t = 0; t < m->n_tri; t++) {
        const int16_t *a = m->pos + 3 * m->idx[3 * t], *b = m->pos + 3 * m->idx[3 * t + 1];
        const int16_t *c = m->pos + 3 * m->idx[3 * t + 2];
        int64_t u[3], v[3];
        for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], v[k] = c[k] - a[k];
        int64_t n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        for (unsigned p = 0; p < m->n_vert; p++) {
            const int16_t *q = m->pos + 3 * p;
            if (n[0] * (q[0] - a[0]) + n[1] * (q[1] - a[1]) + n[2] * (q[2] - a[2]) > 0) return false;
        }
    }
    return true;
}

/* Draw m twice (z-buffered, and without a z-buffer) into bands of `rows` rows; returns the number
 * of differing pixels and the covered pixels (pixels that differ from the clear colour). */
static size_t draw_pair(const qs_mesh *m, const qs_scene_params *sp, qs_format fmt, int rows, size_t *covered)
{
    assert_int_equal(qs_scene_prepare(sp, m, scratch, sizeof scratch), QS_OK);
    size_t pitch = 0;
    for (int pass = 0; pass < 2; pass++) {
        uint8_t *out = pass ? without_z : with_z;
        for (int y0 = 0; y0 < H; y0 += rows) {
            uint16_t n = (uint16_t)(y0 + rows > H ? H - y0 : rows);
            static uint8_t band[W * H * 3];
            qs_fb b;
            assert_int_equal(qs_fb_init(&b, band, sizeof band, fmt, W, H, (uint16_t)y0, n, 0), QS_OK);
            qs_fb_clear(&b, 7, 8, 9);
            qs_zbuf_clear(zbuf, (size_t)W * n);
            qs_target tg = {&b, pass ? NULL : zbuf, NULL};
            assert_int_equal(qs_scene_draw(&tg, sp, m, scratch, sizeof scratch, NULL), QS_OK);
            memcpy(out + (size_t)y0 * b.pitch_bytes, band, (size_t)n * b.pitch_bytes);
            pitch = b.pitch_bytes;
        }
    }
    size_t diff = 0, cov = 0, bpp = pitch / W;
    static uint8_t clear_px[4];
    qs_fb one;
    assert_int_equal(qs_fb_init(&one, clear_px, sizeof clear_px, fmt, 1, 1, 0, 1, 0), QS_OK);
    qs_fb_clear(&one, 7, 8, 9);
    for (size_t p = 0; p < (size_t)W * H; p++) {
        diff += memcmp(with_z + p * bpp, without_z + p * bpp, bpp) != 0;
        cov += memcmp(with_z + p * bpp, clear_px, bpp) != 0;
    }
    *covered = cov;
    return diff;
}

static void params(qs_scene_params *sp, qs_camera *cam, qs_xform *mv, const qs_light *l, const qs_material *mat,
                   qs_method method, double dist)
{
    qs_xform_identity(mv);
    qs_xform_rotate(mv, 0, (qs_bangle_t)rnd());
    qs_xform_rotate(mv, 1, (qs_bangle_t)rnd());
    qs_xform_rotate(mv, 2, (qs_bangle_t)rnd());
    q16_16_t d[3] = {(int32_t)(((int)(rnd() % 41) - 20) * 1638), (int32_t)(((int)(rnd() % 41) - 20) * 1638),
                     (int32_t)(-dist * 65536)};
    qs_xform_translate(mv, d);
    sp->cam = cam, sp->mv = mv, sp->light = l, sp->mat = mat, sp->method = method, sp->cull = QS_CULL_BACK;
}

static qs_light g_light;
static qs_material g_mat;

static int setup(void **state)
{
    (void)state;
    int32_t l[3] = {-26214, 32768, 65536}, v[3] = {0, 0, 65536};
    uint8_t white[3] = {255, 255, 255};
    assert_int_equal(qs_light_set(&g_light, l, v), QS_OK);
    assert_int_equal(qs_material_set(&g_mat, 13107, 52429, 32768, 32, white), QS_OK);
    return 0;
}

/* every method and format, full frames and bands, random views (some through the near plane);
 * returns the differing pixels, *covered_out the covered ones */
static size_t check_mesh(const char *name, const qs_mesh *m, int views, size_t *covered_out)
{
    assert_true(exactly_convex(m));
    qs_camera cam;
    assert_int_equal(qs_camera_perspective(&cam, DEG(60), 16384, 40 * 65536, W, H), QS_OK); /* far = 160 near */
    long draws = 0;
    size_t covered_total = 0, diff_total = 0;
    for (int v = 0; v < views; v++)
        for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
            if (!qs_method_available((qs_method)mi)) continue;
            qs_scene_params sp;
            qs_xform mv;
            /* distances from just inside the near plane's reach to far away */
            const double dist = 0.6 + (rnd() % 300) / 20.0;
            params(&sp, &cam, &mv, &g_light, &g_mat, (qs_method)mi, dist);
            assert_int_equal(qs_scene_depth_free(&sp, m), m->flags ? QS_OK : QS_ENOTSUP);
            const qs_format fmt = (qs_format)(rnd() % QS_FMT_COUNT);
            const int rows_opts[] = {H, 16, 7, 1};
            size_t cov;
            const size_t diff = draw_pair(m, &sp, fmt, rows_opts[rnd() % 4], &cov);
            if (diff) printf("  %s: view %d (distance %.2f), method %d, format %d: %zu px differ\n", name, v, dist, mi, (int)fmt, diff);
            covered_total += cov;
            diff_total += diff;
            draws++;
        }
    printf("%s: %ld draws, %zu covered px, %zu differ without the z-buffer\n", name, draws, covered_total, diff_total);
    assert_true(covered_total > 0);
    *covered_out = covered_total;
    return diff_total;
}

/* qsim_mesh_analyze's flags on a mesh the test draws */
static void analyse(qsim_mesh *s, bool convex)
{
    qs_mesh_info info;
    assert_int_equal(qsim_mesh_analyze(s, &info, NULL, 0), 0);
    assert_int_equal((s->m.flags & QS_MESH_F_CONVEX) != 0, convex);
}

/* The spheres' differing pixels over the views of test_spheres at 96 x 72: at most this many
 * (measured: 0 of 523,664 covered; the 320 x 240 figure is in docs/scene-cost.md). Drawn in
 * mesh order instead (flags cleared: no pass of the hidden slivers) the same views differ in
 * more: the pass is what keeps the count this low. */
#define SPHERE_DIFF_MAX_PX 0

static void test_spheres(void **state)
{
    (void)state;
    const int res[][2] = {{32, 32}, {16, 24}, {8, 8}, {5, 40}};
    size_t diff = 0, diff_mesh_order = 0, cov_all = 0, cov;
    for (int i = 0; i < 4; i++) {
        qsim_mesh s;
        assert_int_equal(qsim_mesh_sphere_convex(res[i][0], res[i][1], i % 2 == 0, &s), 0);
        analyse(&s, true);
        char name[48];
        const uint64_t seed = rng;
        snprintf(name, sizeof name, "convex sphere %dx%d", res[i][0], res[i][1]);
        diff += check_mesh(name, &s.m, SPHERE_VIEWS, &cov);
        cov_all += cov;
        rng = seed; /* the same views, formats and bands in mesh order */
        s.m.flags = 0;
        snprintf(name, sizeof name, "convex sphere %dx%d in mesh order", res[i][0], res[i][1]);
        diff_mesh_order += check_mesh(name, &s.m, SPHERE_VIEWS, &cov);
        qsim_mesh_free(&s);
    }
    printf("convex spheres in mesh order: %zu px differ\n", diff_mesh_order);
    printf("convex spheres: %zu of %zu covered px differ (at most %d)\n", diff, cov_all, SPHERE_DIFF_MAX_PX);
    assert_true(diff <= SPHERE_DIFF_MAX_PX);
    assert_true(diff_mesh_order > diff);
    qsim_mesh c;
    assert_int_equal(qsim_mesh_cube(true, &c), 0);
    analyse(&c, true);
    assert_int_equal(check_mesh("cube", &c.m, 12, &cov), 0);
    qsim_mesh_free(&c);
}

/* A random convex hull of n integer points in a ball: every triangle (i, j, k) with all other
 * points strictly behind it is a face (general position: no 4 points coplanar, checked, else
 * redrawn), oriented outwards; vertex normals are the normalised points (smooth shading). */
static int hull(int n, int16_t *pos, uint16_t *idx)
{
    for (;;) {
        for (int i = 0; i < n; i++) {
            double p[3], r2;
            do {
                for (int k = 0; k < 3; k++) p[k] = (double)(int)(rnd() % 2001) - 1000.0;
                r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
            } while (r2 > 1e6 || r2 < 1e4);
            for (int k = 0; k < 3; k++) pos[3 * i + k] = (int16_t)(p[k] * 16);
        }
        int nt = 0;
        bool general = true;
        for (int i = 0; i < n && general; i++)
            for (int j = i + 1; j < n && general; j++)
                for (int k = j + 1; k < n && general; k++) {
                    int64_t u[3], v[3];
                    for (int q = 0; q < 3; q++) u[q] = pos[3 * j + q] - pos[3 * i + q], v[q] = pos[3 * k + q] - pos[3 * i + q];
                    int64_t nn[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
                    int pos_n = 0, neg_n = 0;
                    for (int p = 0; p < n; p++) {
                        if (p == i || p == j || p == k) continue;
                        int64_t d = nn[0] * (pos[3 * p] - pos[3 * i]) + nn[1] * (pos[3 * p + 1] - pos[3 * i + 1]) +
                                    nn[2] * (pos[3 * p + 2] - pos[3 * i + 2]);
                        if (d == 0) general = false;
                        pos_n += d > 0, neg_n += d < 0;
                    }
                    if (!general || (pos_n && neg_n)) continue;
                    if (nt >= 2 * n) return -1;
                    /* all behind: (i, j, k) faces out; all in front: (i, k, j) does */
                    idx[3 * nt] = (uint16_t)i, idx[3 * nt + 1] = (uint16_t)(pos_n ? k : j), idx[3 * nt + 2] = (uint16_t)(pos_n ? j : k);
                    nt++;
                }
        if (general) return nt;
    }
}

static void test_random_hulls(void **state)
{
    (void)state;
    static int16_t pos[3 * 40], nrm[3 * 40];
    static uint16_t idx[3 * 80];
    static uint8_t rgb[3 * 40];
    static uint32_t an_scratch[QS_MESH_ANALYZE_SCRATCH_BYTES(40, 80) / 4];
    size_t cov_all = 0, cov;
    for (int h = 0; h < HULLS; h++) {
        int n = 4 + (int)(rnd() % 30);
        int nt = hull(n, pos, idx);
        assert_true(nt >= 4);
        for (int i = 0; i < n; i++) {
            double p[3] = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
            double l = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            for (int k = 0; k < 3; k++) nrm[3 * i + k] = (int16_t)lround(p[k] / l * 16384.0), rgb[3 * i + k] = (uint8_t)rnd();
        }
        qs_mesh m = {pos, nrm, (h & 1) ? rgb : NULL, idx, (uint16_t)n, (uint16_t)nt, 4, 0};
        qs_mesh_info info;
        assert_int_equal(qs_mesh_analyze(&m, an_scratch, sizeof an_scratch, &info), QS_OK);
        m.flags = info.flags;
        assert_true(m.flags & QS_MESH_F_CONVEX);
        char name[48];
        snprintf(name, sizeof name, "hull %d (%d points, %d faces)", h, n, nt);
        assert_int_equal(check_mesh(name, &m, 2, &cov), 0);
        cov_all += cov;
    }
    printf("random hulls: %zu covered px, every one equal\n", cov_all);
}

/* Controls: the test sees a difference where the condition fails. */
static void test_controls(void **state)
{
    (void)state;
    qs_camera cam;
    assert_int_equal(qs_camera_perspective(&cam, DEG(60), 16384, 40 * 65536, W, H), QS_OK);
    size_t diff, cov;
    /* the convex sphere in mesh order (its flags cleared: refused, no sliver pass) differs */
    qsim_mesh s;
    assert_int_equal(qsim_mesh_sphere_convex(32, 32, true, &s), 0);
    analyse(&s, true);
    const uint16_t flags = s.m.flags;
    s.m.flags = 0;
    diff = 0;
    for (int v = 0; v < 400 && !diff; v++) {
        qs_scene_params sp;
        qs_xform mv;
        params(&sp, &cam, &mv, &g_light, &g_mat, QS_METHOD_GOURAUD_INCR, 0.6 + (rnd() % 300) / 20.0);
        assert_int_equal(qs_scene_depth_free(&sp, &s.m), QS_ENOTSUP);
        diff += draw_pair(&s.m, &sp, QS_FMT_RGB888, H, &cov);
    }
    assert_true(diff > 0);
    s.m.flags = flags;
    /* back faces drawn too: refused */
    {
        qs_scene_params sp;
        qs_xform mv;
        params(&sp, &cam, &mv, &g_light, &g_mat, QS_METHOD_GOURAUD_INCR, 3.0);
        assert_int_equal(qs_scene_depth_free(&sp, &s.m), QS_OK);
        sp.cull = QS_CULL_NONE;
        assert_int_equal(qs_scene_depth_free(&sp, &s.m), QS_ENOTSUP);
        sp.cull = QS_CULL_FRONT;
        assert_int_equal(qs_scene_depth_free(&sp, &s.m), QS_ENOTSUP);
        assert_int_equal(qs_scene_depth_free(NULL, &s.m), QS_EINVAL);
        assert_int_equal(qs_scene_depth_free(&sp, NULL), QS_EINVAL);
    }
    /* a torus: closed, not convex (refused); some view shows its far inner side through the
     * hole, which mesh order draws over the near side */
    qsim_mesh t;
    assert_int_equal(qsim_mesh_torus(24, 12, 0.4, false, &t), 0);
    analyse(&t, false);
    assert_false(exactly_convex(&t.m));
    diff = 0;
    for (int v = 0; v < 40 && !diff; v++) {
        qs_scene_params sp;
        qs_xform mv;
        params(&sp, &cam, &mv, &g_light, &g_mat, QS_METHOD_GOURAUD_INCR, 2.5);
        assert_int_equal(qs_scene_depth_free(&sp, &t.m), QS_ENOTSUP);
        diff += draw_pair(&t.m, &sp, QS_FMT_RGB888, H, &cov);
    }
    assert_true(diff > 0);
    qsim_mesh_free(&t);
    /* a far plane beyond 4096 near (refused): far pixels' depths round to 0 and fail the
     * z-test, so the z-buffered frame drops pixels the frame without one draws */
    assert_int_equal(qs_camera_perspective(&cam, DEG(2), 16384, 4096 * 16384 + 1, W, H), QS_OK);
    {
        qs_scene_params sp;
        qs_xform mv;
        params(&sp, &cam, &mv, &g_light, &g_mat, QS_METHOD_FLAT, 3.0);
        assert_int_equal(qs_scene_depth_free(&sp, &s.m), QS_ENOTSUP);
        cam.far_q16 = 4096 * 16384;
        assert_int_equal(qs_scene_depth_free(&sp, &s.m), QS_OK);
    }
    /* a mesh changed after qs_scene_prepare: an index out of range is refused by the sliver
     * pass too (QS_ERANGE), never read outside the scratch */
    {
        static uint16_t idx2[3 * 1984];
        assert_int_equal(qs_camera_perspective(&cam, DEG(60), 16384, 40 * 65536, W, H), QS_OK);
        qs_scene_params sp;
        qs_xform mv;
        params(&sp, &cam, &mv, &g_light, &g_mat, QS_METHOD_GOURAUD_INCR, 3.0);
        assert_int_equal(qs_scene_prepare(&sp, &s.m, scratch, sizeof scratch), QS_OK);
        memcpy(idx2, s.m.idx, sizeof idx2);
        qs_mesh bad = s.m;
        bad.idx = idx2;
        static uint8_t px[W * H * 3];
        qs_fb b;
        assert_int_equal(qs_fb_init(&b, px, sizeof px, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
        qs_target tg = {&b, NULL, NULL};
        idx2[1] = (uint16_t)s.m.n_vert; /* the first triangle (drawn in the second pass) */
        assert_int_equal(qs_scene_draw(&tg, &sp, &bad, scratch, sizeof scratch, NULL), QS_ERANGE);
        for (int k = 0; k < 1984; k++) idx2[3 * k + 2] = (uint16_t)s.m.n_vert; /* every one: the slivers too */
        assert_int_equal(qs_scene_draw(&tg, &sp, &bad, scratch, sizeof scratch, NULL), QS_ERANGE);
    }
    assert_int_equal(qs_camera_perspective(&cam, DEG(2), 2, 32000 * 65536, W, H), QS_OK);
    qs_scene_params sp;
    qs_xform mv;
    params(&sp, &cam, &mv, &g_light, &g_mat, QS_METHOD_FLAT, 600.0);
    diff = draw_pair(&s.m, &sp, QS_FMT_RGB888, H, &cov);
    printf("controls: mesh order and the torus differ; far = 2^30 near: %zu px differ (%zu covered)\n", diff, cov);
    assert_true(diff > 0);
    qsim_mesh_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spheres),
        cmocka_unit_test(test_random_hulls),
        cmocka_unit_test(test_controls),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
