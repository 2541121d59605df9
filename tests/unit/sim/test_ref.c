/* SPDX-License-Identifier: MIT */
/* tests/unit/sim/test_ref.c - the host reference renderer (sim/ref), image files (sim/image) and
 * metrics (sim/metrics): fill-rule properties, lighting spot values, quantization through the
 * firmware packer, file round trips. */
#define _XOPEN_SOURCE 700 /* mkdtemp, truncate, access */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "image.h"
#include "metrics.h"
#include "ref.h"

/* ---- helpers ------------------------------------------------------------------------------ */

static const double PI = 3.14159265358979323846;
static const double SQRT1_2 = 0.70710678118654752440;

#define NEAR(a, b, eps) near_((a), (b), (eps), #a, __FILE__, __LINE__)
static void near_(double a, double b, double eps, const char *what, const char *file, int line)
{
    if (!(fabs(a - b) <= eps)) {
        print_error("%s:%d: %s = %.12g, expected %.12g (eps %g)\n", file, line, what, a, b, eps);
        fail();
    }
}

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static uint32_t rnd(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (uint32_t)(rng_state >> 32);
}
/* uniform in [lo, hi] */
static int32_t rnd_in(int32_t lo, int32_t hi)
{
    return lo + (int32_t)(rnd() % (uint32_t)(hi - lo + 1));
}

static qs_pt_q4 pt(int32_t x_q4, int32_t y_q4)
{
    qs_pt_q4 p = {x_q4, y_q4};
    return p;
}
/* point at pixel coordinates given in half pixels (2*i+1 = centre of pixel i) */
static qs_pt_q4 pth(int32_t x2, int32_t y2)
{
    return pt(x2 * 8, y2 * 8);
}

static uint16_t *cover_new(int w, int h)
{
    uint16_t *c = calloc((size_t)w * (size_t)h, sizeof *c);
    assert_non_null(c);
    return c;
}

static long cover3(qs_pt_q4 a, qs_pt_q4 b, qs_pt_q4 c, int w, int h, uint16_t *cov)
{
    qs_pt_q4 v[3] = {a, b, c};
    return qsim_ref_cover_tri(v, w, h, cov);
}

/* ---- coverage -------------------------------------------------------------------------------- */

/* Square with corners on pixel centres (2.5, 2.5)..(12.5, 12.5), both diagonals: each pixel
 * of [2, 12) x [2, 12) exactly once (left/top edges in, right/bottom out; the diagonal passes
 * through pixel centres). */
static void test_square_at_pixel_centres(void **state)
{
    (void)state;
    const int w = 16, h = 16;
    for (int diag = 0; diag < 2; diag++) {
        uint16_t *cov = cover_new(w, h);
        qs_pt_q4 a = pth(5, 5), b = pth(25, 5), c = pth(25, 25), d = pth(5, 25);
        long n;
        if (diag == 0)
            n = cover3(a, b, c, w, h, cov) + cover3(a, c, d, w, h, cov);
        else
            n = cover3(a, b, d, w, h, cov) + cover3(b, c, d, w, h, cov);
        assert_int_equal(n, 100);
        for (int j = 0; j < h; j++)
            for (int i = 0; i < w; i++)
                assert_int_equal(cov[j * w + i], (i >= 2 && i < 12 && j >= 2 && j < 12) ? 1 : 0);
        free(cov);
    }
}

static int covered_set(const qs_pt_q4 v[3], int w, int h, int *out_idx, int max)
{
    int n = 0;
    for (int j = 0; j < h; j++)
        for (int i = 0; i < w; i++)
            if (qsim_ref_covers(v, i, j)) {
                assert_true(n < max);
                out_idx[n++] = j * w + i;
            }
    return n;
}

/* Hand-checked tie cases: centres exactly on top, left, right, bottom and sloped edges. */
static void test_top_left_ties(void **state)
{
    (void)state;
    int idx[16], n;
    const int w = 4;
    /* (0.5,0.5) (2.5,0.5) (0.5,2.5): top edge y=.5 in, left x=.5 in, hypotenuse (right) out */
    qs_pt_q4 t1[3] = {pth(1, 1), pth(5, 1), pth(1, 5)};
    n = covered_set(t1, w, 4, idx, 16);
    assert_int_equal(n, 3);
    assert_int_equal(idx[0], 0);
    assert_int_equal(idx[1], 1);
    assert_int_equal(idx[2], 4);
    /* the complement in the square: bottom y=2.5 out, right x=2.5 out, hypotenuse (left) in */
    qs_pt_q4 t2[3] = {pth(5, 5), pth(1, 5), pth(5, 1)};
    n = covered_set(t2, w, 4, idx, 16);
    assert_int_equal(n, 1);
    assert_int_equal(idx[0], 1 * w + 1);
    /* (0.5,0.5) (2.5,0.5) (2.5,2.5): top in, right x=2.5 out, diagonal y=x is a left edge: in */
    qs_pt_q4 t3[3] = {pth(1, 1), pth(5, 1), pth(5, 5)};
    n = covered_set(t3, w, 4, idx, 16);
    assert_int_equal(n, 3);
    assert_int_equal(idx[0], 0);
    assert_int_equal(idx[1], 1);
    assert_int_equal(idx[2], 1 * w + 1);
    /* one pixel's centre exactly on a horizontal edge shared by an upper and a lower
     * triangle: it belongs to the lower one (top edge) only */
    qs_pt_q4 up[3] = {pth(0, 0), pth(8, 1), pth(0, 1)}; /* bottom edge y = 0.5 */
    qs_pt_q4 lo[3] = {pth(0, 1), pth(8, 1), pth(0, 4)}; /* top edge y = 0.5 */
    assert_false(qsim_ref_covers(up, 0, 0));
    assert_true(qsim_ref_covers(lo, 0, 0));
    /* a vertical edge x = 1.5 shared left/right: the pixel centre goes to the right one */
    qs_pt_q4 lf[3] = {pth(0, 0), pth(3, 0), pth(3, 8)};
    qs_pt_q4 rt[3] = {pth(3, 0), pth(8, 0), pth(3, 8)};
    assert_false(qsim_ref_covers(lf, 1, 0));
    assert_true(qsim_ref_covers(rt, 1, 0));
    /* a centre exactly on a vertex shared by a fan of 4 triangles around it: covered once */
    qs_pt_q4 c = pth(5, 5);
    qs_pt_q4 ring[4] = {pth(1, 1), pth(9, 1), pth(9, 9), pth(1, 9)};
    int hits = 0;
    for (int k = 0; k < 4; k++) {
        qs_pt_q4 v[3] = {c, ring[k], ring[(k + 1) % 4]};
        hits += qsim_ref_covers(v, 2, 2);
    }
    assert_int_equal(hits, 1);
}

