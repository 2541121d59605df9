/* SPDX-License-Identifier: MIT */
/* tests/unit/fb/test_fb_args.c - qs_fb_init / qs_fb_check / qs_fb_get_rgb888 / the packers at
 * the edges of their documented ranges: each argument refused with its own error, the limits
 * themselves accepted, a refused init leaving the descriptor as it was, a bad format packing
 * nothing. The pixel formats themselves are in test_fb.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "qshade/fb.h"

static uint8_t buf[2048 * 3 * 2];

static void test_init_ranges(void **state)
{
    (void)state;
    qs_fb fb, before;
    memset(&fb, 0x5A, sizeof fb);
    before = fb;
    const struct {
        void *b;
        size_t bytes;
        qs_format f;
        uint16_t w, h, y0, rows;
        uint32_t pitch;
        qs_err want;
    } c[] = {
        {buf, sizeof buf, QS_FMT_RGB888, 4, 4, 0, 4, 0, QS_OK},
        {NULL, sizeof buf, QS_FMT_RGB888, 4, 4, 0, 4, 0, QS_EINVAL},
        {buf, sizeof buf, QS_FMT_COUNT, 4, 4, 0, 4, 0, QS_EINVAL},
        {buf, sizeof buf, QS_FMT_RGB888, 0, 4, 0, 4, 0, QS_ERANGE},
        {buf, sizeof buf, QS_FMT_RGB888, 4, 0, 0, 0, 0, QS_ERANGE},
        {buf, sizeof buf, QS_FMT_RGB888, 2049, 1, 0, 1, 0, QS_ERANGE},
        {buf, sizeof buf, QS_FMT_GRAY8, 1, 2049, 0, 1, 0, QS_ERANGE},
        {buf, sizeof buf, QS_FMT_GRAY8, 1, 2048, 2047, 1, 0, QS_OK}, /* the last row */
        {buf, sizeof buf, QS_FMT_GRAY8, 1, 2048, 2047, 2, 0, QS_ERANGE},
        {buf, sizeof buf, QS_FMT_GRAY8, 1, 4, 0, 0, 0, QS_ERANGE},   /* no rows */
        {buf, sizeof buf, QS_FMT_RGB565_LE, 2048, 1, 0, 1, 0, QS_OK},
        {buf, sizeof buf, QS_FMT_RGB565_LE, 8, 2, 0, 2, 15, QS_ERANGE}, /* pitch below a row */
        {buf, sizeof buf, QS_FMT_RGB565_LE, 8, 2, 0, 2, 16, QS_OK},
        /* the last row needs no padding: pitch * (rows - 1) + row bytes */
        {buf, 40 + 16 - 1, QS_FMT_RGB565_BE, 8, 2, 0, 2, 40, QS_ENOSPC},
        {buf, 40 + 16, QS_FMT_RGB565_BE, 8, 2, 0, 2, 40, QS_OK},
    };
    for (size_t i = 0; i < sizeof c / sizeof *c; i++) {
        qs_err e = qs_fb_init(&fb, c[i].b, c[i].bytes, c[i].f, c[i].w, c[i].h, c[i].y0, c[i].rows, c[i].pitch);
        assert_int_equal(e, c[i].want);
        if (e != QS_OK) {
            assert_memory_equal(&fb, &before, sizeof fb); /* unchanged */
            continue;
        }
        assert_int_equal(qs_fb_check(&fb), QS_OK);
        assert_int_equal(fb.pitch_bytes, c[i].pitch ? c[i].pitch : c[i].w * qs_fb_bytes_per_px(c[i].f));
        assert_int_equal(fb.band_y0, c[i].y0);
        assert_false(fb.dither);
        memset(&fb, 0x5A, sizeof fb);
    }
    assert_int_equal(qs_fb_init(NULL, buf, sizeof buf, QS_FMT_RGB888, 1, 1, 0, 1, 0), QS_EINVAL);
}

