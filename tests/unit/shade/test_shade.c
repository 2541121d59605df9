/* SPDX-License-Identifier: MIT */
/* Shading methods against the double reference (sim/ref.c): accuracy bounds, extremes,
 * band equivalence, buffer guards, formats and dithering, executor atomicity. */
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
#include "metrics.h"
#include "qshade/exec.h"
#include "ref.h"
#include "fb/pack.h" /* internal quantizer, tested at its limits */

#define TEST_RNG_SEED 0x243f6a8885a308d3u
#include "test_rng.h"

#define GUARD 64u
#define GUARD_BYTE 0xA5u

/* A command list under construction. */
typedef struct { qs_cmd c[64]; size_t n; } cmds;
static qs_cmd *push(cmds *l, qs_cmd_type t)
{
    assert_true(l->n < 64);
    qs_cmd *c = &l->c[l->n++];
    memset(c, 0, sizeof *c);
    c->type = t;
    return c;
}
static void push_viewport(cmds *l, int w, int h, qs_format f, qs_method m)
{
    qs_cmd *c = push(l, QS_CMD_VIEWPORT);
    c->u.viewport.w = (uint16_t)w, c->u.viewport.h = (uint16_t)h;
    push(l, QS_CMD_FORMAT)->u.format = f;
    push(l, QS_CMD_METHOD)->u.method = m;
}
static void unit_q14(double x, double y, double z, q1_14_t n[3])
{
    double len = sqrt(x * x + y * y + z * z);
    n[0] = (q1_14_t)lround(x / len * 16384), n[1] = (q1_14_t)lround(y / len * 16384), n[2] = (q1_14_t)lround(z / len * 16384);
}

/* Firmware render of l into a guarded buffer (band of the frame, or whole), returns buffer. */
static uint8_t *render_fw(const cmds *l, uint16_t band_y0, uint16_t band_rows, qs_exec *ex, size_t *bytes)
{
    size_t n = (size_t)2048 * 64 * 3 + 2 * GUARD;
    uint8_t *mem = malloc(n);
    memset(mem, GUARD_BYTE, n);
    *bytes = n - 2 * GUARD;
    assert_int_equal(qs_exec_init(ex, mem + GUARD, *bytes, band_y0, band_rows), QS_OK);
    /* lists start with viewport, format, method: after them the band's size is final, and
     * everything outside it is re-armed to catch stray writes by the drawing commands */
    size_t k = 0;
    for (; k < 3 && k < l->n; k++) assert_int_equal(qs_exec_apply(ex, &l->c[k]), QS_OK);
    size_t used = (size_t)ex->fb.pitch_bytes * ex->fb.band_rows;
    memset(mem + GUARD + used, GUARD_BYTE, n - GUARD - used);
    for (; k < l->n; k++) assert_int_equal(qs_exec_apply(ex, &l->c[k]), QS_OK);
    for (size_t i = 0; i < GUARD; i++) assert_int_equal(mem[i], GUARD_BYTE);
    for (size_t i = GUARD + used; i < n; i++)
        if (mem[i] != GUARD_BYTE) fail_msg("write outside the band at byte %zu", i - GUARD);
    return mem;
}

/* Max abs difference (8-bit units) between the firmware and the reference of model. */
static int max_err(const cmds *l, qsim_ref_model model, qsim_metrics *mout)
{
    qs_exec ex;
    size_t bytes;
    uint8_t *mem = render_fw(l, 0, 0, &ex, &bytes);
    qsim_ref_image ref = {0};
    char err[200];
    assert_int_equal(qsim_ref_render(l->c, l->n, model, &ref, err, sizeof err), 0);
    size_t px = (size_t)ref.w * ref.h;
    uint8_t *rb = malloc(px * 3), *a = malloc(px * 3), *b = malloc(px * 3);
    qs_fb rfb;
    assert_int_equal(qs_fb_init(&rfb, rb, px * 3, ref.fmt, (uint16_t)ref.w, (uint16_t)ref.h, 0, (uint16_t)ref.h, 0), QS_OK);
    assert_int_equal(qsim_ref_to_fb(&ref, false, &rfb), 0);
    assert_int_equal(qsim_fb_to_rgb8(&ex.fb, a), 0);
    assert_int_equal(qsim_fb_to_rgb8(&rfb, b), 0);
    qsim_metrics m;
    assert_int_equal(qsim_metrics_rgb8(a, b, ref.w, ref.h, ref.cover, &m), 0);
    if (mout) *mout = m;
    free(rb), free(a), free(b), free(mem);
    qsim_ref_free(&ref);
    return m.all.max_abs;
}

