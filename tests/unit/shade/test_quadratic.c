/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_quadratic.c - method `quadratic` (Q1, firmware/src/shade/quadratic/quadratic.c,
 * docs/phong/quadratic.md).
 *
 * What is asserted:
 *   fit      the coefficients reproduce the six samples' Lagrange interpolant everywhere; the
 *            coefficient and range bounds of quadratic.h hold at the sample limits; the
 *            Bezier range test never says "in range" for a quadratic leaving [0, 255]; the
 *            screen-space form (the x^2, xy, y^2 terms) equals I(u(x, y), v(x, y));
 *   exact    for any quadratic (samples in the accepted range, clamped where they leave
 *            0..255) every covered pixel is within 0.5 + 1/32 step of the exact value, on
 *            triangles from 1 px to 2000 px, slivers, 1/2/3/2048 px spans, vertices at
 *            +-32767 px; coverage equals the reference rasterizer's, nothing outside the
 *            buffer; linear lighting (ambient only, per-vertex colours) is reproduced the same;
 *   formats  RGB565 LE/BE, dithered RGB565 and GRAY8 within their quantization of the exact
 *            value; a depth-tested target keeps the nearer triangle;
 *   lit      against the double per-pixel Blinn-Phong: at the sample points exact; small
 *            triangles, n = 1..1000, saturation, within the measured bounds; sphere-bench,
 *            a screen-filling sphere (n = 10, 100, 1000) and meshes within measured bounds
 *            (the numbers are printed: docs/phong/quadratic.md). */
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
#include "mesh.h"
#include "qshade/scene.h"
#include "qshade/shade.h"
#include "ref.h"
#include "ref_scene.h"
#include "scene_defs.h"
#include "shade/kernel/span.h"
#include "shade/quadratic/quadratic.h"

#define TEST_RNG_SEED 0x51ad5a7e0cafe123u
#include "test_rng.h"

#define GUARD 64u
#define GUARD_BYTE 0xA5u
#define EXACT_TOL (0.5 + 1.0 / 32.0) /* 8-bit steps: rounding + the stated arithmetic bound */

/* ---- the exact quadratic (double) ----------------------------------------------------------- */

/* Lagrange basis of the six samples at (u, v): vertices (0,0), (1,0), (0,1), midpoints of 01, 12, 20 */
static void basis(double u, double v, double phi[6])
{
    double w = 1.0 - u - v;
    phi[0] = w * (2 * w - 1), phi[1] = u * (2 * u - 1), phi[2] = v * (2 * v - 1);
    phi[3] = 4 * u * w, phi[4] = 4 * u * v, phi[5] = 4 * v * w;
}

/* u, v of the point (x, y) px for the triangle p (28.4) */
static void uv_at(const qs_pt_q4 p[3], double x, double y, double *u, double *v)
{
    double x0 = p[0].x_q4 / 16.0, y0 = p[0].y_q4 / 16.0;
    double e1x = p[1].x_q4 / 16.0 - x0, e1y = p[1].y_q4 / 16.0 - y0;
    double e2x = p[2].x_q4 / 16.0 - x0, e2y = p[2].y_q4 / 16.0 - y0;
    double d = e1x * e2y - e1y * e2x, X = x - x0, Y = y - y0;
    *u = (X * e2y - Y * e2x) / d;
    *v = (e1x * Y - e1y * X) / d;
}

/* exact value (steps, unclamped) of channel k at the centre of pixel (i, j) */
static double quad_exact(const qs_pt_q4 p[3], const int32_t s[6][3], int k, int i, int j)
{
    double u, v, phi[6], r = 0;
    uv_at(p, i + 0.5, j + 0.5, &u, &v);
    basis(u, v, phi);
    for (int m = 0; m < 6; m++) r += phi[m] * s[m][k] / 65536.0;
    return r;
}

static double clamp255(double x) { return x < 0 ? 0 : x > 255 ? 255 : x; }

/* ---- guarded band buffers ------------------------------------------------------------------- */

typedef struct {
    uint8_t *raw, *wc;
    uint16_t *z;
    size_t bytes;
    qs_fb fb;
} gfb;

static void gfb_new(gfb *g, int w, int h, int y0, int rows, qs_format fmt, bool zbuf)
{
    g->bytes = (size_t)w * rows * qs_fb_bytes_per_px(fmt);
    g->raw = malloc(g->bytes + 2 * GUARD);
    g->wc = calloc((size_t)w * rows, 1);
    g->z = zbuf ? calloc((size_t)w * rows, 2) : NULL;
    assert_true(g->raw && g->wc && (!zbuf || g->z));
    memset(g->raw, GUARD_BYTE, g->bytes + 2 * GUARD);
    memset(g->raw + GUARD, 0, g->bytes);
    assert_int_equal(qs_fb_init(&g->fb, g->raw + GUARD, g->bytes, fmt, (uint16_t)w, (uint16_t)h,
                                (uint16_t)y0, (uint16_t)rows, 0), QS_OK);
    g->fb.write_count = g->wc;
}

static void gfb_free(gfb *g)
{
    for (size_t i = 0; i < GUARD; i++) {
        assert_int_equal(g->raw[i], GUARD_BYTE);
        assert_int_equal(g->raw[GUARD + g->bytes + i], GUARD_BYTE);
    }
    free(g->raw), free(g->wc), free(g->z);
}

/* qs_quad_draw of triangle p with samples s into g's band (draw.c's job, without depth) */
static void draw_quad(gfb *g, const qs_pt_q4 p[3], const int32_t s[6][3])
{
    static const qs_shade_opts opts;
    qs_raster_tri t;
    qs_rect clip = {0, g->fb.band_y0, g->fb.width_px, g->fb.band_y0 + g->fb.band_rows};
    assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
    if (t.empty) return;
    qs_tri_job job;
    memset(&job, 0, sizeof job);
    job.fb = &g->fb, job.t = &t, job.zbuf = NULL, job.opts = &opts;
    qs_plane_basis_init(&job.basis, &t);
    qs_quad_draw(&job, s);
}

/* ---- fit ------------------------------------------------------------------------------------ */

static void random_samples(int32_t s[6][3], bool wide)
{
    for (int m = 0; m < 6; m++)
        for (int k = 0; k < 3; k++)
            s[m][k] = wide ? rr(QS_QUAD_SAMPLE_MIN_Q16, QS_QUAD_SAMPLE_MAX_Q16) : rr(0, 255 << 16);
}