/* Jittered grid meshes (vertices often exactly on pixel centres, random diagonals, windings
 * and vertex order) covering the viewport: every pixel exactly once. */
static void test_mesh_covers_exactly_once(void **state)
{
    (void)state;
    const int w = 64, h = 48, K = w / 2 + 3, L = h / 2 + 3;
    static qs_pt_q4 g[40][40];
    for (int seed = 0; seed < 60; seed++) {
        uint16_t *cov = cover_new(w, h);
        for (int k = 0; k < K; k++)
            for (int l = 0; l < L; l++) {
                int32_t x = 8 + 32 * (k - 1), y = 8 + 32 * (l - 1);
                if (rnd() & 1) {
                    x += rnd_in(-6, 6);
                    y += rnd_in(-6, 6);
                }
                g[k][l] = pt(x, y);
            }
        long total = 0;
        for (int k = 0; k + 1 < K; k++)
            for (int l = 0; l + 1 < L; l++) {
                qs_pt_q4 a = g[k][l], b = g[k + 1][l], c = g[k + 1][l + 1], d = g[k][l + 1];
                qs_pt_q4 t[2][3];
                if (rnd() & 1) {
                    qs_pt_q4 t0[3] = {a, b, c}, t1[3] = {a, c, d};
                    memcpy(t[0], t0, sizeof t0);
                    memcpy(t[1], t1, sizeof t1);
                } else {
                    qs_pt_q4 t0[3] = {a, b, d}, t1[3] = {b, c, d};
                    memcpy(t[0], t0, sizeof t0);
                    memcpy(t[1], t1, sizeof t1);
                }
                for (int m = 0; m < 2; m++) {
                    int r = (int)(rnd() % 3);
                    bool flip = rnd() & 1;
                    qs_pt_q4 v[3];
                    for (int q = 0; q < 3; q++)
                        v[q] = t[m][(r + (flip ? 3 - q : q)) % 3];
                    long n = qsim_ref_cover_tri(v, w, h, cov);
                    assert_true(n >= 0);
                    total += n;
                }
            }
        assert_int_equal(total, w * h);
        for (int i = 0; i < w * h; i++)
            assert_int_equal(cov[i], 1);
        free(cov);
    }
}

/* Fans of long thin triangles around a point inside the viewport, rim far outside: edges of
 * every slope through the viewport, each pixel exactly once. */
static void test_fan_covers_exactly_once(void **state)
{
    (void)state;
    const int w = 97, h = 61;
    for (int seed = 0; seed < 40; seed++) {
        uint16_t *cov = cover_new(w, h);
        int m = rnd_in(6, 24);
        int32_t cx = rnd_in(0, w * 16 - 1), cy = rnd_in(0, h * 16 - 1);
        if (seed % 3 == 0) { /* centre exactly on a pixel centre */
            cx = (cx & ~15) | 8;
            cy = (cy & ~15) | 8;
        }
        qs_pt_q4 c = pt(cx, cy);
        qs_pt_q4 rim[24];
        for (int k = 0; k < m; k++) {
            double a = (k + 0.1 + 0.8 * (rnd() / 4294967296.0)) * 2.0 * PI / m;
            double r = 3000.0 * 16.0;
            rim[k] = pt(cx + (int32_t)lround(r * cos(a)), cy + (int32_t)lround(r * sin(a)));
        }
        long total = 0;
        for (int k = 0; k < m; k++) {
            qs_pt_q4 v[3] = {c, rim[k], rim[(k + 1) % m]};
            if (rnd() & 1) {
                qs_pt_q4 t = v[1];
                v[1] = v[2];
                v[2] = t;
            }
            total += qsim_ref_cover_tri(v, w, h, cov);
        }
        assert_int_equal(total, w * h);
        for (int i = 0; i < w * h; i++)
            assert_int_equal(cov[i], 1);
        free(cov);
    }
}

static void test_zero_area(void **state)
{
    (void)state;
    uint16_t *cov = cover_new(32, 32);
    assert_int_equal(cover3(pth(1, 1), pth(1, 1), pth(1, 1), 32, 32, cov), 0);
    assert_int_equal(cover3(pth(1, 1), pth(21, 1), pth(41, 1), 32, 32, cov), 0); /* on centres */
    assert_int_equal(cover3(pth(1, 1), pth(11, 11), pth(31, 31), 32, 32, cov), 0);
    assert_int_equal(cover3(pt(3, 7), pt(3 + 100, 7 + 300), pt(3 - 50, 7 - 150), 32, 32, cov), 0);
    assert_int_equal(cover3(pt(-QS_COORD_MAX_Q4, -QS_COORD_MAX_Q4), pt(0, 0),
                            pt(QS_COORD_MAX_Q4, QS_COORD_MAX_Q4), 32, 32, cov), 0);
    for (int i = 0; i < 32 * 32; i++)
        assert_int_equal(cov[i], 0);
    qs_pt_q4 v[3] = {pth(1, 1), pth(11, 11), pth(31, 31)};
    assert_false(qsim_ref_covers(v, 5, 5));
    free(cov);
}