static void test_check_ranges(void **state)
{
    (void)state;
    qs_fb good;
    assert_int_equal(qs_fb_init(&good, buf, sizeof buf, QS_FMT_RGB888, 10, 20, 5, 3, 0), QS_OK);
    assert_int_equal(qs_fb_check(NULL), QS_EINVAL);
    qs_fb f = good;
    f.pixels = NULL;
    assert_int_equal(qs_fb_check(&f), QS_EINVAL);
    f = good, f.format = QS_FMT_COUNT;
    assert_int_equal(qs_fb_check(&f), QS_EINVAL);
    f = good, f.width_px = 0;
    assert_int_equal(qs_fb_check(&f), QS_ERANGE);
    f = good, f.height_px = 0;
    assert_int_equal(qs_fb_check(&f), QS_ERANGE);
    f = good, f.width_px = 2049;
    assert_int_equal(qs_fb_check(&f), QS_ERANGE);
    f = good, f.height_px = 2049;
    assert_int_equal(qs_fb_check(&f), QS_ERANGE);
    f = good, f.band_y0 = 18;
    assert_int_equal(qs_fb_check(&f), QS_ERANGE);
    f = good, f.pitch_bytes = 29;
    assert_int_equal(qs_fb_check(&f), QS_ERANGE);
    f = good, f.band_rows = 0; /* a validation pass: nothing will be drawn */
    assert_int_equal(qs_fb_check(&f), QS_OK);
    /* clear refuses the same and writes nothing */
    memset(buf, 0x11, 200);
    f = good, f.pitch_bytes = 29;
    assert_int_equal(qs_fb_clear(&f, 1, 2, 3), QS_ERANGE);
    assert_int_equal(buf[0], 0x11);
}

static void test_get_and_pack(void **state)
{
    (void)state;
    qs_fb fb;
    uint8_t rgb[3];
    assert_int_equal(qs_fb_init(&fb, buf, sizeof buf, QS_FMT_RGB565_LE, 10, 20, 5, 3, 0), QS_OK);
    assert_int_equal(qs_fb_clear(&fb, 255, 0, 255), QS_OK);
    assert_int_equal(qs_fb_get_rgb888(NULL, 0, 5, rgb), QS_EINVAL);
    assert_int_equal(qs_fb_get_rgb888(&fb, 0, 5, NULL), QS_EINVAL);
    qs_fb bad = fb;
    bad.pixels = NULL;
    assert_int_equal(qs_fb_get_rgb888(&bad, 0, 5, rgb), QS_EINVAL);
    /* outside the band: right of it, above it, below it; its corners inside */
    assert_int_equal(qs_fb_get_rgb888(&fb, 10, 5, rgb), QS_ERANGE);
    assert_int_equal(qs_fb_get_rgb888(&fb, 0, 4, rgb), QS_ERANGE);
    assert_int_equal(qs_fb_get_rgb888(&fb, 0, 8, rgb), QS_ERANGE);
    assert_int_equal(qs_fb_get_rgb888(&fb, 9, 7, rgb), QS_OK);
    assert_int_equal(rgb[0], 255), assert_int_equal(rgb[1], 0), assert_int_equal(rgb[2], 255);
    /* a format that is not one packs nothing */
    uint8_t d[4] = {7, 7, 7, 7};
    assert_int_equal(qs_fb_pack_rgb888(QS_FMT_COUNT, 1, 2, 3, d), 0);
    assert_int_equal(qs_px_pack_q8(QS_FMT_COUNT, true, 0, 0, 256, 256, 256, d), 0);
    assert_int_equal(d[0], 7);
    assert_int_equal(qs_fb_bytes_per_px(QS_FMT_COUNT), 0);
    /* Q8.8 channels above 255 are clamped */
    assert_int_equal(qs_px_pack_q8(QS_FMT_RGB888, false, 0, 0, 70000, 65280, 0, d), 3);
    assert_int_equal(d[0], 255), assert_int_equal(d[1], 255), assert_int_equal(d[2], 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_ranges),
        cmocka_unit_test(test_check_ranges),
        cmocka_unit_test(test_get_and_pack),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
