/* firmware/fb: qs_fb_clear's word stores against a byte-by-byte reference, for every format,
 * packed and pitched bands, aligned and unaligned buffers, widths around the word period;
 * nothing outside the band's rows (the pitch padding) is touched. */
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

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_clear_matches_bytes)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
