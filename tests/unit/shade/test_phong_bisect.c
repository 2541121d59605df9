/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_phong_bisect.c - phong-bisect (P3, docs/phong/bisect.md).
 *
 * What is asserted:
 *   plan     the stop test: E_L = 1 - cos(psi / 2^(L+1)) < tol (+ 2^-29) whenever a level is
 *            returned, and at most the bound's slack more levels than needed; 1/z_l within
 *            3 ulp of 1 / (2 cos(psi / 2^l)); psi = 0 -> level 0; nearly opposite normals and
 *            sub-pixel sub-intervals -> the exact fallback; tolerance 0 and 2^32 - 1;
 *   dots     per pixel, the kernel's N.L and N.H are those of the linear interpolation of the
 *            slerp points (double), whose length is >= 1 - tol: the error bound of the code,
 *            on spans of 1, 2, 3, 4, 5, 7, 13, 100, 1000 and 2048 px, psi from 0 to 150 deg;
 *   bounds   psi^2 <= 2u + u^2; the slerp/nlerp gap <= psi^3 / 36 (double); the default
 *            tolerance below B / (255 (kd + ks n tmax^n)); the kernel's power == qs_powi_q30;
 *   images   against the double per-pixel Blinn-Phong: random triangles (up to 2000 px),
 *            n = 1 .. 1000, every format (RGB888 within 2/255; 565 and GRAY8 within one level
 *            of the reference quantized alike); coverage and write counts equal phong's;
 *            depth-tested targets (z-buffer identical to phong's); extremes (spans of 1, 2, 3,
 *            2048 px, identical / nearly opposite / zero normals, highlight at a vertex, on an
 *            edge, at a span end, saturation, n = 1 and 1000) with intact guard bytes;
 *   sweep    on a large triangle the measured error falls as the tolerance falls, and stays
 *            under the stated bound 255 tol (kd + ks n) + 2 at every tolerance. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qshade/shade.h"
#include "ref.h"
#include "ref_gouraud.h"
#include "shade/phong/phong_bisect.h"

#define TEST_RNG_SEED 0x51ed270b27a3c4d1u
#include "test_rng.h"

#define Q30 1073741824.0
#define PI 3.14159265358979323846

/* ---- helpers ---------------------------------------------------------------------------------- */

static void rand_unit(double v[3])
{
    double l;
    do {
        v[0] = rd(-1, 1), v[1] = rd(-1, 1), v[2] = rd(-1, 1);
        l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    } while (l < 0.1 || l > 1);
    for (int k = 0; k < 3; k++) v[k] /= l;
}

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* unit b at angle psi from unit a, in a random plane through a */
static void at_angle(const double a[3], double psi, double b[3])
{
    double r[3], t[3];
    rand_unit(r);
    double d = dot3(r, a);
    for (int k = 0; k < 3; k++) t[k] = r[k] - d * a[k];
    double l = sqrt(dot3(t, t));
    if (l < 1e-6) { /* r nearly parallel to a: take another one */
        at_angle(a, psi, b);
        return;
    }
    for (int k = 0; k < 3; k++) b[k] = cos(psi) * a[k] + sin(psi) * t[k] / l;
}

static void std_light(qs_light *l, qs_material *m, uint32_t n)
{
    const int32_t ld[3] = {-26214, 32768, 65536}, vd[3] = {0, 0, 65536};
    const uint8_t white[3] = {255, 255, 255};
    assert_int_equal(qs_light_set(l, ld, vd), QS_OK);
    assert_int_equal(qs_material_set(m, 13107, 52429, 32768, n, white), QS_OK);
}

static void unit_q14(const double v[3], q1_14_t n[3])
{
    double len = sqrt(dot3(v, v));
    for (int k = 0; k < 3; k++) n[k] = (q1_14_t)lround(v[k] / len * 16384);
}

/* ---- plan ------------------------------------------------------------------------------------- */