/* All 6 vertex orders (3 of each winding) give the same pixels, for random triangles. */
static void test_windings_equal(void **state)
{
    (void)state;
    static const int perm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    const int w = 40, h = 30;
    for (int it = 0; it < 300; it++) {
        qs_pt_q4 v[3];
        for (int k = 0; k < 3; k++) {
            v[k] = pt(rnd_in(-200, w * 16 + 200), rnd_in(-200, h * 16 + 200));
            if (it % 2) /* snap to the half-pixel grid: many exact ties */
                v[k] = pt(v[k].x_q4 & ~7, v[k].y_q4 & ~7);
        }
        uint16_t *ref = cover_new(w, h);
        long n0 = qsim_ref_cover_tri(v, w, h, ref);
        for (int p = 1; p < 6; p++) {
            qs_pt_q4 u[3] = {v[perm[p][0]], v[perm[p][1]], v[perm[p][2]]};
            uint16_t *cov = cover_new(w, h);
            assert_int_equal(qsim_ref_cover_tri(u, w, h, cov), n0);
            assert_memory_equal(cov, ref, (size_t)w * h * sizeof *cov);
            /* the per-pixel predicate agrees */
            for (int j = 0; j < h; j++)
                for (int i = 0; i < w; i++)
                    assert_int_equal(qsim_ref_covers(u, i, j), ref[j * w + i] != 0);
            free(cov);
        }
        free(ref);
    }
}

/* Triangles reaching +-32767 px clipped to a 2048 x 2048 viewport. */
static void test_huge_clipped(void **state)
{
    (void)state;
    const int n = 2048;
    const int32_t M = QS_COORD_MAX_Q4;
    uint16_t *cov = cover_new(n, n);
    /* split along the diagonal y = x (through every pixel centre (i+.5, i+.5)): the upper
     * right triangle has it as its left edge, so it gets the diagonal pixels */
    assert_int_equal(cover3(pt(-M, -M), pt(M, -M), pt(M, M), n, n, cov), (long)n * (n + 1) / 2);
    assert_int_equal(cover3(pt(-M, -M), pt(M, M), pt(-M, M), n, n, cov), (long)n * (n - 1) / 2);
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i += 37)
            assert_int_equal(cov[j * n + i], 1);
    assert_int_equal(cov[5 * n + 5], 1);
    assert_true(qsim_ref_covers((qs_pt_q4[3]){pt(-M, -M), pt(M, -M), pt(M, M)}, 1000, 1000));
    assert_false(qsim_ref_covers((qs_pt_q4[3]){pt(-M, -M), pt(M, M), pt(-M, M)}, 1000, 1000));
    /* one triangle covering everything; one entirely outside */
    memset(cov, 0, (size_t)n * n * sizeof *cov);
    assert_int_equal(cover3(pt(-M, -M), pt(M, -M), pt(-M, M), n, n, cov) +
                         cover3(pt(M, -M), pt(M, M), pt(-M, M), n, n, cov),
                     (long)n * n);
    assert_int_equal(cover3(pt(-M, -M), pt(-16, -M), pt(-M, M), n, n, cov), 0);
    assert_int_equal(cov[0], 1);
    assert_int_equal(cov[n * n - 1], 1);
    /* out of range */
    assert_int_equal(cover3(pt(-M - 1, 0), pt(16, 0), pt(0, 16), n, n, cov), -1);
    assert_int_equal(cover3(pt(0, 0), pt(16, M + 1), pt(0, 16), n, n, cov), -1);
    assert_int_equal(cover3(pt(0, 0), pt(16, 0), pt(0, 16), 0, n, cov), -1);
    free(cov);
}

/* ---- lighting ------------------------------------------------------------------------------- */

static const qsim_ref_material mat_default = {0.2, 0.8, 0.5, 32, {255, 255, 255}};

static void test_light_spot_values(void **state)
{
    (void)state;
    double l[3], v[3], hh[3], out[3];
    const int32_t z[3] = {0, 0, 7}, x[3] = {-123456, 0, 0}, zz[3] = {0, 0, 65536};
    assert_int_equal(qsim_ref_dirs(z, zz, l, v, hh), 0);
    NEAR(l[2], 1.0, 1e-15);
    NEAR(hh[2], 1.0, 1e-15);
    /* N = L = V: 0.2 + 0.8 + 0.5 clamps to 1 */
    qsim_ref_shade(&mat_default, l, hh, (double[3]){0, 0, 1}, out);
    NEAR(out[0], 255.0, 1e-12);
    /* colour (100, 0, 0): 100/255 + 0.5 -> 227.5; 0 + 0.5 -> 127.5 */
    qsim_ref_material m = mat_default;
    m.rgb[0] = 100;
    m.rgb[1] = 0;
    m.rgb[2] = 0;
    qsim_ref_shade(&m, l, hh, (double[3]){0, 0, 3}, out);
    NEAR(out[0], 227.5, 1e-9);
    NEAR(out[1], 127.5, 1e-9);
    /* N at 45 degrees: N.L = N.H = 0.70710678; 0.7071^32 = 2^-16.
     * 255 * (0.2 + 0.8 * 0.7071067811865476 + 0.5 / 65536) = 195.25172885766 */
    qsim_ref_shade(&mat_default, l, hh, (double[3]){1, 0, 1}, out);
    NEAR(out[1], 195.25172885766, 1e-8);
    /* back-facing and zero normals: ambient only 0.2 * 255 = 51 */
    qsim_ref_shade(&mat_default, l, hh, (double[3]){0, 0, -1}, out);
    NEAR(out[2], 51.0, 1e-12);
    qsim_ref_shade(&mat_default, l, hh, (double[3]){0, 0, 0}, out);
    NEAR(out[0], 51.0, 1e-12);
    qsim_ref_shade(&mat_default, l, hh, (double[3]){1e-10, 0, 0}, out);
    NEAR(out[0], 51.0, 1e-12);
    /* light along -x (l_dir (-123456, 0, 0)), view +z: H = (-1, 0, 1)/sqrt 2; N = +z:
     * N.L = 0, N.H = 0.7071: 51 + 127.5 * 2^-16 = 51.0019454956 */
    assert_int_equal(qsim_ref_dirs(x, z, l, v, hh), 0);
    NEAR(hh[0], -SQRT1_2, 1e-15);
    qsim_ref_shade(&mat_default, l, hh, (double[3]){0, 0, 1}, out);
    NEAR(out[0], 51.00194549560547, 1e-9);
    /* degenerate directions */
    const int32_t zero[3] = {0, 0, 0}, mz[3] = {0, 0, -3};
    assert_int_equal(qsim_ref_dirs(zero, z, l, v, hh), -1);
    assert_int_equal(qsim_ref_dirs(z, zero, l, v, hh), -1);
    assert_int_equal(qsim_ref_dirs(mz, z, l, v, hh), -1);
}

