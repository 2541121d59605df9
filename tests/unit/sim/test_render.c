/* SPDX-License-Identifier: MIT */
/* tests/unit/sim/test_render.c - the 3-D pipeline (firmware/src/scene) against the double
 * reference (sim/ref_scene), band rendering, limits, and the sphere-bench scene (sim/scene_defs).
 *
 * Firmware and reference get the same fixed-point inputs; they differ only by the firmware's
 * fixed-point transform/projection rounding (a vertex may land one 1/16 px step away), so
 * coverage may differ on a few edge pixels. Measured (see the asserts' comments): sphere-bench
 * frames 0 and 100, torus and cube: at most 2 px of ~40000 differ in coverage; on pixels covered
 * by both gouraud, gouraud-incr and phong are within 1/255 (asserted 1 and 2). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image.h"
#include "mesh.h"
#include "qshade/scene.h"
#include "ref.h"
#include "ref_scene.h"
#include "scene_defs.h"

#define GUARD 64u
#define GUARD_BYTE 0xA5u

/* ---- helpers ------------------------------------------------------------------------------ */

/* A buffer with GUARD bytes of GUARD_BYTE on each side. */
typedef struct {
    uint8_t *raw;
    size_t n;
} guarded;

static uint8_t *guarded_new(guarded *g, size_t n)
{
    g->n = n;
    g->raw = malloc(n + 2 * GUARD);
    assert_non_null(g->raw);
    memset(g->raw, GUARD_BYTE, n + 2 * GUARD);
    return g->raw + GUARD;
}

static void guarded_check(const guarded *g)
{
    for (size_t i = 0; i < GUARD; i++) {
        assert_int_equal(g->raw[i], GUARD_BYTE);
        assert_int_equal(g->raw[GUARD + g->n + i], GUARD_BYTE);
    }
}

static void guarded_free(guarded *g)
{
    guarded_check(g);
    free(g->raw);
    g->raw = NULL;
}

/* Firmware frame: qs_scene_prepare once, then clear + draw band by band into band buffers of
 * `band` rows (guarded), copied into out (w * h * bpp). writes (optional, w * h) counts pixel
 * writes. Returns the first error (QS_OK). */
static qs_err fw_render(const qs_scene_params *sp, const qs_mesh *m, bool zbuf, qs_format fmt,
                        int band, uint8_t *out, uint8_t *writes, qs_scene_stats *st)
{
    const int w = sp->cam->width_px, h = sp->cam->height_px;
    const uint32_t bpp = qs_fb_bytes_per_px(fmt);
    const size_t row = (size_t)w * bpp;
    guarded gs, gc, gz, gw;
    size_t scratch_bytes = (size_t)m->n_vert * QS_SCENE_VTX_BYTES;
    void *scratch = guarded_new(&gs, scratch_bytes);
    uint8_t *px = guarded_new(&gc, (size_t)band * row);
    uint16_t *z = (uint16_t *)(void *)guarded_new(&gz, (size_t)band * (size_t)w * 2u);
    uint8_t *wc = guarded_new(&gw, (size_t)band * (size_t)w);
    qs_scene_stats local;
    memset(&local, 0, sizeof local);
    qs_err e = qs_scene_prepare(sp, m, scratch, scratch_bytes);
    for (int y0 = 0; e == QS_OK && y0 < h; y0 += band) {
        int rows = h - y0 < band ? h - y0 : band;
        qs_fb fb;
        e = qs_fb_init(&fb, px, (size_t)rows * row, fmt, (uint16_t)w, (uint16_t)h, (uint16_t)y0,
                       (uint16_t)rows, 0);
        if (e != QS_OK)
            break;
        memset(wc, 0, (size_t)rows * (size_t)w);
        fb.write_count = wc;
        qs_target tg = {&fb, zbuf ? z : NULL, NULL};
        (void)qs_fb_clear(&fb, 0, 0, 0);
        if (zbuf)
            qs_zbuf_clear(z, (size_t)rows * (size_t)w);
        e = qs_scene_draw(&tg, sp, m, scratch, scratch_bytes, &local);
        guarded_check(&gc);
        guarded_check(&gz);
        guarded_check(&gw);
        guarded_check(&gs);
        memcpy(out + (size_t)y0 * row, px, (size_t)rows * row);
        if (writes)
            memcpy(writes + (size_t)y0 * (size_t)w, wc, (size_t)rows * (size_t)w);
    }
    guarded_free(&gs);
    guarded_free(&gc);
    guarded_free(&gz);
    guarded_free(&gw);
    if (st)
        *st = local;
    return e;
}

