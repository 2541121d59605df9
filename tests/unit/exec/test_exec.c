/* SPDX-License-Identifier: MIT */
/* firmware/exec: qs_exec init, defaults, every command's effect, refusals that change nothing. */
/* Build: cc ... -Ifirmware/include -Ifirmware/config -Itests/unit (test_rng.h) ... -lcmocka */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include "qshade/exec.h"
#include "test_rng.h"

#define FULL (320 * 240 * 3)
#define PAD 64
#define W 64
#define H 48

static uint8_t buf[FULL + PAD];
static qs_exec ex;

static qs_cmd cmd(qs_cmd_type t)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = t;
    return c;
}
static qs_cmd viewport(uint16_t w, uint16_t h)
{
    qs_cmd c = cmd(QS_CMD_VIEWPORT);
    c.u.viewport.w = w, c.u.viewport.h = h;
    return c;
}
static qs_cmd format(qs_format f)
{
    qs_cmd c = cmd(QS_CMD_FORMAT);
    c.u.format = f;
    return c;
}
static qs_cmd method(qs_method m)
{
    qs_cmd c = cmd(QS_CMD_METHOD);
    c.u.method = m;
    return c;
}
static qs_cmd rgb(qs_cmd_type t, uint8_t r, uint8_t g, uint8_t b)
{
    qs_cmd c = cmd(t);
    c.u.rgb[0] = r, c.u.rgb[1] = g, c.u.rgb[2] = b;
    return c;
}
static qs_cmd dir(qs_cmd_type t, int32_t x, int32_t y, int32_t z)
{
    qs_cmd c = cmd(t);
    c.u.dir[0] = x, c.u.dir[1] = y, c.u.dir[2] = z;
    return c;
}
static qs_cmd material(q16_16_t ka, q16_16_t kd, q16_16_t ks, uint32_t n)
{
    qs_cmd c = cmd(QS_CMD_MATERIAL);
    c.u.material.ka = ka, c.u.material.kd = kd, c.u.material.ks = ks, c.u.material.n = n;
    return c;
}
/* a TRI of one colour, vertices in 28.4 */
static qs_cmd tri_q4(const int32_t xy[6], uint8_t r, uint8_t g, uint8_t b)
{
    qs_cmd c = cmd(QS_CMD_TRI);
    for (int v = 0; v < 3; v++) {
        c.u.tri[v].p.x_q4 = xy[2 * v], c.u.tri[v].p.y_q4 = xy[2 * v + 1];
        c.u.tri[v].rgb[0] = r, c.u.tri[v].rgb[1] = g, c.u.tri[v].rgb[2] = b;
    }
    return c;
}
/* a PTRI with one normal (Q1.14) at every vertex */
static qs_cmd ptri_q4(const int32_t xy[6], int16_t nx, int16_t ny, int16_t nz)
{
    qs_cmd c = cmd(QS_CMD_PTRI);
    for (int v = 0; v < 3; v++) {
        c.u.ptri[v].p.x_q4 = xy[2 * v], c.u.ptri[v].p.y_q4 = xy[2 * v + 1];
        c.u.ptri[v].n[0] = nx, c.u.ptri[v].n[1] = ny, c.u.ptri[v].n[2] = nz;
    }
    return c;
}
static void ok(qs_cmd c) { assert_int_equal(qs_exec_apply(&ex, &c), QS_OK); }

/* c is refused with want by apply and by check; the executor (but cmds_failed + 1) and every
 * byte of the buffer are as before. */
static void refused(qs_cmd c, qs_err want)
{
    static qs_exec before;
    static uint8_t px[sizeof buf];
    memcpy(&before, &ex, sizeof before);
    memcpy(px, buf, sizeof buf);
    assert_int_equal(qs_exec_check(&ex, &c), want);
    assert_memory_equal(&before, &ex, sizeof before);
    assert_int_equal(qs_exec_apply(&ex, &c), want);
    before.cmds_failed++;
    assert_memory_equal(&before, &ex, sizeof before);
    assert_memory_equal(px, buf, sizeof buf);
}

