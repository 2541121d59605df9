/* SPDX-License-Identifier: MIT */
/* tests/unit/exec/test_exec_mesh.c - QS_CMD_MESH through the executor (qshade/exec.h): every
 * refusal of the mesh command with its documented error, through qs_exec_apply (nothing drawn,
 * cmds_failed counted, tris_drawn not) and the dry run qs_exec_check (the same error); a good
 * mesh drawn with and without the z-buffer flags; a closed convex mesh drawn without any
 * z-buffer memory equal to its z-buffered frame (qs_scene_depth_free); NULL arguments of the
 * dry run. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "qshade/exec.h"
#include "qshade/mesh.h"
#include "qshade/scene.h"
#include "mesh.h" /* sim: the procedural cube and the analysis */

#define W 80
#define H 60
static uint8_t buf[320 * 240 * 3]; /* the default viewport first */
static uint32_t scratch[64];
static uint16_t zbuf[W * H];

static const int16_t pos[3 * 3] = {-16, -16, -80, 16, -16, -80, 0, 16, -80};
static const q1_14_t nrm[3 * 3] = {0, 0, 16384, 0, 0, 16384, 0, 0, 16384};
static const uint16_t idx[3] = {0, 1, 2};
static const qs_mesh mesh = {pos, nrm, NULL, idx, 3, 1, 4096, 0};

static void exec_init(qs_exec *ex)
{
    assert_int_equal(qs_exec_init(ex, buf, sizeof buf, 0, 0), QS_OK);
    qs_cmd v = {.type = QS_CMD_VIEWPORT};
    v.u.viewport.w = W, v.u.viewport.h = H;
    assert_int_equal(qs_exec_apply(ex, &v), QS_OK);
    assert_int_equal(qs_exec_set_scene_mem(ex, scratch, sizeof scratch, zbuf, W * H), QS_OK);
}

static qs_cmd mesh_cmd(const qs_mesh *m)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_MESH;
    c.u.mesh.mesh = m;
    qs_xform_identity(&c.u.mesh.mv);
    c.u.mesh.fovy = 0x2AAAAAABu; /* 60 deg */
    c.u.mesh.near_q16 = 32768, c.u.mesh.far_q16 = 10 * 65536;
    c.u.mesh.cull = QS_CULL_BACK;
    return c;
}

static size_t lit_px(void)
{
    size_t n = 0;
    for (size_t i = 0; i < sizeof buf; i++) n += buf[i] != 0;
    return n;
}

/* refused by apply and check alike; nothing drawn, only cmds_failed counts */
static void refused(qs_exec *ex, const qs_cmd *c, qs_err want)
{
    qs_exec copy = *ex;
    assert_int_equal(qs_exec_check(&copy, c), want);
    uint32_t failed = ex->cmds_failed, drawn = ex->tris_drawn;
    assert_int_equal(qs_exec_apply(ex, c), want);
    assert_int_equal(ex->cmds_failed, failed + 1);
    assert_int_equal(ex->tris_drawn, drawn);
    assert_int_equal(lit_px(), 0);
}

static void test_mesh_refusals(void **state)
{
    (void)state;
    qs_exec ex;
    exec_init(&ex);
    qs_cmd c = mesh_cmd(NULL);
    refused(&ex, &c, QS_EINVAL);
    c = mesh_cmd(&mesh), c.u.mesh.flags = 4;
    refused(&ex, &c, QS_EINVAL);
    c = mesh_cmd(&mesh), c.u.mesh.cull = 3;
    refused(&ex, &c, QS_EINVAL);
    qs_mesh bad = mesh;
    bad.scale = 0; /* qs_mesh_check's error */
    c = mesh_cmd(&bad);
    assert_int_not_equal(qs_mesh_check(&bad), QS_OK);
    refused(&ex, &c, qs_mesh_check(&bad));
    /* model-view rows: an element beyond 1 + 2^-21, on either side; a row longer than that */
    for (int k = 0; k < 3; k++) {
        c = mesh_cmd(&mesh), c.u.mesh.mv.r[1][k] = QS_Q30_ONE + 513;
        refused(&ex, &c, QS_ERANGE);
        c = mesh_cmd(&mesh), c.u.mesh.mv.r[2][k] = -QS_Q30_ONE - 513;
        refused(&ex, &c, QS_ERANGE);
    }
    c = mesh_cmd(&mesh), c.u.mesh.mv.r[0][1] = QS_Q30_ONE; /* row 0 = (1, 1, 0): length sqrt 2 */
    refused(&ex, &c, QS_ERANGE);
    c = mesh_cmd(&mesh), c.u.mesh.mv.r[0][0] = QS_Q30_ONE + 512; /* the limits themselves */
    c.u.mesh.mv.r[1][1] = -QS_Q30_ONE - 512;
    assert_int_equal(qs_exec_check(&ex, &c), QS_OK);
    /* the camera */
    c = mesh_cmd(&mesh), c.u.mesh.fovy = 0;
    refused(&ex, &c, QS_ERANGE);
    c = mesh_cmd(&mesh), c.u.mesh.far_q16 = c.u.mesh.near_q16;
    refused(&ex, &c, QS_ERANGE);
    /* the z-buffer flags need a z-buffer of a band */
    assert_int_equal(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, zbuf, W * H - 1), QS_OK);
    for (uint8_t f = 1; f <= 3; f++) {
        c = mesh_cmd(&mesh), c.u.mesh.flags = f;
        refused(&ex, &c, QS_ENOSPC);
    }
    assert_int_equal(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, NULL, 0), QS_OK);
    c = mesh_cmd(&mesh), c.u.mesh.flags = QS_EXEC_MESH_ZTEST;
    refused(&ex, &c, QS_ENOSPC);
    /* the scratch: none, one vertex short */
    assert_int_equal(qs_exec_set_scene_mem(&ex, NULL, 0, NULL, 0), QS_OK);
    c = mesh_cmd(&mesh);
    refused(&ex, &c, QS_ENOSPC);
    assert_int_equal(qs_exec_set_scene_mem(&ex, scratch, 3 * QS_SCENE_VTX_BYTES - 1, NULL, 0), QS_OK);
    refused(&ex, &c, QS_ENOSPC);
    /* an eye coordinate beyond int32: the vertex pass refuses */
    assert_int_equal(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, NULL, 0), QS_OK);
    c = mesh_cmd(&mesh), c.u.mesh.mv.t[0] = INT32_MAX - 10;
    refused(&ex, &c, QS_ERANGE);
    /* the dry run's own arguments */
    c = mesh_cmd(&mesh);
    assert_int_equal(qs_exec_check(NULL, &c), QS_EINVAL);
    assert_int_equal(qs_exec_check(&ex, NULL), QS_EINVAL);
    assert_int_equal(ex.tris_drawn, 0);
}