/* Comparison of a firmware frame with a reference frame of the same inputs. */
typedef struct {
    long fw_cov, ref_cov; /* covered pixels */
    long cov_diff;        /* pixels covered by exactly one of them */
    long both;            /* covered by both */
    int max_err;          /* max channel error (8-bit steps) over `both` */
    long n_over1, n_over2; /* pixels of `both` with an error > 1, > 2 */
} cmp_result;

static void compare(const qs_scene_params *sp, const qs_mesh *m, qs_format fmt,
                    qsim_ref_model model, cmp_result *r, qs_scene_stats *fst,
                    qsim_ref_scene_stats *rst)
{
    const int w = sp->cam->width_px, h = sp->cam->height_px;
    const size_t n = (size_t)w * (size_t)h;
    const uint32_t bpp = qs_fb_bytes_per_px(fmt);
    uint8_t *fwpx = calloc(n, bpp), *wc = calloc(n, 1), *refpx = calloc(n, bpp);
    uint8_t *a = malloc(n * 3), *b = malloc(n * 3);
    assert_true(fwpx && wc && refpx && a && b);
    assert_int_equal(fw_render(sp, m, true, fmt, h, fwpx, wc, fst), QS_OK);
    qsim_ref_image ref;
    char err[200] = "";
    qsim_ref_scene_stats rs;
    memset(&rs, 0, sizeof rs);
    assert_int_equal(qsim_ref_scene_render(&ref, sp, m, true, fmt, model, &rs, err, sizeof err), 0);
    if (rst)
        *rst = rs;
    qs_fb ffb, rfb;
    assert_int_equal(qs_fb_init(&ffb, fwpx, n * bpp, fmt, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0),
                     QS_OK);
    assert_int_equal(qs_fb_init(&rfb, refpx, n * bpp, fmt, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0),
                     QS_OK);
    assert_int_equal(qsim_ref_to_fb(&ref, false, &rfb), 0);
    assert_int_equal(qsim_fb_to_rgb8(&ffb, a), 0);
    assert_int_equal(qsim_fb_to_rgb8(&rfb, b), 0);
    memset(r, 0, sizeof *r);
    for (size_t i = 0; i < n; i++) {
        bool fc = wc[i] != 0, rc = ref.cover[i] != 0;
        r->fw_cov += fc;
        r->ref_cov += rc;
        r->cov_diff += fc != rc;
        if (fc && rc) {
            int e = 0;
            for (int c = 0; c < 3; c++) {
                int d = abs((int)a[i * 3 + (size_t)c] - (int)b[i * 3 + (size_t)c]);
                if (d > e)
                    e = d;
            }
            r->both++;
            if (e > r->max_err)
                r->max_err = e;
            r->n_over1 += e > 1;
            r->n_over2 += e > 2;
        }
    }
    qsim_ref_free(&ref);
    free(fwpx), free(wc), free(refpx), free(a), free(b);
}

static void load_spec(const char *spec, qsim_mesh *m)
{
    char err[256] = "";
    if (qsim_mesh_from_spec(spec, m, err, sizeof err) != 0) {
        print_error("%s: %s\n", spec, err);
        fail();
    }
}

/* ---- firmware vs reference ------------------------------------------------------------------ */

