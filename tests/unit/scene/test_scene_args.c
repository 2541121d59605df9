/* SPDX-License-Identifier: MIT */
/* tests/unit/scene/test_scene_args.c - the 3-D pipeline's public calls (qshade/scene.h) at the
 * edges of their contracts, black box: every argument of qs_xform_*, qs_camera_perspective,
 * qs_scene_prepare and qs_scene_draw refused with its documented error and nothing written;
 * an eye coordinate leaving int32 below INT32_MIN (scratch untouched) and a transform whose
 * quick bound fails though every vertex fits; front-face culling; the far plane clipping a
 * triangle; a triangle outside the frustum's corner that no single plane rejects (clipped to
 * nothing); an index changed after prepare. Accuracy and watertightness: test_scene.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "qshade/mesh.h"
#include "qshade/scene.h"
#include "qshade/shade.h"

#define W 96
#define H 64
static uint8_t px[W * H * 3];
static uint16_t zb[W * H];
static uint32_t scratch[4096]; /* 4-byte aligned */

typedef struct {
    qs_light light;
    qs_material mat;
    qs_camera cam;
    qs_xform mv;
    qs_scene_params sp;
    qs_fb fb;
    qs_target tg;
} rig;

static void rig_init(rig *r, q16_16_t far_q16)
{
    memset(r, 0, sizeof *r);
    const int32_t l[3] = {-26214, 32768, 65536}, v[3] = {0, 0, 65536};
    const uint8_t rgb[3] = {200, 180, 160};
    assert_int_equal(qs_light_set(&r->light, l, v), QS_OK);
    assert_int_equal(qs_material_set(&r->mat, 13107, 52429, 0, 8, rgb), QS_OK);
    assert_int_equal(qs_camera_perspective(&r->cam, 0x2AAAAAABu /* 60 deg */, 32768, far_q16, W, H), QS_OK);
    qs_xform_identity(&r->mv);
    r->sp = (qs_scene_params){&r->cam, &r->mv, &r->light, &r->mat, QS_METHOD_GOURAUD, QS_CULL_NONE};
    assert_int_equal(qs_fb_init(&r->fb, px, sizeof px, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
    r->tg = (qs_target){&r->fb, NULL, NULL};
    memset(px, 0, sizeof px);
}

static size_t lit_px(void)
{
    size_t n = 0;
    for (size_t i = 0; i < W * H; i++) n += (px[3 * i] | px[3 * i + 1] | px[3 * i + 2]) != 0;
    return n;
}

/* a mesh of up to 4 triangles from positions in 1/16 eye units */
typedef struct {
    int16_t pos[12 * 3];
    q1_14_t nrm[12 * 3];
    uint16_t idx[4 * 3];
    qs_mesh m;
} mesh;

static void mesh_of(mesh *x, const int16_t (*p)[3], int n_vert, const uint16_t *idx, int n_tri)
{
    memset(x, 0, sizeof *x);
    for (int i = 0; i < n_vert; i++) {
        for (int k = 0; k < 3; k++) x->pos[3 * i + k] = p[i][k];
        x->nrm[3 * i + 2] = 16384;
    }
    memcpy(x->idx, idx, (size_t)n_tri * 3 * sizeof *idx);
    x->m = (qs_mesh){x->pos, x->nrm, NULL, x->idx, (uint16_t)n_vert, (uint16_t)n_tri, 4096, 0};
}

static void test_xform_camera(void **state)
{
    (void)state;
    qs_xform x, before;
    qs_xform_identity(&x);
    assert_int_equal(qs_xform_rotate(NULL, 0, 1000), QS_EINVAL);
    assert_int_equal(qs_xform_rotate(&x, -1, 1000), QS_EINVAL);
    assert_int_equal(qs_xform_rotate(&x, 3, 1000), QS_EINVAL);
    const q16_16_t d[3] = {0, INT32_MIN, 5};
    assert_int_equal(qs_xform_translate(NULL, d), QS_EINVAL);
    assert_int_equal(qs_xform_translate(&x, NULL), QS_EINVAL);
    assert_int_equal(qs_xform_translate(&x, d), QS_OK);
    before = x;
    const q16_16_t down[3] = {7, -1, 0}; /* y below INT32_MIN: refused, nothing changed (x too) */
    assert_int_equal(qs_xform_translate(&x, down), QS_ERANGE);
    assert_memory_equal(&x, &before, sizeof x);
    qs_camera c;
    assert_int_equal(qs_camera_perspective(NULL, 0x2AAAAAABu, 32768, 65536, W, H), QS_EINVAL);
    assert_int_equal(qs_camera_perspective(&c, 0x2AAAAAABu, 32768, 65536, W, 0), QS_ERANGE);
    assert_int_equal(qs_camera_perspective(&c, 0x2AAAAAABu, 32768, 65536, W, 2049), QS_ERANGE);
    assert_int_equal(qs_camera_perspective(&c, 0x2AAAAAABu, 32768, 65536, 2048, 2048), QS_OK);
    /* the smallest angle: half of it is 0, whose sine is 0 */
    assert_int_equal(qs_camera_perspective(&c, 1, 32768, 65536, W, H), QS_ERANGE);
}

/* every argument of prepare and draw, refused before anything is written */
static void test_prepare_draw_arguments(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 10 * 65536);
    static const int16_t p[3][3] = {{-16, -16, -80}, {16, -16, -80}, {0, 16, -80}};
    static const uint16_t idx[3] = {0, 1, 2};
    mesh x;
    mesh_of(&x, p, 3, idx, 1);
    const size_t sb = sizeof scratch;
    memset(scratch, 0xA5, sizeof scratch);
    const uint32_t canary = scratch[0];
    qs_scene_params sp = r.sp;
#define BOTH(want)                                                                        \
    do {                                                                                  \
        assert_int_equal(qs_scene_prepare(&sp, &x.m, scratch, sb), (want));               \
        assert_int_equal(qs_scene_draw(&r.tg, &sp, &x.m, scratch, sb, NULL), (want));     \
        sp = r.sp;                                                                        \
    } while (0)
    sp.cam = NULL;
    BOTH(QS_EINVAL);
    sp.mv = NULL;
    BOTH(QS_EINVAL);
    sp.light = NULL;
    BOTH(QS_EINVAL);
    sp.mat = NULL;
    BOTH(QS_EINVAL);
    sp.method = QS_METHOD_COUNT;
    BOTH(QS_EINVAL);
    sp.cull = (qs_cull)3;
    BOTH(QS_EINVAL);
#undef BOTH
    assert_int_equal(qs_scene_prepare(NULL, &x.m, scratch, sb), QS_EINVAL);
    assert_int_equal(qs_scene_prepare(&sp, NULL, scratch, sb), QS_EINVAL);
    assert_int_equal(qs_scene_prepare(&sp, &x.m, NULL, sb), QS_EINVAL);
    assert_int_equal(qs_scene_prepare(&sp, &x.m, (uint8_t *)scratch + 2, sb - 2), QS_EINVAL);
    assert_int_equal(qs_scene_prepare(&sp, &x.m, scratch, 3 * QS_SCENE_VTX_BYTES - 1), QS_ENOSPC);
    assert_int_equal(qs_scene_draw(&r.tg, &sp, &x.m, scratch, 3 * QS_SCENE_VTX_BYTES - 1, NULL), QS_ENOSPC);
    assert_int_equal(scratch[0], canary);
    assert_int_equal(qs_scene_prepare(&sp, &x.m, scratch, 3 * QS_SCENE_VTX_BYTES), QS_OK);
    /* draw: the index array, the target */
    qs_scene_stats st;
    memset(&st, 0, sizeof st);
    qs_mesh m = x.m;
    m.idx = NULL;
    assert_int_equal(qs_scene_draw(&r.tg, &sp, &m, scratch, sb, &st), QS_EINVAL);
    m = x.m;
    m.idx = (const uint16_t *)((const uint8_t *)x.idx + 1);
    assert_int_equal(qs_scene_draw(&r.tg, &sp, &m, scratch, sb, &st), QS_EINVAL);
    m = x.m, m.n_tri = 0, m.idx = NULL; /* no triangles: no index array needed */
    assert_int_equal(qs_scene_draw(&r.tg, &sp, &m, scratch, sb, &st), QS_OK);
    assert_int_equal(qs_scene_draw(NULL, &sp, &x.m, scratch, sb, &st), QS_EINVAL);
    qs_target t = {NULL, NULL, NULL};
    assert_int_equal(qs_scene_draw(&t, &sp, &x.m, scratch, sb, &st), QS_EINVAL);
    qs_fb fb = r.fb;
    fb.pixels = NULL;
    t.fb = &fb;
    assert_int_equal(qs_scene_draw(&t, &sp, &x.m, scratch, sb, &st), QS_EINVAL);
    fb = r.fb, fb.width_px = W - 1; /* not the camera's viewport */
    assert_int_equal(qs_scene_draw(&t, &sp, &x.m, scratch, sb, &st), QS_EINVAL);
    fb = r.fb, fb.height_px = H + 1, fb.band_rows = 1;
    assert_int_equal(qs_scene_draw(&t, &sp, &x.m, scratch, sb, &st), QS_EINVAL);
    fb = r.fb, fb.format = QS_FMT_COUNT; /* the draw's own check of the target */
    assert_int_equal(qs_scene_draw(&t, &sp, &x.m, scratch, sb, &st), QS_EINVAL);
    assert_int_equal(lit_px(), 0);
    assert_int_equal(st.tris_in + st.tris_drawn, 0);
    assert_int_equal(qs_scene_draw(&r.tg, &sp, &x.m, scratch, sb, &st), QS_OK);
    assert_int_equal(st.tris_drawn, 1);
    assert_true(lit_px() > 100);
}

/* an index changed after prepare, at each corner: QS_ERANGE, the triangles before it drawn */
static void test_changed_index(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 10 * 65536);
    static const int16_t p[6][3] = {{-40, -30, -80}, {-4, -30, -80}, {-20, 30, -80},
                                    {4, -30, -80},   {40, -30, -80}, {20, 30, -80}};
    for (int corner = 0; corner < 3; corner++) {
        uint16_t idx[6] = {0, 1, 2, 3, 4, 5};
        mesh x;
        mesh_of(&x, p, 6, idx, 2);
        assert_int_equal(qs_scene_prepare(&r.sp, &x.m, scratch, sizeof scratch), QS_OK);
        x.idx[3 + corner] = 6;
        memset(px, 0, sizeof px);
        qs_scene_stats st;
        memset(&st, 0, sizeof st);
        assert_int_equal(qs_scene_draw(&r.tg, &r.sp, &x.m, scratch, sizeof scratch, &st), QS_ERANGE);
        assert_int_equal(st.tris_in, 1);
        assert_int_equal(st.tris_drawn, 1);
        assert_true(lit_px() > 50);
    }
}

