/* SPDX-License-Identifier: MIT */
/* firmware/fb: qs_fb_clear's word stores against a byte-by-byte reference, for every format,
 * packed and pitched bands, aligned and unaligned buffers, widths around the word period;
 * nothing outside the band's rows (the pitch padding) is touched. qs_fb_init's size rule at
 * its limit and qs_fb_check on hand-built descriptors. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <string.h>

#include "qshade/fb.h"

static void test_clear_matches_bytes(void **state)
{
    (void)state;
    static uint8_t mem[4 + 40 * 9 * 3 + 64], want[sizeof mem];
    const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    long cases = 0;
    for (unsigned f = 0; f < sizeof fmts / sizeof fmts[0]; f++)
        for (uint32_t off = 0; off < 4; off++)
            for (uint16_t w = 1; w <= 40; w++)
                for (uint32_t pad = 0; pad <= 5; pad += 5) {
                    uint32_t bpp = qs_fb_bytes_per_px(fmts[f]);
                    uint32_t pitch = pad ? w * bpp + pad : 0, rows = 9;
                    qs_fb fb;
                    memset(mem, 0xA5, sizeof mem);
                    if (qs_fb_init(&fb, mem + off, sizeof mem - off - 64, fmts[f], w, 20, 3, (uint16_t)rows, pitch) != QS_OK)
                        continue;
                    memcpy(want, mem, sizeof mem);
                    uint8_t px[3];
                    assert_int_equal(qs_fb_pack_rgb888(fmts[f], 200, 17, 99, px), bpp);
                    for (uint32_t y = 0; y < rows; y++)
                        for (uint32_t x = 0; x < (uint32_t)w * bpp; x++)
                            want[off + y * fb.pitch_bytes + x] = px[x % bpp];
                    assert_int_equal(qs_fb_clear(&fb, 200, 17, 99), QS_OK);
                    assert_memory_equal(mem, want, sizeof mem);
                    cases++;
                }
    assert_true(cases > 900);
    assert_int_equal(qs_fb_clear(NULL, 0, 0, 0), QS_EINVAL);
}

static void test_init_size_limit(void **state)
{
    (void)state;
    static uint8_t mem[4096];
    const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    for (unsigned f = 0; f < 4; f++)
        for (uint16_t w = 1; w <= 20; w++)
            for (uint32_t pad = 0; pad <= 7; pad += 7)
                for (uint16_t rows = 1; rows <= 5; rows++) {
                    const uint32_t bpp = qs_fb_bytes_per_px(fmts[f]), pitch = w * bpp + pad;
                    const size_t need = (size_t)pitch * (rows - 1u) + (size_t)w * bpp; /* fb.h */
                    qs_fb fb;
                    assert_int_equal(qs_fb_init(&fb, mem, need, fmts[f], w, 10, 2, rows, pitch), QS_OK);
                    assert_int_equal(qs_fb_init(&fb, mem, need - 1u, fmts[f], w, 10, 2, rows, pitch), QS_ENOSPC);
                    /* a clear of the smallest buffer stays inside it */
                    memset(mem, 0x5a, sizeof mem);
                    assert_int_equal(qs_fb_init(&fb, mem, need, fmts[f], w, 10, 2, rows, pitch), QS_OK);
                    assert_int_equal(qs_fb_clear(&fb, 1, 2, 3), QS_OK);
                    for (size_t i = need; i < need + 16; i++) assert_int_equal(mem[i], 0x5a);
                }
}

static void test_check_hand_built(void **state)
{
    (void)state;
    static uint8_t mem[64 * 8 * 3];
    qs_fb good;
    assert_int_equal(qs_fb_init(&good, mem, sizeof mem, QS_FMT_RGB888, 64, 16, 4, 8, 0), QS_OK);
    assert_int_equal(qs_fb_check(&good), QS_OK);
    assert_int_equal(qs_fb_check(NULL), QS_EINVAL);
    qs_fb b = good;
    b.pixels = NULL;
    assert_int_equal(qs_fb_check(&b), QS_EINVAL);
    b = good, b.format = (qs_format)99;
    assert_int_equal(qs_fb_check(&b), QS_EINVAL);
    b = good, b.width_px = 0;
    assert_int_equal(qs_fb_check(&b), QS_ERANGE);
    b = good, b.height_px = 0;
    assert_int_equal(qs_fb_check(&b), QS_ERANGE);
    b = good, b.width_px = QS_FB_MAX_DIM + 1;
    assert_int_equal(qs_fb_check(&b), QS_ERANGE);
    b = good, b.pitch_bytes = 64 * 3 - 1; /* a row longer than the pitch */
    assert_int_equal(qs_fb_check(&b), QS_ERANGE);
    b = good, b.band_rows = 0; /* an empty band: allowed, nothing drawn */
    assert_int_equal(qs_fb_check(&b), QS_OK);
    b = good, b.band_y0 = 9; /* 9 + 8 > 16 */
    assert_int_equal(qs_fb_check(&b), QS_ERANGE);
    /* and qs_fb_clear refuses each, writing nothing */
    memset(mem, 0x33, sizeof mem);
    b = good, b.pitch_bytes = 10;
    assert_int_equal(qs_fb_clear(&b, 200, 200, 200), QS_ERANGE);
    b = good, b.width_px = 0;
    assert_int_equal(qs_fb_clear(&b, 200, 200, 200), QS_ERANGE);
    for (size_t i = 0; i < sizeof mem; i++) assert_int_equal(mem[i], 0x33);
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_clear_matches_bytes), cmocka_unit_test(test_init_size_limit),
                                       cmocka_unit_test(test_check_hand_built)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