/* ---- rendering --------------------------------------------------------------------------------- */

static qs_cmd c_viewport(uint16_t w, uint16_t h)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_VIEWPORT;
    c.u.viewport.w = w;
    c.u.viewport.h = h;
    return c;
}
static qs_cmd c_method(qs_method m)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_METHOD;
    c.u.method = m;
    return c;
}
static qs_cmd c_rgb(qs_cmd_type t, uint8_t r, uint8_t g, uint8_t b)
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = t;
    c.u.rgb[0] = r;
    c.u.rgb[1] = g;
    c.u.rgb[2] = b;
    return c;
}
static qs_cmd c_tri(qs_pt_q4 a, qs_pt_q4 b, qs_pt_q4 d, const uint8_t col[3][3])
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_TRI;
    c.u.tri[0].p = a;
    c.u.tri[1].p = b;
    c.u.tri[2].p = d;
    for (int k = 0; k < 3; k++)
        memcpy(c.u.tri[k].rgb, col[k], 3);
    return c;
}
static qs_cmd c_ptri(qs_pt_q4 a, qs_pt_q4 b, qs_pt_q4 d, const int16_t n[3][3])
{
    qs_cmd c;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_PTRI;
    c.u.ptri[0].p = a;
    c.u.ptri[1].p = b;
    c.u.ptri[2].p = d;
    for (int k = 0; k < 3; k++)
        for (int q = 0; q < 3; q++)
            c.u.ptri[k].n[q] = n[k][q];
    return c;
}

static const double *px(const qsim_ref_image *img, int i, int j)
{
    return &img->rgb[((size_t)j * (size_t)img->w + (size_t)i) * 3];
}

static void test_defaults(void **state)
{
    (void)state;
    qsim_ref_state st;
    char err[128];
    assert_int_equal(qsim_ref_init(&st, QSIM_REF_TRUTH, err, sizeof err), 0);
    assert_int_equal(st.img.w, 320);
    assert_int_equal(st.img.h, 240);
    assert_int_equal(st.img.fmt, QS_FMT_RGB888);
    assert_int_equal(st.method, QS_METHOD_GOURAUD_INCR);
    NEAR(st.mat.ka, 0.2, 0);
    NEAR(st.mat.kd, 0.8, 0);
    NEAR(st.mat.ks, 0.5, 0);
    assert_int_equal(st.mat.n, 32);
    assert_int_equal(st.mat.rgb[1], 255);
    NEAR(st.l[2], 1.0, 0);
    NEAR(st.h[2], 1.0, 0);
    for (int i = 0; i < 320 * 240 * 3; i++)
        assert_true(st.img.rgb[i] == 0.0);
    qsim_ref_state_free(&st);

    qsim_ref_image img;
    assert_int_equal(qsim_ref_render(NULL, 0, QSIM_REF_METHOD, &img, err, sizeof err), 0);
    assert_int_equal(img.w * img.h, 320 * 240);
    assert_int_equal(img.cover[0], 0);
    qsim_ref_free(&img);
    assert_null(img.rgb);
}