static void check_scene(const char *what, const qsim_scene *sc, uint32_t frame, const qs_mesh *m)
{
    static const qs_method methods[] = {QS_METHOD_GOURAUD_INCR, QS_METHOD_GOURAUD,
                                        QS_METHOD_PHONG, QS_METHOD_FLAT};
    qs_xform mv;
    assert_int_equal(qsim_scene_xform(sc, frame, &mv), 0);
    for (size_t k = 0; k < sizeof methods / sizeof methods[0]; k++) {
        qs_scene_params sp;
        qsim_scene_params(sc, &mv, methods[k], &sp);
        bool phong = qs_method_is_phong_family(methods[k]);
        cmp_result r;
        qs_scene_stats fst;
        qsim_ref_scene_stats rst;
        compare(&sp, m, QS_FMT_RGB888, phong ? QSIM_REF_TRUTH : QSIM_REF_METHOD, &r, &fst, &rst);
        print_message("%s frame %u %-12s: covered fw %ld ref %ld, %ld differ (%.4f%%), max err %d, "
                      ">1 %ld px; tris fw drawn %u culled %u clipped %u, ref %u %u %u\n",
                      what, frame, qs_method_name(methods[k]), r.fw_cov, r.ref_cov, r.cov_diff,
                      100.0 * (double)r.cov_diff / (double)r.ref_cov, r.max_err, r.n_over1,
                      fst.tris_drawn, fst.tris_culled, fst.tris_clipped, rst.tris_drawn,
                      rst.tris_culled, rst.tris_clipped);
        /* coverage: measured over all 200 sphere-bench frames <= 8 px per frame (0.02%), here
         * 0..2 px; bound 0.5% */
        assert_true(r.ref_cov > 0);
        assert_true((double)r.cov_diff < 0.005 * (double)r.ref_cov);
        assert_int_equal(fst.tris_in, rst.tris_in);
        assert_true(abs((int)fst.tris_drawn - (int)rst.tris_drawn) <= 4);
        /* values on pixels covered by both: within 1/255 (Gouraud family, vs the exact model)
         * and 2/255 (Phong, vs truth) except on sub-pixel slivers next to the sphere's poles
         * whose vertices round to different 1/16 px points in the two pipelines (11 of 1089
         * vertices at frame 0): there the screen-space barycentrics differ. Measured over all 200
         * frames: <= 3 px per frame beyond the bound, max error 4. Bounds: <= 0.02% of the
         * pixels beyond, none beyond 6. */
        long allowed = (long)(0.0002 * (double)r.both) + 1;
        if (methods[k] == QS_METHOD_GOURAUD_INCR || methods[k] == QS_METHOD_GOURAUD) {
            assert_true(r.n_over1 <= allowed);
            assert_in_range(r.max_err, 0, 6);
        } else if (phong) {
            assert_true(r.n_over2 <= allowed);
            assert_in_range(r.max_err, 0, 6);
        } else { /* flat: neighbours of different colour swap on rounded shared edges
                  * (measured <= 25 px per frame, 0.063%) */
            assert_true((double)r.n_over1 < 0.002 * (double)r.both);
        }
    }
}

static void test_sphere_bench_vs_ref(void **state)
{
    (void)state;
    qsim_scene sc;
    qsim_mesh m;
    char err[200];
    assert_int_equal(qsim_scene_sphere_bench(&sc, err, sizeof err), 0);
    assert_int_equal(qsim_scene_sphere_bench_mesh(&m), 0);
    assert_int_equal(m.m.n_vert, 1089);
    assert_int_equal(m.m.n_tri, 1984);
    assert_non_null(m.m.rgb);
    check_scene("sphere-bench", &sc, 0, &m.m);
    check_scene("sphere-bench", &sc, 100, &m.m);
    qsim_mesh_free(&m);
}

static void test_torus_cube_vs_ref(void **state)
{
    (void)state;
    static const char *const specs[] = {"torus", "cube", "torus:24:12:0.3:rgb"};
    for (size_t i = 0; i < sizeof specs / sizeof specs[0]; i++) {
        qsim_mesh m;
        qsim_scene sc;
        char err[200];
        load_spec(specs[i], &m);
        assert_int_equal(qsim_scene_for_mesh(&sc, 320, 240, m.radius, 7.0, 30.0, 40, err, sizeof err), 0);
        check_scene(specs[i], &sc, 3, &m.m);
        qsim_mesh_free(&m);
    }
}

/* sphere-bench covers about 39,580 px per frame; the exact disc of the true sphere
 * would be pi * (f tan(asin(1/2.1)))^2 = 39,820 px, the 32x32 polygon is a little smaller. */
static void test_sphere_bench_covered(void **state)
{
    (void)state;
    qsim_scene sc;
    qsim_mesh m;
    char err[200];
    assert_int_equal(qsim_scene_sphere_bench(&sc, err, sizeof err), 0);
    assert_int_equal(qsim_scene_sphere_bench_mesh(&m), 0);
    assert_int_equal(sc.cam.width_px, 320);
    assert_int_equal(sc.cam.height_px, 240);
    assert_int_equal(sc.frames, 200);
    static const uint32_t frames[] = {0, 1, 50, 100, 199};
    size_t n = 320u * 240u;
    uint8_t *px = malloc(n * 3), *wc = malloc(n);
    assert_true(px && wc);
    for (size_t k = 0; k < sizeof frames / sizeof frames[0]; k++) {
        qs_xform mv;
        qs_scene_params sp;
        assert_int_equal(qsim_scene_xform(&sc, frames[k], &mv), 0);
        qsim_scene_params(&sc, &mv, QS_METHOD_GOURAUD_INCR, &sp);
        assert_int_equal(fw_render(&sp, &m.m, true, QS_FMT_RGB565_LE, 240, px, wc, NULL), QS_OK);
        long cov = 0, writes = 0;
        for (size_t i = 0; i < n; i++)
            cov += wc[i] != 0, writes += wc[i];
        print_message("sphere-bench frame %u: %ld covered px, %ld writes\n", frames[k], cov, writes);
        assert_in_range(cov, 38788, 40372); /* 39,580 +- 2% */
        assert_int_equal(writes, cov);      /* convex + culled: no overdraw */
    }
    /* a full turn is 512 frames: frame 512 is frame 0 exactly */
    qs_xform a, b;
    assert_int_equal(qsim_scene_xform(&sc, 0, &a), 0);
    assert_int_equal(qsim_scene_xform(&sc, 512, &b), 0);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(b.t[2], -137626); /* -2.1 in Q16.16 */
    assert_int_equal(qsim_deg_to_bangle(20.0), 238609294u);
    assert_int_equal(qsim_deg_to_bangle(-90.0), 3221225472u);
    assert_int_equal(qsim_deg_to_bangle(360.0 / 512.0), 1u << 23);
    free(px), free(wc);
    qsim_mesh_free(&m);
}