static void random_tri(qs_cmd *c, int w, int h, int kind)
{
    for (int k = 0; k < 3; k++) {
        qs_cvtx *v = &c->u.tri[k];
        if (kind == 0) v->p.x_q4 = rr(-200, w * 16 + 200), v->p.y_q4 = rr(-200, h * 16 + 200);
        else v->p.x_q4 = rr(0, w * 16), v->p.y_q4 = rr(0, h * 16);
        for (int ch = 0; ch < 3; ch++) v->rgb[ch] = (uint8_t)(rnd() & 1 ? rr(0, 255) : (int32_t)(rnd() & 1) * 255);
    }
    if (kind == 2) { /* sliver: third vertex near the midpoint of the first two */
        c->u.tri[2].p.x_q4 = (c->u.tri[0].p.x_q4 + c->u.tri[1].p.x_q4) / 2 + rr(-3, 3);
        c->u.tri[2].p.y_q4 = (c->u.tri[0].p.y_q4 + c->u.tri[1].p.y_q4) / 2 + rr(-3, 3);
    }
}

/* Gouraud-family and flat `tri`: within 1/255 of exact interpolation on every pixel,
 * including 2000 px triangles and slivers. */
static void test_gouraud_tri_accuracy(void **state)
{
    (void)state;
    const qs_method ms[] = {QS_METHOD_GOURAUD_INCR, QS_METHOD_GOURAUD, QS_METHOD_FLAT};
    int worst[3] = {0, 0, 0};
    for (int mi = 0; mi < 3; mi++)
        for (int rep = 0; rep < 60; rep++) {
            cmds l = {.n = 0};
            int w = rep % 3 == 0 ? 2048 : 200, h = rep % 3 == 0 ? 48 : 150;
            push_viewport(&l, w, h, QS_FMT_RGB888, ms[mi]);
            for (int t = 0; t < 12; t++) random_tri(push(&l, QS_CMD_TRI), w, h, (rep + t) % 3);
            if (rep % 3 == 0) { /* one triangle 2000 px long */
                qs_cmd *c = push(&l, QS_CMD_TRI);
                random_tri(c, w, h, 1);
                c->u.tri[0].p.x_q4 = rr(0, 40 * 16), c->u.tri[1].p.x_q4 = rr(2020 * 16, 2040 * 16);
            }
            int e = max_err(&l, QSIM_REF_METHOD, NULL);
            if (e > worst[mi]) worst[mi] = e;
        }
    printf("tri max error vs exact interpolation: gouraud-incr %d, gouraud %d, flat %d (1/255)\n",
           worst[0], worst[1], worst[2]);
    for (int mi = 0; mi < 3; mi++) assert_true(worst[mi] <= 1);
}

static void random_ptri(qs_cmd *c, int w, int h, bool opposite)
{
    double bx = rd(-1, 1), by = rd(-1, 1), bz = rd(0.2, 1);
    for (int k = 0; k < 3; k++) {
        qs_nvtx *v = &c->u.ptri[k];
        v->p.x_q4 = rr(0, w * 16), v->p.y_q4 = rr(0, h * 16);
        double s = opposite ? (k == 0 ? 1 : -1) : 1;
        unit_q14(s * bx + rd(-0.6, 0.6), s * by + rd(-0.6, 0.6), s * bz + rd(-0.3, 0.6), v->n);
    }
}

/* Phong: within 2/255 of per-pixel Blinn-Phong for n = 1..1000; Gouraud ptri within 1/255 of
 * exact vertex lighting interpolated. */
static void test_ptri_accuracy(void **state)
{
    (void)state;
    const uint32_t ns[] = {1, 2, 3, 5, 10, 32, 64, 100, 200, 333, 500, 777, 1000};
    int worst_phong = 0, worst_g = 0;
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++)
        for (int rep = 0; rep < 6; rep++) {
            for (int family = 0; family < 2; family++) {
                cmds l = {.n = 0};
                int w = 160, h = 120;
                push_viewport(&l, w, h, QS_FMT_RGB888, family ? QS_METHOD_PHONG : QS_METHOD_GOURAUD_INCR);
                qs_cmd *c = push(&l, QS_CMD_LIGHT);
                c->u.dir[0] = rr(-65536, 65536), c->u.dir[1] = rr(-65536, 65536), c->u.dir[2] = rr(20000, 65536);
                c = push(&l, QS_CMD_MATERIAL);
                c->u.material.ka = rr(0, 20000), c->u.material.kd = rr(20000, 65536);
                c->u.material.ks = rr(20000, 65536), c->u.material.n = ns[ni];
                c = push(&l, QS_CMD_COLOR);
                c->u.rgb[0] = (uint8_t)rr(0, 255), c->u.rgb[1] = (uint8_t)rr(0, 255), c->u.rgb[2] = 255;
                for (int t = 0; t < 6; t++) random_ptri(push(&l, QS_CMD_PTRI), w, h, t == 5);
                int e = max_err(&l, family ? QSIM_REF_TRUTH : QSIM_REF_METHOD, NULL);
                if (family) worst_phong = e > worst_phong ? e : worst_phong;
                else worst_g = e > worst_g ? e : worst_g;
            }
        }
    printf("ptri max error: phong vs per-pixel truth %d, gouraud-incr vs exact vertex lighting %d (1/255)\n",
           worst_phong, worst_g);
    assert_true(worst_phong <= 2);
    assert_true(worst_g <= 1);
}

