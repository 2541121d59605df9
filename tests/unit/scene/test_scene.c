/* SPDX-License-Identifier: MIT */
/* firmware/scene: transforms, projection accuracy, clipping (watertight across the near plane),
 * guard band, culling, depth test, bands, error paths. Includes scene.c to reach internals. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/scene.c"
#include "mesh.h"

#define DEG(d) ((qs_bangle_t)(int64_t)llround((d) / 360.0 * 4294967296.0))
#define W 160
#define H 120

static uint64_t rng = 0x1234567;
static double rd(double lo, double hi)
{
    rng = rng * 6364136223846793005u + 1442695040888963407u;
    return lo + (hi - lo) * (double)(rng >> 11) / 9007199254740992.0;
}

static qs_light light;
static qs_material mat;
static qs_camera cam;
static uint8_t scratch[64 * 4096] __attribute__((aligned(8)));

static int setup(void **state)
{
    (void)state;
    int32_t l[3] = {-26214, 32768, 65536}, v[3] = {0, 0, 65536};
    uint8_t white[3] = {255, 255, 255};
    assert_int_equal(qs_light_set(&light, l, v), QS_OK);
    assert_int_equal(qs_material_set(&mat, 13107, 52429, 32768, 32, white), QS_OK);
    assert_int_equal(qs_camera_perspective(&cam, DEG(60), 32768, 10 * 65536, W, H), QS_OK);
    return 0;
}

static void test_camera_and_xform(void **state)
{
    (void)state;
    qs_camera c;
    assert_int_equal(qs_camera_perspective(&c, 0, 32768, 65536, W, H), QS_ERANGE);
    assert_int_equal(qs_camera_perspective(&c, 0x80000000u, 32768, 65536, W, H), QS_ERANGE);
    assert_int_equal(qs_camera_perspective(&c, DEG(60), 0, 65536, W, H), QS_ERANGE);
    assert_int_equal(qs_camera_perspective(&c, DEG(60), 65536, 65536, W, H), QS_ERANGE);
    assert_int_equal(qs_camera_perspective(&c, DEG(60), 32768, 65536, 0, H), QS_ERANGE);
    assert_int_equal(qs_camera_perspective(&c, DEG(60), 32768, 65536, 4096, H), QS_ERANGE);
    assert_int_equal(qs_camera_perspective(&c, DEG(1e-4), 32768, 65536, W, H), QS_ERANGE); /* focal too big */
    /* the whole documented range up to pi: just under it the focal length is its smallest */
    assert_int_equal(qs_camera_perspective(&c, 0x7FFFFFFFu, 32768, 65536, W, H), QS_OK);
    assert_int_equal(c.focal_px_q16, 1);
    assert_int_equal(qs_camera_perspective(&c, 0x7FFF0000u, 32768, 65536, W, H), QS_OK);
    assert_true(c.focal_px_q16 >= 1);
    assert_int_equal(qs_camera_perspective(&c, DEG(60), 32768, 65536, 320, 240), QS_OK);
    assert_true(fabs(c.focal_px_q16 / 65536.0 - 120.0 / tan(3.14159265358979323846 / 6)) < 1e-3);
    /* four quarter turns about each axis, and 512 steps of 2pi/512: back to the identity */
    for (int axis = 0; axis < 3; axis++) {
        qs_xform x;
        qs_xform_identity(&x);
        for (int k = 0; k < 512; k++) assert_int_equal(qs_xform_rotate(&x, axis, DEG(360.0 / 512)), QS_OK);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                assert_true(abs(x.r[i][j] - (i == j ? QS_Q30_ONE : 0)) < 2048); /* < 2^-19 drift */
    }
    qs_xform x;
    qs_xform_identity(&x);
    assert_int_equal(qs_xform_rotate(&x, 3, 0), QS_EINVAL);
    q16_16_t big[3] = {INT32_MAX, 0, 0};
    assert_int_equal(qs_xform_translate(&x, big), QS_OK);
    assert_int_equal(qs_xform_translate(&x, big), QS_ERANGE);
}