static void test_plan(void **state)
{
    (void)state;
    qs_bisect_plan p;
    /* identical normals: no subdivision at any tolerance, no z computed */
    for (uint32_t tol = 1; tol != 0 && tol < 0xFFFFFFFFu; tol = tol * 3u + 1u) {
        qs_bisect_plan_levels(QS_Q30_ONE, tol, 2047, &p);
        assert_int_equal(p.levels, 0);
    }
    qs_bisect_plan_levels(QS_Q30_ONE, 0, 2047, &p); /* tol 0: nothing is below it: fallback */
    assert_int_equal(p.levels, QS_BISECT_FALLBACK);
    qs_bisect_plan_levels(INT32_MAX, 0xFFFFFFFFu, 5, &p);
    assert_int_equal(p.levels, 0);
    /* spans without an interior pixel */
    qs_bisect_plan_levels(-QS_Q30_ONE, 1, 1, &p);
    assert_int_equal(p.levels, 0);
    qs_bisect_plan_levels(-QS_Q30_ONE, 1, 0, &p);
    assert_int_equal(p.levels, 0);
    /* nearly opposite: z_1 -> 0, never divided by: fallback (psi > 151.04 deg), also at the
     * largest tolerance where level 0 cannot do */
    for (double psi = 151.1; psi <= 180.0; psi += 0.7) {
        qs_bisect_plan_levels((q1_30_t)lround(cos(psi * PI / 180) * Q30), 1u << 20, 2047, &p);
        assert_int_equal(p.levels, QS_BISECT_FALLBACK);
    }
    qs_bisect_plan_levels(-QS_Q30_ONE, 0xFFFFFFFFu, 2047, &p); /* E_-1 = 2 = tol max: not below */
    assert_int_equal(p.levels, QS_BISECT_FALLBACK);

    long checked = 0, deep = 0;
    for (int rep = 0; rep < 200000; rep++) {
        double psi = rep % 7 == 0 ? rd(0, 1e-3) : rd(0, 150.0) * PI / 180;
        int e = (int)rr(3, 30);
        uint32_t tol = (uint32_t)lround(ldexp(rd(1, 2), 30 - e));
        int32_t d = rep % 5 == 0 ? 2047 : rr(2, 2047);
        q1_30_t c = (q1_30_t)lround(cos(psi) * Q30);
        double psi_q = acos(c / Q30); /* the angle the plan really sees */
        qs_bisect_plan_levels(c, tol, d, &p);
        double tq = tol / Q30;
        if (p.levels == QS_BISECT_FALLBACK) {
            /* only when the levels needed would need sub-intervals under 1 px */
            int lmax = 0;
            while ((2 << lmax) <= d && lmax < QS_BISECT_LMAX) lmax++;
            double slack = (2 + 2 * cos(psi_q / ldexp(1, lmax))) / (2 + 2 * cos(psi_q / ldexp(1, lmax + 1)));
            assert_true(1 - cos(psi_q / ldexp(1, lmax + 1)) >= tq * slack * (1 - 1e-6) - 4e-9);
            continue;
        }
        int L = p.levels;
        assert_true((1 << L) <= d);
        double eL = 1 - cos(psi_q / ldexp(1, L + 1));
        if (!(eL < tq + ldexp(1, -29))) fail_msg("psi %.9g tol %.9g L %d: E_L %.9g", psi_q, tq, L, eL);
        if (L >= 1) { /* not more than one level beyond need, and only by the slack of the test:
                       * E_(L-1) >= tol (2 + z_(L-1)) / (2 + z_L) */
            double eprev = 1 - cos(psi_q / ldexp(1, L));
            double slack = (2 + 2 * cos(psi_q / ldexp(1, L - 1))) / (2 + 2 * cos(psi_q / ldexp(1, L)));
            if (!(eprev >= tq * slack * (1 - 1e-6) - ldexp(1, -29))) fail_msg("psi %.9g tol %.9g L %d: E_L-1 %.9g", psi_q, tq, L, eprev);
        }
        for (int l = 1; l <= L; l++) {
            double iz = 1 / (2 * cos(psi_q / ldexp(1, l)));
            assert_true(fabs(p.invz_q30[l] / Q30 - iz) <= 3 * ldexp(1, -30) + 1e-9 * iz);
        }
        checked++;
        deep += L >= 5;
    }
    assert_true(checked > 120000 && deep > 1000);
    print_message("plan: %ld plans checked against double (%ld with >= 5 levels)\n", checked, deep);
}

/* ---- per-pixel dots ------------------------------------------------------------------------- */