/* eye coordinates at the int32 edge */
static void test_eye_range(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 10 * 65536);
    /* x = -1000 units (pos -16000 at 1/16), t.x = INT32_MIN + 100: below INT32_MIN; the scratch
     * stays as it was */
    static const int16_t p[3][3] = {{-16000, 0, -80}, {16, 0, -80}, {0, 16, -80}};
    static const uint16_t idx[3] = {0, 1, 2};
    mesh x;
    mesh_of(&x, p, 3, idx, 1);
    r.mv.t[0] = INT32_MIN + 100;
    memset(scratch, 0x5C, sizeof scratch);
    assert_int_equal(qs_scene_prepare(&r.sp, &x.m, scratch, sizeof scratch), QS_ERANGE);
    for (size_t i = 0; i < 3 * QS_SCENE_VTX_BYTES / 4; i++) assert_int_equal(scratch[i], 0x5C5C5C5Cu);
    /* a 45 degree turn about z with t near INT32_MAX: the quick bound (sum of |r| times the
     * largest |pos|) overflows, every vertex itself fits: accepted */
    static const int16_t q[3][3] = {{16000, 16000, -80}, {16000, 15990, -80}, {15990, 16000, -80}};
    mesh_of(&x, q, 3, idx, 1);
    qs_xform_identity(&r.mv);
    assert_int_equal(qs_xform_rotate(&r.mv, 2, 0x20000000u), QS_OK); /* 45 deg: x' = (x - y) / sqrt 2 */
    /* the bound: 1.41 * 16000 * 4096 = 9.3e7 above t; the vertices: |x'| <= 7 * 4096 / 1.41 */
    r.mv.t[0] = INT32_MAX - 100000;
    assert_int_equal(qs_scene_prepare(&r.sp, &x.m, scratch, sizeof scratch), QS_OK);
    static const int16_t beyond[3][3] = {{16000, -16000, -80}, {16000, -15990, -80}, {15990, -16000, -80}};
    mesh_of(&x, beyond, 3, idx, 1); /* x' = 1.41 * 16000 * 4096: beyond */
    assert_int_equal(qs_scene_prepare(&r.sp, &x.m, scratch, sizeof scratch), QS_ERANGE);
}