/* Extremes: huge triangles, identical and opposite normals, n = 1 and 1000, saturation. */
static void test_extremes(void **state)
{
    (void)state;
    const int32_t M = QS_COORD_MAX_Q4;
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
        for (int rep = 0; rep < 10; rep++) {
            cmds l = {.n = 0};
            push_viewport(&l, 300, 64, rep & 1 ? QS_FMT_RGB565_BE : QS_FMT_RGB888, (qs_method)mi);
            qs_cmd *c = push(&l, QS_CMD_MATERIAL);
            c->u.material.ka = rep & 2 ? 65536 : 0, c->u.material.kd = 65536, c->u.material.ks = 65536;
            c->u.material.n = rep & 4 ? 1000 : 1;
            c = push(&l, QS_CMD_PTRI);
            for (int k = 0; k < 3; k++) {
                c->u.ptri[k].p.x_q4 = rr(-M, M), c->u.ptri[k].p.y_q4 = rr(-M, M);
                if (rep < 5) unit_q14(0.1, 0.2, 1, c->u.ptri[k].n); /* identical normals */
                else unit_q14(k ? -1 : 1, 1e-3 * k, k ? -1e-3 : 1e-3, c->u.ptri[k].n); /* opposite */
            }
            qsim_metrics m;
            int e = max_err(&l, QSIM_REF_METHOD, &m);
            if (rep < 5 || mi == QS_METHOD_FLAT) assert_true(e <= (rep & 1 ? 9 : 2));
            /* opposite normals: Phong's interpolated normal passes through zero length (the
             * direction is ill-conditioned there): only the pixels right at it may differ */
            else assert_true(m.all.n_over4 <= m.all.n_px / 200 + 8);
        }
    }
}

/* The same frame rendered in bands of any height equals the full-frame render bit for bit. */
static void test_bands_equal_full_frame(void **state)
{
    (void)state;
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++)
        for (int f = 0; f < QS_FMT_COUNT; f++) {
            cmds l = {.n = 0};
            push_viewport(&l, 120, 64, (qs_format)f, (qs_method)mi);
            for (int t = 0; t < 8; t++) random_ptri(push(&l, QS_CMD_PTRI), 120, 64, t == 7);
            qs_exec full, band;
            size_t bytes;
            uint8_t *a = render_fw(&l, 0, 0, &full, &bytes);
            const int heights[] = {1, 7, 16, 64};
            for (int hi = 0; hi < 4; hi++)
                for (int y0 = 0; y0 < 64; y0 += heights[hi]) {
                    uint16_t rows = (uint16_t)(y0 + heights[hi] > 64 ? 64 - y0 : heights[hi]);
                    uint8_t *b = render_fw(&l, (uint16_t)y0, rows, &band, &bytes);
                    assert_memory_equal(a + GUARD + (size_t)y0 * full.fb.pitch_bytes, b + GUARD,
                                        (size_t)rows * full.fb.pitch_bytes);
                    free(b);
                }
            free(a);
        }
}