static void test_fit_reproduces_samples(void **state)
{
    (void)state;
    for (int it = 0; it < 2000; it++) {
        int32_t s[6], c[6];
        for (int m = 0; m < 6; m++) s[m] = rr(QS_QUAD_SAMPLE_MIN_Q16, QS_QUAD_SAMPLE_MAX_Q16);
        qs_quad_fit(s, c);
        for (int q = 0; q < 20; q++) {
            double u = rd(0, 1), v = rd(0, 1 - u), phi[6], lag = 0;
            basis(u, v, phi);
            for (int m = 0; m < 6; m++) lag += phi[m] * s[m];
            double mono = c[0] + c[1] * u + c[2] * v + c[3] * u * u + c[4] * u * v + c[5] * v * v;
            assert_true(fabs(mono - lag) < 1e-6 * 65536.0);
        }
    }
}

/* Every sample at a limit (2^6 combinations): the coefficient bounds and the range of the
 * quadratic over the triangle stated in quadratic.h. */
static void test_fit_bounds_at_limits(void **state)
{
    (void)state;
    int32_t cmax[6] = {0}, lo = QS_QUAD_SAMPLE_MIN_Q16, hi = QS_QUAD_SAMPLE_MAX_Q16;
    double vmin = 1e9, vmax = -1e9;
    for (int b = 0; b < 64; b++) {
        int32_t s[6], c[6];
        for (int m = 0; m < 6; m++) s[m] = (b >> m) & 1 ? hi : lo;
        qs_quad_fit(s, c);
        for (int m = 0; m < 6; m++) cmax[m] = abs(c[m]) > cmax[m] ? abs(c[m]) : cmax[m];
        for (int i = 0; i <= 200; i++)
            for (int j = 0; i + j <= 200; j++) {
                double phi[6], r = 0;
                basis(i / 200.0, j / 200.0, phi);
                for (int m = 0; m < 6; m++) r += phi[m] * s[m] / 65536.0;
                vmin = r < vmin ? r : vmin, vmax = r > vmax ? r : vmax;
            }
    }
    print_message("coefficient maxima at the sample limits (steps): c1 %.0f c3 %.0f c4 %.0f; range [%.1f, %.1f]\n",
                  cmax[1] / 65536.0, cmax[3] / 65536.0, cmax[4] / 65536.0, vmin, vmax);
    for (int m = 1; m < 6; m++) assert_true(cmax[m] <= (m == 4 ? 8 : 4) * 383 * 65536);
    assert_true(cmax[4] < (1 << 28) && cmax[1] < (1 << 27));
    assert_true(vmin >= -192.0 && vmax <= 447.0 && vmax < 512.0 && vmin > -512.0);
    assert_true(vmax > 440.0); /* the Lebesgue bound 5/3 is reached: the range is needed */
}

static void test_fit_in_range_test(void **state)
{
    (void)state;
    int n_in = 0;
    for (int it = 0; it < 20000; it++) {
        int32_t s[6];
        int base = rr(0, 255), spread = rr(0, 120);
        for (int m = 0; m < 6; m++) s[m] = (base + rr(-spread, spread)) * 65536 + rr(0, 65535);
        for (int m = 0; m < 6; m++) s[m] = s[m] < -64 * 65536 ? 0 : s[m] > 319 * 65536 ? 319 * 65536 : s[m];
        if (!qs_quad_in_range(s)) continue;
        n_in++;
        for (int i = 0; i <= 40; i++)
            for (int j = 0; i + j <= 40; j++) {
                double phi[6], r = 0;
                basis(i / 40.0, j / 40.0, phi);
                for (int m = 0; m < 6; m++) r += phi[m] * s[m] / 65536.0;
                assert_true(r >= -1e-9 && r <= 255.0 + 1e-9);
            }
    }
    assert_true(n_in > 1000);
    int32_t flat[6] = {0, 0, 0, 0, 0, 0}, top[6], bump[6] = {0, 0, 0, 65536, 0, 0};
    for (int m = 0; m < 6; m++) top[m] = 255 << 16;
    assert_true(qs_quad_in_range(flat) && qs_quad_in_range(top));
    top[4] = 254 << 16; /* a dip below 255 on an edge: fine; a bump above it: not */
    assert_true(qs_quad_in_range(top));
    /* edge 01 from 0 to 255 through 200 at its middle: peaks at 256.06 near its end */
    bump[0] = 0, bump[1] = 255 << 16, bump[3] = 200 << 16, bump[4] = 128 << 16;
    assert_false(qs_quad_in_range(bump));
}

/* The screen-space form: with (X, Y) = (x - x0, y - y0), u = ax X + ay Y, v = bx X + by Y,
 *   I = C + (c1 ax + c2 bx) X + (c1 ay + c2 by) Y + Axx X^2 + Axy X Y + Ayy Y^2,
 *   Axx = c3 ax^2 + c4 ax bx + c5 bx^2,   Ayy = c3 ay^2 + c4 ay by + c5 by^2,
 *   Axy = 2 c3 ax ay + c4 (ax by + ay bx) + 2 c5 bx by,
 * and the second difference along a span is 2 Axx (the term the firmware steps as dd). */
static void test_screen_form(void **state)
{
    (void)state;
    for (int it = 0; it < 500; it++) {
        qs_pt_q4 p[3];
        for (int i = 0; i < 3; i++) p[i].x_q4 = rr(0, 2047 * 16), p[i].y_q4 = rr(0, 2047 * 16);
        if (qs_edge_q8(&p[0], &p[1], &p[2]) == 0) continue;
        int32_t s[6], c[6];
        for (int m = 0; m < 6; m++) s[m] = rr(0, 255 << 16);
        qs_quad_fit(s, c);
        double x0 = p[0].x_q4 / 16.0, y0 = p[0].y_q4 / 16.0;
        double e1x = p[1].x_q4 / 16.0 - x0, e1y = p[1].y_q4 / 16.0 - y0;
        double e2x = p[2].x_q4 / 16.0 - x0, e2y = p[2].y_q4 / 16.0 - y0, d = e1x * e2y - e1y * e2x;
        double ax = e2y / d, ay = -e2x / d, bx = -e1y / d, by = e1x / d;
        double C[6];
        for (int m = 0; m < 6; m++) C[m] = c[m] / 65536.0;
        double axx = C[3] * ax * ax + C[4] * ax * bx + C[5] * bx * bx;
        double ayy = C[3] * ay * ay + C[4] * ay * by + C[5] * by * by;
        double axy = 2 * C[3] * ax * ay + C[4] * (ax * by + ay * bx) + 2 * C[5] * bx * by;
        double gx = C[1] * ax + C[2] * bx, gy = C[1] * ay + C[2] * by;
        for (int q = 0; q < 10; q++) {
            double u = rd(0, 1), v = rd(0, 1 - u);
            double X = u * e1x + v * e2x, Y = u * e1y + v * e2y, phi[6], lag = 0;
            basis(u, v, phi);
            for (int m = 0; m < 6; m++) lag += phi[m] * s[m] / 65536.0;
            double scr = C[0] + gx * X + gy * Y + axx * X * X + axy * X * Y + ayy * Y * Y;
            assert_true(fabs(scr - lag) < 1e-6 * (1 + fabs(lag)));
            /* second difference along x */
            double f0 = scr, f1 = scr + gx + axx * (2 * X + 1) + axy * Y, f2 = f1 + gx + axx * (2 * X + 3) + axy * Y;
            assert_true(fabs((f2 - 2 * f1 + f0) - 2 * axx) < 1e-6 * (1 + fabs(axx)));
        }
    }
}

