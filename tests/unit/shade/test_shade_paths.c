/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_shade_paths.c - method paths the image tests do not take:
 * phong-bisect with a specular approximation (no culling of the specular pieces; every pixel
 * within 2/255 of phong with the same approximation, the same pixel set), phong-bisect on
 * spans whose end normal is exactly zero (its exact fallback: the same pixels as phong's), and
 * the method dispatch table (an entry for every method compiled in, none for a bad value). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "qshade/shade.h"
#include "qshade/specular.h"
#include "shade/method.h"

#define W 96
#define H 80
static uint8_t a_px[W * H * 3], b_px[W * H * 3], a_wc[W * H], b_wc[W * H];

static void fb_pair(qs_fb *a, qs_fb *b)
{
    memset(a_px, 0, sizeof a_px), memset(b_px, 0, sizeof b_px);
    memset(a_wc, 0, sizeof a_wc), memset(b_wc, 0, sizeof b_wc);
    assert_int_equal(qs_fb_init(a, a_px, sizeof a_px, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
    assert_int_equal(qs_fb_init(b, b_px, sizeof b_px, QS_FMT_RGB888, W, H, 0, H, 0), QS_OK);
    a->write_count = a_wc, b->write_count = b_wc;
}

/* largest channel difference; the written pixel sets must be equal */
static int compare(void)
{
    assert_memory_equal(a_wc, b_wc, sizeof a_wc);
    int worst = 0;
    for (size_t i = 0; i < sizeof a_px; i++) {
        int d = abs((int)a_px[i] - (int)b_px[i]);
        if (d > worst) worst = d;
    }
    return worst;
}

static size_t written(void)
{
    size_t n = 0;
    for (size_t i = 0; i < sizeof a_wc; i++) n += a_wc[i] != 0;
    return n;
}

static void vtx(qs_vtx *v, double x, double y, int32_t nx, int32_t ny, int32_t nz)
{
    v->p.x_q4 = (int32_t)(x * 16), v->p.y_q4 = (int32_t)(y * 16);
    v->depth_q8 = 0;
    v->n_q29[0] = nx, v->n_q29[1] = ny, v->n_q29[2] = nz;
    for (int k = 0; k < 3; k++) v->rgb_q16[k] = (uint32_t)(180 + 30 * k) << 16;
}

static void test_bisect_with_approximation(void **state)
{
    (void)state;
    if (!qs_method_available(QS_METHOD_PHONG_BISECT)) skip();
    const int32_t ld[3] = {-20000, 30000, 65536}, vd[3] = {0, 0, 65536};
    const uint8_t rgb[3] = {255, 255, 255};
    qs_light l;
    assert_int_equal(qs_light_set(&l, ld, vd), QS_OK);
    const int one = 1 << 29;
    qs_vtx v[3];
    vtx(&v[0], 4.3, 3.1, -one / 2, -one / 3, one);
    vtx(&v[1], 90.2, 10.7, one / 2, -one / 4, one);
    vtx(&v[2], 30.6, 76.9, 0, one / 2, one);
    static const qs_spec_method sm[] = {QS_SPEC_SCHLICK, QS_SPEC_COSK2_SQRT, QS_SPEC_POLY3, QS_SPEC_LUT};
    static const uint32_t ns[] = {4, 60, 400};
    int cases = 0;
    for (size_t i = 0; i < sizeof sm / sizeof *sm; i++)
        for (size_t j = 0; j < sizeof ns / sizeof *ns; j++) {
            qs_specular sp;
            static uint16_t lut[1024];
            if (qs_specular_setup(&sp, sm[i], ns[j], lut, 1024) != QS_OK) continue;
            qs_material mat;
            assert_int_equal(qs_material_set(&mat, 9000, 40000, 50000, ns[j], rgb), QS_OK);
            mat.spec = &sp;
            qs_fb fa, fb;
            fb_pair(&fa, &fb);
            qs_target ta = {&fa, NULL, NULL}, tb = {&fb, NULL, NULL};
            assert_int_equal(qs_draw_vtx(&ta, QS_METHOD_PHONG_BISECT, &l, &mat, v), QS_OK);
            assert_int_equal(qs_draw_vtx(&tb, QS_METHOD_PHONG, &l, &mat, v), QS_OK);
            assert_true(written() > 2000);
            assert_true(compare() <= 2);
            cases++;
        }
    assert_true(cases >= 6);
}

/* a left edge on pixel centres whose vertices have zero normals: every span of the triangle
 * starts at a zero normal, which phong-bisect cannot normalize; it draws those spans exactly */
static void test_bisect_zero_normal_span_end(void **state)
{
    (void)state;
    if (!qs_method_available(QS_METHOD_PHONG_BISECT)) skip();
    const int32_t ld[3] = {-20000, 30000, 65536}, vd[3] = {0, 0, 65536};
    const uint8_t rgb[3] = {200, 150, 100};
    qs_light l;
    assert_int_equal(qs_light_set(&l, ld, vd), QS_OK);
    qs_material mat;
    assert_int_equal(qs_material_set(&mat, 13107, 52429, 32768, 20, rgb), QS_OK);
    qs_vtx v[3];
    vtx(&v[0], 4.5, 0.5, 0, 0, 0);
    vtx(&v[1], 4.5, 60.5, 0, 0, 0);
    vtx(&v[2], 70.5, 30.5, 1 << 27, 1 << 26, 1 << 29);
    qs_fb fa, fb;
    fb_pair(&fa, &fb);
    qs_target ta = {&fa, NULL, NULL}, tb = {&fb, NULL, NULL};
    assert_int_equal(qs_draw_vtx(&ta, QS_METHOD_PHONG_BISECT, &l, &mat, v), QS_OK);
    assert_int_equal(qs_draw_vtx(&tb, QS_METHOD_PHONG, &l, &mat, v), QS_OK);
    assert_true(written() > 1000);
    assert_true(compare() <= 2);
    /* the left column (zero normal: ambient only) is phong's exactly */
    for (int y = 1; y < 60; y++) {
        size_t i = ((size_t)y * W + 4) * 3;
        assert_true(a_wc[(size_t)y * W + 4]);
        assert_memory_equal(a_px + i, b_px + i, 3);
    }
}

static void test_method_entries(void **state)
{
    (void)state;
    for (int m = 0; m < QS_METHOD_COUNT; m++)
        assert_int_equal(qs_method_entry((qs_method)m) != NULL, qs_method_available((qs_method)m));
    assert_null(qs_method_entry(QS_METHOD_COUNT));
    assert_null(qs_method_entry((qs_method)255));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bisect_with_approximation),
        cmocka_unit_test(test_bisect_zero_normal_span_end),
        cmocka_unit_test(test_method_entries),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