/* init on the whole buffer, then a W x H rgb888 frame */
static void fresh(void)
{
    memset(buf, 0xAA, sizeof buf);
    assert_int_equal(qs_exec_init(&ex, buf, sizeof buf, 0, 0), QS_OK);
    ok(viewport(W, H));
}

static int count_px(uint8_t r, uint8_t g, uint8_t b)
{
    int n = 0;
    for (int i = 0; i < W * H; i++) n += buf[3 * i] == r && buf[3 * i + 1] == g && buf[3 * i + 2] == b;
    return n;
}

static void test_init_errors(void **state)
{
    (void)state;
    assert_int_equal(qs_exec_init(NULL, buf, sizeof buf, 0, 0), QS_EINVAL);
    assert_int_equal(qs_exec_init(&ex, NULL, sizeof buf, 0, 0), QS_EINVAL);
    assert_int_equal(qs_exec_init(&ex, buf, FULL - 1, 0, 0), QS_ENOSPC);
    assert_int_equal(qs_exec_init(&ex, buf, FULL, 0, 0), QS_OK);
    /* a band of 16 rows of the 320 px default needs 320 * 16 * 3 bytes */
    assert_int_equal(qs_exec_init(&ex, buf, 320 * 16 * 3 - 1, 100, 16), QS_ENOSPC);
    assert_int_equal(qs_exec_init(&ex, buf, 320 * 16 * 3, 100, 16), QS_OK);
    assert_int_equal(ex.fb.band_y0, 100);
    assert_int_equal(ex.fb.band_rows, 16);
    assert_int_equal(ex.fb.pitch_bytes, 960);
    /* a band reaching below the frame keeps the rows that exist; one below it is refused */
    assert_int_equal(qs_exec_init(&ex, buf, sizeof buf, 232, 16), QS_OK);
    assert_int_equal(ex.fb.band_rows, 8);
    assert_int_equal(qs_exec_init(&ex, buf, sizeof buf, 240, 16), QS_ERANGE);
    /* scene memory */
    static uint32_t scratch[64];
    static uint16_t zb[16];
    assert_int_equal(qs_exec_init(&ex, buf, sizeof buf, 0, 0), QS_OK);
    assert_int_equal(qs_exec_set_scene_mem(NULL, scratch, sizeof scratch, zb, 16), QS_EINVAL);
    assert_int_equal(qs_exec_set_scene_mem(&ex, (uint8_t *)scratch + 2, 8, zb, 16), QS_EINVAL);
    assert_int_equal(qs_exec_set_scene_mem(&ex, NULL, 8, zb, 16), QS_EINVAL);
    assert_int_equal(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, NULL, 16), QS_EINVAL);
    assert_null(ex.scratch);
    assert_int_equal(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, zb, 16), QS_OK);
    assert_ptr_equal(ex.scratch, scratch);
    assert_int_equal(ex.scratch_bytes, sizeof scratch);
    assert_ptr_equal(ex.zbuf, zb);
    assert_int_equal(ex.zbuf_px, 16);
    assert_int_equal(qs_exec_set_scene_mem(&ex, NULL, 0, NULL, 0), QS_OK);
    assert_null(ex.scratch);
    assert_null(ex.zbuf);
}