/* ---- bands ----------------------------------------------------------------------------------- */

static void test_bands_bit_exact(void **state)
{
    (void)state;
    static const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE,
                                     QS_FMT_GRAY8};
    static const int bands[] = {1, 7, 16, 240};
    qsim_scene scs[2];
    qsim_mesh ms[2];
    char err[200];
    uint32_t frame[2] = {37, 5};
    assert_int_equal(qsim_scene_sphere_bench(&scs[0], err, sizeof err), 0);
    assert_int_equal(qsim_scene_sphere_bench_mesh(&ms[0]), 0);
    load_spec("torus", &ms[1]); /* overlapping depth: the z-buffer decides */
    assert_int_equal(qsim_scene_for_mesh(&scs[1], 320, 240, ms[1].radius, 3.0, 50.0, 32, err,
                                         sizeof err), 0);
    size_t n = 320u * 240u * 3u;
    uint8_t *full = malloc(n), *banded = malloc(n), *wf = malloc(320u * 240u),
            *wb = malloc(320u * 240u);
    assert_true(full && banded && wf && wb);
    for (int s = 0; s < 2; s++) {
        qs_xform mv;
        assert_int_equal(qsim_scene_xform(&scs[s], frame[s], &mv), 0);
        for (int mth = 0; mth < QS_METHOD_COUNT; mth++)
            for (size_t f = 0; f < sizeof fmts / sizeof fmts[0]; f++) {
                qs_scene_params sp;
                qsim_scene_params(&scs[s], &mv, (qs_method)mth, &sp);
                size_t bytes = 320u * 240u * qs_fb_bytes_per_px(fmts[f]);
                memset(full, 0x5A, n);
                assert_int_equal(fw_render(&sp, &ms[s].m, true, fmts[f], 240, full, wf, NULL), QS_OK);
                for (size_t b = 0; b < sizeof bands / sizeof bands[0]; b++) {
                    memset(banded, 0xC3, n);
                    assert_int_equal(
                        fw_render(&sp, &ms[s].m, true, fmts[f], bands[b], banded, wb, NULL), QS_OK);
                    if (memcmp(full, banded, bytes) != 0 || memcmp(wf, wb, 320u * 240u) != 0) {
                        print_error("scene %d method %s format %d band %d differs from the full "
                                    "frame\n", s, qs_method_name((qs_method)mth), (int)fmts[f],
                                    bands[b]);
                        fail();
                    }
                }
            }
    }
    free(full), free(banded), free(wf), free(wb);
    qsim_mesh_free(&ms[0]);
    qsim_mesh_free(&ms[1]);
}

/* ---- limits ------------------------------------------------------------------------------------ */

static uint64_t rng = 0x2545F4914F6CDD1Dull;
static uint32_t rnd(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (uint32_t)(rng >> 32);
}

/* Cube of half-size 32767 steps (24 vertices, outward CCW faces) with the given scale. */
typedef struct {
    int16_t pos[24 * 3];
    q1_14_t nrm[24 * 3];
    uint16_t idx[36];
    qs_mesh m;
} big_cube;

static void big_cube_init(big_cube *c, q16_16_t scale)
{
    int v = 0, t = 0;
    for (int axis = 0; axis < 3; axis++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            int u = (axis + 1) % 3, w = (axis + 2) % 3;
            static const int su[4] = {-1, 1, 1, -1}, sw[4] = {-1, -1, 1, 1};
            for (int k = 0; k < 4; k++) {
                int16_t p[3];
                p[axis] = (int16_t)(sgn * 32767);
                p[u] = (int16_t)(su[k] * 32767);
                p[w] = (int16_t)(sw[k] * 32767 * sgn); /* flip winding on the negative side */
                for (int c3 = 0; c3 < 3; c3++) {
                    c->pos[(v + k) * 3 + c3] = p[c3];
                    c->nrm[(v + k) * 3 + c3] = (q1_14_t)(c3 == axis ? sgn * 16384 : 0);
                }
            }
            static const int q[6] = {0, 1, 2, 0, 2, 3};
            for (int k = 0; k < 6; k++)
                c->idx[t++] = (uint16_t)(v + q[k]);
            v += 4;
        }
    c->m.pos = c->pos;
    c->m.nrm = c->nrm;
    c->m.rgb = NULL;
    c->m.idx = c->idx;
    c->m.n_vert = 24;
    c->m.n_tri = 12;
    c->m.scale = scale;
    c->m.flags = 0; /* not analysed */
}