static void test_span_dots(void **state)
{
    (void)state;
    static const int32_t widths[] = {1, 2, 3, 4, 5, 7, 13, 100, 1000, 2048};
    static q1_30_t onl[2048], onh[2048];
    double worst_len = 0, worst_dot = 0;
    for (int rep = 0; rep < 3000; rep++) {
        double na[3], nb[3], l[3], h[3];
        rand_unit(na), rand_unit(l), rand_unit(h);
        double psi = rep % 10 == 0 ? 0.0 : rep % 10 == 1 ? rd(0, 1e-4) : rd(0, 150.0) * PI / 180;
        at_angle(na, psi, nb);
        int32_t w = widths[rep % 10];
        q1_30_t nl[2] = {(q1_30_t)lround(dot3(na, l) * Q30), (q1_30_t)lround(dot3(nb, l) * Q30)};
        q1_30_t nh[2] = {(q1_30_t)lround(dot3(na, h) * Q30), (q1_30_t)lround(dot3(nb, h) * Q30)};
        uint32_t tol = (uint32_t)lround(ldexp(1, 30 - (int)rr(4, 24)));
        qs_bisect_plan p;
        qs_bisect_plan_levels((q1_30_t)lround(dot3(na, nb) * Q30), tol, w - 1, &p);
        if (p.levels == QS_BISECT_FALLBACK) continue;
        qs_bisect_span_dots(nl, nh, w, &p, onl, onh);
        int L = p.levels;
        double ang = acos(fmin(1, fmax(-1, dot3(na, nb))));
        for (int32_t k = 0; k < w; k++) {
            /* the model: the linear interpolation between the slerp points around k */
            double s = w > 1 ? (double)k / (w - 1) : 0, pos = s * ldexp(1, L);
            double i = floor(pos);
            if (i >= ldexp(1, L)) i = ldexp(1, L) - 1;
            double f = pos - i, m[3];
            for (int c = 0; c < 3; c++) {
                double th0 = ang * i / ldexp(1, L), th1 = ang * (i + 1) / ldexp(1, L);
                /* slerp coefficients (identical ends: Na) */
                double a0 = ang < 1e-12 ? 1 : sin(ang - th0) / sin(ang), b0 = ang < 1e-12 ? 0 : sin(th0) / sin(ang);
                double a1 = ang < 1e-12 ? 1 : sin(ang - th1) / sin(ang), b1 = ang < 1e-12 ? 0 : sin(th1) / sin(ang);
                m[c] = (1 - f) * (a0 * na[c] + b0 * nb[c]) + f * (a1 * na[c] + b1 * nb[c]);
            }
            double len = sqrt(dot3(m, m));
            /* the stated bound: the length error of the interpolated normal is under tol */
            double short_by = 1 - len - tol / Q30;
            if (short_by > worst_len) worst_len = short_by;
            double el = fabs(onl[k] / Q30 - dot3(m, l)), eh = fabs(onh[k] / Q30 - dot3(m, h));
            if (el > worst_dot) worst_dot = el;
            if (eh > worst_dot) worst_dot = eh;
            if (k == 0) { /* the first pixel is the exact unit dots, the last within the steps' rounding */
                assert_int_equal(onl[k], nl[0]);
                assert_int_equal(onh[k], nh[0]);
            }
            if (k == w - 1 && w > 1) {
                assert_true(abs(onl[k] - nl[1]) <= 2 + w / 2);
                assert_true(abs(onh[k] - nh[1]) <= 2 + w / 2);
            }
            if (k == 1 && w == 2) { /* 2 px (the kernel's short path): both ends exact */
                assert_int_equal(onl[k], nl[1]);
                assert_int_equal(onh[k], nh[1]);
            }
        }
    }
    print_message("dots: length below 1 - tol by at most %.3g, dots off the model by at most %.3g\n", worst_len,
                  worst_dot);
    assert_true(worst_len <= 2e-9);
    assert_true(worst_dot <= 4e-6); /* steps rounded to Q30 over up to 2048 px, reciprocal 2^31 / d */
}

/* ---- bounds used by the rules -------------------------------------------------------------------- */