static void assert_defaults(void)
{
    assert_int_equal(ex.fb.width_px, 320);
    assert_int_equal(ex.fb.height_px, 240);
    assert_int_equal(ex.fb.format, QS_FMT_RGB888);
    assert_int_equal(ex.fb.pitch_bytes, 960);
    assert_int_equal(ex.fb.band_y0, 0);
    assert_int_equal(ex.fb.band_rows, 240);
    assert_ptr_equal(ex.fb.pixels, buf);
    assert_int_equal(ex.method, QS_METHOD_GOURAUD_INCR);
    for (int k = 0; k < 3; k++) {
        assert_int_equal(ex.light_dir[k], k == 2 ? 65536 : 0);
        assert_int_equal(ex.view_dir[k], k == 2 ? 65536 : 0);
        assert_int_equal(ex.mat.rgb[k], 255);
    }
    const qs_vec3_q30 *u[3] = {&ex.light.l, &ex.light.v, &ex.light.h};
    for (int i = 0; i < 3; i++) {
        assert_int_equal(u[i]->x, 0);
        assert_int_equal(u[i]->y, 0);
        assert_int_equal(u[i]->z, QS_Q30_ONE);
    }
    assert_int_equal(ex.mat.ka, 13107);
    assert_int_equal(ex.mat.kd, 52429);
    assert_int_equal(ex.mat.ks, 32768);
    assert_int_equal(ex.mat.n, 32);
    assert_null(ex.mat.spec);
    for (size_t i = 0; i < FULL; i++)
        if (buf[i] != 0) fail_msg("byte %zu not cleared", i);
    for (size_t i = FULL; i < sizeof buf; i++) assert_int_equal(buf[i], 0xAA);
}

static void test_defaults(void **state)
{
    (void)state;
    memset(buf, 0xAA, sizeof buf);
    assert_int_equal(qs_exec_init(&ex, buf, sizeof buf, 0, 0), QS_OK);
    assert_defaults();
    assert_int_equal(ex.tris_drawn, 0);
    assert_int_equal(ex.cmds_failed, 0);
    assert_null(ex.opts);
    assert_null(ex.scratch);
    assert_null(ex.zbuf);
}

static void test_viewport_format_clear(void **state)
{
    (void)state;
    fresh();
    assert_int_equal(ex.fb.width_px, W);
    assert_int_equal(ex.fb.height_px, H);
    assert_int_equal(ex.fb.pitch_bytes, W * 3);
    memset(buf, 0x55, sizeof buf);
    ok(viewport(W, H)); /* clears exactly the new frame */
    for (int i = 0; i < W * H * 3; i++) assert_int_equal(buf[i], 0);
    assert_int_equal(buf[W * H * 3], 0x55);
    ok(rgb(QS_CMD_CLEAR, 10, 20, 30));
    assert_int_equal(count_px(10, 20, 30), W * H);
    assert_int_equal(buf[W * H * 3], 0x55);
    refused(viewport(0, 10), QS_ERANGE);
    refused(viewport(10, 0), QS_ERANGE);
    refused(viewport(2049, 10), QS_ERANGE);
    refused(viewport(2048, 2048), QS_ENOSPC);
    refused(format(QS_FMT_COUNT), QS_EINVAL);
    refused(format((qs_format)200), QS_EINVAL);
    /* RGB565 both byte orders, GRAY8 */
    ok(format(QS_FMT_RGB565_BE));
    assert_int_equal(ex.fb.pitch_bytes, W * 2);
    for (int i = 0; i < W * H * 2; i++) assert_int_equal(buf[i], 0);
    ok(rgb(QS_CMD_CLEAR, 255, 0, 0));
    for (int i = 0; i < W * H; i++) assert_true(buf[2 * i] == 0xF8 && buf[2 * i + 1] == 0x00);
    ok(format(QS_FMT_RGB565_LE));
    ok(rgb(QS_CMD_CLEAR, 0, 255, 0)); /* 0x07E0 */
    for (int i = 0; i < W * H; i++) assert_true(buf[2 * i] == 0xE0 && buf[2 * i + 1] == 0x07);
    ok(format(QS_FMT_GRAY8));
    ok(rgb(QS_CMD_CLEAR, 100, 200, 50)); /* (77*100 + 150*200 + 29*50) / 256 = 152.9 -> 153 */
    for (int i = 0; i < W * H; i++) assert_int_equal(buf[i], 153);
    /* 480 x 240 fits the buffer in RGB565 only: neither the format nor a larger viewport goes */
    ok(format(QS_FMT_RGB565_BE));
    ok(viewport(480, 240));
    refused(format(QS_FMT_RGB888), QS_ENOSPC);
    refused(viewport(481, 240), QS_ENOSPC);
    assert_int_equal(ex.cmds_failed, 8);
}