/* ---- exactness over whole triangles ----------------------------------------------------------- */

typedef struct {
    double max_err;  /* max |out - clamp(exact)| over covered pixels and channels, steps */
    long px, off;    /* covered pixels; channel values != round(clamp(exact)) */
} exact_stats;

/* Draw p with s band by band (64 rows) into a w x h RGB888 frame and check every pixel:
 * covered exactly where the reference rasterizer covers, within EXACT_TOL of the exact
 * clamped quadratic; guards intact. */
static void check_exact(const qs_pt_q4 p[3], const int32_t s[6][3], int w, int h, exact_stats *st)
{
    for (int y0 = 0; y0 < h; y0 += 64) {
        int rows = h - y0 < 64 ? h - y0 : 64;
        gfb g;
        gfb_new(&g, w, h, y0, rows, QS_FMT_RGB888, false);
        draw_quad(&g, p, s);
        /* bounding box (+1 px): outside it nothing may be written */
        int bx0 = w, bx1 = -1, by0 = h, by1 = -1;
        for (int v = 0; v < 3; v++) {
            int x = p[v].x_q4 >> 4, y = p[v].y_q4 >> 4;
            bx0 = x - 1 < bx0 ? x - 1 : bx0, bx1 = x + 1 > bx1 ? x + 1 : bx1;
            by0 = y - 1 < by0 ? y - 1 : by0, by1 = y + 1 > by1 ? y + 1 : by1;
        }
        for (int j = 0; j < rows; j++)
            for (int i = 0; i < w; i++) {
                size_t o = (size_t)j * (size_t)w + (size_t)i;
                if (i < bx0 || i > bx1 || y0 + j < by0 || y0 + j > by1) {
                    assert_int_equal(g.wc[o], 0);
                    continue;
                }
                bool cov = qsim_ref_covers(p, i, y0 + j);
                assert_int_equal(g.wc[o], cov ? 1 : 0);
                if (!cov) {
                    for (int k = 0; k < 3; k++) assert_int_equal(g.fb.pixels[o * 3 + (size_t)k], 0);
                    continue;
                }
                st->px++;
                for (int k = 0; k < 3; k++) {
                    double e = clamp255(quad_exact(p, s, k, i, y0 + j));
                    double d = fabs(g.fb.pixels[o * 3 + (size_t)k] - e);
                    if (d > EXACT_TOL) {
                        print_error("pixel (%d, %d) ch %d: %u vs exact %.4f\n", i, y0 + j, k,
                                    g.fb.pixels[o * 3 + (size_t)k], e);
                        fail();
                    }
                    st->max_err = d > st->max_err ? d : st->max_err;
                    st->off += g.fb.pixels[o * 3 + (size_t)k] != (int)lround(e);
                }
            }
        gfb_free(&g);
    }
}

static void random_tri_size(qs_pt_q4 p[3], int size, int w, int h)
{
    for (;;) {
        int cx = rr(0, w - 1), cy = rr(0, h - 1);
        for (int i = 0; i < 3; i++) {
            p[i].x_q4 = cx * 16 + rr(-size * 8, size * 8);
            p[i].y_q4 = cy * 16 + rr(-size * 8, size * 8);
        }
        if (qs_edge_q8(&p[0], &p[1], &p[2]) != 0) return;
    }
}

/* Random quadratics on triangles of 1 px to 2000 px: the error table of the docs. */
static void test_exact_vs_size(void **state)
{
    (void)state;
    static const int sizes[] = {1, 2, 3, 8, 32, 128, 512, 1000, 2000};
    for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
        int size = sizes[z], w = size > 1024 ? 2048 : size > 256 ? 1024 : 256;
        int reps = size >= 1000 ? 2 : size >= 128 ? 4 : size == 1 ? 400 : 60;
        exact_stats st = {0, 0, 0};
        for (int r = 0; r < reps; r++) {
            qs_pt_q4 p[3];
            int32_t s[6][3];
            random_tri_size(p, size, w, w);
            random_samples(s, r & 1); /* odd: wide range, clamped */
            check_exact(p, s, w, w, &st);
        }
        print_message("exact quadratic, triangles ~%4d px: %8ld px, max |out - exact| %.4f steps, "
                      "%.4f%% channels off round(exact)\n",
                      size, st.px, st.max_err, 100.0 * (double)st.off / (3.0 * (double)(st.px ? st.px : 1)));
        assert_true(st.px > 0);
    }
}

