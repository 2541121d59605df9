/* SPDX-License-Identifier: MIT */
/* tests/unit/raster/test_raster_args.c - qs_raster_setup(_fine) and qs_raster_walk at the edges
 * of their contracts: every NULL, each coordinate one beyond the range on each side (and the
 * limit itself accepted, at both sub-pixel precisions), each clip bound out of range or
 * inverted, an empty clip (no span), a walk with no callback. Coverage rules: test_raster.c. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <string.h>

#include "qshade/fb.h"
#include "qshade/raster.h"

static void count_span(void *user, const qs_span *s) { *(long *)user += s->x1 - s->x0; }

static void test_setup_arguments(void **state)
{
    (void)state;
    const qs_pt_q4 v[3] = {{16, 16}, {800, 40}, {40, 900}};
    const qs_rect clip = {0, 0, 16, 16};
    qs_raster_tri t;
    assert_int_equal(qs_raster_setup(NULL, v, &clip), QS_EINVAL);
    assert_int_equal(qs_raster_setup(&t, NULL, &clip), QS_EINVAL);
    assert_int_equal(qs_raster_setup(&t, v, NULL), QS_EINVAL);
    assert_int_equal(qs_raster_setup_fine(&t, v, QS_SUBPIXEL_BITS - 1, &clip), QS_EINVAL);
    assert_int_equal(qs_raster_setup_fine(&t, v, QS_SUBPIXEL_BITS + 2, &clip), QS_EINVAL);
    /* each coordinate of each vertex one beyond the range, both signs, both precisions */
    for (int sub = QS_SUBPIXEL_BITS; sub <= QS_SUBPIXEL_BITS + 1; sub++) {
        const int32_t max = QS_COORD_MAX_Q4 << (sub - QS_SUBPIXEL_BITS);
        for (int k = 0; k < 3; k++)
            for (int c = 0; c < 4; c++) {
                qs_pt_q4 w[3];
                memcpy(w, v, sizeof w);
                int32_t *p = c & 1 ? &w[k].y_q4 : &w[k].x_q4;
                *p = c & 2 ? -max : max;
                assert_int_equal(qs_raster_setup_fine(&t, w, sub, &clip), QS_OK);
                *p = c & 2 ? -max - 1 : max + 1;
                assert_int_equal(qs_raster_setup_fine(&t, w, sub, &clip), QS_ERANGE);
            }
    }
    /* the clip: within [0, QS_FB_MAX_DIM], not inverted */
    const qs_rect bad[] = {{-1, 0, 8, 8}, {0, -1, 8, 8}, {0, 0, QS_FB_MAX_DIM + 1, 8},
                           {0, 0, 8, QS_FB_MAX_DIM + 1}, {9, 0, 8, 8}, {0, 9, 8, 8}};
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++)
        assert_int_equal(qs_raster_setup(&t, v, &bad[i]), QS_ERANGE);
    const qs_rect whole = {0, 0, QS_FB_MAX_DIM, QS_FB_MAX_DIM};
    assert_int_equal(qs_raster_setup(&t, v, &whole), QS_OK);
    assert_false(t.empty);
    long px = 0;
    qs_raster_walk(&t, count_span, &px);
    assert_true(px > 1000);
    /* an empty clip, no columns or no rows: nothing to walk */
    const qs_rect no_cols = {4, 0, 4, 16}, no_rows = {0, 5, 16, 5};
    assert_int_equal(qs_raster_setup(&t, v, &no_cols), QS_OK);
    assert_true(t.empty);
    px = 0;
    qs_raster_walk(&t, count_span, &px);
    assert_int_equal(px, 0);
    assert_int_equal(qs_raster_setup(&t, v, &no_rows), QS_OK);
    assert_true(t.empty);
    /* the walk's own arguments */
    assert_int_equal(qs_raster_setup(&t, v, &whole), QS_OK);
    qs_raster_walk(NULL, count_span, &px);
    qs_raster_walk(&t, NULL, &px);
    assert_int_equal(px, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_setup_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
