/* SPDX-License-Identifier: MIT */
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

/* ---- the walker's edges (qs_raster_edges_start + qs_edge_step) ----------------------------- */

typedef struct { int32_t y[4096], x0[4096], x1[4096]; int n; } span_log;

static void log_span(void *user, const qs_span *sp)
{
    span_log *g = user;
    assert_true(g->n < 4096);
    g->y[g->n] = sp->y, g->x0[g->n] = sp->x0, g->x1[g->n] = sp->x1, g->n++;
}

/* The fused walker's way (raster.h): rows [j0, jm) between lng and top, [jm, j1) between lng
 * and bot, each row's span clipped; must give qs_raster_walk's spans exactly. */
static void edges_spans(const qs_raster_tri *t, span_log *g)
{
    qs_raster_edges e;
    qs_raster_edges_start(t, &e);
    for (int part = 0; part < 2; part++) {
        int32_t ja = part ? e.jm : e.j0, jb = part ? e.j1 : e.jm;
        qs_edge_dda *sh = part ? &e.bot : &e.top;
        qs_edge_dda *l = e.long_left ? &e.lng : sh, *r = e.long_left ? sh : &e.lng;
        for (int32_t j = ja; j < jb; j++) {
            qs_span sp = {j, l->px < t->clip.x0 ? t->clip.x0 : l->px, r->px > t->clip.x1 ? t->clip.x1 : r->px};
            if (sp.x0 < sp.x1) log_span(g, &sp);
            (void)qs_edge_step(l);
            (void)qs_edge_step(r);
        }
    }
}

static void test_edges_match_walk(void **state)
{
    (void)state;
    static span_log a, b;
    long spans = 0;
    for (int it = 0; it < 20000; it++) {
        /* small, screen-size, guard-band-size and limit triangles; clips and bands */
        int32_t lim = it % 4 == 0 ? 64 * 16 : it % 4 == 1 ? 400 * 16 : it % 4 == 2 ? 16384 * 16 : QS_COORD_MAX_Q4;
        qs_pt_q4 v[3];
        for (int k = 0; k < 3; k++) v[k].x_q4 = rr(-lim, lim), v[k].y_q4 = rr(-lim / 4, lim / 4);
        if (it % 5 == 0) v[1].y_q4 = v[0].y_q4; /* flat tops and bottoms */
        int32_t y0 = rr(0, 200);
        qs_rect clip = {rr(0, 100), y0, rr(150, 320), y0 + rr(1, 300)};
        int fine = it % 7 == 0 ? 5 : 4;
        qs_raster_tri t;
        if (qs_raster_setup_fine(&t, v, fine, &clip) != QS_OK || t.empty) continue;
        a.n = b.n = 0;
        qs_raster_walk(&t, log_span, &a);
        edges_spans(&t, &b);
        assert_int_equal(a.n, b.n);
        for (int k = 0; k < a.n; k++) {
            assert_int_equal(a.y[k], b.y[k]);
            assert_int_equal(a.x0[k], b.x0[k]);
            assert_int_equal(a.x1[k], b.x1[k]);
        }
        spans += a.n;
    }
    printf("edges: the walker's edges equal qs_raster_walk on %ld spans\n", spans);
}

/* rn(n / d) (ties away from zero) modulo 2^32, exact in 128 bits: the reference of the planes. */
static uint32_t ref_div_rn(__int128 n, __int128 d)
{
    if (d < 0) n = -n, d = -d;
    __int128 a = n < 0 ? -n : n, q = a / d, r = a % d;
    if (2 * r >= d) q++;
    return (uint32_t)(uint64_t)(n < 0 ? -q : q);
}

/* Planes fitted on a shared basis (qs_plane_basis_init + qs_plane_fit, and qs_plane_setup)
 * against the plane definition of raster.h computed independently in 128 bits: triangles up to
 * the coordinate limits, values over the whole allowed range. */
static void test_plane_basis(void **state)
{
    (void)state;
    for (int it = 0; it < 20000; it++) {
        int32_t lim = it % 3 == 0 ? 64 * 16 : it % 3 == 1 ? 2048 * 16 : QS_COORD_MAX_Q4;
        qs_pt_q4 v[3];
        for (int k = 0; k < 3; k++) v[k].x_q4 = rr(-lim, lim), v[k].y_q4 = rr(-lim, lim);
        qs_rect clip = {0, 0, 2048, 2048};
        qs_raster_tri t;
        if (qs_raster_setup(&t, v, &clip) != QS_OK || t.empty) continue;
        qs_plane_basis b;
        qs_plane_basis_init(&b, &t);
        const qs_pt_q4 *s0 = &t.v[0], *s1 = &t.v[1], *s2 = &t.v[2];
        __int128 e1x = s1->x_q4 - s0->x_q4, e1y = s1->y_q4 - s0->y_q4;
        __int128 e2x = s2->x_q4 - s0->x_q4, e2y = s2->y_q4 - s0->y_q4, det = e1x * e2y - e1y * e2x;
        int32_t rx = s0->x_q4 >> 4, ry = s0->y_q4 >> 4;
        rx = rx < 0 ? 0 : rx > 2047 ? 2047 : rx, ry = ry < 0 ? 0 : ry > 2047 ? 2047 : ry;
        __int128 ox = (__int128)rx * 16 + 8 - s0->x_q4, oy = (__int128)ry * 16 + 8 - s0->y_q4;
        for (int p = 0; p < 4; p++) {
            int32_t val[3]; /* |val[a] - val[b]| < 2^31 */
            for (int k = 0; k < 3; k++) val[k] = p == 3 ? rr(-(1 << 30) + 1, (1 << 30) - 1) : rr(0, 255 << 16);
            __int128 v0 = val[t.order[0]], d1 = val[t.order[1]] - v0, d2 = val[t.order[2]] - v0;
            __int128 gx = d1 * e2y - d2 * e1y, gy = d2 * e1x - d1 * e2x;
            qs_plane f, s;
            qs_plane_fit(&f, &b, val);
            qs_plane_setup(&s, &t, val);
            assert_int_equal(f.ref_x, rx);
            assert_int_equal(f.ref_y, ry);
            assert_int_equal(f.v_ref, (uint32_t)(int32_t)v0 + ref_div_rn(gx * ox + gy * oy, det));
            assert_int_equal(f.dx, ref_div_rn(gx * 16, det));
            assert_int_equal(f.dy, ref_div_rn(gy * 16, det));
            assert_int_equal(s.v_ref, f.v_ref);
            assert_int_equal(s.dx, f.dx);
            assert_int_equal(s.dy, f.dy);
        }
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
        cmocka_unit_test(test_edges_match_walk),
        cmocka_unit_test(test_plane_basis),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