/* Each format holds the quantization of the same RGB888 render; dithering reduces banding. */
static void test_formats_and_dither(void **state)
{
    (void)state;
    /* a slow horizontal ramp: 0..40 over 256 px, quantized to 5 bits -> wide bands */
    uint8_t buf[256 * 2], rgb[3];
    qs_fb fb;
    double err_plain = 0, err_dith = 0;
    for (int d = 0; d < 2; d++) {
        for (int y = 0; y < 4; y++) {
            assert_int_equal(qs_fb_init(&fb, buf, sizeof buf, QS_FMT_RGB565_LE, 256, 4, (uint16_t)y, 1, 0), QS_OK);
            fb.dither = d;
            qs_cvtx v[3] = {{{0, y * 16}, {0, 0, 0}}, {{256 * 16, y * 16}, {40, 40, 40}}, {{0, (y + 1) * 16}, {0, 0, 0}}};
            qs_cvtx w[3] = {{{256 * 16, y * 16}, {40, 40, 40}}, {{256 * 16, (y + 1) * 16}, {40, 40, 40}}, {{0, (y + 1) * 16}, {0, 0, 0}}};
            assert_int_equal(qs_draw_tri(&fb, QS_METHOD_GOURAUD_INCR, v), QS_OK);
            assert_int_equal(qs_draw_tri(&fb, QS_METHOD_GOURAUD_INCR, w), QS_OK);
            /* error of the 4-pixel box average against the true ramp: what the eye integrates */
            for (int x = 0; x < 256; x += 4) {
                double s = 0, truth = 0;
                for (int k = 0; k < 4; k++) {
                    assert_int_equal(qs_fb_get_rgb888(&fb, (uint16_t)(x + k), (uint16_t)y, rgb), QS_OK);
                    s += rgb[0];
                    truth += 40.0 * (x + k + 0.5) / 256.0;
                }
                *(d ? &err_dith : &err_plain) += fabs(s - truth) / 4;
            }
        }
    }
    printf("rgb565 ramp 0..40: mean 4x4-box error %.3f plain, %.3f dithered (1/255)\n",
           err_plain / 256, err_dith / 256);
    assert_true(err_dith < err_plain);
    /* byte orders */
    uint8_t le[2], be[2];
    qs_px_pack_q8(QS_FMT_RGB565_LE, false, 0, 0, 255 << 8, 0, 10 << 8, le);
    qs_px_pack_q8(QS_FMT_RGB565_BE, false, 0, 0, 255 << 8, 0, 10 << 8, be);
    assert_int_equal(le[0], be[1]);
    assert_int_equal(le[1], be[0]);
    assert_int_equal(le[1] >> 3, 31);
    /* full-scale and zero survive every format */
    for (int f = 0; f < QS_FMT_COUNT; f++) {
        assert_int_equal(qs_fb_init(&fb, buf, sizeof buf, (qs_format)f, 16, 1, 0, 1, 0), QS_OK);
        assert_int_equal(qs_fb_clear(&fb, 255, 255, 255), QS_OK);
        assert_int_equal(qs_fb_get_rgb888(&fb, 3, 0, rgb), QS_OK);
        assert_int_equal(rgb[0], 255);
        assert_int_equal(qs_fb_clear(&fb, 0, 0, 0), QS_OK);
        assert_int_equal(qs_fb_get_rgb888(&fb, 3, 0, rgb), QS_OK);
        assert_int_equal(rgb[2], 0);
    }
    assert_int_equal(qs_fb_init(&fb, buf, sizeof buf, QS_FMT_RGB888, 256, 1, 0, 1, 0), QS_ENOSPC);
    assert_int_equal(qs_fb_init(&fb, buf, sizeof buf, QS_FMT_COUNT, 16, 1, 0, 1, 0), QS_EINVAL);
    assert_int_equal(qs_fb_init(&fb, buf, sizeof buf, QS_FMT_RGB888, 16, 4, 3, 2, 0), QS_ERANGE);
}

/* The unclamped RGB565 rounding equals the clamped one over the packer's whole input range
 * (biased Q8.8 up to 255.4 * 256 + bias), and 8-bit rounding never exceeds 255 there. */
static void test_pack_limits_exhaustive(void **state)
{
    (void)state;
    const uint32_t cmax = (uint32_t)(255.4 * 256) + QS_PACK_BIAS_Q8;
    for (uint32_t c = 0; c <= cmax; c++) {
        uint32_t a = qs_pack_565_round(c, c, c), b = qs_pack_565(c, c, c, 1u << 24);
        if (a != b) fail_msg("c = %u: %04x != %04x", c, a, b);
        assert_true(qs_pack_c8(c) <= 255);
        for (uint32_t k = 0; k < 16; k++) /* dithered values stay in their fields too */
            assert_true(qs_pack_565(c, c, c, ((2 * k + 1) << 20)) <= 0xffffu);
    }
    /* rounding is to nearest: v = 4.5 steps of 31/255 lands on 5 */
    uint32_t c45 = (uint32_t)(4.5 * 255.0 / 31.0 * 256.0 + 0.5) + QS_PACK_BIAS_Q8 + 1;
    assert_int_equal(qs_pack_565_round(c45, 0, 0) >> 11, 5);
}

/* qs_fb_clear: every pixel of every format, any width, padded pitch, unaligned buffers; the
 * padding between rows and the bytes around the band stay untouched. */
static void test_clear_patterns(void **state)
{
    (void)state;
    static uint8_t mem[64 * 7 * 3 + 64];
    for (int f = 0; f < QS_FMT_COUNT; f++)
        for (int w = 1; w <= 40; w++)
            for (int off = 0; off < 4; off++) {
                uint32_t bpp = qs_fb_bytes_per_px((qs_format)f), pitch = (uint32_t)w * bpp + (uint32_t)(w % 3);
                memset(mem, 0xEE, sizeof mem);
                qs_fb fb;
                assert_int_equal(qs_fb_init(&fb, mem + 8 + off, pitch * 7, (qs_format)f, (uint16_t)w, 9, 2, 7, pitch), QS_OK);
                assert_int_equal(qs_fb_clear(&fb, 200, 100, 50), QS_OK);
                uint8_t want[3], got[3];
                qs_fb_pack_rgb888((qs_format)f, 200, 100, 50, want);
                for (uint32_t y = 0; y < 7; y++) {
                    const uint8_t *row = mem + 8 + off + y * pitch;
                    for (uint32_t i = 0; i < (uint32_t)w * bpp; i++) assert_int_equal(row[i], want[i % bpp]);
                    for (uint32_t i = (uint32_t)w * bpp; i < pitch; i++) assert_int_equal(row[i], 0xEE);
                    assert_int_equal(qs_fb_get_rgb888(&fb, (uint16_t)(w - 1), (uint16_t)(y + 2), got), QS_OK);
                }
                for (int i = 0; i < 8 + off; i++) assert_int_equal(mem[i], 0xEE);
                for (size_t i = 8 + (size_t)off + pitch * 7; i < sizeof mem; i++) assert_int_equal(mem[i], 0xEE);
            }
}