static void limits_case(const qs_mesh *m, const qs_camera *cam, const qs_xform *mv, qs_cull cull,
                        bool expect_full_cover)
{
    qs_light light;
    qs_material mat;
    static const int32_t l[3] = {-26214, 32768, 65536}, vv[3] = {0, 0, 65536};
    static const uint8_t rgb[3] = {200, 150, 100};
    assert_int_equal(qs_light_set(&light, l, vv), QS_OK);
    assert_int_equal(qs_material_set(&mat, 13107, 52429, 32768, 32, rgb), QS_OK);
    size_t n = (size_t)cam->width_px * cam->height_px;
    uint8_t *full = malloc(n * 3), *wc = malloc(n), *banded = malloc(n * 3);
    assert_true(full && wc && banded);
    for (int mth = 0; mth < QS_METHOD_COUNT; mth++) {
        qs_scene_params sp = {cam, mv, &light, &mat, (qs_method)mth, cull};
        qs_scene_stats st;
        qs_err e = fw_render(&sp, m, true, QS_FMT_RGB888, cam->height_px, full, wc, &st);
        /* an eye coordinate beyond Q16.16 is refused (QS_ERANGE); nothing else may happen */
        assert_true(e == QS_OK || e == QS_ERANGE);
        if (e != QS_OK) {
            assert_false(expect_full_cover);
            continue;
        }
        qs_err e7 = fw_render(&sp, m, true, QS_FMT_RGB888, 7, banded, NULL, NULL);
        assert_int_equal(e7, QS_OK);
        assert_memory_equal(full, banded, n * 3);
        qsim_ref_image ref;
        char err[200];
        assert_int_equal(qsim_ref_scene_render(&ref, &sp, m, true, QS_FMT_RGB888, QSIM_REF_METHOD,
                                               NULL, err, sizeof err), 0);
        long cov = 0, diff = 0;
        for (size_t i = 0; i < n; i++) {
            cov += wc[i] != 0;
            diff += (wc[i] != 0) != (ref.cover[i] != 0);
        }
        if (mth == 0)
            print_message("limits: %s, covered %ld of %zu, %ld px differ from the reference, "
                          "clipped %u drawn %u\n", qs_method_name((qs_method)mth), cov, n, diff,
                          st.tris_clipped, st.tris_drawn);
        assert_true((double)diff <= 0.005 * (double)n);
        if (expect_full_cover) {
            assert_int_equal(cov, (long)n);
            assert_true(st.tris_clipped > 0);
        }
        qsim_ref_free(&ref);
    }
    free(full), free(wc), free(banded);
}