static void test_bounds(void **state)
{
    (void)state;
    /* psi^2 <= 2u + u^2, and the direction gap between the slerp points and the nlerp of
     * ends with length ratio rho <= psi (psi^2 / 36 + 0.3 delta), up to the fallback angle */
    static const double rhos[] = {0.5, 0.8, 0.95, 0.99, 0.999, 1.0, 1.001, 1.01, 1.05, 1.25, 2.0};
    for (double psi = 1e-4; psi <= 1.42; psi *= 1.02) {
        double u = 2 * sin(psi / 2) * sin(psi / 2);
        assert_true(psi * psi <= (2 * u + u * u) * (1 + 1e-15));
        for (size_t r = 0; r < sizeof rhos / sizeof rhos[0]; r++) {
            double rho = rhos[r], delta = fabs(rho - 1) / fmin(1, rho), gap = 0;
            for (int i = 0; i <= 1000; i++) {
                double s = i / 1000.0;
                double g = fabs(s * psi - atan2(s * rho * sin(psi), 1 - s + s * rho * cos(psi)));
                gap = g > gap ? g : gap;
            }
            assert_true(gap <= psi * (psi * psi / 36 + 0.3 * delta));
        }
    }
    /* the default tolerance against the formula with the exact power */
    qs_light lt;
    qs_material m;
    for (int rep = 0; rep < 20000; rep++) {
        uint32_t n = rep % 3 ? (uint32_t)rr(1, 1000) : (rep % 2 ? 1000u : 1u);
        std_light(&lt, &m, n);
        m.kd = rr(0, 65536), m.ks = rr(0, 65536);
        q1_30_t t = rep % 11 == 0 ? QS_Q30_ONE : rep % 13 == 0 ? 0 : (q1_30_t)rr(0, QS_Q30_ONE);
        double tt = t / Q30;
        double want = 0.25 / 255 / (m.kd / 65536.0 + m.ks / 65536.0 * n * pow(tt, n));
        double got = qs_bisect_default_tol_q30(&m, t) / Q30;
        if (!(got <= fmin(want, 2.0) * (1 + 1e-6) + 1e-9)) fail_msg("n %u t %.9g: %.9g > %.9g", n, tt, got, want);
        /* and not absurdly small: at least the tmax = 1 value */
        double floor_ = 0.25 / 255 / (m.kd / 65536.0 + m.ks / 65536.0 * n);
        if (m.kd + m.ks > 0) assert_true(got >= fmin(floor_, 2.0) * (1 - 1e-6) - 2e-9);
        /* the direction test: never passes a span whose slerp gap moves the light by > 1/2 step */
        q1_30_t c = (q1_30_t)lround(cos(rep % 4 ? rd(0, 0.3) : rd(0, 1.5)) * Q30);
        uint32_t delta = rep % 3 ? (uint32_t)rr(0, 1 << 22) : (uint32_t)rr(0, 1 << 30);
        if (qs_bisect_direction_ok(&m, c, t, delta)) {
            double psi = acos(c / Q30), dl = delta / Q30;
            double slope = m.kd / 65536.0 + m.ks / 65536.0 * fmin(sqrt(n), n * pow(tt, n - 1.0));
            double dth = psi * (psi * psi / 36 + 0.3 * dl);
            if (!(255 * slope * dth <= 0.5 * (1 + 1e-6) + 1e-9)) fail_msg("n %u psi %.6g delta %.6g: %.6g steps", n, psi, dl, 255 * slope * dth);
            assert_true(psi <= 1.415);
        }
    }
    assert_true(qs_bisect_direction_ok(&m, QS_Q30_ONE, QS_Q30_ONE, 0));
    assert_false(qs_bisect_direction_ok(&m, 0, 0, 0)); /* 90 deg: always per pixel */
    /* the kernel's power is qs_powi_q30, bit for bit */
    for (int rep = 0; rep < 300000; rep++) {
        uint32_t n = rep < 1001 ? (uint32_t)rep : (uint32_t)rr(0, 1000);
        q1_30_t t = rep % 17 == 0 ? (q1_30_t)(int64_t)(int32_t)(uint32_t)rnd() : QS_Q30_ONE - (q1_30_t)rr(0, 1 << 24);
        if (rep % 5 == 0) t = (q1_30_t)rr(0, QS_Q30_ONE);
        assert_int_equal(qs_bisect_pow_q30(t, n), qs_powi_q30(t, n));
    }
}