/* Colour triangles: exact barycentric values at pixel centres; flat (METHOD) = mean. */
static void test_tri_values(void **state)
{
    (void)state;
    static const uint8_t col[3][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
    qs_cmd cmds[3] = {c_viewport(16, 16), c_method(QS_METHOD_GOURAUD),
                      c_tri(pth(1, 1), pth(17, 1), pth(1, 17), col)};
    qsim_ref_image img;
    char err[128];
    for (int model = 0; model < 2; model++) {
        assert_int_equal(qsim_ref_render(cmds, 3, (qsim_ref_model)model, &img, err, sizeof err), 0);
        NEAR(px(&img, 0, 0)[0], 255.0, 1e-12);
        NEAR(px(&img, 0, 0)[1], 0.0, 1e-12);
        NEAR(px(&img, 4, 0)[0], 127.5, 1e-12); /* edge midpoint */
        NEAR(px(&img, 4, 0)[1], 127.5, 1e-12);
        NEAR(px(&img, 2, 2)[0], 127.5, 1e-12); /* weights 1/2, 1/4, 1/4 */
        NEAR(px(&img, 2, 2)[1], 63.75, 1e-12);
        NEAR(px(&img, 2, 2)[2], 63.75, 1e-12);
        NEAR(px(&img, 8, 0)[1], 0.0, 1e-12); /* (8.5, .5) is on the right edge: not covered */
        assert_int_equal(img.cover[8], 0);
        assert_int_equal(img.cover[7], 1);
        qsim_ref_free(&img);
    }
    cmds[1] = c_method(QS_METHOD_FLAT);
    assert_int_equal(qsim_ref_render(cmds, 3, QSIM_REF_METHOD, &img, err, sizeof err), 0);
    for (int j = 0; j < 16; j++)
        for (int i = 0; i < 16; i++)
            if (img.cover[j * 16 + i])
                NEAR(px(&img, i, j)[2], 85.0, 1e-12);
    qsim_ref_free(&img);
    assert_int_equal(qsim_ref_render(cmds, 3, QSIM_REF_TRUTH, &img, err, sizeof err), 0);
    NEAR(px(&img, 2, 2)[0], 127.5, 1e-12); /* TRUTH interpolates even under flat */
    qsim_ref_free(&img);
    /* a Phong-family method refuses colour triangles, as the executor does */
    cmds[1] = c_method(QS_METHOD_PHONG);
    assert_int_equal(qsim_ref_render(cmds, 3, QSIM_REF_TRUTH, &img, err, sizeof err), 1);
    assert_non_null(strstr(err, "TRI"));
    assert_non_null(strstr(err, "QS_EINVAL"));
    assert_int_equal(img.cover[0], 0);
    qsim_ref_free(&img);
}

/* Lit triangles: raw normals interpolated then normalized (Phong/TRUTH), vertex lighting
 * interpolated (Gouraud), lighting of the normalized mean normal (flat). */
static void test_ptri_models(void **state)
{
    (void)state;
    /* vertices (.5,.5) (4.5,.5) (.5,4.5); pixel (2, 0) is the midpoint of edge 0-1 (top) */
    static const int16_t nrm[3][3] = {{0, 0, 8192}, {16384, 0, 0}, {0, 0, 16384}};
    qs_cmd cmds[3] = {c_viewport(8, 8), c_method(QS_METHOD_GOURAUD),
                      c_ptri(pth(1, 1), pth(9, 1), pth(1, 9), nrm)};
    qsim_ref_image img;
    char err[128];
    /* TRUTH: N = (0.5, 0, 0.25) -> N.L = N.H = 1/sqrt 5;
     * 255 * (0.2 + 0.8 / sqrt 5) + 127.5 * 5^-16 = 142.231573482827 */
    const double phong_mid = 142.231573482827;
    assert_int_equal(qsim_ref_render(cmds, 3, QSIM_REF_TRUTH, &img, err, sizeof err), 0);
    NEAR(px(&img, 2, 0)[0], phong_mid, 1e-9);
    NEAR(px(&img, 0, 0)[0], 255.0, 1e-12); /* vertex 0: (0,0,0.5) normalized -> clamps */
    qsim_ref_free(&img);
    /* Gouraud: vertex 0 -> 255 (clamped), vertex 1 (N.L = N.H = 0) -> 51: midpoint 153 */
    assert_int_equal(qsim_ref_render(cmds, 3, QSIM_REF_METHOD, &img, err, sizeof err), 0);
    NEAR(px(&img, 2, 0)[1], 153.0, 1e-12);
    NEAR(px(&img, 1, 0)[1], 255.0 * 0.75 + 51.0 * 0.25, 1e-12);
    qsim_ref_free(&img);
    cmds[1] = c_method(QS_METHOD_GOURAUD_INCR);
    assert_int_equal(qsim_ref_render(cmds, 3, QSIM_REF_METHOD, &img, err, sizeof err), 0);
    NEAR(px(&img, 2, 0)[1], 153.0, 1e-12);
    qsim_ref_free(&img);
    /* Phong METHOD = TRUTH */
    cmds[1] = c_method(QS_METHOD_PHONG);
    assert_int_equal(qsim_ref_render(cmds, 3, QSIM_REF_METHOD, &img, err, sizeof err), 0);
    NEAR(px(&img, 2, 0)[2], phong_mid, 1e-9);
    qsim_ref_free(&img);
    /* flat: mean of (0,0,1) (1,0,0) (0,0,1) -> (1,0,2)/sqrt 5: N.L = N.H = 2/sqrt 5,
     * (2/sqrt 5)^32 = 0.8^16 = 0.0281474976710656;
     * 255 * (0.2 + 0.8 * 0.894427190999916 + 0.5 * 0.0281474976710656) = 237.051952961 */
    cmds[1] = c_method(QS_METHOD_FLAT);
    assert_int_equal(qsim_ref_render(cmds, 3, QSIM_REF_METHOD, &img, err, sizeof err), 0);
    int n = 0;
    for (int i = 0; i < 64; i++)
        if (img.cover[i]) {
            NEAR(img.rgb[3 * i], 237.05195296, 1e-7);
            n++;
        }
    assert_int_equal(n, 10); /* rows 0..3 hold 4, 3, 2, 1 pixels */
    qsim_ref_free(&img);
    /* zero normals: ambient only, in every model */
    static const int16_t zn[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int m = 0; m < (int)QS_METHOD_COUNT; m++) {
        qs_cmd z[4] = {c_viewport(8, 8), c_method((qs_method)m),
                       c_rgb(QS_CMD_COLOR, 100, 50, 0), c_ptri(pth(1, 1), pth(9, 1), pth(1, 9), zn)};
        assert_int_equal(qsim_ref_render(z, 4, QSIM_REF_METHOD, &img, err, sizeof err), 0);
        NEAR(px(&img, 1, 1)[0], 20.0, 1e-12);
        NEAR(px(&img, 1, 1)[1], 10.0, 1e-12);
        qsim_ref_free(&img);
    }
}

/* Reordering the vertices (with their attributes) of a triangle, either winding, changes no
 * value in any model or method. */
static void test_vertex_order_invariance(void **state)
{
    (void)state;
    static const int perm[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
    char err[128];
    for (int it = 0; it < 40; it++) {
        qs_method m = (qs_method)(it % (int)QS_METHOD_COUNT);
        qsim_ref_model model = (qsim_ref_model)((it / 4) % 2);
        bool lit = (it / 8) % 2 || qs_method_is_phong_family(m);
        qs_pt_q4 p[3];
        uint8_t col[3][3];
        int16_t nrm[3][3];
        for (int k = 0; k < 3; k++) {
            p[k] = pt(rnd_in(-100, 24 * 16 + 100), rnd_in(-100, 20 * 16 + 100));
            for (int c = 0; c < 3; c++) {
                col[k][c] = (uint8_t)rnd();
                nrm[k][c] = (int16_t)rnd_in(-20000, 20000);
            }
        }
        qsim_ref_image ref;
        for (int q = 0; q < 6; q++) {
            const int *o = perm[q];
            uint8_t pc[3][3];
            int16_t pn[3][3];
            for (int k = 0; k < 3; k++) {
                memcpy(pc[k], col[o[k]], 3);
                memcpy(pn[k], nrm[o[k]], sizeof pn[k]);
            }
            qs_cmd cmds[3] = {c_viewport(24, 20), c_method(m),
                              lit ? c_ptri(p[o[0]], p[o[1]], p[o[2]], pn)
                                  : c_tri(p[o[0]], p[o[1]], p[o[2]], pc)};
            qsim_ref_image img;
            assert_int_equal(qsim_ref_render(cmds, 3, model, &img, err, sizeof err), 0);
            if (q == 0) {
                ref = img;
                continue;
            }
            assert_memory_equal(img.cover, ref.cover, 24 * 20 * sizeof *img.cover);
            for (int i = 0; i < 24 * 20 * 3; i++)
                NEAR(img.rgb[i], ref.rgb[i], 1e-9);
            qsim_ref_free(&img);
        }
        qsim_ref_free(&ref);
    }
}

/* Command semantics: MATERIAL scale, COLOR, LIGHT, CLEAR, VIEWPORT, FORMAT, rejections. */
static void test_commands(void **state)
{
    (void)state;
    qsim_ref_state st;
    char err[128];
    assert_int_equal(qsim_ref_init(&st, QSIM_REF_TRUTH, err, sizeof err), 0);
    qs_cmd c = c_viewport(10, 5);
    assert_int_equal(qsim_ref_apply(&st, &c, err, sizeof err), QS_OK);
    assert_int_equal(st.img.w, 10);
    assert_int_equal(st.img.h, 5);
    c = c_rgb(QS_CMD_CLEAR, 1, 2, 3);
    assert_int_equal(qsim_ref_apply(&st, &c, err, sizeof err), QS_OK);
    NEAR(st.img.rgb[3 * 49 + 2], 3.0, 0);
    /* ka = 1, kd = ks = 0: out = C exactly */
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_MATERIAL;
    c.u.material.ka = 65536;
    c.u.material.n = 1;
    assert_int_equal(qsim_ref_apply(&st, &c, err, sizeof err), QS_OK);
    c = c_rgb(QS_CMD_COLOR, 10, 20, 30);
    assert_int_equal(qsim_ref_apply(&st, &c, err, sizeof err), QS_OK);
    static const int16_t up[3][3] = {{0, 0, 16384}, {0, 0, 16384}, {0, 0, 16384}};
    c = c_ptri(pth(0, 0), pth(20, 0), pth(0, 10), up);
    assert_int_equal(qsim_ref_apply(&st, &c, err, sizeof err), QS_OK);
    NEAR(px(&st.img, 1, 1)[0], 10.0, 1e-12);
    NEAR(px(&st.img, 1, 1)[2], 30.0, 1e-12);
    assert_int_equal(st.img.cover[1 * 10 + 1], 1);
    assert_int_equal(st.tris_drawn, 1);
    /* LIGHT scale-free: (0, 0, 5) is the default direction */
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_LIGHT;
    c.u.dir[0] = 3;
    c.u.dir[2] = 4;
    assert_int_equal(qsim_ref_apply(&st, &c, err, sizeof err), QS_OK);
    NEAR(st.l[0], 0.6, 1e-15);
    NEAR(st.l[2], 0.8, 1e-15);
    /* FORMAT sets the format and clears black, as the executor */
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_FORMAT;
    c.u.format = QS_FMT_RGB565_BE;
    assert_int_equal(qsim_ref_apply(&st, &c, err, sizeof err), QS_OK);
    assert_int_equal(st.img.fmt, QS_FMT_RGB565_BE);
    NEAR(px(&st.img, 1, 1)[0], 0.0, 0);
    assert_int_equal(st.img.cover[11], 0);

    /* rejections: nothing changes */
    uint32_t failed = st.cmds_failed;
    qs_cmd bad[12];
    qs_err want[12];
    int nb = 0;
    bad[nb] = c_viewport(0, 5), want[nb++] = QS_ERANGE;
    bad[nb] = c_viewport(2049, 5), want[nb++] = QS_ERANGE;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_FORMAT;
    c.u.format = QS_FMT_COUNT;
    bad[nb] = c, want[nb++] = QS_EINVAL;
    bad[nb] = c_method(QS_METHOD_COUNT), want[nb++] = QS_EINVAL;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_LIGHT;
    bad[nb] = c, want[nb++] = QS_EDEGEN; /* zero */
    c.u.dir[2] = -1;
    bad[nb] = c, want[nb++] = QS_EDEGEN; /* L = -V */
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_MATERIAL;
    c.u.material.ks = 65537;
    c.u.material.n = 5;
    bad[nb] = c, want[nb++] = QS_ERANGE;
    c.u.material.ks = 0;
    c.u.material.n = 0;
    bad[nb] = c, want[nb++] = QS_ERANGE;
    c.u.material.n = 1001;
    bad[nb] = c, want[nb++] = QS_ERANGE;
    bad[nb] = c_ptri(pt(QS_COORD_MAX_Q4 + 1, 0), pth(20, 0), pth(0, 10), up), want[nb++] = QS_ERANGE;
    memset(&c, 0, sizeof c);
    c.type = QS_CMD_COUNT;
    bad[nb] = c, want[nb++] = QS_EINVAL;
    double l0 = st.l[0];
    for (int k = 0; k < nb; k++) {
        err[0] = '\0';
        assert_int_equal(qsim_ref_apply(&st, &bad[k], err, sizeof err), want[k]);
        assert_true(strlen(err) > 0);
    }
    assert_int_equal(st.cmds_failed, failed + (uint32_t)nb);
    assert_int_equal(st.img.w, 10);
    assert_int_equal(st.img.fmt, QS_FMT_RGB565_BE);
    NEAR(st.l[0], l0, 0);
    assert_int_equal(st.mat.n, 1);
    assert_int_equal(st.tris_drawn, 1);
    qsim_ref_state_free(&st);

    /* render counts rejected commands and reports the first */
    qs_cmd list[3] = {c_viewport(4, 4), c_viewport(0, 0), c_method(QS_METHOD_COUNT)};
    qsim_ref_image img;
    assert_int_equal(qsim_ref_render(list, 3, QSIM_REF_TRUTH, &img, err, sizeof err), 2);
    assert_non_null(strstr(err, "cmd 1"));
    assert_int_equal(img.w, 4);
    qsim_ref_free(&img);
    assert_int_equal(qsim_ref_render(NULL, 1, QSIM_REF_TRUTH, &img, err, sizeof err), -1);
}

/* Quantization goes through qs_px_pack_q8 with Q8.8 = lround(v * 256). */
static void test_to_fb(void **state)
{
    (void)state;
    static const uint8_t col[3][3] = {{255, 0, 10}, {0, 255, 200}, {30, 40, 255}};
    for (int f = 0; f < (int)QS_FMT_COUNT; f++) {
        qs_cmd cmds[4] = {c_viewport(12, 9), {0}, c_rgb(QS_CMD_CLEAR, 7, 99, 200),
                          c_tri(pth(1, 1), pth(23, 3), pth(3, 17), col)};
        cmds[1].type = QS_CMD_FORMAT;
        cmds[1].u.format = (qs_format)f;
        qsim_ref_image img;
        char err[128];
        assert_int_equal(qsim_ref_render(cmds, 4, QSIM_REF_TRUTH, &img, err, sizeof err), 0);
        uint32_t bpp = qs_fb_bytes_per_px((qs_format)f);
        for (int dither = 0; dither < 2; dither++) {
            uint8_t buf[12 * 9 * 3 + 64];
            qs_fb fb;
            /* a band of rows 2..6 with a padded pitch */
            uint32_t pitch = 12 * bpp + 5;
            assert_int_equal(qs_fb_init(&fb, buf, sizeof buf, (qs_format)f, 12, 9, 2, 5, pitch),
                             QS_OK);
            assert_int_equal(qsim_ref_to_fb(&img, dither != 0, &fb), 0);
            int covered = 0;
            for (int y = 2; y < 7; y++)
                for (int x = 0; x < 12; x++) {
                    const double *v = px(&img, x, y);
                    bool cov = img.cover[y * 12 + x] != 0;
                    covered += cov;
                    uint8_t want[3];
                    qs_px_pack_q8((qs_format)f, dither && cov, (uint16_t)x, (uint16_t)y,
                                  (uint32_t)lround(v[0] * 256), (uint32_t)lround(v[1] * 256),
                                  (uint32_t)lround(v[2] * 256), want);
                    assert_memory_equal(buf + (size_t)(y - 2) * pitch + (size_t)x * bpp, want,
                                        bpp);
                }
            assert_true(covered > 10);
            if (f == QS_FMT_RGB888) {
                uint8_t rgb[3];
                assert_int_equal(qs_fb_get_rgb888(&fb, 0, 2, rgb), QS_OK);
                assert_int_equal(rgb[1], 99); /* clear colour (row 2, col 0 uncovered) */
            }
        }
        /* mismatching fb */
        uint8_t big[16 * 9 * 3];
        qs_fb fb;
        assert_int_equal(qs_fb_init(&fb, big, sizeof big, (qs_format)f, 16, 9, 0, 9, 0), QS_OK);
        assert_int_equal(qsim_ref_to_fb(&img, false, &fb), -1);
        qsim_ref_free(&img);
    }
}

/* ---- metrics ----------------------------------------------------------------------------------- */

static void test_metrics(void **state)
{
    (void)state;
    enum { W = 5, H = 4, N = W * H };
    uint8_t a[N * 3], b[N * 3];
    uint16_t cov[N] = {0};
    memset(a, 10, sizeof a);
    memset(b, 10, sizeof b);
    qsim_metrics m;
    assert_int_equal(qsim_metrics_rgb8(a, b, W, H, NULL, &m), 0);
    assert_int_equal(m.all.max_abs, 0);
    assert_true(isinf(m.all.psnr_db) && m.all.psnr_db > 0);
    assert_int_equal(m.has_cover, 0);
    b[3 * 2 + 1] = 13;  /* pixel 2: off by 3 */
    b[3 * 7 + 0] = 4;   /* pixel 7: off by 6 */
    b[3 * 7 + 2] = 11;  /* and 1 */
    b[3 * 9 + 2] = 11;  /* pixel 9: off by 1 only */
    cov[7] = 2;
    cov[9] = 1;
    cov[0] = 1;
    assert_int_equal(qsim_metrics_rgb8(a, b, W, H, cov, &m), 0);
    assert_int_equal(m.all.n_px, N);
    assert_int_equal(m.all.max_abs, 6);
    NEAR(m.all.mean_abs, (3.0 + 6 + 1 + 1) / (3.0 * N), 1e-12);
    NEAR(m.all.psnr_db, 10.0 * log10(255.0 * 255.0 / ((9.0 + 36 + 1 + 1) / (3.0 * N))), 1e-9);
    assert_int_equal(m.all.n_over1, 2);
    assert_int_equal(m.all.n_over4, 1);
    assert_int_equal(m.has_cover, 1);
    assert_int_equal(m.covered.n_px, 3);
    assert_int_equal(m.covered.max_abs, 6);
    NEAR(m.covered.mean_abs, 8.0 / 9.0, 1e-12);
    NEAR(m.covered.psnr_db, 10.0 * log10(255.0 * 255.0 / (38.0 / 9.0)), 1e-9);
    assert_int_equal(m.covered.n_over1, 1);
    assert_int_equal(m.covered.n_over4, 1);
    /* worst case: 0 vs 255 everywhere -> 0 dB */
    memset(a, 0, sizeof a);
    memset(b, 255, sizeof b);
    assert_int_equal(qsim_metrics_rgb8(a, b, W, H, NULL, &m), 0);
    NEAR(m.all.psnr_db, 0.0, 1e-12);
    NEAR(m.all.mean_abs, 255.0, 0);
    assert_int_equal(m.all.n_over4, N);
    assert_int_equal(qsim_metrics_rgb8(NULL, b, W, H, NULL, &m), -1);
    /* printing: one line */
    char line[512] = {0};
    FILE *f = tmpfile();
    assert_non_null(f);
    assert_int_equal(qsim_metrics_rgb8(a, b, W, H, cov, &m), 0);
    qsim_metrics_print(f, "test", &m);
    rewind(f);
    assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    assert_non_null(strstr(line, "test: max 255"));
    assert_non_null(strstr(line, "covered:"));
    assert_non_null(strchr(line, '\n'));
}

/* ---- image files --------------------------------------------------------------------------------- */

static char tmpdir[64];

static void tmp_path(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmpdir, name);
}

static void test_image_round_trip(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/qsim_test_ref_XXXXXX");
    assert_non_null(mkdtemp(tmpdir));
    enum { W = 37, H = 23 };
    static uint8_t rgb[W * H * 3];
    for (size_t i = 0; i < sizeof rgb; i++)
        rgb[i] = (uint8_t)rnd();
    char path[128], err[256];
    static const char *const names[] = {"a.png", "b.ppm", "C.PNG"};
    for (int k = 0; k < 3; k++) {
        tmp_path(path, sizeof path, names[k]);
        assert_int_equal(qsim_image_write_rgb8(path, rgb, W, H, err, sizeof err), 0);
        uint8_t *back = NULL;
        int w = 0, h = 0;
        assert_int_equal(qsim_image_read_rgb8(path, &back, &w, &h, err, sizeof err), 0);
        assert_int_equal(w, W);
        assert_int_equal(h, H);
        assert_memory_equal(back, rgb, sizeof rgb);
        free(back);
        assert_int_equal(remove(path), 0);
    }
    /* grey: PGM header + data; grey PNG reads back as R = G = B */
    uint8_t g[W * H];
    uint16_t cnt[W * H];
    for (int i = 0; i < W * H; i++) {
        g[i] = (uint8_t)i;
        cnt[i] = (uint16_t)(i * 3);
    }
    tmp_path(path, sizeof path, "g.png");
    assert_int_equal(qsim_image_write_gray8(path, g, W, H, err, sizeof err), 0);
    uint8_t *back = NULL;
    int w, h;
    assert_int_equal(qsim_image_read_rgb8(path, &back, &w, &h, err, sizeof err), 0);
    for (int i = 0; i < W * H; i++)
        assert_true(back[3 * i] == g[i] && back[3 * i + 2] == g[i]);
    free(back);
    remove(path);
    tmp_path(path, sizeof path, "c.pgm");
    assert_int_equal(qsim_image_write_counts(path, cnt, W, H, err, sizeof err), 0);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char hdr[32] = {0};
    assert_non_null(fgets(hdr, sizeof hdr, f));
    assert_string_equal(hdr, "P5\n");
    assert_non_null(fgets(hdr, sizeof hdr, f));
    assert_string_equal(hdr, "37 23\n");
    assert_non_null(fgets(hdr, sizeof hdr, f));
    assert_string_equal(hdr, "255\n");
    uint8_t data[W * H];
    assert_int_equal(fread(data, 1, sizeof data, f), sizeof data);
    fclose(f);
    for (int i = 0; i < W * H; i++)
        assert_int_equal(data[i], cnt[i] > 255 ? 255 : cnt[i]);
    remove(path);

    /* fb helper: written image equals the fb read back */
    uint8_t fbuf[W * H * 2];
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, fbuf, sizeof fbuf, QS_FMT_RGB565_LE, W, H, 0, H, 0), QS_OK);
    for (size_t i = 0; i < sizeof fbuf; i++)
        fbuf[i] = (uint8_t)rnd();
    uint8_t expect[W * H * 3];
    assert_int_equal(qsim_fb_to_rgb8(&fb, expect), 0);
    tmp_path(path, sizeof path, "fb.ppm");
    assert_int_equal(qsim_image_write_fb(path, &fb, err, sizeof err), 0);
    assert_int_equal(qsim_image_read_rgb8(path, &back, &w, &h, err, sizeof err), 0);
    assert_memory_equal(back, expect, sizeof expect);
    free(back);
    remove(path);

    /* errors: unwritable path, unknown extension, garbage / truncated / missing input */
    err[0] = '\0';
    assert_int_equal(qsim_image_write_rgb8("/nonexistent-dir/x.png", rgb, W, H, err, sizeof err),
                     -1);
    assert_true(strlen(err) > 0);
    assert_int_equal(qsim_image_write_rgb8("/nonexistent-dir/x.ppm", rgb, W, H, err, sizeof err),
                     -1);
    assert_int_equal(qsim_image_write_gray8("/nonexistent-dir/x.pgm", g, W, H, err, sizeof err),
                     -1);
    tmp_path(path, sizeof path, "x.bmp");
    assert_int_equal(qsim_image_write_rgb8(path, rgb, W, H, err, sizeof err), -1);
    assert_int_equal(qsim_image_write_rgb8(path, rgb, 0, H, err, sizeof err), -1);
    assert_int_equal(access(path, F_OK), -1);
    tmp_path(path, sizeof path, "junk.png");
    f = fopen(path, "wb");
    assert_non_null(f);
    fputs("not an image at all", f);
    fclose(f);
    assert_int_equal(qsim_image_read_rgb8(path, &back, &w, &h, err, sizeof err), -1);
    /* truncated PNG and PPM */
    tmp_path(path, sizeof path, "t.png");
    assert_int_equal(qsim_image_write_rgb8(path, rgb, W, H, err, sizeof err), 0);
    assert_int_equal(truncate(path, 60), 0);
    err[0] = '\0';
    assert_int_equal(qsim_image_read_rgb8(path, &back, &w, &h, err, sizeof err), -1);
    assert_true(strlen(err) > 0);
    remove(path);
    tmp_path(path, sizeof path, "t.ppm");
    assert_int_equal(qsim_image_write_rgb8(path, rgb, W, H, err, sizeof err), 0);
    assert_int_equal(truncate(path, 100), 0);
    assert_int_equal(qsim_image_read_rgb8(path, &back, &w, &h, err, sizeof err), -1);
    remove(path);
    tmp_path(path, sizeof path, "junk.png");
    remove(path);
    assert_int_equal(qsim_image_read_rgb8(path, &back, &w, &h, err, sizeof err), -1);
    assert_int_equal(rmdir(tmpdir), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_square_at_pixel_centres),
        cmocka_unit_test(test_top_left_ties),
        cmocka_unit_test(test_mesh_covers_exactly_once),
        cmocka_unit_test(test_fan_covers_exactly_once),
        cmocka_unit_test(test_zero_area),
        cmocka_unit_test(test_windings_equal),
        cmocka_unit_test(test_huge_clipped),
        cmocka_unit_test(test_light_spot_values),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_tri_values),
        cmocka_unit_test(test_ptri_models),
        cmocka_unit_test(test_vertex_order_invariance),
        cmocka_unit_test(test_commands),
        cmocka_unit_test(test_to_fb),
        cmocka_unit_test(test_metrics),
        cmocka_unit_test(test_image_round_trip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