/* Spans of 1, 2, 3 and 2048 px, slivers, 1 px and sub-pixel triangles, vertices at +-32767 px. */
static void test_exact_limits(void **state)
{
    (void)state;
    exact_stats st = {0, 0, 0};
    int32_t s[6][3];
    /* 2048 px spans: the top row of a triangle across the whole 2048 px frame (clipped) */
    const qs_pt_q4 wide[3] = {{-16, 8}, {2049 * 16, 8}, {1024 * 16, 200 * 16}};
    for (int r = 0; r < 4; r++) {
        random_samples(s, r & 1);
        check_exact(wide, s, 2048, 200, &st);
    }
    /* strongly curved along the 2048 px span (largest |dd| error growth): 0 at both ends, 255 mid */
    for (int k = 0; k < 3; k++)
        s[0][k] = s[1][k] = 0, s[3][k] = 255 << 16, s[2][k] = s[4][k] = s[5][k] = 128 << 16;
    check_exact(wide, s, 2048, 200, &st);
    /* thin slivers: every span 1, 2 or 3 px wide */
    for (int wpx = 1; wpx <= 3; wpx++)
        for (int r = 0; r < 20; r++) {
            int x = rr(10, 200), y = rr(0, 20), len = rr(20, 230);
            qs_pt_q4 p[3] = {{x * 16, y * 16}, {x * 16 + wpx * 16, y * 16}, {x * 16 + rr(0, 16 * wpx), (y + len) * 16}};
            if (r & 1) p[1].x_q4 = x * 16 + rr(0, 16 * wpx), p[1].y_q4 = (y + len) * 16, p[2].x_q4 = x * 16 + wpx * 16, p[2].y_q4 = y * 16;
            random_samples(s, r & 2);
            check_exact(p, s, 256, 256, &st);
        }
    /* near-degenerate slivers (huge u, v gradients), 1 px and sub-pixel triangles */
    for (int r = 0; r < 300; r++) {
        qs_pt_q4 p[3];
        int x = rr(16, 200) * 16, y = rr(16, 200) * 16;
        p[0].x_q4 = x, p[0].y_q4 = y;
        if (r % 3 == 0) {
            p[1].x_q4 = x + rr(-400, 400), p[1].y_q4 = y + rr(-400, 400);
            p[2].x_q4 = x + 2 * (p[1].x_q4 - x) + rr(-1, 1), p[2].y_q4 = y + 2 * (p[1].y_q4 - y) + rr(-1, 1);
        } else {
            p[1].x_q4 = x + rr(-24, 24), p[1].y_q4 = y + rr(-24, 24);
            p[2].x_q4 = x + rr(-24, 24), p[2].y_q4 = y + rr(-24, 24);
        }
        if (qs_edge_q8(&p[0], &p[1], &p[2]) == 0) continue;
        random_samples(s, r & 1);
        check_exact(p, s, 256, 256, &st);
    }
    /* vertices at +-32767 px: the clipped part of a huge triangle */
    const qs_pt_q4 huge[3] = {{-QS_COORD_MAX_Q4, -QS_COORD_MAX_Q4}, {QS_COORD_MAX_Q4, -QS_COORD_MAX_Q4 + 5},
                              {-QS_COORD_MAX_Q4 + 3, QS_COORD_MAX_Q4}};
    for (int r = 0; r < 2; r++) {
        random_samples(s, r & 1);
        check_exact(huge, s, 2048, 128, &st);
    }
    print_message("limits: %ld px, max |out - exact| %.4f steps\n", st.px, st.max_err);
}

/* Ambient-only lighting of per-vertex colours is linear: the lit path must reproduce it as the
 * exact plane (through qs_draw_vtx, the method's public entry). */
static void test_linear_lighting_exact(void **state)
{
    (void)state;
    qs_light light;
    qs_material mat;
    const int32_t l[3] = {-3, 4, 9}, v[3] = {0, 0, 1};
    const uint8_t white[3] = {255, 255, 255};
    assert_int_equal(qs_light_set(&light, l, v), QS_OK);
    assert_int_equal(qs_material_set(&mat, 65536, 0, 0, 32, white), QS_OK);
    double worst = 0;
    for (int it = 0; it < 24; it++) {
        int size = it < 8 ? 6 : it < 20 ? 200 : 2000, W = size > 256 ? 2048 : 256;
        qs_vtx vx[3];
        memset(vx, 0, sizeof vx);
        qs_pt_q4 p[3];
        random_tri_size(p, size, W, W);
        int32_t s[6][3];
        for (int i = 0; i < 3; i++) {
            vx[i].p = p[i];
            for (int k = 0; k < 3; k++) {
                vx[i].rgb_q16[k] = (uint32_t)rr(0, 255 << 16);
                vx[i].n_q29[k] = rr(-16384, 16384) * (1 << 15);
                s[i][k] = (int32_t)vx[i].rgb_q16[k];
            }
        }
        for (int e = 0; e < 3; e++)
            for (int k = 0; k < 3; k++) s[3 + e][k] = (s[e][k] + s[(e + 1) % 3][k]) / 2;
        for (int y0 = 0; y0 < W; y0 += 128) {
            gfb g;
            gfb_new(&g, W, W, y0, 128, QS_FMT_RGB888, false);
            qs_target tg = {&g.fb, NULL, NULL};
            assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_QUADRATIC, &light, &mat, vx), QS_OK);
            for (int j = 0; j < 128; j++)
                for (int i = 0; i < W; i++) {
                    size_t o = (size_t)j * (size_t)W + (size_t)i;
                    if (!g.wc[o]) continue;
                    for (int k = 0; k < 3; k++) {
                        double d = fabs(g.fb.pixels[o * 3 + (size_t)k] - quad_exact(p, s, k, i, y0 + j));
                        worst = d > worst ? d : worst;
                        /* + 1/2^16: the midpoint colours' rounding in the method */
                        assert_true(d <= EXACT_TOL + 1e-4);
                    }
                }
            gfb_free(&g);
        }
    }
    print_message("linear lighting (ambient only): max |out - exact plane| %.4f steps\n", worst);
}

/* qs_shade_quadratic = the documented samples through qs_quad_draw from QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2
 * px^2 on (bit-identical, also exactly at the limit), phong below it (bit-identical). */