/* A command that fails changes nothing: state and pixels are byte-identical afterwards. */
static void test_exec_atomic(void **state)
{
    (void)state;
    static uint8_t buf[64 * 48 * 3];
    qs_exec ex;
    assert_int_equal(qs_exec_init(&ex, buf, sizeof buf, 0, 0), QS_ENOSPC); /* 320x240 won't fit */
    static uint8_t big[320 * 240 * 3];
    assert_int_equal(qs_exec_init(&ex, big, sizeof big, 0, 0), QS_OK);
    qs_cmd bad[12];
    memset(bad, 0, sizeof bad);
    bad[0].type = QS_CMD_VIEWPORT, bad[0].u.viewport.w = 4000, bad[0].u.viewport.h = 10;
    bad[1].type = QS_CMD_VIEWPORT, bad[1].u.viewport.w = 400, bad[1].u.viewport.h = 400; /* ENOSPC */
    bad[2].type = QS_CMD_FORMAT, bad[2].u.format = QS_FMT_COUNT;
    bad[3].type = QS_CMD_METHOD, bad[3].u.method = QS_METHOD_COUNT;
    bad[4].type = QS_CMD_LIGHT; /* zero vector */
    bad[5].type = QS_CMD_MATERIAL, bad[5].u.material.n = 0;
    bad[6].type = QS_CMD_MATERIAL, bad[6].u.material.n = 5000;
    bad[7].type = QS_CMD_MATERIAL, bad[7].u.material.ka = -1, bad[7].u.material.n = 3;
    bad[8].type = QS_CMD_TRI, bad[8].u.tri[0].p.x_q4 = QS_COORD_MAX_Q4 + 1;
    bad[9].type = QS_CMD_PTRI, bad[9].u.ptri[1].p.y_q4 = -QS_COORD_MAX_Q4 - 16;
    bad[10].type = QS_CMD_COUNT;
    bad[11].type = QS_CMD_VIEW, bad[11].u.dir[2] = -65536; /* view opposite to light: H undefined */
    qs_cmd ph = {.type = QS_CMD_METHOD, .u.method = QS_METHOD_PHONG};
    qs_cmd tri = {.type = QS_CMD_TRI};
    tri.u.tri[1].p.x_q4 = 1600, tri.u.tri[2].p.y_q4 = 1600;
    for (size_t i = 0; i < 12; i++) {
        qs_exec before = ex;
        static uint8_t snap[sizeof big];
        memcpy(snap, big, sizeof big);
        qs_err e = qs_exec_apply(&ex, &bad[i]);
        assert_int_not_equal(e, QS_OK);
        before.cmds_failed++;
        assert_memory_equal(&before, &ex, sizeof ex);
        assert_memory_equal(snap, big, sizeof big);
    }
    assert_int_equal(qs_exec_apply(&ex, &ph), QS_OK);
    assert_int_equal(qs_exec_apply(&ex, &tri), QS_EINVAL); /* tri with a Phong method */
    assert_int_equal(qs_exec_apply(NULL, &tri), QS_EINVAL);
}

/* ---- batch draws, the registry's flags and the per-triangle colour step -------------------- */

/* The README's light and a material of colour rgb (ka .2 kd .8 ks .5 n 32). */
static void readme_light(qs_light *light, qs_material *mat, const uint8_t rgb[3])
{
    const int32_t l[3] = {-26214, 32768, 65536}, vw[3] = {0, 0, 65536};
    assert_int_equal(qs_light_set(light, l, vw), QS_OK);
    assert_int_equal(qs_material_set(mat, 13107, 52429, 32768, 32, rgb), QS_OK);
}

/* A random prepared triangle: positions in and around a 96x64 frame, depths, base or lit
 * colours, normals. */
static void random_vtx(qs_vtx v[3])
{
    for (int i = 0; i < 3; i++) {
        v[i].p.x_q4 = rr(-40 * 16, 136 * 16), v[i].p.y_q4 = rr(-30 * 16, 94 * 16);
        v[i].depth_q8 = (uint32_t)rr(0, (1 << 24) - 1);
        for (int k = 0; k < 3; k++) {
            v[i].rgb_q16[k] = (uint32_t)rr(0, 255 << 16);
            v[i].n_q29[k] = rr(-(1 << 29), 1 << 29);
        }
    }
}