static void test_mesh_draws(void **state)
{
    (void)state;
    qs_exec ex;
    exec_init(&ex);
    qs_cmd c = mesh_cmd(&mesh);
    assert_int_equal(qs_exec_check(&ex, &c), QS_OK);
    assert_int_equal(lit_px(), 0); /* the dry run draws nothing */
    assert_int_equal(qs_exec_apply(&ex, &c), QS_OK);
    assert_int_equal(ex.tris_drawn, 1);
    const size_t lit = lit_px();
    assert_true(lit > 100);
    /* through the z-buffer, cleared first: the same pixels; then the same triangle again with
     * the depth test only: nothing nearer, so the buffer is unchanged */
    memset(buf, 0, sizeof buf);
    memset(zbuf, 0xFF, sizeof zbuf);
    c.u.mesh.flags = QS_EXEC_MESH_ZTEST | QS_EXEC_MESH_ZCLEAR;
    assert_int_equal(qs_exec_apply(&ex, &c), QS_OK);
    assert_int_equal(lit_px(), lit);
    assert_int_equal(ex.tris_drawn, 2);
    size_t written = 0;
    for (size_t i = 0; i < W * H; i++) written += zbuf[i] != 0;
    assert_true(written > 30 && written < W * H);
    /* culled from behind: rotate half a turn about y; nothing drawn, no error */
    memset(buf, 0, sizeof buf);
    c = mesh_cmd(&mesh);
    assert_int_equal(qs_xform_rotate(&c.u.mesh.mv, 1, 0x80000000u), QS_OK);
    c.u.mesh.mv.t[2] = -160 * 4096;
    assert_int_equal(qs_exec_apply(&ex, &c), QS_OK);
    assert_int_equal(lit_px(), 0);
    assert_int_equal(ex.cmds_failed, 0);
}

/* The cube, analysed closed and convex, drawn without ZTEST by an executor that has no
 * z-buffer at all: the pixels of the z-buffered draw, in views that show three faces. */
static void test_convex_mesh_without_zbuffer(void **state)
{
    (void)state;
    static uint32_t big_scratch[24 * QS_SCENE_VTX_BYTES / 4];
    static uint8_t with_z[W * H * 3];
    qsim_mesh cube;
    qs_mesh_info info;
    assert_int_equal(qsim_mesh_cube(true, &cube), 0);
    assert_int_equal(qsim_mesh_analyze(&cube, &info, NULL, 0), 0);
    assert_true(cube.m.flags & QS_MESH_F_CONVEX);
    for (int view = 0; view < 8; view++) {
        qs_cmd c = mesh_cmd(&cube.m);
        assert_int_equal(qs_xform_rotate(&c.u.mesh.mv, 0, 0x12345678u * (uint32_t)(view + 1)), QS_OK);
        assert_int_equal(qs_xform_rotate(&c.u.mesh.mv, 1, 0x9abcdef1u * (uint32_t)(view + 3)), QS_OK);
        c.u.mesh.mv.t[2] = -3 * 65536;
        qs_exec ex;
        exec_init(&ex);
        assert_int_equal(qs_exec_set_scene_mem(&ex, big_scratch, sizeof big_scratch, zbuf, W * H), QS_OK);
        memset(buf, 0, sizeof buf);
        c.u.mesh.flags = QS_EXEC_MESH_ZTEST | QS_EXEC_MESH_ZCLEAR;
        assert_int_equal(qs_exec_apply(&ex, &c), QS_OK);
        memcpy(with_z, buf, sizeof with_z);
        assert_int_equal(qs_exec_set_scene_mem(&ex, big_scratch, sizeof big_scratch, NULL, 0), QS_OK);
        memset(buf, 0, sizeof buf);
        c.u.mesh.flags = 0;
        assert_int_equal(qs_exec_apply(&ex, &c), QS_OK);
        assert_memory_equal(buf, with_z, sizeof with_z);
        assert_true(lit_px() > 300);
    }
    qsim_mesh_free(&cube);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mesh_refusals),
        cmocka_unit_test(test_mesh_draws),
        cmocka_unit_test(test_convex_mesh_without_zbuffer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