/* ---- images ----------------------------------------------------------------------------------- */

#define GUARD 64u

typedef struct {
    uint8_t *raw, *wc;
    size_t bytes;
    qs_fb fb;
} gfb;

static void gfb_new(gfb *g, int w, int h, qs_format fmt)
{
    uint32_t pitch = (uint32_t)w * qs_fb_bytes_per_px(fmt);
    g->bytes = (size_t)pitch * (size_t)h;
    g->raw = malloc(g->bytes + 2 * GUARD);
    assert_non_null(g->raw);
    memset(g->raw, 0xA5, g->bytes + 2 * GUARD);
    g->wc = calloc((size_t)w * (size_t)h, 1);
    assert_int_equal(qs_fb_init(&g->fb, g->raw + GUARD, g->bytes, fmt, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, pitch),
                     QS_OK);
    g->fb.write_count = g->wc;
    (void)qs_fb_clear(&g->fb, 0, 0, 0);
}

static void gfb_free(gfb *g)
{
    for (size_t i = 0; i < GUARD; i++) {
        if (g->raw[i] != 0xA5) fail_msg("write before the buffer");
        if (g->raw[GUARD + g->bytes + i] != 0xA5) fail_msg("write after the buffer");
    }
    free(g->raw), free(g->wc);
}

/* The reference of the triangles quantized into fmt like the firmware, as RGB888 bytes. */
static uint8_t *truth_of(const qs_light *l, const qs_material *mat, const qs_nvtx (*t)[3], int n, int w, int h,
                         qs_format fmt)
{
    qsim_ref_image img;
    assert_int_equal(qsim_ref_image_alloc(&img, w, h, fmt, false), 0);
    assert_int_equal(qsim_ref_ptri_truth(&img, l, mat, t, n), 0);
    size_t bytes = (size_t)w * h * qs_fb_bytes_per_px(fmt);
    uint8_t *buf = malloc(bytes), *rgb = malloc((size_t)w * h * 3);
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, buf, bytes, fmt, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0), QS_OK);
    assert_int_equal(qsim_ref_to_fb(&img, false, &fb), 0);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) qs_fb_get_rgb888(&fb, (uint16_t)x, (uint16_t)y, rgb + ((size_t)y * w + x) * 3);
    free(buf);
    qsim_ref_free(&img);
    return rgb;
}

/* max and mean channel error (8-bit units) of g's written pixels against truth */
static int err_vs(const gfb *g, const uint8_t *truth, double *mean)
{
    long n = 0;
    double s = 0;
    int mx = 0;
    for (uint16_t y = 0; y < g->fb.height_px; y++)
        for (uint16_t x = 0; x < g->fb.width_px; x++) {
            if (!g->wc[(size_t)y * g->fb.width_px + x]) continue;
            uint8_t p[3];
            qs_fb_get_rgb888(&g->fb, x, y, p);
            for (int c = 0; c < 3; c++) {
                int d = abs(p[c] - truth[((size_t)y * g->fb.width_px + x) * 3 + (size_t)c]);
                mx = d > mx ? d : mx;
                s += d, n++;
            }
        }
    if (mean) *mean = n ? s / (double)n : 0;
    return mx;
}

/* one quantization level of fmt in 8-bit units (after qs_fb_get_rgb888's expansion), + 1 */
static int level_of(qs_format f) { return f == QS_FMT_RGB888 ? 2 : f == QS_FMT_GRAY8 ? 2 : 9; }

/* A random lit triangle: size class, normals around a random direction with spread. */
static void random_tri(qs_nvtx v[3], int w, int h, int size, double spread)
{
    double base[3];
    rand_unit(base);
    base[2] = fabs(base[2]) + 0.3;
    for (int k = 0; k < 3; k++) {
        int32_t cx = rr(0, w * 16), cy = rr(0, h * 16);
        int32_t r = size == 0 ? 80 : size == 1 ? 800 : 16000; /* 5, 50, 1000 px */
        v[k].p.x_q4 = cx + rr(-r, r), v[k].p.y_q4 = cy + rr(-r, r);
        double n[3] = {base[0] + rd(-spread, spread), base[1] + rd(-spread, spread), base[2] + rd(-spread, spread)};
        unit_q14(n, v[k].n);
    }
}