/* Triangles whose normals lie near each other around +z (the Phong-family fast paths), with
 * the wide random ones of random_vtx one time in four. */
static void smooth_vtx(qs_vtx v[3])
{
    random_vtx(v);
    if (rr(0, 3) == 0) return;
    const int32_t cx = rr(-(1 << 27), 1 << 27), cy = rr(-(1 << 27), 1 << 27), sp = 1 << rr(18, 27);
    for (int i = 0; i < 3; i++) {
        v[i].n_q29[0] = cx + rr(-sp, sp), v[i].n_q29[1] = cy + rr(-sp, sp), v[i].n_q29[2] = 1 << 29;
    }
}

/* Every method in every format, dithered or not, with and without a z-buffer, in bands: the
 * test build's write counter (its own kernel, not a branch of the release loop) draws the same
 * pixels and depths as the release loop, counts every pixel it changed, and nothing outside
 * the band is written. */
static void test_write_count_matrix(void **state)
{
    (void)state;
    enum { W = 80, H = 56 };
    static uint8_t pa[W * H * 3 + 64], pb[W * H * 3 + 64], bg[W * H * 3 + 64], wc[W * H];
    static uint16_t za[W * H], zb[W * H];
    qs_light light;
    qs_material mat;
    const uint8_t rgb[3] = {230, 190, 140};
    readme_light(&light, &mat, rgb);
    static const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    long cases = 0, counted = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m)) continue;
        for (int f = 0; f < 4; f++)
            for (int variant = 0; variant < 8; variant++) {
                const bool dither = variant & 1, z = variant & 2, band = variant & 4;
                const uint16_t y0 = (uint16_t)(band ? rr(1, H / 2) : 0), rows = (uint16_t)(band ? rr(1, H - y0) : H);
                qs_fb fa, fbb;
                const size_t need = (size_t)W * qs_fb_bytes_per_px(fmts[f]) * rows;
                if (qs_fb_init(&fa, pa, need, fmts[f], W, H, y0, rows, 0) != QS_OK) continue; /* compiled out */
                assert_int_equal(qs_fb_init(&fbb, pb, need, fmts[f], W, H, y0, rows, 0), QS_OK);
                fa.dither = fbb.dither = dither;
                for (size_t i = 0; i < sizeof bg; i++) bg[i] = (uint8_t)(i * 37u + 11u);
                memcpy(pa, bg, sizeof pa), memcpy(pb, bg, sizeof pb);
                memset(za, 0, sizeof za), memset(zb, 0, sizeof zb), memset(wc, 0, sizeof wc);
                fbb.write_count = wc;
                qs_target ta = {&fa, z ? za : 0, 0}, tb = {&fbb, z ? zb : 0, 0};
                qs_draw_batch ba, bb;
                assert_int_equal(qs_draw_batch_begin(&ba, &ta, (qs_method)m, &light, &mat), QS_OK);
                assert_int_equal(qs_draw_batch_begin(&bb, &tb, (qs_method)m, &light, &mat), QS_OK);
                for (int k = 0; k < 5; k++) {
                    qs_vtx v[3];
                    smooth_vtx(v);
                    for (int i = 0; i < 3; i++)
                        for (int c = 0; c < 3; c++) v[i].rgb_q16[c] = (uint32_t)mat.rgb[c] << 16; /* base colours */
                    assert_int_equal(qs_draw_batch_vtx(&ba, v), qs_draw_batch_vtx(&bb, v));
                }
                if (memcmp(pa, pb, sizeof pa) != 0)
                    fail_msg("%s %d variant %d: the write-count build drew other pixels", qs_method_name((qs_method)m), f, variant);
                assert_memory_equal(za, zb, sizeof za);
                assert_memory_equal(pa + need, bg + need, sizeof pa - need); /* nothing past the band */
                const uint32_t bpp = qs_fb_bytes_per_px(fmts[f]);
                for (uint32_t i = 0; i < (uint32_t)W * rows; i++)
                    if (memcmp(pa + i * bpp, bg + i * bpp, bpp) != 0) {
                        assert_true(wc[i] > 0); /* changed: counted */
                        counted++;
                    }
                cases++;
            }
    }
    printf("write count: %ld cases (method x format x dither x depth x band), %ld changed pixels all counted\n", cases, counted);
    assert_true(counted > 10000);
}

/* qs_draw_batch_vtx draws exactly what qs_draw_vtx draws (every method, format, with and
 * without a z-buffer, in bands; phong-fd's batch takes the specular term from its table: the
 * same pixels and depths, values within one level), and qs_draw_batch_begin refuses what
 * qs_draw_vtx refuses. */