static void test_samples_and_small_triangles(void **state)
{
    (void)state;
    qs_light light;
    qs_material mat;
    const int32_t l[3] = {-3, 4, 9}, v[3] = {0, 0, 1};
    const uint8_t col[3] = {220, 160, 90};
    assert_int_equal(qs_light_set(&light, l, v), QS_OK);
    assert_int_equal(qs_material_set(&mat, 13107, 52429, 52429, 1000, col), QS_OK);
    long quad_px = 0, phong_px = 0;
    for (int it = 0; it < 400; it++) {
        /* twice the area in 1/256 px^2: around the limit 512 * QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2 */
        const int64_t lim = 512 * (int64_t)QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2;
        qs_vtx vx[3];
        memset(vx, 0, sizeof vx);
        int64_t det;
        do {
            int x = rr(40, 200) * 16 + rr(0, 15), y = rr(40, 200) * 16 + rr(0, 15);
            int w = rr(8, 80), h;
            vx[0].p.x_q4 = x, vx[0].p.y_q4 = y;
            vx[1].p.x_q4 = x + w, vx[1].p.y_q4 = y + rr(-3, 3);
            h = (int)(lim / w) + rr(-2, 2); /* det about w * h: just below or above lim */
            vx[2].p.x_q4 = x + rr(-20, 40), vx[2].p.y_q4 = vx[1].p.y_q4 + h;
            det = qs_edge_q8(&vx[0].p, &vx[1].p, &vx[2].p);
            det = det < 0 ? -det : det;
        } while (det == 0 || det < lim - 400 || det > lim + 400);
        if (it == 0) { /* exactly at the limit: 4 px by 2 px, quadratic */
            vx[0].p.x_q4 = 1000, vx[0].p.y_q4 = 1000, vx[1].p.x_q4 = 1000 + 64, vx[1].p.y_q4 = 1000;
            vx[2].p.x_q4 = 1000, vx[2].p.y_q4 = 1000 + 8 * QS_CFG_SHADE_QUADRATIC_PHONG_BELOW_PX2;
            det = qs_edge_q8(&vx[0].p, &vx[1].p, &vx[2].p);
            assert_true(det == lim || det == -lim);
            det = lim;
        }
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) {
                vx[i].rgb_q16[k] = (uint32_t)col[k] << 16;
                vx[i].n_q29[k] = (k == 2 ? rr(9000, 16000) : rr(-6000, 6000)) * (1 << 15);
            }
        gfb a, b;
        gfb_new(&a, 256, 256, 0, 256, QS_FMT_RGB888, false);
        gfb_new(&b, 256, 256, 0, 256, QS_FMT_RGB888, false);
        qs_target ta = {&a.fb, NULL, NULL}, tb = {&b.fb, NULL, NULL};
        assert_int_equal(qs_draw_vtx(&ta, QS_METHOD_QUADRATIC, &light, &mat, vx), QS_OK);
        if (det < lim) {
            assert_int_equal(qs_draw_vtx(&tb, QS_METHOD_PHONG, &light, &mat, vx), QS_OK);
        } else { /* the samples of quadratic.c, built from the public lighting calls */
            int32_t s[6][3];
            for (int m = 0; m < 6; m++) {
                int32_t n[3];
                uint32_t base[3], out[3];
                int ia = m < 3 ? m : m - 3, ib = m < 3 ? m : (m - 2) % 3;
                for (int k = 0; k < 3; k++) {
                    n[k] = m < 3 ? vx[ia].n_q29[k] : vx[ia].n_q29[k] / 2 + vx[ib].n_q29[k] / 2;
                    base[k] = (vx[ia].rgb_q16[k] + vx[ib].rgb_q16[k] + 1u) >> 1;
                }
                int32_t diff, spec;
                qs_light_normal_terms(&light, &mat, n[0], n[1], n[2], &diff, &spec);
                qs_light_combine(base, diff, spec, out);
                for (int k = 0; k < 3; k++) s[m][k] = (int32_t)out[k];
            }
            qs_pt_q4 p[3] = {vx[0].p, vx[1].p, vx[2].p};
            draw_quad(&b, p, s);
        }
        assert_memory_equal(a.fb.pixels, b.fb.pixels, a.bytes);
        assert_memory_equal(a.wc, b.wc, 256u * 256u);
        long px = 0;
        for (size_t o = 0; o < 256u * 256u; o++) px += a.wc[o];
        if (det < lim) phong_px += px;
        else quad_px += px;
        gfb_free(&a), gfb_free(&b);
    }
    print_message("around the phong limit: %ld px by phong, %ld px by the quadratic\n", phong_px, quad_px);
    assert_true(phong_px > 50 && quad_px > 50);
}

/* ---- formats and depth ---------------------------------------------------------------------- */

static void test_formats(void **state)
{
    (void)state;
    static const qs_format fmts[] = {QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8, QS_FMT_RGB565_LE};
    for (size_t f = 0; f < sizeof fmts / sizeof fmts[0]; f++) {
        bool dither = f == 3;
        for (int r = 0; r < 30; r++) {
            qs_pt_q4 p[3];
            int32_t s[6][3];
            random_tri_size(p, r < 10 ? 10 : 120, 256, 256);
            random_samples(s, r & 1);
            gfb g;
            gfb_new(&g, 256, 256, 0, 256, fmts[f], false);
            g.fb.dither = dither;
            draw_quad(&g, p, s);
            for (int j = 0; j < 256; j++)
                for (int i = 0; i < 256; i++) {
                    size_t o = (size_t)j * 256u + (size_t)i;
                    assert_int_equal(g.wc[o], qsim_ref_covers(p, i, j) ? 1 : 0);
                    if (!g.wc[o]) continue;
                    double e[3];
                    for (int k = 0; k < 3; k++) e[k] = clamp255(quad_exact(p, s, k, i, j));
                    if (fmts[f] == QS_FMT_GRAY8) {
                        double y = (77 * e[0] + 150 * e[1] + 29 * e[2]) / 256.0;
                        assert_true(fabs(g.fb.pixels[o] - y) <= EXACT_TOL + 0.01);
                        continue;
                    }
                    const uint8_t *q = g.fb.pixels + o * 2;
                    unsigned px = fmts[f] == QS_FMT_RGB565_BE ? (unsigned)q[0] << 8 | q[1] : (unsigned)q[1] << 8 | q[0];
                    double got[3] = {(double)(px >> 11), (double)((px >> 5) & 63u), (double)(px & 31u)};
                    double want[3] = {e[0] * 31 / 255, e[1] * 63 / 255, e[2] * 31 / 255};
                    for (int k = 0; k < 3; k++) {
                        double tol = dither ? 1.0 : 0.5 + (k == 1 ? 63.0 : 31.0) / 255 / 32 + 0.001;
                        assert_true(fabs(got[k] - want[k]) <= tol);
                    }
                }
            gfb_free(&g);
        }
    }
}

/* Two overlapping lit triangles with a z-buffer: the nearer one's pixels are exactly its
 * standalone render, in either drawing order. */
