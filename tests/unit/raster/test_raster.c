/* Rasterizer: exact coverage against the independent reference (sim/ref.c), watertight
 * meshes (each pixel written exactly once), clipping, extremes. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/raster.h"
#include "ref.h"

#define TEST_RNG_SEED 0x9e3779b97f4a7c15u
#include "test_rng.h"

typedef struct { int w, h; uint16_t *count; long spans; } counter;

static void count_span(void *user, const qs_span *s)
{
    counter *c = user;
    assert_true(s->x0 < s->x1);
    assert_true(s->y >= 0 && s->y < c->h && s->x0 >= 0 && s->x1 <= c->w);
    for (int32_t x = s->x0; x < s->x1; x++) c->count[s->y * c->w + x]++;
    c->spans++;
}

/* Firmware coverage of one triangle added into fw, reference coverage into ref. */
static void cover_both(const qs_pt_q4 v[3], const qs_rect *clip, counter *fw, uint16_t *ref)
{
    qs_raster_tri t;
    assert_int_equal(qs_raster_setup(&t, v, clip), QS_OK);
    qs_raster_walk(&t, count_span, fw);
    assert_true(qsim_ref_cover_tri(v, fw->w, fw->h, ref) >= 0);
}

static void assert_same_cover(const counter *fw, const uint16_t *ref, const qs_rect *clip)
{
    for (int y = 0; y < fw->h; y++)
        for (int x = 0; x < fw->w; x++) {
            bool in = x >= clip->x0 && x < clip->x1 && y >= clip->y0 && y < clip->y1;
            uint16_t want = in ? ref[y * fw->w + x] : 0;
            if (fw->count[y * fw->w + x] != want) {
                fprintf(stderr, "pixel (%d,%d): firmware %u, reference %u\n", x, y,
                        fw->count[y * fw->w + x], want);
                fail();
            }
        }
}

static counter counter_new(int w, int h)
{
    counter c = {w, h, calloc((size_t)w * h, sizeof(uint16_t)), 0};
    assert_non_null(c.count);
    return c;
}

/* Random triangles of every size and shape, on and off the pixel-centre grid. */
static void test_random_triangles_match_reference(void **state)
{
    (void)state;
    const int W = 160, H = 120;
    qs_rect clip = {0, 0, W, H};
    for (int n = 0; n < 3000; n++) {
        counter fw = counter_new(W, H);
        uint16_t *ref = calloc((size_t)W * H, sizeof *ref);
        qs_pt_q4 v[3];
        int kind = n % 4;
        for (int k = 0; k < 3; k++) {
            if (kind == 0) { /* anywhere, sub-pixel */
                v[k].x_q4 = rr(-40 * 16, (W + 40) * 16);
                v[k].y_q4 = rr(-40 * 16, (H + 40) * 16);
            } else if (kind == 1) { /* on pixel centres: every tie case of the fill rule */
                v[k].x_q4 = rr(-2, W + 2) * 16 + 8;
                v[k].y_q4 = rr(-2, H + 2) * 16 + 8;
            } else if (kind == 2) { /* small, 1-3 px */
                v[k].x_q4 = 800 + rr(-48, 48);
                v[k].y_q4 = 800 + rr(-48, 48);
            } else { /* integer-pixel corners: edges through pixel boundaries */
                v[k].x_q4 = rr(0, W) * 16;
                v[k].y_q4 = rr(0, H) * 16;
            }
        }
        cover_both(v, &clip, &fw, ref);
        assert_same_cover(&fw, ref, &clip);
        free(fw.count);
        free(ref);
    }
}

/* Slivers: one sub-pixel wide, long, at all angles. */
static void test_slivers_match_reference(void **state)
{
    (void)state;
    const int W = 200, H = 200;
    qs_rect clip = {0, 0, W, H};
    for (int n = 0; n < 500; n++) {
        counter fw = counter_new(W, H);
        uint16_t *ref = calloc((size_t)W * H, sizeof *ref);
        qs_pt_q4 v[3];
        v[0].x_q4 = rr(0, W * 16);
        v[0].y_q4 = rr(0, H * 16);
        v[1].x_q4 = rr(0, W * 16);
        v[1].y_q4 = rr(0, H * 16);
        v[2].x_q4 = (v[0].x_q4 + v[1].x_q4) / 2 + rr(-1, 1);
        v[2].y_q4 = (v[0].y_q4 + v[1].y_q4) / 2 + rr(-1, 1);
        cover_both(v, &clip, &fw, ref);
        assert_same_cover(&fw, ref, &clip);
        free(fw.count);
        free(ref);
    }
}

/* A perturbed grid mesh (thousands of triangles sharing edges) covers each pixel inside it
 * exactly once, and exactly as the reference says. */