static void test_batch_equals_draw(void **state)
{
    (void)state;
    enum { W = 96, H = 64 };
    static uint8_t pa[W * H * 3], pb[W * H * 3];
    static uint16_t za[W * H], zb[W * H];
    qs_light light;
    qs_material mat;
    const uint8_t white[3] = {255, 255, 255};
    readme_light(&light, &mat, white);
    static const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    long drawn = 0;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (!qs_method_available((qs_method)m)) continue;
        for (int it = 0; it < 120; it++) {
            qs_format f = fmts[it % 4];
            uint16_t y0 = (uint16_t)(it % 3 == 0 ? 0 : rr(0, 40)), rows = (uint16_t)(it % 3 == 0 ? H : rr(1, H - y0));
            qs_fb fa, fbb;
            assert_int_equal(qs_fb_init(&fa, pa, sizeof pa, f, W, H, y0, rows, 0), QS_OK);
            assert_int_equal(qs_fb_init(&fbb, pb, sizeof pb, f, W, H, y0, rows, 0), QS_OK);
            fa.dither = fbb.dither = (it % 5 == 0);
            memset(pa, 0x5a, sizeof pa), memset(pb, 0x5a, sizeof pb);
            memset(za, 0, sizeof za), memset(zb, 0, sizeof zb);
            const bool z = it % 2;
            qs_target ta = {&fa, z ? za : 0, 0}, tb = {&fbb, z ? zb : 0, 0};
            qs_draw_batch bt;
            assert_int_equal(qs_draw_batch_begin(&bt, &tb, (qs_method)m, &light, &mat), QS_OK);
            for (int k = 0; k < 6; k++) {
                qs_vtx v[3];
                random_vtx(v);
                qs_err e = qs_draw_vtx(&ta, (qs_method)m, &light, &mat, v);
                assert_int_equal(e, QS_OK);
                assert_true(qs_draw_batch_vtx(&bt, v));
                drawn++;
            }
            assert_memory_equal(za, zb, sizeof za);
#if QS_CFG_METHOD_PHONG_FD && QS_CFG_SHADE_FD_LUT_ENTRIES
            if ((m == QS_METHOD_PHONG_FD || m == QS_METHOD_AUTO) && bt.fd_spec_on) {
                /* phong-fd: the batch's specular table (<= 0.015 ks + 0.002 step from the exact
                 * power): the same pixels, each within one level of the format. auto: in a
                 * batch small triangles skip the decision (drawn by phong-fd): both within
                 * auto's default budget 2/255 of the exact value, so within 4 of each other */
                const int slack = m == QS_METHOD_AUTO ? 4 : 0;
                for (uint16_t y = y0; y < y0 + rows; y++)
                    for (uint16_t x = 0; x < W; x++) {
                        uint8_t a[3], b[3];
                        assert_int_equal(qs_fb_get_rgb888(&fa, x, y, a), QS_OK);
                        assert_int_equal(qs_fb_get_rgb888(&fbb, x, y, b), QS_OK);
                        for (int c = 0; c < 3; c++) {
                            int lv = f == QS_FMT_RGB888 || f == QS_FMT_GRAY8 ? 1 : c == 1 ? 4 : 8;
                            if (abs(a[c] - b[c]) > lv + slack + (f == QS_FMT_GRAY8))
                                fail_msg("%s batch: %d,%d channel %d: %d vs %d", qs_method_name((qs_method)m), x, y, c, a[c], b[c]);
                        }
                    }
                continue;
            }
#endif
            assert_memory_equal(pa, pb, sizeof pa);
        }
    }
    /* the checks it makes once are qs_draw_vtx's */
    qs_draw_batch bt;
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, pa, sizeof pa, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
    qs_target tg = {&fb, 0, 0};
    assert_int_equal(qs_draw_batch_begin(0, &tg, QS_METHOD_GOURAUD_INCR, 0, 0), QS_EINVAL);
    assert_int_equal(qs_draw_batch_begin(&bt, 0, QS_METHOD_GOURAUD_INCR, 0, 0), QS_EINVAL);
    assert_int_equal(qs_draw_batch_begin(&bt, &tg, QS_METHOD_COUNT, 0, 0), QS_EINVAL);
    assert_int_equal(qs_draw_batch_begin(&bt, &tg, QS_METHOD_GOURAUD_INCR, 0, 0), QS_OK);
    if (qs_method_available(QS_METHOD_PHONG))
        assert_int_equal(qs_draw_batch_begin(&bt, &tg, QS_METHOD_PHONG, 0, &mat), QS_EINVAL);
    qs_vtx out[3];
    random_vtx(out);
    out[0].p.x_q4 = QS_COORD_MAX_Q4 + 1; /* beyond the raster's range: refused, nothing drawn */
    assert_int_equal(qs_draw_batch_begin(&bt, &tg, QS_METHOD_GOURAUD_INCR, 0, 0), QS_OK);
    memset(pa, 0x33, sizeof pa);
    assert_false(qs_draw_batch_vtx(&bt, out));
    for (size_t i = 0; i < sizeof pa; i++) assert_int_equal(pa[i], 0x33);
    printf("batch: %ld triangles equal to qs_draw_vtx, every method and format (phong-fd and auto: within their stated slack)\n", drawn);
}