static void test_depth(void **state)
{
    (void)state;
    qs_light light;
    qs_material mat;
    const int32_t l[3] = {-2, 3, 8}, v[3] = {0, 0, 1};
    const uint8_t col[3] = {200, 150, 90};
    assert_int_equal(qs_light_set(&light, l, v), QS_OK);
    assert_int_equal(qs_material_set(&mat, 13107, 52429, 32768, 40, col), QS_OK);
    qs_vtx a[3], b[3];
    memset(a, 0, sizeof a), memset(b, 0, sizeof b);
    const int pa[3][2] = {{10, 10}, {200, 30}, {60, 220}}, pb[3][2] = {{240, 5}, {30, 120}, {180, 250}};
    for (int i = 0; i < 3; i++) {
        a[i].p.x_q4 = pa[i][0] * 16 + 3, a[i].p.y_q4 = pa[i][1] * 16 + 5, a[i].depth_q8 = 40000u << 8;
        b[i].p.x_q4 = pb[i][0] * 16 + 7, b[i].p.y_q4 = pb[i][1] * 16 + 1, b[i].depth_q8 = (30000u + 9000u * (uint32_t)i) << 8;
        for (int k = 0; k < 3; k++) {
            a[i].rgb_q16[k] = b[i].rgb_q16[k] = (uint32_t)col[k] << 16;
            a[i].n_q29[k] = rr(-9000, 9000) * (1 << 15);
            b[i].n_q29[k] = rr(-9000, 9000) * (1 << 15);
        }
        a[i].n_q29[2] = b[i].n_q29[2] = 14000 << 15;
    }
    gfb alone_a, alone_b;
    gfb_new(&alone_a, 256, 256, 0, 256, QS_FMT_RGB888, true);
    gfb_new(&alone_b, 256, 256, 0, 256, QS_FMT_RGB888, true);
    qs_target ta = {&alone_a.fb, alone_a.z, NULL}, tb = {&alone_b.fb, alone_b.z, NULL};
    assert_int_equal(qs_draw_vtx(&ta, QS_METHOD_QUADRATIC, &light, &mat, a), QS_OK);
    assert_int_equal(qs_draw_vtx(&tb, QS_METHOD_QUADRATIC, &light, &mat, b), QS_OK);
    for (int order = 0; order < 2; order++) {
        gfb g;
        gfb_new(&g, 256, 256, 0, 256, QS_FMT_RGB888, true);
        qs_target tg = {&g.fb, g.z, NULL};
        assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_QUADRATIC, &light, &mat, order ? b : a), QS_OK);
        assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_QUADRATIC, &light, &mat, order ? a : b), QS_OK);
        long both = 0, a_won = 0, b_won = 0;
        for (size_t o = 0; o < 256u * 256u; o++) {
            bool ca = alone_a.wc[o], cb = alone_b.wc[o];
            if (!ca && !cb) continue;
            bool a_near = ca && (!cb || alone_a.z[o] >= alone_b.z[o]);
            const gfb *src = a_near ? &alone_a : &alone_b;
            assert_memory_equal(g.fb.pixels + o * 3, src->fb.pixels + o * 3, 3);
            assert_int_equal(g.z[o], src->z[o]);
            if (ca && cb) both++, a_won += a_near, b_won += !a_near;
        }
        assert_true(both > 1000 && a_won > 100 && b_won > 100); /* the planes cross */
        gfb_free(&g);
    }
    gfb_free(&alone_a), gfb_free(&alone_b);
}

/* ---- against per-pixel Blinn-Phong (double) ------------------------------------------------- */

typedef struct {
    int max_err;
    double sum, sq;
    long n;
} lit_stats;

/* Random lit triangle of about `size` px with unit normals within `spread` rad of a random
 * axis (z > 0 hemisphere); firmware quadratic against the double per-pixel model, both
 * quantized to 8 bits. */
static void lit_tri(int size, double spread, unsigned n, q16_16_t ka, q16_16_t kd, q16_16_t ks,
                    lit_stats *st, bool at_samples_only, const qs_pt_q4 *fixed_p)
{
    qs_light light;
    qs_material mat;
    int32_t ldir[3] = {rr(-400, 400), rr(-400, 400), rr(300, 1000)}, vdir[3] = {0, 0, 1000};
    uint8_t col[3] = {(uint8_t)rr(0, 255), (uint8_t)rr(0, 255), (uint8_t)rr(0, 255)};
    assert_int_equal(qs_light_set(&light, ldir, vdir), QS_OK);
    assert_int_equal(qs_material_set(&mat, ka, kd, ks, n, col), QS_OK);
    double l[3], v[3], h[3];
    assert_int_equal(qsim_ref_dirs(ldir, vdir, l, v, h), 0);
    qsim_ref_material rm = {ka / 65536.0, kd / 65536.0, ks / 65536.0, n, {col[0], col[1], col[2]}};
    const int W = 2048, H = 2048;
    qs_pt_q4 p[3];
    int band = size > 256 ? 64 : 256;
    int cx = 0, cy = 0;
    if (at_samples_only) { /* vertices and midpoints on pixel centres */
        int half = size / 2 > 1 ? size / 2 : 1;
        for (;;) {
            cx = rr(half, 255 - half), cy = rr(half, 255 - half);
            for (int i = 0; i < 3; i++) p[i].x_q4 = (cx + 2 * rr(-half / 2, half / 2)) * 16 + 8,
                                        p[i].y_q4 = (cy + 2 * rr(-half / 2, half / 2)) * 16 + 8;
            if (qs_edge_q8(&p[0], &p[1], &p[2]) != 0) break;
        }
    } else if (fixed_p) {
        memcpy(p, fixed_p, sizeof p);
    } else {
        random_tri_size(p, size, size > 200 ? W : 256, size > 200 ? H : 256);
    }
    /* normals: h rotated by up to `spread` (so the highlight is near or inside) */
    qs_vtx vx[3];
    double nd[3][3];
    memset(vx, 0, sizeof vx);
    for (int i = 0; i < 3; i++) {
        double a = rd(0, spread), b = rd(0, 6.283185307179586);
        double t[3] = {sin(a) * cos(b), sin(a) * sin(b), cos(a)};
        /* rotate t from z to h */
        double zx = h[0], zy = h[1], zz = h[2], ux, uy, uz;
        if (fabs(zz) > 0.999) ux = 1, uy = 0, uz = 0;
        else ux = -zy, uy = zx, uz = 0;
        double un = sqrt(ux * ux + uy * uy + uz * uz);
        ux /= un, uy /= un, uz /= un;
        double wx = zy * uz - zz * uy, wy = zz * ux - zx * uz, wz = zx * uy - zy * ux;
        double nn[3] = {t[0] * ux + t[1] * wx + t[2] * zx, t[0] * uy + t[1] * wy + t[2] * zy,
                        t[0] * uz + t[1] * wz + t[2] * zz};
        vx[i].p = p[i];
        for (int k = 0; k < 3; k++) {
            int q = (int)lround(nn[k] * 16383);
            vx[i].n_q29[k] = q * (1 << 15);
            nd[i][k] = q;
            vx[i].rgb_q16[k] = (uint32_t)col[k] << 16;
        }
    }
    int rows_total = size > 200 ? H : 256, Wd = size > 200 ? W : 256;
    for (int y0 = 0; y0 < rows_total; y0 += band) {
        gfb g;
        gfb_new(&g, Wd, rows_total, y0, band, QS_FMT_RGB888, false);
        qs_target tg = {&g.fb, NULL, NULL};
        assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_QUADRATIC, &light, &mat, vx), QS_OK);
        for (int j = 0; j < band; j++)
            for (int i = 0; i < Wd; i++) {
                size_t o = (size_t)j * (size_t)Wd + (size_t)i;
                if (!g.wc[o]) continue;
                double u, vv;
                uv_at(p, i + 0.5, y0 + j + 0.5, &u, &vv);
                if (at_samples_only) { /* only pixels whose centre is a sample point */
                    bool sample = false;
                    double pts[6][2] = {{0, 0}, {1, 0}, {0, 1}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
                    for (int m = 0; m < 6; m++) sample |= fabs(u - pts[m][0]) < 1e-9 && fabs(vv - pts[m][1]) < 1e-9;
                    if (!sample) continue;
                }
                double w0 = 1 - u - vv, nn[3], base[3] = {col[0], col[1], col[2]}, out[3];
                for (int k = 0; k < 3; k++) nn[k] = w0 * nd[0][k] + u * nd[1][k] + vv * nd[2][k];
                qsim_ref_shade_rgb(&rm, base, l, h, nn, out);
                for (int k = 0; k < 3; k++) {
                    int d = abs((int)g.fb.pixels[o * 3 + (size_t)k] - (int)lround(out[k]));
                    st->max_err = d > st->max_err ? d : st->max_err;
                    st->sum += d, st->sq += (double)d * d, st->n++;
                }
            }
        gfb_free(&g);
    }
}