static void test_grid_mesh_watertight(void **state)
{
    (void)state;
    enum { W = 256, H = 192, GX = 40, GY = 30 };
    qs_rect clip = {0, 0, W, H};
    static qs_pt_q4 g[41 * 31];
    for (int j = 0; j <= GY; j++)
        for (int i = 0; i <= GX; i++) {
            int32_t x = 8 * 16 + i * (W - 16) * 16 / GX, y = 8 * 16 + j * (H - 16) * 16 / GY;
            bool inner = i > 0 && i < GX && j > 0 && j < GY;
            g[j * (GX + 1) + i].x_q4 = x + (inner ? rr(-24, 24) : 0);
            g[j * (GX + 1) + i].y_q4 = y + (inner ? rr(-24, 24) : 0);
        }
    counter fw = counter_new(W, H);
    uint16_t *ref = calloc((size_t)W * H, sizeof *ref);
    long tris = 0;
    for (int j = 0; j < GY; j++)
        for (int i = 0; i < GX; i++) {
            qs_pt_q4 a = g[j * (GX + 1) + i], b = g[j * (GX + 1) + i + 1];
            qs_pt_q4 c = g[(j + 1) * (GX + 1) + i], d = g[(j + 1) * (GX + 1) + i + 1];
            qs_pt_q4 t1[3] = {a, b, d}, t2[3] = {a, d, c};
            if ((i + j) & 1) { t1[2] = c; t2[0] = b; } /* alternate the diagonal */
            cover_both(t1, &clip, &fw, ref);
            cover_both(t2, &clip, &fw, ref);
            tris += 2;
        }
    assert_same_cover(&fw, ref, &clip);
    long once = 0;
    for (int k = 0; k < W * H; k++) {
        assert_true(fw.count[k] <= 1);
        once += fw.count[k];
    }
    /* the interior (well inside the border) is fully covered */
    for (int y = 10; y < H - 10; y++)
        for (int x = 10; x < W - 10; x++) assert_int_equal(fw.count[y * W + x], 1);
    printf("grid: %ld triangles, %ld pixels each written once\n", tris, once);
    free(fw.count);
    free(ref);
}

/* Fans around a centre (on a pixel centre: the hardest tie case) and strips. */
static void test_fans_and_strips_watertight(void **state)
{
    (void)state;
    const int W = 220, H = 220;
    qs_rect clip = {0, 0, W, H};
    for (int rep = 0; rep < 20; rep++) {
        counter fw = counter_new(W, H);
        uint16_t *ref = calloc((size_t)W * H, sizeof *ref);
        int spokes = 4 + rep * 8; /* a multiple of 4: the square's corners are vertices */
        qs_pt_q4 c = {110 * 16 + 8 * (rep & 1), 110 * 16 + 8 * (rep & 1)};
        qs_pt_q4 prev = {0, 0}, first = {0, 0};
        /* polygon: a square ring so the fan's union is convex and gap-free */
        for (int s = 0; s <= spokes; s++) {
            qs_pt_q4 p;
            int per = s % spokes, side = per * 4 / spokes, off = (per * 4 % spokes) * 200 * 16 / spokes;
            p.x_q4 = side == 0 ? 10 * 16 + off : side == 1 ? 210 * 16 : side == 2 ? 210 * 16 - off : 10 * 16;
            p.y_q4 = side == 0 ? 10 * 16 : side == 1 ? 10 * 16 + off : side == 2 ? 210 * 16 : 210 * 16 - off;
            if (s == 0) first = p;
            else {
                qs_pt_q4 t[3] = {c, prev, s == spokes ? first : p};
                cover_both(t, &clip, &fw, ref);
            }
            prev = p;
        }
        assert_same_cover(&fw, ref, &clip);
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                bool inside = x >= 10 && x < 210 && y >= 10 && y < 210;
                assert_int_equal(fw.count[y * W + x], inside ? 1 : 0);
            }
        free(fw.count);
        free(ref);
    }
    /* a triangle strip with random sub-pixel vertices along two rails */
    counter fw = counter_new(W, H);
    uint16_t *ref = calloc((size_t)W * H, sizeof *ref);
    qs_pt_q4 s[202];
    for (int k = 0; k < 202; k++) {
        s[k].x_q4 = 5 * 16 + (k / 2) * 16 + rr(0, 15);
        s[k].y_q4 = (k & 1) ? 200 * 16 + rr(-30, 30) : 20 * 16 + rr(-30, 30);
    }
    for (int k = 0; k + 2 < 202; k++) {
        qs_pt_q4 t[3] = {s[k], s[k + 1], s[k + 2]};
        cover_both(t, &clip, &fw, ref);
    }
    assert_same_cover(&fw, ref, &clip);
    for (int k = 0; k < W * H; k++) assert_true(fw.count[k] <= 1);
    free(fw.count);
    free(ref);
}