/* Projection of random eye points against the double formula: within 1/16 px and 1 depth unit. */
static void test_projection_accuracy(void **state)
{
    (void)state;
    double worst_px = 0, worst_d = 0;
    for (int n = 0; n < 200000; n++) {
        scene_vtx v;
        double z = -exp(rd(log(0.5), log(10.0)));
        double x = rd(-1, 1) * 16000 / 207.8 * -z, y = rd(-1, 1) * 16000 / 207.8 * -z;
        v.eye[0] = (int32_t)lround(x * 65536), v.eye[1] = (int32_t)lround(y * 65536), v.eye[2] = (int32_t)lround(z * 65536);
        if (outcode(&cam, v.eye)) continue;
        project(&cam, &v);
        double f = cam.focal_px_q16 / 65536.0, w = -v.eye[2] / 65536.0;
        double px = W / 2.0 + f * (v.eye[0] / 65536.0) / w, py = H / 2.0 - f * (v.eye[1] / 65536.0) / w;
        double dpx = fmax(fabs(v.x_q4 / 16.0 - px), fabs(v.y_q4 / 16.0 - py));
        double dd = fabs(v.depth_q8 / 256.0 - 65535.0 * (cam.near_q16 / 65536.0) / w);
        worst_px = fmax(worst_px, dpx), worst_d = fmax(worst_d, dd);
    }
    printf("projection: max error %.4f px, depth %.4f units (guard band +-16384 px)\n", worst_px, worst_d);
    assert_true(worst_px <= 1.0 / 16);
    assert_true(worst_d <= 1.0);
}

/* A flat grid facing the camera, tilted through the near plane and beyond the guard band:
 * after clipping every pixel is written exactly once (clip points of shared edges agree). */