static double psnr(const lit_stats *s) { return s->sq > 0 ? 10 * log10(255.0 * 255.0 * (double)s->n / s->sq) : INFINITY; }

/* The fit is exact where it was sampled: pixels whose centre is a vertex or an edge midpoint. */
static void test_lit_exact_at_samples(void **state)
{
    (void)state;
    lit_stats st = {0, 0, 0, 0};
    static const unsigned ns[] = {1, 32, 1000};
    for (int r = 0; r < 150; r++)
        lit_tri(rr(4, 60), rd(0, 0.8), ns[r % 3], 13107, 52429, 52429, &st, true, NULL);
    print_message("at the sample points: %ld channel values, max error %d\n", st.n, st.max_err);
    assert_true(st.n > 300);
    assert_in_range(st.max_err, 0, 1); /* lighting error <= 2^-6 step, then rounding */
}

/* Small triangles (what meshes give) against per-pixel Phong, n = 1..1000, and saturation
 * (ka + kd + ks = 2.2: most highlights clip at 255). Bounds: the measured maxima (printed). */
static void test_lit_small_triangles(void **state)
{
    (void)state;
    rng_state = TEST_RNG_SEED + 1000u; /* the bounds below are measured on this sequence */
    static const struct { unsigned n; double spread; int size; int bound; } cases[] = {
        {1, 0.5, 12, 3}, {32, 0.15, 12, 6}, {1000, 0.02, 12, 4}, {1000, 0.3, 12, 119}, {100, 0.05, 40, 2}};
    /* bounds = the measured maxima (a highlight narrower than the sample spacing: 119) */
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        lit_stats st = {0, 0, 0, 0};
        for (int r = 0; r < 60; r++)
            lit_tri(cases[c].size, cases[c].spread, cases[c].n, 13107, 52429, 32768, &st, false, NULL);
        print_message("lit n %4u, normals within %.2f rad, ~%d px: max %d mean %.4f psnr %.2f dB\n",
                      cases[c].n, cases[c].spread, cases[c].size, st.max_err, st.sum / (double)st.n, psnr(&st));
        assert_in_range(st.max_err, 0, cases[c].bound);
    }
    lit_stats sat = {0, 0, 0, 0};
    for (int r = 0; r < 60; r++) lit_tri(16, 0.3, 8, 26214, 65536, 65536, &sat, false, NULL);
    print_message("saturation (ka .4 kd 1 ks 1, n 8): max %d mean %.4f\n", sat.max_err, sat.sum / (double)sat.n);
    assert_in_range(sat.max_err, 0, 9); /* measured 9 */
    /* error vs triangle size: one triangle shape scaled from 8 to 2000 px with the same
     * normals (within 0.3 rad of H), light and colour: the fit's error is a function of (u, v)
     * only, so it must not grow with the size; the arithmetic's growth does not show */
    static const int sizes[] = {8, 16, 32, 64, 128, 256, 512, 1024, 2000};
    lit_stats first = {0, 0, 0, 0};
    for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
        const int sz = sizes[z];
        const qs_pt_q4 fp[3] = {{8 + 16 * 2, 5 + 16 * 3}, {(2 + sz) * 16 + 3, (3 + sz / 8) * 16},
                                {(2 + sz * 3 / 10) * 16 + 11, (3 + sz) * 16 + 7}};
        for (int r = 0; r < 4; r++) {
            lit_stats st = {0, 0, 0, 0};
            rng_state = TEST_RNG_SEED + 77u * (uint64_t)(r + 1); /* same normals at every size */
            lit_tri(sz, 0.3, 32, 13107, 52429, 32768, &st, false, fp);
            print_message("size %4d px (case %d), normals within 0.3 rad, n 32: max %d mean %.4f psnr %.2f dB (%ld values)\n",
                          sz, r, st.max_err, st.sum / (double)st.n, psnr(&st), st.n);
            if (z == 4 && r == 0) first = st;
            if (z > 4 && r == 0) { /* from 128 px on the sampling of the same function converges */
                assert_true(abs(st.max_err - first.max_err) <= 1);
                assert_true(fabs(st.sum / (double)st.n - first.sum / (double)first.n) < 0.05);
            }
        }
    }
}

/* ---- scenes --------------------------------------------------------------------------------- */

typedef struct {
    long both, cov_diff;
    int max_err;
    double mean, psnr;
    long over1, over2;
} scene_err;

static qs_err fw_frame(const qs_scene_params *sp, const qs_mesh *m, qs_format fmt, uint8_t *out, uint8_t *wc)
{
    const int w = sp->cam->width_px, h = sp->cam->height_px;
    size_t n = (size_t)w * (size_t)h, scratch_bytes = (size_t)m->n_vert * QS_SCENE_VTX_BYTES;
    void *scratch = malloc(scratch_bytes);
    uint16_t *z = malloc(n * 2);
    assert_true(scratch && z);
    qs_fb fb;
    qs_err e = qs_fb_init(&fb, out, n * qs_fb_bytes_per_px(fmt), fmt, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0);
    if (e == QS_OK) e = qs_scene_prepare(sp, m, scratch, scratch_bytes);
    if (e == QS_OK) {
        memset(wc, 0, n);
        fb.write_count = wc;
        qs_target tg = {&fb, z, NULL};
        (void)qs_fb_clear(&fb, 0, 0, 0);
        qs_zbuf_clear(z, n);
        qs_scene_stats stt;
        memset(&stt, 0, sizeof stt);
        e = qs_scene_draw(&tg, sp, m, scratch, scratch_bytes, &stt);
    }
    free(scratch), free(z);
    return e;
}