static void test_limits_and_inside(void **state)
{
    (void)state;
    qs_camera cam;
    qs_xform mv;
    char err[200];
    /* a cube of 32767 units half-size (pos +-32767, scale 65536: |pos * scale| = 2^31 - 2^16)
     * around the camera: near, far and guard-band clipping all active */
    big_cube *bc = malloc(sizeof *bc);
    assert_non_null(bc);
    big_cube_init(bc, 65536);
    assert_int_equal(qs_mesh_check(&bc->m), QS_OK);
    assert_int_equal(qs_camera_perspective(&cam, qsim_deg_to_bangle(60), 65536, 32767 * 65536, 160,
                                           120), QS_OK);
    qs_xform_identity(&mv);
    limits_case(&bc->m, &cam, &mv, QS_CULL_NONE, false);
    limits_case(&bc->m, &cam, &mv, QS_CULL_FRONT, false);
    /* rotated: eye coordinates beyond 32768 units: refused or drawn, never a crash */
    assert_int_equal(qs_xform_rotate(&mv, 1, qsim_deg_to_bangle(37)), QS_OK);
    assert_int_equal(qs_xform_rotate(&mv, 0, qsim_deg_to_bangle(-23)), QS_OK);
    limits_case(&bc->m, &cam, &mv, QS_CULL_NONE, false);
    /* the same cube small enough to rotate (half-size 14648 units: corners within 25371 of its
     * centre) and moved, camera inside, wide odd-sized view */
    big_cube_init(bc, 30000);
    assert_int_equal(qs_camera_perspective(&cam, qsim_deg_to_bangle(100), 65536, 32767 * 65536, 97,
                                           61), QS_OK);
    const q16_16_t d[3] = {1000 * 65536, -2000 * 65536, 500 * 65536};
    assert_int_equal(qs_xform_translate(&mv, d), QS_OK);
    limits_case(&bc->m, &cam, &mv, QS_CULL_FRONT, true);
    free(bc);

    /* camera at the centre of the sphere, looking at its inside: every pixel covered */
    qsim_mesh s;
    load_spec("sphere:32:32", &s);
    assert_int_equal(qs_camera_perspective(&cam, qsim_deg_to_bangle(90), 3277, 10 * 65536, 128, 96),
                     QS_OK);
    qs_xform_identity(&mv);
    assert_int_equal(qs_xform_rotate(&mv, 0, qsim_deg_to_bangle(70)), QS_OK);
    limits_case(&s.m, &cam, &mv, QS_CULL_FRONT, true);
    /* camera inside the sphere, off-centre and near its wall: near-plane clipping */
    const q16_16_t d2[3] = {0, 0, 60000};
    assert_int_equal(qs_xform_translate(&mv, d2), QS_OK);
    limits_case(&s.m, &cam, &mv, QS_CULL_NONE, true);
    qsim_mesh_free(&s);

    /* random triangle soup at the limits of the format, random rotations */
    int16_t *pos = malloc(300 * 3 * sizeof *pos);
    q1_14_t *nrm = malloc(300 * 3 * sizeof *nrm);
    uint16_t *idx = malloc(400 * 3 * sizeof *idx);
    uint8_t *rgb = malloc(300 * 3);
    assert_true(pos && nrm && idx && rgb);
    for (int i = 0; i < 300 * 3; i++) {
        uint32_t r = rnd();
        pos[i] = (int16_t)(r % 3 == 0 ? 32767 : r % 3 == 1 ? -32767 : (int16_t)(rnd() & 0xffff));
        if (pos[i] == INT16_MIN)
            pos[i] = -32767;
        nrm[i] = (q1_14_t)(rnd() & 0xffff); /* any length, |v| < 2, may be zero-ish */
        rgb[i] = (uint8_t)rnd();
    }
    for (int i = 0; i < 400 * 3; i++)
        idx[i] = (uint16_t)(rnd() % 300);
    qs_mesh soup = {pos, nrm, rgb, idx, 300, 400, 30000, 0};
    assert_int_equal(qs_camera_perspective(&cam, qsim_deg_to_bangle(75), 30000, 32000 * 65536, 200,
                                           150), QS_OK);
    for (int k = 0; k < 6; k++) {
        qs_xform_identity(&mv);
        assert_int_equal(qs_xform_rotate(&mv, (int)(rnd() % 3), rnd()), QS_OK);
        assert_int_equal(qs_xform_rotate(&mv, (int)(rnd() % 3), rnd()), QS_OK);
        const q16_16_t dt[3] = {(q16_16_t)(rnd() % 10000) * 65536 - 5000 * 65536, 0,
                                -(q16_16_t)(rnd() % 5000) * 65536};
        assert_int_equal(qs_xform_translate(&mv, dt), QS_OK);
        limits_case(&soup, &cam, &mv, k & 1 ? QS_CULL_NONE : QS_CULL_BACK, false);
    }
    free(pos), free(nrm), free(idx), free(rgb);
    (void)err;
}

/* ---- reference self-checks -------------------------------------------------------------------- */

/* An unclipped triangle through the 3-D reference equals the 2-D reference of the same
 * rounded window positions (PTRI) under the Gouraud model (vertex lighting, where the
 * normals' lengths do not matter), pixel for pixel. */