/* The registry's flags against its named checks; flat's triangle colour step against
 * qs_draw_ptri's flat (which lights the mean normal with the material colour). */
static void test_registry_flags(void **state)
{
    (void)state;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        uint32_t f = qs_method_flags((qs_method)m);
        int fam = !!(f & QS_MF_FAMILY_FLAT) + !!(f & QS_MF_FAMILY_GOURAUD) + !!(f & QS_MF_FAMILY_PHONG) +
                  !!(f & QS_MF_FAMILY_QUADRATIC) + !!(f & QS_MF_FAMILY_AUTO);
        assert_int_equal(fam, 1); /* one family each */
        assert_int_equal(qs_method_is_phong_family((qs_method)m), !!(f & QS_MF_FAMILY_PHONG));
        assert_int_equal(qs_method_needs_normals((qs_method)m), !!(f & QS_MF_NORMALS));
        assert_int_equal(qs_method_takes_base((qs_method)m), !!(f & (QS_MF_NORMALS | QS_MF_TRI_COLOUR)));
        assert_true(!(f & QS_MF_FAMILY_PHONG) || (f & QS_MF_NORMALS)); /* per-pixel needs normals */
        assert_string_not_equal(qs_method_name((qs_method)m), "?");
    }
    assert_int_equal(qs_method_flags(QS_METHOD_COUNT), 0);
    assert_int_equal(qs_method_flags((qs_method)-1), 0);
    assert_false(qs_method_takes_base(QS_METHOD_COUNT));
    assert_true(qs_method_takes_base(QS_METHOD_FLAT));
    assert_false(qs_method_takes_base(QS_METHOD_GOURAUD_INCR));
    if (!qs_method_available(QS_METHOD_FLAT)) return;
    enum { W = 64, H = 48 };
    static uint8_t pa[W * H * 3], pb[W * H * 3];
    qs_light light;
    qs_material mat;
    const uint8_t col[3] = {230, 190, 140};
    readme_light(&light, &mat, col);
    for (int it = 0; it < 500; it++) {
        qs_nvtx nv[3];
        qs_vtx v[3];
        for (int i = 0; i < 3; i++) {
            nv[i].p.x_q4 = rr(-8 * 16, 72 * 16), nv[i].p.y_q4 = rr(-8 * 16, 56 * 16);
            for (int k = 0; k < 3; k++) nv[i].n[k] = (q1_14_t)rr(-16384, 16384);
            if (it % 9 == 0 && i == 1) nv[i].n[0] = nv[i].n[1] = nv[i].n[2] = 0; /* left out */
            v[i].p = nv[i].p, v[i].depth_q8 = 0;
            for (int k = 0; k < 3; k++) v[i].n_q29[k] = nv[i].n[k] * (1 << 15), v[i].rgb_q16[k] = (uint32_t)col[k] << 16;
        }
        qs_fb fa, fbb;
        assert_int_equal(qs_fb_init(&fa, pa, sizeof pa, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
        assert_int_equal(qs_fb_init(&fbb, pb, sizeof pb, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
        memset(pa, 0, sizeof pa), memset(pb, 0, sizeof pb);
        assert_int_equal(qs_draw_ptri(&fa, QS_METHOD_FLAT, &light, &mat, nv), QS_OK);
        qs_method_tri_colour(QS_METHOD_FLAT, &light, &mat, v);
        for (int i = 1; i < 3; i++)
            for (int k = 0; k < 3; k++) assert_int_equal(v[i].rgb_q16[k], v[0].rgb_q16[k]);
        qs_target tg = {&fbb, 0, 0};
        assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_FLAT, &light, &mat, v), QS_OK);
        assert_memory_equal(pa, pb, sizeof pa);
        /* a method without the step leaves v alone */
        qs_vtx w[3];
        memcpy(w, v, sizeof w);
        qs_method_tri_colour(QS_METHOD_GOURAUD_INCR, &light, &mat, w);
        qs_method_tri_colour(QS_METHOD_FLAT, 0, &mat, w);
        assert_memory_equal(w, v, sizeof w);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gouraud_tri_accuracy), cmocka_unit_test(test_ptri_accuracy),
        cmocka_unit_test(test_extremes),             cmocka_unit_test(test_bands_equal_full_frame),
        cmocka_unit_test(test_formats_and_dither),   cmocka_unit_test(test_exec_atomic),
        cmocka_unit_test(test_pack_limits_exhaustive), cmocka_unit_test(test_clear_patterns),
        cmocka_unit_test(test_batch_equals_draw),    cmocka_unit_test(test_write_count_matrix),
        cmocka_unit_test(test_registry_flags),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