static void test_state_commands(void **state)
{
    (void)state;
    fresh();
    ok(method(QS_METHOD_PHONG));
    assert_int_equal(ex.method, QS_METHOD_PHONG);
    refused(method(QS_METHOD_COUNT), QS_EINVAL);
    refused(method((qs_method)99), QS_EINVAL);
    ok(dir(QS_CMD_LIGHT, 0, 7, 0));
    assert_int_equal(ex.light_dir[1], 7);
    assert_int_equal(ex.light.l.x, 0);
    assert_int_equal(ex.light.l.y, QS_Q30_ONE);
    assert_int_equal(ex.light.l.z, 0);
    assert_int_equal(ex.light.h.x, 0); /* h = (0, 1, 1) / sqrt 2 */
    assert_in_range(ex.light.h.y, 759250124 - 4, 759250125 + 4);
    assert_in_range(ex.light.h.z, 759250124 - 4, 759250125 + 4);
    refused(dir(QS_CMD_LIGHT, 0, 0, 0), QS_EDEGEN);
    refused(dir(QS_CMD_VIEW, 0, 0, 0), QS_EDEGEN);
    refused(dir(QS_CMD_VIEW, 0, -3, 0), QS_EDEGEN); /* opposite to the light */
    ok(dir(QS_CMD_VIEW, -9, 0, 0));
    assert_int_equal(ex.view_dir[0], -9);
    assert_int_equal(ex.light.v.x, -QS_Q30_ONE);
    refused(dir(QS_CMD_LIGHT, 1 << 20, 0, 0), QS_EDEGEN); /* opposite to the view */
    ok(rgb(QS_CMD_COLOR, 1, 2, 3));
    static const int32_t bad[][4] = {{-1, 0, 0, 1}, {65537, 0, 0, 1}, {0, -1, 0, 1},
                                     {0, 65537, 0, 1}, {0, 0, -1, 1}, {0, 0, 65537, 1},
                                     {0, 0, 0, 0}, {0, 0, 0, 1001}, {INT32_MIN, 0, 0, 5}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
        refused(material(bad[i][0], bad[i][1], bad[i][2], (uint32_t)bad[i][3]), QS_ERANGE);
    refused(material(0, 0, 0, 65537u + 1000u), QS_ERANGE);
    ok(material(65536, 0, 65536, 1000));
    assert_int_equal(ex.mat.ka, 65536);
    assert_int_equal(ex.mat.kd, 0);
    assert_int_equal(ex.mat.ks, 65536);
    assert_int_equal(ex.mat.n, 1000);
    assert_memory_equal(ex.mat.rgb, ((uint8_t[3]){1, 2, 3}), 3); /* kept over MATERIAL */
    ok(material(0, 65536, 0, 1));
    assert_int_equal(ex.mat.n, 1);
    /* unknown command type, a mesh without a mesh */
    refused(cmd(QS_CMD_COUNT), QS_EINVAL);
    refused(cmd((qs_cmd_type)77), QS_EINVAL);
    refused(cmd(QS_CMD_MESH), QS_EINVAL);
    assert_int_equal(qs_exec_apply(&ex, NULL), QS_EINVAL);
    assert_int_equal(qs_exec_apply(NULL, &(qs_cmd){.type = QS_CMD_CLEAR}), QS_EINVAL);
    assert_int_equal(ex.tris_drawn, 0);
}

static void test_tri_ptri_pixels(void **state)
{
    (void)state;
    fresh();
    /* 28.4 right triangle (0,0) (16,0) (0,16) px: centres with i + j <= 14 -> 120 pixels */
    const int32_t small[6] = {0, 0, 16 * 16, 0, 0, 16 * 16};
    ok(tri_q4(small, 10, 200, 30));
    assert_int_equal(count_px(10, 200, 30), 120);
    assert_int_equal(count_px(0, 0, 0), W * H - 120);
    for (int j = 0; j < 16; j++)
        for (int i = 0; i < 16; i++) {
            const uint8_t *p = buf + 3 * (j * W + i);
            assert_int_equal(p[1], i + j <= 14 ? 200 : 0);
        }
    assert_int_equal(ex.tris_drawn, 1);
    /* out of range: one coordinate past 32767 px */
    int32_t far[6] = {0, 0, QS_COORD_MAX_Q4 + 1, 0, 0, 256};
    refused(tri_q4(far, 1, 1, 1), QS_ERANGE);
    far[2] = 256, far[5] = -QS_COORD_MAX_Q4 - 1;
    refused(ptri_q4(far, 0, 0, 16384), QS_ERANGE);
    /* covering the whole frame */
    const int32_t all[6] = {-16, -16, 2 * W * 16 + 16, -16, -16, 2 * H * 16 + 16};
    ok(tri_q4(all, 7, 8, 9));
    assert_int_equal(count_px(7, 8, 9), W * H);
    /* PTRI: ka + kd = 1, ks 0, normal = light: exactly the base colour; facing away: ka only */
    ok(rgb(QS_CMD_COLOR, 200, 100, 50));
    ok(material(13107, 52429, 0, 8));
    const qs_method ms[] = {QS_METHOD_GOURAUD_INCR, QS_METHOD_GOURAUD, QS_METHOD_FLAT, QS_METHOD_PHONG};
    for (size_t m = 0; m < sizeof ms / sizeof ms[0]; m++) {
        ok(method(ms[m]));
        ok(ptri_q4(all, 0, 0, 16384));
        assert_int_equal(count_px(200, 100, 50), W * H);
        ok(ptri_q4(small, 0, 0, -16384)); /* 0.2 * C = (40, 20, 10) after rounding */
        assert_int_equal(count_px(40, 20, 10), 120);
    }
    assert_int_equal(ex.tris_drawn, 2 + 2 * 4);
    /* TRI needs a colour method: refused under phong, pixels unchanged */
    refused(tri_q4(small, 1, 2, 3), QS_EINVAL);
    ok(method(QS_METHOD_PHONG_SEGMENTS));
    refused(tri_q4(small, 1, 2, 3), QS_EINVAL);
    assert_int_equal(ex.tris_drawn, 10);
    assert_int_equal(ex.cmds_failed, 4);
}

/* check is a dry run: state as apply, no pixel, no count */
static void test_check_dry_run(void **state)
{
    (void)state;
    fresh();
    ok(rgb(QS_CMD_CLEAR, 5, 5, 5));
    static uint8_t px[sizeof buf];
    memcpy(px, buf, sizeof buf);
    const int32_t t[6] = {0, 0, 640, 0, 0, 640};
    qs_cmd c[] = {tri_q4(t, 1, 2, 3), rgb(QS_CMD_CLEAR, 9, 9, 9), viewport(32, 16),
                  ptri_q4(t, 0, 0, 1000), method(QS_METHOD_FLAT), format(QS_FMT_GRAY8)};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) assert_int_equal(qs_exec_check(&ex, &c[i]), QS_OK);
    assert_memory_equal(px, buf, sizeof buf);
    assert_int_equal(ex.tris_drawn, 0);
    assert_int_equal(ex.fb.width_px, 32);
    assert_int_equal(ex.fb.height_px, 16);
    assert_int_equal(ex.fb.format, QS_FMT_GRAY8);
    assert_int_equal(ex.method, QS_METHOD_FLAT);
}