static void test_ref_matches_2d(void **state)
{
    (void)state;
    static const int16_t pos[9] = {-9000, -7000, 0, 11000, -5000, 3000, 1000, 12000, -2000};
    static const q1_14_t nrm[9] = {-5000, 3000, 15000, 7000, -2000, 14000, 0, 9000, 13000};
    static const uint16_t idx[3] = {0, 1, 2};
    qs_mesh m = {pos, nrm, NULL, idx, 3, 1, 4, 0};
    qs_camera cam;
    qs_xform mv;
    qs_light light;
    qs_material mat;
    static const int32_t l[3] = {-26214, 32768, 65536}, vv[3] = {0, 0, 65536};
    static const uint8_t rgb[3] = {255, 255, 255};
    assert_int_equal(qs_camera_perspective(&cam, qsim_deg_to_bangle(60), 32768, 655360, 320, 240),
                     QS_OK);
    qs_xform_identity(&mv);
    const q16_16_t d[3] = {0, 0, -2 * 65536};
    assert_int_equal(qs_xform_translate(&mv, d), QS_OK);
    assert_int_equal(qs_light_set(&light, l, vv), QS_OK);
    assert_int_equal(qs_material_set(&mat, 13107, 52429, 32768, 32, rgb), QS_OK);
    qs_scene_params sp = {&cam, &mv, &light, &mat, QS_METHOD_GOURAUD, QS_CULL_NONE};
    qsim_ref_image img3;
    char err[200];
    qsim_ref_scene_stats st;
    memset(&st, 0, sizeof st);
    assert_int_equal(qsim_ref_scene_render(&img3, &sp, &m, false, QS_FMT_RGB888, QSIM_REF_METHOD,
                                           &st, err, sizeof err), 0);
    assert_int_equal(st.tris_in, 1);
    assert_int_equal(st.tris_drawn, 1);
    assert_int_equal(st.tris_clipped, 0);
    /* the same triangle as a 2-D command */
    qs_cmd cmds[4];
    memset(cmds, 0, sizeof cmds);
    cmds[0].type = QS_CMD_METHOD;
    cmds[0].u.method = QS_METHOD_GOURAUD;
    cmds[1].type = QS_CMD_LIGHT;
    memcpy(cmds[1].u.dir, l, sizeof l);
    cmds[3].type = QS_CMD_MATERIAL; /* the same Q16.16 coefficients (0.2 is 13107 / 65536) */
    cmds[3].u.material.ka = 13107;
    cmds[3].u.material.kd = 52429;
    cmds[3].u.material.ks = 32768;
    cmds[3].u.material.n = 32;
    cmds[2].type = QS_CMD_PTRI;
    for (int k = 0; k < 3; k++) {
        double e[3] = {pos[k * 3] / 16384.0, pos[k * 3 + 1] / 16384.0, pos[k * 3 + 2] / 16384.0 - 2.0};
        double x, y, dep;
        qsim_ref_project(&cam, e, &x, &y, &dep);
        cmds[2].u.ptri[k].p.x_q4 = (int32_t)lround(x * 16.0);
        cmds[2].u.ptri[k].p.y_q4 = (int32_t)lround(y * 16.0);
        for (int c = 0; c < 3; c++)
            cmds[2].u.ptri[k].n[c] = nrm[k * 3 + c];
    }
    qsim_ref_image img2;
    qs_cmd ordered[4] = {cmds[0], cmds[1], cmds[3], cmds[2]};
    assert_int_equal(qsim_ref_render(ordered, 4, QSIM_REF_METHOD, &img2, err, sizeof err), 0);
    long covered = 0;
    double max_d = 0;
    for (size_t i = 0; i < 320u * 240u; i++) {
        assert_int_equal(img2.cover[i], img3.cover[i]);
        covered += img3.cover[i] != 0;
        for (int c = 0; c < 3; c++) {
            double dd = fabs(img2.rgb[i * 3 + (size_t)c] - img3.rgb[i * 3 + (size_t)c]);
            if (dd > max_d)
                max_d = dd;
        }
    }
    assert_true(covered > 5000);
    /* the 3-D light is the firmware's Q1.30 one converted back: ~1e-9 off in direction */
    print_message("3-D vs 2-D reference: %ld px, max difference %.3g\n", covered, max_d);
    assert_true(max_d < 1e-5);
    assert_int_equal(st.px_written, covered);
    qsim_ref_free(&img2);
    qsim_ref_free(&img3);

    /* errors: a bad index, an image of the wrong size */
    static const uint16_t bad_idx[3] = {0, 1, 3};
    qs_mesh bad = m;
    bad.idx = bad_idx;
    assert_int_equal(qsim_ref_scene_render(&img3, &sp, &bad, true, QS_FMT_RGB888, QSIM_REF_TRUTH,
                                           NULL, err, sizeof err), -1);
    assert_int_equal(qsim_ref_image_alloc(&img3, 10, 10, QS_FMT_RGB888, true), 0);
    assert_int_equal(qsim_ref_scene_draw(&img3, &sp, &m, QSIM_REF_TRUTH, NULL, err, sizeof err), -1);
    qsim_ref_free(&img3);
}

/* ---- the pieces a peer renderer draws (qsim_ref_scene_pieces, qshade-trade tris) ----------- */

typedef struct {
    qsim_ref_image *img;
    long n, px;
} pieces_ctx;