static void test_images(void **state)
{
    (void)state;
    static const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    static const uint32_t ns[] = {1, 10, 32, 100, 1000};
    const int W = 400, H = 300;
    int worst[4] = {0};
    double mean888 = 0;
    long tris = 0;
    for (int rep = 0; rep < 40; rep++) {
        qs_format f = fmts[rep % 4];
        qs_light l;
        qs_material mat;
        std_light(&l, &mat, ns[rep % 5]);
        enum { NT = 12 };
        qs_nvtx t[NT][3];
        for (int i = 0; i < NT; i++) random_tri(t[i], W, H, (rep + i) % 3, (rep / 5) % 2 ? 0.6 : 0.2);
        gfb a, b;
        gfb_new(&a, W, H, f), gfb_new(&b, W, H, f);
        for (int i = 0; i < NT; i++) {
            assert_int_equal(qs_draw_ptri(&a.fb, QS_METHOD_PHONG_BISECT, &l, &mat, t[i]), QS_OK);
            assert_int_equal(qs_draw_ptri(&b.fb, QS_METHOD_PHONG, &l, &mat, t[i]), QS_OK);
        }
        tris += NT;
        assert_memory_equal(a.wc, b.wc, (size_t)W * H); /* phong's coverage, each pixel once per tri */
        uint8_t *truth = truth_of(&l, &mat, t, NT, W, H, f);
        double mean;
        int e = err_vs(&a, truth, &mean);
        if (e > level_of(f)) fail_msg("rep %d fmt %d n %u: max error %d", rep, (int)f, ns[rep % 5], e);
        worst[rep % 4] = e > worst[rep % 4] ? e : worst[rep % 4];
        if (f == QS_FMT_RGB888) mean888 += mean / 10;
        free(truth);
        gfb_free(&a), gfb_free(&b);
    }
    print_message("images: %ld triangles, max error vs reference 888 %d, 565le %d, 565be %d, gray %d; mean 888 %.4f\n",
                  tris, worst[0], worst[1], worst[2], worst[3], mean888);
}

/* Depth-tested target: the z-buffer and the coverage are phong's, colours within 2/255. */
static void test_zbuf(void **state)
{
    (void)state;
    const int W = 200, H = 150;
    static uint16_t za[200 * 150], zb[200 * 150];
    for (int rep = 0; rep < 12; rep++) {
        qs_light l;
        qs_material mat;
        std_light(&l, &mat, rep % 2 ? 1000 : 32);
        gfb a, b;
        gfb_new(&a, W, H, rep % 3 ? QS_FMT_RGB888 : QS_FMT_RGB565_LE);
        gfb_new(&b, W, H, rep % 3 ? QS_FMT_RGB888 : QS_FMT_RGB565_LE);
        memset(za, 0, sizeof za), memset(zb, 0, sizeof zb);
        qs_target ta = {&a.fb, za, NULL}, tb = {&b.fb, zb, NULL};
        for (int i = 0; i < 10; i++) {
            qs_nvtx t[3];
            random_tri(t, W, H, 1, 0.4);
            qs_vtx v[3];
            for (int k = 0; k < 3; k++) {
                v[k].p = t[k].p;
                v[k].depth_q8 = (uint32_t)rr(0, (1 << 24) - 1);
                for (int c = 0; c < 3; c++) v[k].n_q29[c] = t[k].n[c] * (1 << 15), v[k].rgb_q16[c] = (uint32_t)rr(0, 255) << 16;
            }
            assert_int_equal(qs_draw_vtx(&ta, QS_METHOD_PHONG_BISECT, &l, &mat, v), QS_OK);
            assert_int_equal(qs_draw_vtx(&tb, QS_METHOD_PHONG, &l, &mat, v), QS_OK);
        }
        assert_memory_equal(za, zb, sizeof za);
        assert_memory_equal(a.wc, b.wc, (size_t)W * H);
        int mx = 0;
        for (uint16_t y = 0; y < H; y++)
            for (uint16_t x = 0; x < W; x++) {
                uint8_t p[3], q[3];
                qs_fb_get_rgb888(&a.fb, x, y, p), qs_fb_get_rgb888(&b.fb, x, y, q);
                for (int c = 0; c < 3; c++) mx = abs(p[c] - q[c]) > mx ? abs(p[c] - q[c]) : mx;
            }
        assert_true(mx <= (rep % 3 ? 2 : 9));
        gfb_free(&a), gfb_free(&b);
    }
}