static void test_clipped_grid_watertight(void **state)
{
    (void)state;
    enum { G = 24 };
    static int16_t pos[(G + 1) * (G + 1) * 3];
    static q1_14_t nrm[(G + 1) * (G + 1) * 3];
    static uint16_t idx[G * G * 6];
    for (int j = 0; j <= G; j++)
        for (int i = 0; i <= G; i++) {
            int k = j * (G + 1) + i;
            pos[3 * k] = (int16_t)((i - G / 2) * 1300), pos[3 * k + 1] = (int16_t)((j - G / 2) * 1300);
            pos[3 * k + 2] = 0;
            nrm[3 * k] = nrm[3 * k + 1] = 0, nrm[3 * k + 2] = 16384;
        }
    int t = 0;
    for (int j = 0; j < G; j++)
        for (int i = 0; i < G; i++) {
            uint16_t a = (uint16_t)(j * (G + 1) + i), b = (uint16_t)(a + 1), c = (uint16_t)(a + G + 1), d = (uint16_t)(c + 1);
            uint16_t q[6] = {a, b, d, a, d, c};
            memcpy(&idx[6 * t++], q, sizeof q);
        }
    qs_mesh m = {pos, nrm, NULL, idx, (G + 1) * (G + 1), G * G * 2, 8 /* 1 unit = 8192 steps */, 0};
    static uint8_t buf[W * H * 3], wc[W * H];
    for (int rep = 0; rep < 12; rep++) {
        qs_xform mv;
        qs_xform_identity(&mv);
        qs_xform_rotate(&mv, 0, DEG(50 + 3 * rep)); /* tilt: the near edge comes toward the eye */
        qs_xform_rotate(&mv, 1, DEG(3.0 * (rep - 6)));
        q16_16_t d[3] = {(rep - 6) * 1000, 2000, -(int32_t)(1.0 * 65536) - rep * 2000};
        qs_xform_translate(&mv, d);
        qs_scene_params sp = {&cam, &mv, &light, &mat, (qs_method)(rep % QS_METHOD_COUNT), QS_CULL_NONE};
        assert_int_equal(qs_scene_prepare(&sp, &m, scratch, sizeof scratch), QS_OK);
        qs_fb fb;
        assert_int_equal(qs_fb_init(&fb, buf, sizeof buf, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
        memset(wc, 0, sizeof wc);
        fb.write_count = wc;
        qs_target tg = {&fb, NULL, NULL};
        qs_scene_stats st = {0};
        assert_int_equal(qs_scene_draw(&tg, &sp, &m, scratch, sizeof scratch, &st), QS_OK);
        assert_true(st.tris_clipped > 0);
        long once = 0;
        for (int k = 0; k < W * H; k++) {
            assert_true(wc[k] <= 1);
            once += wc[k];
        }
        assert_true(once > W * H / 8); /* the plane covers a good part of the view */
        if (rep % 4 == 0) printf("clipped grid: %u triangles clipped, %ld px written once\n", st.tris_clipped, once);
    }
}

/* Depth test: two overlapping squares in either order give the same picture, nearer wins. */
static void test_depth_order_independent(void **state)
{
    (void)state;
    static const int16_t pos[] = {-8000, -8000, 0, 8000, -8000, 0, 8000, 8000, 0, -8000, 8000, 0,
                                  -4000, -4000, 3000, 12000, -4000, 3000, 12000, 12000, 3000, -4000, 12000, 3000};
    static const q1_14_t nrm[24] = {0, 0, 16384, 0, 0, 16384, 0, 0, 16384, 0, 0, 16384,
                                    0, 0, 16384, 0, 0, 16384, 0, 0, 16384, 0, 0, 16384};
    static const uint8_t rgb[24] = {255, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 0, 0, 255, 0, 0, 255, 0, 0, 255, 0, 0, 255};
    static const uint16_t near_last[] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    static const uint16_t near_first[] = {4, 5, 6, 4, 6, 7, 0, 1, 2, 0, 2, 3};
    qs_mesh a = {pos, nrm, rgb, near_last, 8, 4, 4, 0}, b = a;
    b.idx = near_first;
    static uint8_t fa[W * H * 3], fbuf[W * H * 3];
    static uint16_t za[W * H], zb[W * H];
    qs_xform mv;
    qs_xform_identity(&mv);
    q16_16_t d[3] = {0, 0, -3 * 65536};
    qs_xform_translate(&mv, d);
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        qs_scene_params sp = {&cam, &mv, &light, &mat, (qs_method)m, QS_CULL_BACK};
        qs_fb f1, f2;
        qs_fb_init(&f1, fa, sizeof fa, QS_FMT_RGB888, W, H, 0, H, 0);
        qs_fb_init(&f2, fbuf, sizeof fbuf, QS_FMT_RGB888, W, H, 0, H, 0);
        qs_fb_clear(&f1, 0, 0, 0), qs_fb_clear(&f2, 0, 0, 0);
        qs_zbuf_clear(za, W * H), qs_zbuf_clear(zb, W * H);
        qs_target t1 = {&f1, za, 0}, t2 = {&f2, zb, 0};
        assert_int_equal(qs_scene_prepare(&sp, &a, scratch, sizeof scratch), QS_OK);
        assert_int_equal(qs_scene_draw(&t1, &sp, &a, scratch, sizeof scratch, NULL), QS_OK);
        assert_int_equal(qs_scene_draw(&t2, &sp, &b, scratch, sizeof scratch, NULL), QS_OK);
        assert_memory_equal(fa, fbuf, sizeof fa);
        uint8_t px[3];
        qs_fb_get_rgb888(&f1, W / 2 + 20, H / 2 - 20, px); /* inside both: the near (blue) one */
        assert_true(px[2] > px[0] + 100); /* blue base colour (+ white specular) */
    }
}

/* A prepared sphere drawn band by band equals the full frame, for every method and format. */
static void test_bands_bit_exact(void **state)
{
    (void)state;
    qsim_mesh s;
    assert_int_equal(qsim_mesh_sphere(16, 24, true, &s), 0);
    static uint8_t full[W * H * 3], band[W * H * 3];
    static uint16_t zf[W * H], zb[W * H];
    qs_xform mv;
    qs_xform_identity(&mv);
    qs_xform_rotate(&mv, 0, DEG(20));
    q16_16_t d[3] = {0, 0, (int32_t)(-1.6 * 65536)};
    qs_xform_translate(&mv, d);
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        for (int f = 0; f < QS_FMT_COUNT; f++) {
            qs_scene_params sp = {&cam, &mv, &light, &mat, (qs_method)m, QS_CULL_BACK};
            assert_int_equal(qs_scene_prepare(&sp, &s.m, scratch, sizeof scratch), QS_OK);
            qs_fb fb;
            assert_int_equal(qs_fb_init(&fb, full, sizeof full, (qs_format)f, W, H, 0, H, 0), QS_OK);
            qs_fb_clear(&fb, 1, 2, 3);
            qs_zbuf_clear(zf, W * H);
            qs_target tg = {&fb, zf, 0};
            assert_int_equal(qs_scene_draw(&tg, &sp, &s.m, scratch, sizeof scratch, NULL), QS_OK);
            const int rows[] = {1, 7, 16, H};
            for (int r = 0; r < 4; r++)
                for (int y0 = 0; y0 < H; y0 += rows[r]) {
                    uint16_t n = (uint16_t)(y0 + rows[r] > H ? H - y0 : rows[r]);
                    qs_fb b;
                    assert_int_equal(qs_fb_init(&b, band, sizeof band, (qs_format)f, W, H, (uint16_t)y0, n, 0), QS_OK);
                    qs_fb_clear(&b, 1, 2, 3);
                    qs_zbuf_clear(zb, (size_t)W * n);
                    qs_target tb = {&b, zb, 0};
                    assert_int_equal(qs_scene_draw(&tb, &sp, &s.m, scratch, sizeof scratch, NULL), QS_OK);
                    assert_memory_equal(band, full + (size_t)y0 * fb.pitch_bytes, (size_t)n * fb.pitch_bytes);
                    assert_memory_equal(zb, zf + (size_t)y0 * W, (size_t)n * W * 2);
                }
        }
    qsim_mesh_free(&s);
}

/* Bad input: clear errors, nothing drawn, scratch untouched on a range error. */
static void test_errors(void **state)
{
    (void)state;
    static const int16_t pos[9] = {32767, 32767, 32767, -32768, 0, 0, 0, -32768, 0};
    static const q1_14_t nrm[9] = {0, 0, 16384, 0, 0, 16384, 0, 0, 16384};
    static const uint16_t idx[3] = {0, 1, 2}, bad_idx[3] = {0, 1, 3};
    qs_mesh m = {pos, nrm, NULL, idx, 3, 1, 4, 0};
    qs_xform mv;
    qs_xform_identity(&mv);
    qs_scene_params sp = {&cam, &mv, &light, &mat, QS_METHOD_GOURAUD_INCR, QS_CULL_BACK};
    assert_int_equal(qs_scene_prepare(&sp, &m, scratch, 3 * QS_SCENE_VTX_BYTES - 1), QS_ENOSPC);
    assert_int_equal(qs_scene_prepare(&sp, &m, scratch + 1, sizeof scratch - 1), QS_EINVAL);
    assert_int_equal(qs_scene_prepare(NULL, &m, scratch, sizeof scratch), QS_EINVAL);
    qs_mesh mb = m;
    mb.idx = bad_idx;
    assert_int_equal(qs_scene_prepare(&sp, &mb, scratch, sizeof scratch), QS_ERANGE);
    /* limits: the largest positions with a scale that keeps pos * scale < 2^31 */
    qs_mesh big = m;
    big.scale = 65535;
    assert_int_equal(qs_scene_prepare(&sp, &big, scratch, sizeof scratch), QS_OK);
    /* translation pushing eye coordinates past int32: refused, scratch untouched */
    memset(scratch, 0x5a, 3 * QS_SCENE_VTX_BYTES);
    q16_16_t far[3] = {INT32_MAX, 0, 0};
    qs_xform_translate(&mv, far);
    assert_int_equal(qs_scene_prepare(&sp, &big, scratch, sizeof scratch), QS_ERANGE);
    for (unsigned i = 0; i < 3 * QS_SCENE_VTX_BYTES; i++) assert_int_equal(scratch[i], 0x5a);
    /* fb of another size than the camera */
    static uint8_t buf[64 * 64 * 3];
    qs_fb fb;
    qs_fb_init(&fb, buf, sizeof buf, QS_FMT_RGB888, 64, 64, 0, 64, 0);
    qs_target tg = {&fb, NULL, NULL};
    qs_xform_identity(&mv);
    assert_int_equal(qs_scene_prepare(&sp, &m, scratch, sizeof scratch), QS_OK);
    assert_int_equal(qs_scene_draw(&tg, &sp, &m, scratch, sizeof scratch, NULL), QS_EINVAL);
    sp.method = QS_METHOD_COUNT;
    assert_int_equal(qs_scene_prepare(&sp, &m, scratch, sizeof scratch), QS_EINVAL);
}


static void count_span(void *user, const qs_span *sp)
{
    (void)sp;
    (*(long *)user)++;
}

/* The band test before setup (misses_band) against the rasterizer itself, on random triangles
 * and bands: a rejected triangle has no span in the band; for triangles within the viewport's
 * columns the row decision is exactly the rasterizer's (reject <=> no row in the band). */
static void test_band_reject_exact(void **state)
{
    (void)state;
    long rejected = 0, kept = 0;
    for (int n = 0; n < 400000; n++) {
        scene_vtx v[3];
        bool inside_x = n % 2 == 0;
        for (int i = 0; i < 3; i++) {
            /* small triangles near band edges: coordinates on and around pixel centres */
            int32_t cx = (int32_t)rd(inside_x ? 8 : -64, inside_x ? W * 16 - 9 : W * 16 + 64);
            v[i].x_q4 = cx, v[i].y_q4 = (int32_t)rd(-64, H * 16 + 64);
        }
        if (n % 3 == 0) v[1].y_q4 = v[0].y_q4 + (int32_t)rd(-20, 20), v[2].y_q4 = v[0].y_q4 + (int32_t)rd(-40, 40);
        band_rows bd;
        bd.y0 = (int32_t)rd(0, H - 1);
        bd.y1 = bd.y0 + 1 + (int32_t)rd(0, 16);
        if (bd.y1 > H) bd.y1 = H;
        bd.w = W;
        qs_pt_q4 p[3];
        for (int i = 0; i < 3; i++) p[i].x_q4 = v[i].x_q4, p[i].y_q4 = v[i].y_q4;
        qs_rect clip = {0, bd.y0, W, bd.y1};
        qs_raster_tri t;
        assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
        bool miss = misses_band(&bd, &v[0], &v[1], &v[2]);
        if (miss) {
            rejected++;
            if (!t.empty) { /* columns rejected: no span may exist */
                long k = 0;
                qs_raster_walk(&t, count_span, &k);
                assert_int_equal(k, 0);
            }
        } else {
            kept++;
        }
        if (inside_x && t.det_q8 != 0) assert_int_equal(miss, t.empty);
    }
    printf("band test: %ld rejected, %ld kept\n", rejected, kept);
    assert_true(rejected > 1000 && kept > 1000);
}

/* Word stores: every entry of [0, n) cleared, nothing outside, any alignment and length. */
static void test_zbuf_clear_words(void **state)
{
    (void)state;
    static uint16_t z[300];
    for (size_t off = 0; off < 4; off++)
        for (size_t n = 0; n < 40; n++) {
            for (size_t i = 0; i < 300; i++) z[i] = 0xBEEF;
            qs_zbuf_clear(z + off, n);
            for (size_t i = 0; i < 300; i++) assert_int_equal(z[i], i >= off && i < off + n ? 0 : 0xBEEF);
        }
    qs_zbuf_clear(NULL, 10); /* no effect, no crash */
}

/* Gouraud lights only the vertices a drawable triangle uses: the same frame as with every
 * vertex lit (prepared without culling, drawn with it), fewer lighting calls' worth of
 * vertices lit. */
static void test_selective_lighting(void **state)
{
    (void)state;
    qsim_mesh s;
    assert_int_equal(qsim_mesh_sphere(16, 24, true, &s), 0);
    static uint8_t a[W * H * 2], b[W * H * 2];
    static uint16_t z[W * H];
    qs_xform mv;
    qs_xform_identity(&mv);
    qs_xform_rotate(&mv, 0, DEG(20));
    q16_16_t d[3] = {0, 0, (int32_t)(-1.6 * 65536)};
    qs_xform_translate(&mv, d);
    const qs_method ms[] = {QS_METHOD_GOURAUD, QS_METHOD_GOURAUD_INCR, QS_METHOD_GOURAUD_EVENODD};
    for (unsigned k = 0; k < sizeof ms / sizeof ms[0]; k++) {
        uint8_t *out[2] = {a, b};
        uint32_t unlit = 0;
        for (int pass = 0; pass < 2; pass++) {
            qs_scene_params sp = {&cam, &mv, &light, &mat, ms[k], pass ? QS_CULL_NONE : QS_CULL_BACK};
            assert_int_equal(qs_scene_prepare(&sp, &s.m, scratch, sizeof scratch), QS_OK);
            if (pass == 0) {
                const scene_vtx *vc = (const scene_vtx *)(const void *)scratch;
                for (uint32_t i = 0; i < s.m.n_vert; i++)
                    unlit += vc[i].rgb_q8[0] == 0 && vc[i].rgb_q8[1] == 0 && vc[i].rgb_q8[2] == 0;
            }
            sp.cull = QS_CULL_BACK;
            qs_fb fb;
            assert_int_equal(qs_fb_init(&fb, out[pass], W * H * 2, QS_FMT_RGB565_BE, W, H, 0, H, 0), QS_OK);
            qs_fb_clear(&fb, 9, 9, 9);
            qs_zbuf_clear(z, W * H);
            qs_target tg = {&fb, z, 0};
            assert_int_equal(qs_scene_draw(&tg, &sp, &s.m, scratch, sizeof scratch, NULL), QS_OK);
        }
        assert_memory_equal(a, b, sizeof a);
        printf("selective lighting %s: %u of %u vertices not lit\n", qs_method_name(ms[k]), unlit, s.m.n_vert);
        assert_true(unlit > s.m.n_vert / 4); /* the far side of the sphere */
    }
    qsim_mesh_free(&s);
}

/* qs_scene_draw trusts prepare's mesh check but bounds-checks each index it reads. */
static void test_draw_index_checked(void **state)
{
    (void)state;
    static const int16_t pos[9] = {-8000, -8000, 0, 8000, -8000, 0, 0, 8000, 0};
    static const q1_14_t nrm[9] = {0, 0, 16384, 0, 0, 16384, 0, 0, 16384};
    static const uint16_t idx[6] = {0, 1, 2, 0, 1, 2}, bad[6] = {0, 1, 2, 0, 1, 3};
    qs_mesh m = {pos, nrm, NULL, idx, 3, 2, 4, 0}, mb = m;
    mb.idx = bad;
    qs_xform mv;
    qs_xform_identity(&mv);
    q16_16_t d[3] = {0, 0, -3 * 65536};
    qs_xform_translate(&mv, d);
    qs_scene_params sp = {&cam, &mv, &light, &mat, QS_METHOD_GOURAUD_INCR, QS_CULL_NONE};
    static uint8_t buf[W * H * 3];
    qs_fb fb;
    qs_fb_init(&fb, buf, sizeof buf, QS_FMT_RGB888, W, H, 0, H, 0);
    qs_target tg = {&fb, NULL, NULL};
    assert_int_equal(qs_scene_prepare(&sp, &m, scratch, sizeof scratch), QS_OK);
    qs_scene_stats st = {0, 0, 0, 0, 0};
    assert_int_equal(qs_scene_draw(&tg, &sp, &m, scratch, sizeof scratch, &st), QS_OK);
    assert_int_equal(st.tris_drawn, 2);
    assert_int_equal(qs_scene_draw(&tg, &sp, &mb, scratch, sizeof scratch, NULL), QS_ERANGE);
    mb.idx = NULL;
    assert_int_equal(qs_scene_draw(&tg, &sp, &mb, scratch, sizeof scratch, NULL), QS_EINVAL);
    /* a band the triangle misses: counted outside, not drawn */
    qs_fb band;
    qs_fb_init(&band, buf, sizeof buf, QS_FMT_RGB888, W, H, 0, 4, 0);
    qs_target tb = {&band, NULL, NULL};
    qs_scene_stats sb = {0, 0, 0, 0, 0};
    assert_int_equal(qs_scene_draw(&tb, &sp, &m, scratch, sizeof scratch, &sb), QS_OK);
    assert_int_equal(sb.tris_drawn, 0);
    assert_int_equal(sb.tris_outside, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_camera_and_xform),       cmocka_unit_test(test_projection_accuracy),
        cmocka_unit_test(test_clipped_grid_watertight), cmocka_unit_test(test_depth_order_independent),
        cmocka_unit_test(test_bands_bit_exact),         cmocka_unit_test(test_errors),
        cmocka_unit_test(test_band_reject_exact),       cmocka_unit_test(test_zbuf_clear_words),
        cmocka_unit_test(test_selective_lighting),      cmocka_unit_test(test_draw_index_checked),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