/* Huge triangles at the +-32767 px limit are clipped without overflow, exactly. */
static void test_huge_and_limits(void **state)
{
    (void)state;
    const int W = 128, H = 96;
    qs_rect clip = {0, 0, W, H};
    const int32_t M = QS_COORD_MAX_Q4;
    qs_pt_q4 cases[][3] = {
        {{-M, -M}, {M, -M}, {-M, M}},
        {{-M, M}, {M, -M}, {M, M}},
        {{-M, -M}, {M, M}, {-M, M}}, /* diagonal through the viewport */
        {{-M, 0}, {M, 1}, {0, M}},
        {{60 * 16 + 3, -M}, {61 * 16 + 5, M}, {60 * 16 + 4, 0}}, /* tall sliver */
        {{-M, 40 * 16 + 1}, {M, 40 * 16 + 9}, {M, 40 * 16 + 2}},  /* wide sliver */
    };
    for (size_t n = 0; n < sizeof cases / sizeof cases[0]; n++) {
        counter fw = counter_new(W, H);
        uint16_t *ref = calloc((size_t)W * H, sizeof *ref);
        cover_both(cases[n], &clip, &fw, ref);
        assert_same_cover(&fw, ref, &clip);
        free(fw.count);
        free(ref);
    }
    for (int n = 0; n < 300; n++) { /* random triangles with vertices anywhere in range */
        counter fw = counter_new(W, H);
        uint16_t *ref = calloc((size_t)W * H, sizeof *ref);
        qs_pt_q4 v[3];
        for (int k = 0; k < 3; k++) v[k].x_q4 = rr(-M, M), v[k].y_q4 = rr(-M, M);
        cover_both(v, &clip, &fw, ref);
        assert_same_cover(&fw, ref, &clip);
        free(fw.count);
        free(ref);
    }
    qs_raster_tri t;
    qs_pt_q4 out[3] = {{M + 1, 0}, {0, 0}, {0, 16}};
    assert_int_equal(qs_raster_setup(&t, out, &clip), QS_ERANGE);
    out[0].x_q4 = -M - 1;
    assert_int_equal(qs_raster_setup(&t, out, &clip), QS_ERANGE);
    qs_rect bad = {0, 0, 4096, 10};
    assert_int_equal(qs_raster_setup(&t, cases[0], &bad), QS_ERANGE);
    assert_int_equal(qs_raster_setup(NULL, cases[0], &clip), QS_EINVAL);
}

/* Zero area writes nothing; both windings write the same set; bands partition the frame. */
static void test_degenerate_winding_bands(void **state)
{
    (void)state;
    const int W = 64, H = 64;
    qs_rect clip = {0, 0, W, H};
    qs_raster_tri t;
    qs_pt_q4 line[3] = {{16, 16}, {500, 500}, {1000, 1000}};
    assert_int_equal(qs_raster_setup(&t, line, &clip), QS_OK);
    assert_true(t.empty);
    qs_pt_q4 point[3] = {{200, 200}, {200, 200}, {200, 200}};
    assert_int_equal(qs_raster_setup(&t, point, &clip), QS_OK);
    assert_true(t.empty);
    for (int n = 0; n < 500; n++) {
        qs_pt_q4 v[3], r[3];
        for (int k = 0; k < 3; k++) v[k].x_q4 = rr(-100, W * 16 + 100), v[k].y_q4 = rr(-100, H * 16 + 100);
        r[0] = v[2], r[1] = v[1], r[2] = v[0];
        counter a = counter_new(W, H), b = counter_new(W, H), band = counter_new(W, H);
        assert_int_equal(qs_raster_setup(&t, v, &clip), QS_OK);
        qs_raster_walk(&t, count_span, &a);
        assert_int_equal(qs_raster_setup(&t, r, &clip), QS_OK);
        qs_raster_walk(&t, count_span, &b);
        int rows = 1 + n % 13;
        for (int y0 = 0; y0 < H; y0 += rows) {
            qs_rect bc = {0, y0, W, y0 + rows > H ? H : y0 + rows};
            assert_int_equal(qs_raster_setup(&t, v, &bc), QS_OK);
            qs_raster_walk(&t, count_span, &band);
        }
        assert_memory_equal(a.count, b.count, (size_t)W * H * sizeof(uint16_t));
        assert_memory_equal(a.count, band.count, (size_t)W * H * sizeof(uint16_t));
        free(a.count), free(b.count), free(band.count);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_triangles_match_reference),
        cmocka_unit_test(test_slivers_match_reference),
        cmocka_unit_test(test_grid_mesh_watertight),
        cmocka_unit_test(test_fans_and_strips_watertight),
        cmocka_unit_test(test_huge_and_limits),
        cmocka_unit_test(test_degenerate_winding_bands),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