/* culling: counter-clockwise (eye space) faces are front faces */
static void test_cull_modes(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 10 * 65536);
    static const int16_t p[6][3] = {{-40, -30, -80}, {-4, -30, -80}, {-20, 30, -80},
                                    {4, -30, -80},   {40, -30, -80}, {20, 30, -80}};
    static const uint16_t idx[6] = {0, 1, 2, 3, 5, 4}; /* front, back */
    mesh x;
    mesh_of(&x, p, 6, idx, 2);
    size_t lit[3];
    const qs_cull modes[3] = {QS_CULL_NONE, QS_CULL_BACK, QS_CULL_FRONT};
    for (int i = 0; i < 3; i++) {
        r.sp.cull = modes[i];
        memset(px, 0, sizeof px);
        assert_int_equal(qs_scene_prepare(&r.sp, &x.m, scratch, sizeof scratch), QS_OK);
        qs_scene_stats st;
        memset(&st, 0, sizeof st);
        assert_int_equal(qs_scene_draw(&r.tg, &r.sp, &x.m, scratch, sizeof scratch, &st), QS_OK);
        assert_int_equal(st.tris_culled, i == 0 ? 0 : 1);
        assert_int_equal(st.tris_drawn, i == 0 ? 2 : 1);
        lit[i] = lit_px();
        if (i == 2) { /* the front face on the left is gone, the right one stays */
            assert_int_equal(px[3 * ((H / 2) * W + W / 2 - 12)], 0);
            assert_int_not_equal(px[3 * ((H / 2) * W + W / 2 + 12)], 0);
        }
    }
    assert_int_equal(lit[1] + lit[2], lit[0]);
    assert_true(lit[1] > 0 && lit[2] > 0);
}