static void test_reset(void **state)
{
    (void)state;
    fresh();
    static const qs_shade_opts opts = {0, 0, 0, 0, 512};
    static uint32_t scratch[32];
    ex.opts = &opts;
    assert_int_equal(qs_exec_set_scene_mem(&ex, scratch, sizeof scratch, NULL, 0), QS_OK);
    const int32_t t[6] = {0, 0, 640, 0, 0, 640};
    ok(format(QS_FMT_RGB565_LE));
    ok(method(QS_METHOD_PHONG));
    ok(dir(QS_CMD_LIGHT, 1, 2, 3));
    ok(dir(QS_CMD_VIEW, 3, 2, 1));
    ok(material(1, 2, 3, 4));
    ok(rgb(QS_CMD_COLOR, 9, 8, 7));
    ok(ptri_q4(t, 1, 2, 3));
    refused(tri_q4(t, 1, 2, 3), QS_EINVAL);
    memset(buf, 0xAA, sizeof buf);
    ok(cmd(QS_CMD_RESET));
    assert_defaults();
    assert_int_equal(ex.tris_drawn, 1);
    assert_int_equal(ex.cmds_failed, 1);
    assert_ptr_equal(ex.opts, &opts);
    assert_ptr_equal(ex.scratch, scratch);
}