static void redraw_piece(void *user, const qsim_ref_piece_vtx pv[3])
{
    pieces_ctx *c = user;
    qsim_ref_vtx v[3];
    qsim_ref_shader sh;
    memset(v, 0, sizeof v);
    memset(&sh, 0, sizeof sh);
    sh.kind = QSIM_REF_SHADE_COLOR;
    for (int k = 0; k < 3; k++) {
        /* on the 1/16 px grid: x * 16 is an integer exactly */
        assert_true(pv[k].x_px * 16.0 == floor(pv[k].x_px * 16.0) && pv[k].y_px * 16.0 == floor(pv[k].y_px * 16.0));
        v[k].p.x_q4 = (int32_t)lround(pv[k].x_px * 16.0);
        v[k].p.y_q4 = (int32_t)lround(pv[k].y_px * 16.0);
        v[k].depth = pv[k].depth;
        double len = sqrt(pv[k].n[0] * pv[k].n[0] + pv[k].n[1] * pv[k].n[1] + pv[k].n[2] * pv[k].n[2]);
        assert_true(fabs(len - 1.0) < 1e-9); /* unit at mesh vertices (sphere-bench clips nothing) */
        for (int ch = 0; ch < 3; ch++) {
            assert_true(pv[k].lit[ch] >= 0.0 && pv[k].lit[ch] <= 255.0);
            assert_true(pv[k].base[ch] >= 0.0 && pv[k].base[ch] <= 255.0);
            v[k].rgb[ch] = pv[k].lit[ch];
        }
    }
    assert_true(qs_edge_q8(&v[0].p, &v[1].p, &v[2].p) < 0); /* front faces only, winding kept */
    long px = qsim_ref_draw_vtx(c->img, v, &sh);
    assert_true(px >= 0);
    c->px += px, c->n++;
}

/* The pieces are what qsim_ref_scene_draw draws: redrawn with their lit colours they give the
 * reference's gouraud-incr image bit for bit, with the same counts. */
static void test_ref_pieces(void **state)
{
    (void)state;
    qsim_scene sc;
    qsim_mesh m;
    char err[200];
    assert_int_equal(qsim_scene_sphere_bench(&sc, err, sizeof err), 0);
    assert_int_equal(qsim_scene_sphere_bench_mesh(&m), 0);
    static const uint32_t frames[] = {0, 1, 100};
    for (size_t f = 0; f < sizeof frames / sizeof frames[0]; f++) {
        qs_xform mv;
        qs_scene_params sp;
        assert_int_equal(qsim_scene_xform(&sc, frames[f], &mv), 0);
        qsim_scene_params(&sc, &mv, QS_METHOD_GOURAUD_INCR, &sp);
        qsim_ref_image a, b;
        qsim_ref_scene_stats sa, sb;
        memset(&sa, 0, sizeof sa), memset(&sb, 0, sizeof sb);
        assert_int_equal(qsim_ref_scene_render(&a, &sp, &m.m, true, QS_FMT_RGB888, QSIM_REF_METHOD, &sa, err, sizeof err), 0);
        assert_int_equal(qsim_ref_image_alloc(&b, 320, 240, QS_FMT_RGB888, true), 0);
        pieces_ctx c = {&b, 0, 0};
        assert_int_equal(qsim_ref_scene_pieces(&sp, &m.m, redraw_piece, &c, &sb, err, sizeof err), 0);
        print_message("sphere-bench frame %u: %ld pieces, %ld px\n", frames[f], c.n, c.px);
        assert_int_equal(c.n, sa.tris_drawn);
        assert_int_equal(sb.tris_drawn, sa.tris_drawn);
        assert_int_equal(sb.tris_culled, sa.tris_culled);
        assert_int_equal(sb.px_written, 0);
        assert_int_equal(c.px, sa.px_written);
        assert_memory_equal(a.rgb, b.rgb, 320u * 240u * 3u * sizeof *a.rgb);
        assert_memory_equal(a.cover, b.cover, 320u * 240u * sizeof *a.cover);
        qsim_ref_free(&a), qsim_ref_free(&b);
    }
    assert_int_equal(qsim_ref_scene_pieces(NULL, &m.m, redraw_piece, NULL, NULL, err, sizeof err), -1);
    assert_int_equal(qsim_ref_scene_pieces(&(qs_scene_params){0}, &m.m, NULL, NULL, NULL, err, sizeof err), -1);
    qsim_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ref_matches_2d),
        cmocka_unit_test(test_sphere_bench_covered),
        cmocka_unit_test(test_sphere_bench_vs_ref),
        cmocka_unit_test(test_torus_cube_vs_ref),
        cmocka_unit_test(test_bands_bit_exact),
        cmocka_unit_test(test_limits_and_inside),
        cmocka_unit_test(test_ref_pieces),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