static void scene_compare(const qsim_scene *sc, const qs_mesh *m, uint32_t frame, qs_method method, scene_err *r)
{
    qs_xform mv;
    assert_int_equal(qsim_scene_xform(sc, frame, &mv), 0);
    qs_scene_params sp;
    qsim_scene_params(sc, &mv, method, &sp);
    const int w = sp.cam->width_px, h = sp.cam->height_px;
    const size_t n = (size_t)w * (size_t)h;
    uint8_t *fw = calloc(n, 3), *wc = calloc(n, 1), *rp = calloc(n, 3);
    assert_true(fw && wc && rp);
    assert_int_equal(fw_frame(&sp, m, QS_FMT_RGB888, fw, wc), QS_OK);
    qsim_ref_image ref;
    char err[200] = "";
    assert_int_equal(qsim_ref_scene_render(&ref, &sp, m, true, QS_FMT_RGB888, QSIM_REF_TRUTH, NULL, err, sizeof err), 0);
    qs_fb rfb;
    assert_int_equal(qs_fb_init(&rfb, rp, n * 3, QS_FMT_RGB888, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0), QS_OK);
    assert_int_equal(qsim_ref_to_fb(&ref, false, &rfb), 0);
    memset(r, 0, sizeof *r);
    double sum = 0, sq = 0;
    for (size_t i = 0; i < n; i++) {
        bool fc = wc[i] != 0, rc = ref.cover[i] != 0;
        r->cov_diff += fc != rc;
        if (!fc || !rc) continue;
        int e = 0;
        for (int c = 0; c < 3; c++) {
            int d = abs((int)fw[i * 3 + (size_t)c] - (int)rp[i * 3 + (size_t)c]);
            e = d > e ? d : e;
            sum += d, sq += (double)d * d;
        }
        r->both++;
        r->max_err = e > r->max_err ? e : r->max_err;
        r->over1 += e > 1, r->over2 += e > 2;
    }
    r->mean = sum / (3.0 * (double)r->both);
    r->psnr = sq > 0 ? 10 * log10(255.0 * 255.0 * 3.0 * (double)r->both / sq) : INFINITY;
    qsim_ref_free(&ref);
    free(fw), free(wc), free(rp);
}

static void report(const char *what, uint32_t frame, qs_method method, const scene_err *r)
{
    print_message("| %s | %u | %s | %d | %.4f | %.2f | %ld | %ld | %ld | %ld |\n", what, frame,
                  qs_method_name(method), r->max_err, r->mean, r->psnr, r->over1, r->over2, r->both, r->cov_diff);
}

static void test_scenes(void **state)
{
    (void)state;
    char err[200];
    qsim_scene sc;
    qsim_mesh m;
    scene_err r;
    static const qs_method methods[] = {QS_METHOD_QUADRATIC, QS_METHOD_GOURAUD_INCR, QS_METHOD_PHONG};
    print_message("| scene | frame | method | max | mean | PSNR dB | >1 px | >2 px | px both | cov diff |\n");
    assert_int_equal(qsim_scene_sphere_bench(&sc, err, sizeof err), 0);
    assert_int_equal(qsim_scene_sphere_bench_mesh(&m), 0);
    static const uint32_t frames[] = {0, 50, 100, 150};
    for (size_t f = 0; f < sizeof frames / sizeof frames[0]; f++)
        for (size_t k = 0; k < 3; k++) {
            scene_compare(&sc, &m.m, frames[f], methods[k], &r);
            report("sphere-bench", frames[f], methods[k], &r);
            assert_true(r.cov_diff < 0.005 * (double)r.both);
            /* quadratic: measured max 9..10 (the n = 32 highlight is about one triangle wide),
             * mean 0.15..0.19 */
            if (methods[k] == QS_METHOD_QUADRATIC) assert_in_range(r.max_err, 0, 10), assert_true(r.mean < 0.2);
        }
    qsim_mesh_free(&m);
    /* the screen-filling sphere; measured max 3, 7, 25 and mean 0.030, 0.046, 0.075 */
    static const unsigned ns[] = {10, 100, 1000};
    static const int ns_max[] = {3, 7, 25};
    char e2[256] = "";
    assert_int_equal(qsim_mesh_from_spec("sphere:64:64", &m, e2, sizeof e2), 0);
    for (size_t i = 0; i < 3; i++) {
        assert_int_equal(qsim_scene_for_mesh(&sc, 320, 240, m.radius, 0.703125, 20.0, ns[i], err, sizeof err), 0);
        char what[64];
        snprintf(what, sizeof what, "sphere:64:64 n %u", ns[i]);
        for (size_t k = 0; k < 3; k++) {
            scene_compare(&sc, &m.m, 0, methods[k], &r);
            report(what, 0, methods[k], &r);
            if (methods[k] == QS_METHOD_QUADRATIC) assert_in_range(r.max_err, 0, ns_max[i]), assert_true(r.mean < 0.08);
        }
    }
    qsim_mesh_free(&m);
    /* meshes (tilt as qshade-bench paths: Blender is Z-up); measured maxima in the table */
    static const struct { const char *spec; double tilt; int max; } meshes[] = {
        {"torus", 20.0, 11},
        {"/usr/share/assimp/models/BLEND/Suzanne_248.blend", -90.0, 63},
        {"/usr/share/assimp/models/OBJ/spider.obj", 20.0, 68}};
    for (size_t i = 0; i < sizeof meshes / sizeof meshes[0]; i++) {
        if (qsim_mesh_from_spec(meshes[i].spec, &m, e2, sizeof e2) != 0) {
            print_message("%s: not available (%s), skipped\n", meshes[i].spec, e2);
            continue;
        }
        assert_int_equal(qsim_scene_for_mesh(&sc, 320, 240, m.radius, 0.703125, meshes[i].tilt, 32, err, sizeof err), 0);
        for (size_t k = 0; k < 3; k++) {
            scene_compare(&sc, &m.m, 0, methods[k], &r);
            report(strrchr(meshes[i].spec, '/') ? strrchr(meshes[i].spec, '/') + 1 : meshes[i].spec, 0, methods[k], &r);
            if (methods[k] == QS_METHOD_QUADRATIC) assert_in_range(r.max_err, 0, meshes[i].max);
        }
        qsim_mesh_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_reproduces_samples),
        cmocka_unit_test(test_fit_bounds_at_limits),
        cmocka_unit_test(test_fit_in_range_test),
        cmocka_unit_test(test_screen_form),
        cmocka_unit_test(test_exact_vs_size),
        cmocka_unit_test(test_exact_limits),
        cmocka_unit_test(test_linear_lighting_exact),
        cmocka_unit_test(test_samples_and_small_triangles),
        cmocka_unit_test(test_formats),
        cmocka_unit_test(test_depth),
        cmocka_unit_test(test_lit_exact_at_samples),
        cmocka_unit_test(test_lit_small_triangles),
        cmocka_unit_test(test_scenes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