/* the same commands on a full frame and band by band (7 rows each): bit-identical rows */
static void test_bands_equal_full_frame(void **state)
{
    (void)state;
    enum { ROWS = 7, N = 40 };
    static qs_cmd c[N + 6];
    int n = 0;
    c[n++] = viewport(W, H);
    c[n++] = rgb(QS_CMD_CLEAR, 3, 4, 5);
    c[n++] = dir(QS_CMD_LIGHT, -3, 4, 9);
    c[n++] = material(9000, 40000, 30000, 20);
    for (int i = 0; i < N; i++) {
        int32_t xy[6];
        for (int k = 0; k < 6; k++) xy[k] = rr(-20 * 16, (k & 1 ? H + 20 : W + 20) * 16);
        if (i == N / 2) c[n++] = method(QS_METHOD_PHONG);
        if (i < N / 2) {
            c[n] = tri_q4(xy, 0, 0, 0);
            for (int v = 0; v < 3; v++)
                for (int k = 0; k < 3; k++) c[n].u.tri[v].rgb[k] = (uint8_t)rr(0, 255);
        } else {
            c[n] = ptri_q4(xy, 0, 0, 0);
            for (int v = 0; v < 3; v++)
                for (int k = 0; k < 3; k++) c[n].u.ptri[v].n[k] = (int16_t)rr(k == 2 ? 2000 : -16000, 16000);
        }
        n++;
    }
    fresh();
    for (int i = 0; i < n; i++) ok(c[i]);
    assert_int_equal(ex.tris_drawn, N);
    static uint8_t band[320 * ROWS * 3];
    static qs_exec bx;
    for (uint16_t y0 = 0; y0 < H; y0 += ROWS) {
        assert_int_equal(qs_exec_init(&bx, band, sizeof band, y0, ROWS), QS_OK);
        for (int i = 0; i < n; i++) assert_int_equal(qs_exec_apply(&bx, &c[i]), QS_OK);
        uint16_t rows = (uint16_t)(y0 + ROWS <= H ? ROWS : H - y0);
        assert_int_equal(bx.fb.band_rows, rows);
        assert_memory_equal(band, buf + (size_t)y0 * W * 3, (size_t)rows * W * 3);
    }
    /* the last band holds rows 42..47: a frame of 40 rows ends above it (refused, band kept),
     * one of 45 rows cuts it to 3 rows */
    static qs_exec keep;
    memcpy(&keep, &bx, sizeof keep);
    qs_cmd v = viewport(W, 40);
    assert_int_equal(qs_exec_apply(&bx, &v), QS_ERANGE);
    keep.cmds_failed++;
    assert_memory_equal(&keep, &bx, sizeof keep);
    v = viewport(W, 45);
    assert_int_equal(qs_exec_apply(&bx, &v), QS_OK);
    assert_int_equal(bx.fb.band_y0, 42);
    assert_int_equal(bx.fb.band_rows, 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_errors),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_viewport_format_clear),
        cmocka_unit_test(test_state_commands),
        cmocka_unit_test(test_tri_ptri_pixels),
        cmocka_unit_test(test_check_dry_run),
        cmocka_unit_test(test_reset),
        cmocka_unit_test(test_bands_equal_full_frame),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