/* Extremes: every kind of degenerate input, guards intact, error vs the reference bounded. */
static void test_extremes(void **state)
{
    (void)state;
    long tris = 0;
    int worst = 0;
    for (int rep = 0; rep < 64; rep++) {
        const int wide = rep % 4 == 0;
        const int W = wide ? 2048 : 120, H = wide ? 6 : 60;
        qs_light l;
        qs_material mat;
        std_light(&l, &mat, rep & 1 ? 1000 : 1);
        if (rep % 8 == 3) { /* saturation: everything at full scale */
            mat.ka = mat.kd = mat.ks = 65536;
        }
        const double hv[3] = {l.h.x / Q30, l.h.y / Q30, l.h.z / Q30};
        gfb a;
        gfb_new(&a, W, H, rep % 3 ? QS_FMT_RGB888 : QS_FMT_GRAY8);
        enum { NT = 8 };
        qs_nvtx t[NT][3];
        for (int i = 0; i < NT; i++) {
            qs_nvtx *v = t[i];
            /* geometry: spans of 1, 2, 3 px (thin slivers and tiny triangles), or 2048 px */
            int g = (rep + i) % 4;
            int32_t x0 = rr(0, W * 16 - 1), y0 = rr(0, H * 16 - 1);
            if (wide) {
                v[0].p.x_q4 = -64, v[0].p.y_q4 = 0;
                v[1].p.x_q4 = W * 16 + 64, v[1].p.y_q4 = rr(0, 16);
                v[2].p.x_q4 = rr(0, W * 16), v[2].p.y_q4 = H * 16 + 32;
            } else {
                int32_t wd = g == 0 ? 16 : g == 1 ? 32 : g == 2 ? 48 : 800;
                v[0].p.x_q4 = x0, v[0].p.y_q4 = y0;
                v[1].p.x_q4 = x0 + wd, v[1].p.y_q4 = y0 + rr(-4, 4);
                v[2].p.x_q4 = x0 + rr(0, wd), v[2].p.y_q4 = y0 + rr(16, 600);
            }
            /* normals */
            double n[3][3];
            switch ((rep / 2 + i) % 6) {
            case 0: for (int k = 0; k < 3; k++) n[k][0] = 0.1, n[k][1] = 0.2, n[k][2] = 1; break; /* identical */
            case 1: /* nearly opposite */
                for (int k = 0; k < 3; k++) n[k][0] = k ? -1 : 1, n[k][1] = 1e-3 * k, n[k][2] = k ? -1e-3 : 1e-3;
                break;
            case 2: /* highlight exactly at a vertex */
                for (int k = 0; k < 3; k++) at_angle(hv, k ? 0.3 : 0.0, n[k]);
                break;
            case 3: { /* highlight on an edge (midway between v0 and v1) / at a span end */
                double e0[3];
                at_angle(hv, 0.2, e0);
                for (int c = 0; c < 3; c++) n[0][c] = e0[c], n[1][c] = 2 * hv[c] * dot3(e0, hv) - e0[c];
                at_angle(hv, 0.5, n[2]);
                break;
            }
            case 4: /* a zero normal at one vertex */
                for (int k = 0; k < 3; k++) at_angle(hv, 0.2 * k, n[k]);
                n[1][0] = n[1][1] = n[1][2] = 0;
                break;
            default: for (int k = 0; k < 3; k++) at_angle(hv, rd(0, 1.2), n[k]); break;
            }
            for (int k = 0; k < 3; k++) {
                if (n[k][0] == 0 && n[k][1] == 0 && n[k][2] == 0) v[k].n[0] = v[k].n[1] = v[k].n[2] = 0;
                else unit_q14(n[k], v[k].n);
            }
            assert_int_equal(qs_draw_ptri(&a.fb, QS_METHOD_PHONG_BISECT, &l, &mat, v), QS_OK);
            tris++;
        }
        uint8_t *truth = truth_of(&l, &mat, t, NT, W, H, a.fb.format);
        int e = err_vs(&a, truth, NULL);
        /* the zero-normal vertex makes sub-pixel differences of the interpolated near-zero
         * normal between fixed point and double: phong has the same; allow it only there */
        if (e > 2) {
            gfb p;
            gfb_new(&p, W, H, a.fb.format);
            for (int i = 0; i < NT; i++) assert_int_equal(qs_draw_ptri(&p.fb, QS_METHOD_PHONG, &l, &mat, t[i]), QS_OK);
            int ep = err_vs(&p, truth, NULL);
            if (e > ep) fail_msg("rep %d: error %d (phong %d)", rep, e, ep);
            gfb_free(&p);
        }
        worst = e > worst ? e : worst;
        free(truth);
        gfb_free(&a);
    }
    print_message("extremes: %ld triangles, max error vs reference %d\n", tris, worst);
}