/* the far plane clips: nothing beyond it is drawn */
static void test_far_clip(void **state)
{
    (void)state;
    static const int16_t p[3][3] = {{-16, -16, -80}, {16, -16, -80}, {0, 16, -320}};
    static const uint16_t idx[3] = {0, 1, 2};
    mesh x;
    mesh_of(&x, p, 3, idx, 1);
    size_t lit[2];
    for (int k = 0; k < 2; k++) {
        rig r;
        rig_init(&r, k ? 100 * 65536 : 10 * 65536); /* the apex at 20 units: beyond 10 */
        r.tg.zbuf = zb;
        qs_zbuf_clear(zb, W * H);
        assert_int_equal(qs_scene_prepare(&r.sp, &x.m, scratch, sizeof scratch), QS_OK);
        qs_scene_stats st;
        memset(&st, 0, sizeof st);
        assert_int_equal(qs_scene_draw(&r.tg, &r.sp, &x.m, scratch, sizeof scratch, &st), QS_OK);
        assert_int_equal(st.tris_clipped, k ? 0 : 1);
        assert_int_equal(st.tris_drawn, k ? 1 : 2); /* clipped: a quad, drawn as a fan of two */
        lit[k] = lit_px();
        /* depth = 65535 near / w: at the far plane (10 units) 65535 / 20 */
        uint32_t zmin = 65535;
        for (size_t i = 0; i < W * H; i++)
            if (zb[i] && zb[i] < zmin) zmin = zb[i];
        if (k == 0) assert_true(zmin + 2 >= 65535u / 20u);
        else assert_true(zmin < 65535u / 20u);
    }
    assert_true(lit[0] < lit[1]);
}

/* a triangle around the frustum's corner: each vertex outside the x+ or the y+ side, none
 * outside all planes of one kind, the part inside both empty: clipped to nothing */
static void test_clipped_to_nothing(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 10 * 65536);
    /* at w = 1 unit the guard band is 16384 / focal (~296 at 64 px, 60 deg) units from the
     * axis; the edge x + y = 1000 units passes outside the corner (296, 296) */
    static const int16_t p[3][3] = {{16000, 0, -16}, {0, 16000, -16}, {16000, 16000, -16}};
    static const uint16_t idx[3] = {0, 1, 2};
    mesh x;
    mesh_of(&x, p, 3, idx, 1);
    assert_int_equal(qs_scene_prepare(&r.sp, &x.m, scratch, sizeof scratch), QS_OK);
    qs_scene_stats st;
    memset(&st, 0, sizeof st);
    assert_int_equal(qs_scene_draw(&r.tg, &r.sp, &x.m, scratch, sizeof scratch, &st), QS_OK);
    assert_int_equal(st.tris_in, 1);
    assert_int_equal(st.tris_clipped, 1);
    assert_int_equal(st.tris_drawn, 0);
    assert_int_equal(lit_px(), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_xform_camera),  cmocka_unit_test(test_prepare_draw_arguments),
        cmocka_unit_test(test_changed_index), cmocka_unit_test(test_eye_range),
        cmocka_unit_test(test_cull_modes),    cmocka_unit_test(test_far_clip),
        cmocka_unit_test(test_clipped_to_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