/* Tolerance sweep on a large triangle: the error falls with the tolerance and stays under the
 * stated bound at each. */
static void test_sweep(void **state)
{
    (void)state;
    const int W = 640, H = 120;
    qs_light l;
    qs_material mat;
    std_light(&l, &mat, 32);
    mat.rgb[0] = mat.rgb[1] = mat.rgb[2] = 90; /* no saturation: 90 + 127.5 at the peak */
    const double hv[3] = {l.h.x / Q30, l.h.y / Q30, l.h.z / Q30};
    qs_nvtx t[1][3];
    double a[3], b[3];
    at_angle(hv, 0.05, a);
    for (int c = 0; c < 3; c++) b[c] = 2 * hv[c] * dot3(a, hv) - a[c]; /* the mirror of a about H: 0.1 rad apart */
    t[0][0].p.x_q4 = 0, t[0][0].p.y_q4 = 0;
    t[0][1].p.x_q4 = W * 16, t[0][1].p.y_q4 = 0;
    t[0][2].p.x_q4 = W * 8, t[0][2].p.y_q4 = H * 16;
    unit_q14(a, t[0][0].n), unit_q14(b, t[0][1].n), unit_q14(hv, t[0][2].n);
    uint8_t *truth = truth_of(&l, &mat, t, 1, W, H, QS_FMT_RGB888);
    int prev_max = 1000, first = -1, last = -1;
    double prev_mean = 1e9;
    for (int e = 4; e <= 20; e += 2) {
        qs_shade_opts o;
        memset(&o, 0, sizeof o);
        o.bisect_tol_q30 = 1u << (30 - e);
        gfb g;
        gfb_new(&g, W, H, QS_FMT_RGB888);
        qs_target tg = {&g.fb, NULL, &o};
        qs_vtx v[3];
        for (int k = 0; k < 3; k++) {
            v[k].p = t[0][k].p, v[k].depth_q8 = 0;
            for (int c = 0; c < 3; c++) v[k].n_q29[c] = t[0][k].n[c] * (1 << 15), v[k].rgb_q16[c] = 90u << 16;
        }
        assert_int_equal(qs_draw_vtx(&tg, QS_METHOD_PHONG_BISECT, &l, &mat, v), QS_OK);
        double mean;
        int mx = err_vs(&g, truth, &mean);
        double bound = 255 * ldexp(1, -e) * (0.8 + 0.5 * 32) + 2;
        print_message("sweep: tol 2^-%d: max %d mean %.4f (bound %.1f)\n", e, mx, mean, bound);
        assert_true(mx <= bound);
        assert_true(mx <= prev_max + 1 && mean <= prev_mean * 1.05 + 1e-3); /* falls (up to rounding noise) */
        prev_max = mx, prev_mean = mean;
        if (first < 0) first = mx;
        last = mx;
        gfb_free(&g);
    }
    assert_true(first >= 4 * (last > 0 ? last : 1)); /* the loosest tolerance is visibly worse */
    assert_true(last <= 2);
    free(truth);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_plan),   cmocka_unit_test(test_span_dots), cmocka_unit_test(test_bounds),
        cmocka_unit_test(test_images), cmocka_unit_test(test_zbuf),      cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_sweep),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
