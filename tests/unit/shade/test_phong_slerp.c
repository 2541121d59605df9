/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_phong_slerp.c - phong-slerp (P4, docs/phong/slerp.md).
 *
 * What is asserted, each bound of firmware/src/shade/phong/phong_slerp.c and qshade/introspect.h at its limit:
 *   kernel   N.L, N.H along a piece within 1e-8 + 1.5e-9 L of the double slerp of the same
 *            ends, for theta from 1e-4 rad to the cap pi/8 and L up to 2048 px (phi <= pi/2);
 *            the state bounds |x| <= 1 + 2^-20, |D| < 0.4 at the cap with an amplitude-1
 *            circle; a 1-step piece from -1 to +1 (D = 2, the largest);
 *   angle    qs_slerp_angle within 4e-9 rad from 0 (identical normals) through the
 *            series/acos switch to pi (opposite), zero ends give 0;
 *   rule     qs_slerp_piece_ok at each cap and one unit beyond, the model bound at equality,
 *            zero ends; qs_slerp_emax_q20 against its formula;
 *   images   every pixel within 2/255 of the double per-pixel Blinn-Phong (and coverage equal
 *            to phong's) for random triangles, spans of 1, 2, 3 and 2048 px, n = 1 and 1000,
 *            highlights at a vertex, on an edge and at a span end, saturation, identical,
 *            nearly opposite and zero normals, every restart interval 1..2048 (1 is phong bit for
 *            bit), a specular LUT, RGB565 and a z-buffer; guards around the buffers intact. */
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
#include "qshade/specular.h"
#include "ref.h"
#include "ref_gouraud.h"
#include "qshade/introspect.h"

#define TEST_RNG_SEED 0x5eed51e4f00dull
#include "test_rng.h"

static const double PI = 3.14159265358979323846;
#define Q30 1073741824.0

/* ---- helpers -------------------------------------------------------------------------------- */

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static void unit3(double v[3])
{
    double n = sqrt(dot3(v, v));
    for (int k = 0; k < 3; k++) v[k] /= n;
}
static void rand_unit(double v[3])
{
    do {
        for (int k = 0; k < 3; k++) v[k] = rd(-1, 1);
    } while (dot3(v, v) < 0.01 || dot3(v, v) > 1);
    unit3(v);
}
static void to_q30(const double v[3], qs_vec3_q30 *o)
{
    o->x = (int32_t)lround(v[0] * Q30), o->y = (int32_t)lround(v[1] * Q30), o->z = (int32_t)lround(v[2] * Q30);
}
/* a light whose l and h are the given unit vectors (h need not be normalize(l + v) here) */
static void light_lh(qs_light *lt, const double l[3], const double h[3])
{
    to_q30(l, &lt->l), to_q30(h, &lt->h), to_q30(l, &lt->v);
}

/* Run the kernel over a piece of `len` px from a along the circle towards the unit tangent u
 * at theta per px; return the max error against double and the state extremes. */
static double run_piece(const double a[3], const double u[3], double th, int len, const qs_light *lt,
                        double *xmax, double *dmax)
{
    const double phi = th * (len - 1);
    double b[3], l[3] = {lt->l.x / Q30, lt->l.y / Q30, lt->l.z / Q30}, h[3] = {lt->h.x / Q30, lt->h.y / Q30, lt->h.z / Q30};
    for (int k = 0; k < 3; k++) b[k] = cos(phi) * a[k] + sin(phi) * u[k];
    qs_vec3_q30 qa, qb;
    to_q30(a, &qa), to_q30(b, &qb);
    qs_slerp_end ea, eb;
    qs_slerp_end_unit(&ea, lt, &qa), qs_slerp_end_unit(&eb, lt, &qb);
    uint32_t ph = qs_slerp_angle(&ea, &eb);
    qs_slerp_coef kc;
    qs_slerp_acc al, ah;
    qs_slerp_start(&ea, &eb, ph, (uint32_t)(len - 1), &kc, &al, &ah);
    double e = 0;
    for (int t = 0; t < len; t++) {
        double n[3];
        for (int k = 0; k < 3; k++) n[k] = cos(t * th) * a[k] + sin(t * th) * u[k];
        e = fmax(e, fabs(qs_slerp_hi(&al) / Q30 - dot3(n, l)));
        e = fmax(e, fabs(qs_slerp_hi(&ah) / Q30 - dot3(n, h)));
        if (xmax) *xmax = fmax(*xmax, fmax(fabs(ldexp((double)al.x, -61)), fabs(ldexp((double)ah.x, -61))));
        if (dmax) *dmax = fmax(*dmax, fmax(fabs(ldexp((double)al.d, -61)), fabs(ldexp((double)ah.d, -61))));
        qs_slerp_step(&al, &kc), qs_slerp_step(&ah, &kc);
    }
    return e;
}

static void rand_circle(double a[3], double u[3])
{
    rand_unit(a);
    do {
        rand_unit(u);
        double d = dot3(a, u);
        for (int k = 0; k < 3; k++) u[k] -= d * a[k];
    } while (dot3(u, u) < 1e-2);
    unit3(u);
}

/* ---- kernel ----------------------------------------------------------------------------------- */

static void test_kernel_error_vs_span(void **state)
{
    (void)state;
    static const double thetas[] = {1e-4, 1e-3, 1e-2, 0.1, 0.39269908169872414 /* pi/8, the cap */};
    static const int lens[] = {2, 3, 4, 17, 256, 2048};
    double worst_ratio = 0;
    long pieces = 0;
    for (size_t it = 0; it < 5; it++)
        for (size_t il = 0; il < 6; il++) {
            double th = thetas[it];
            int len = lens[il];
            if (th * (len - 1) > PI / 2) th = PI / 2 / (len - 1); /* the largest phi the rule runs */
            for (int tr = 0; tr < 12; tr++) {
                double a[3], u[3], l[3], h[3];
                rand_circle(a, u), rand_unit(l), rand_unit(h);
                qs_light lt;
                light_lh(&lt, l, h);
                double e = run_piece(a, u, th, len, &lt, NULL, NULL);
                double bound = 1e-8 + 1.5e-9 * len; /* stated in qshade/introspect.h (measured 1.1e-9 L) */
                if (e > bound) fail_msg("theta %g L %d: error %.3g > %.3g", th, len, e, bound);
                worst_ratio = fmax(worst_ratio, e / bound);
                pieces++;
            }
        }
    print_message("kernel: %ld pieces, worst error / bound = %.3f\n", pieces, worst_ratio);
    assert_true(worst_ratio > 0.2); /* the bound is not vacuous: the 2048 px pieces come near it */
}

static void test_kernel_state_bounds(void **state)
{
    (void)state;
    /* amplitude 1: L and H in the circle's plane; theta at the cap, and theta tiny over 2048 px */
    double a[3] = {1, 0, 0}, u[3] = {0, 1, 0};
    double l[3] = {cos(0.3), sin(0.3), 0}, h[3] = {0, 1, 0};
    qs_light lt;
    light_lh(&lt, l, h);
    double xmax = 0, dmax = 0;
    double e = run_piece(a, u, (double)QS_SLERP_THETA_CAP * 2 * PI / 4294967296.0, 5, &lt, &xmax, &dmax);
    e = fmax(e, run_piece(a, u, PI / 2 / 2047, 2048, &lt, &xmax, &dmax));
    assert_true(e < 1e-8 + 1.5e-9 * 2048);
    assert_true(xmax <= 1 + ldexp(1, -20)); /* the bound of the Q3.61 state */
    assert_true(xmax > 0.999999);             /* reached: amplitude 1 */
    assert_true(dmax < 0.4);
    assert_true(dmax > 0.38); /* 2 sin(pi/16) = 0.390 at the cap */
    /* 1-step piece from -1 to +1 (opposite normals, both drawn exactly): D = 2 in Q61 */
    qs_vec3_q30 na = {QS_Q30_ONE, 0, 0}, nb = {-QS_Q30_ONE, 0, 0};
    qs_slerp_end ea, eb;
    qs_light lx;
    double ex[3] = {1, 0, 0};
    light_lh(&lx, ex, ex);
    qs_slerp_end_unit(&ea, &lx, &nb), qs_slerp_end_unit(&eb, &lx, &na);
    uint32_t ph = qs_slerp_angle(&ea, &eb);
    assert_int_equal(ph, 1u << 31);
    assert_false(qs_slerp_piece_ok(&ea, &eb, ph, 2, 1u << 24));
    assert_true(qs_slerp_piece_ok(&ea, &eb, ph, 1, 1u << 24));
    qs_slerp_coef kc;
    qs_slerp_acc al, ah;
    qs_slerp_start(&ea, &eb, ph, 1, &kc, &al, &ah);
    assert_int_equal(qs_slerp_hi(&al), -QS_Q30_ONE);
    assert_true(al.d == (int64_t)1 << 62);
    qs_slerp_step(&al, &kc), qs_slerp_step(&ah, &kc);
    assert_int_equal(qs_slerp_hi(&al), QS_Q30_ONE);
    qs_slerp_step(&al, &kc); /* the step past the piece (never read): |x| = 3 < 4, no overflow */
    assert_true(al.x == 3 * ((int64_t)1 << 61));
}

/* ---- angle ------------------------------------------------------------------------------------ */

static void test_angle(void **state)
{
    (void)state;
    qs_light lt;
    double ex[3] = {0, 0, 1};
    light_lh(&lt, ex, ex);
    double worst = 0;
    /* phi from 0 to pi, log-spaced near 0 and near pi, dense around the series/acos switch */
    for (int i = 0; i < 4000; i++) {
        double phi;
        if (i < 1000) phi = 1e-9 * pow(10, i / 1000.0 * 8.5);          /* 1e-9 .. 0.3 */
        else if (i < 2000) phi = 2 * asin(0.25) + (i - 1500) * 1e-6;    /* the switch at h = 1/4 */
        else if (i < 3000) phi = PI - 1e-8 * pow(10, (i - 2000) / 1000.0 * 7); /* towards pi */
        else phi = rd(0, PI);
        double a[3], u[3];
        rand_circle(a, u);
        double b[3];
        for (int k = 0; k < 3; k++) b[k] = cos(phi) * a[k] + sin(phi) * u[k];
        qs_vec3_q30 qa, qb;
        to_q30(a, &qa), to_q30(b, &qb);
        qs_slerp_end ea, eb;
        qs_slerp_end_unit(&ea, &lt, &qa), qs_slerp_end_unit(&eb, &lt, &qb);
        /* the truth is the angle of the quantized vectors */
        double da[3] = {qa.x / Q30, qa.y / Q30, qa.z / Q30}, db[3] = {qb.x / Q30, qb.y / Q30, qb.z / Q30};
        double c[3] = {da[1] * db[2] - da[2] * db[1], da[2] * db[0] - da[0] * db[2], da[0] * db[1] - da[1] * db[0]};
        double truth = atan2(sqrt(dot3(c, c)), dot3(da, db));
        double got = (double)qs_slerp_angle(&ea, &eb) * 2 * PI / 4294967296.0;
        worst = fmax(worst, fabs(got - truth));
    }
    print_message("angle: worst abs error %.3g rad\n", worst);
    assert_true(worst <= 4e-9);
    /* identical normals: exactly 0 (no division anywhere) */
    qs_vec3_q30 n = {123456789, -98765432, 987654321};
    qs_slerp_end e1, e2;
    qs_slerp_end_unit(&e1, &lt, &n), qs_slerp_end_unit(&e2, &lt, &n);
    assert_int_equal(qs_slerp_angle(&e1, &e2), 0);
    /* a zero end */
    qs_slerp_end_set(&e2, &lt, 0, 0, 0);
    assert_true(e2.sq == 0 && e2.dl == 0 && e2.dh == 0);
    assert_int_equal(qs_slerp_angle(&e1, &e2), 0);
}

/* ---- the piece rule --------------------------------------------------------------------------- */

static void test_rule_limits(void **state)
{
    (void)state;
    qs_slerp_end a, b, z;
    memset(&a, 0, sizeof a), memset(&b, 0, sizeof b), memset(&z, 0, sizeof z);
    a.sq = b.sq = (uint64_t)1 << 58;
    const uint32_t big = 1u << 24;
    /* phi cap: pi/2 accepted, one unit more refused (steps large enough for the theta cap) */
    assert_true(qs_slerp_piece_ok(&a, &b, QS_SLERP_PHI_CAP, 8, big));
    assert_false(qs_slerp_piece_ok(&a, &b, QS_SLERP_PHI_CAP + 1u, 8, big));
    /* theta cap: phi = cap * steps accepted, + 1 refused */
    assert_true(qs_slerp_piece_ok(&a, &b, 3u * QS_SLERP_THETA_CAP, 3, big));
    assert_false(qs_slerp_piece_ok(&a, &b, 3u * QS_SLERP_THETA_CAP + 1u, 3, big));
    /* 0 or 1 step: always (no interior pixel) */
    assert_true(qs_slerp_piece_ok(&a, &z, 1u << 31, 1, 0));
    assert_true(qs_slerp_piece_ok(&z, &a, 1u << 31, 0, 0));
    /* zero ends: refused with one, accepted with two (constant ambient) */
    assert_false(qs_slerp_piece_ok(&a, &z, 0, 2, big));
    assert_true(qs_slerp_piece_ok(&z, &z, 0, 2, big));
    /* model bound at equality: equal lengths, E = phi^3 / 48; phi in Q20 = (phi_b 6588397) >> 32 */
    for (uint32_t phi_b = 1u << 20; phi_b <= QS_SLERP_PHI_CAP; phi_b += phi_b / 3u + 7u) {
        uint64_t p20 = ((uint64_t)phi_b * 6588397u) >> 32;
        uint64_t p3 = (((p20 * p20) >> 20) * p20) >> 20;
        /* 8 p3 min <= 384 min emax  <=>  p3 <= 48 emax */
        uint32_t emax = (uint32_t)((p3 + 47u) / 48u);
        assert_true(qs_slerp_piece_ok(&a, &b, phi_b, 4096, emax));
        if (p3 % 48u != 0 && emax > 1) assert_false(qs_slerp_piece_ok(&a, &b, phi_b, 4096, emax - 1u));
    }
    /* the length term: phi tiny, lengths 1 and 1 + 2^-k: 48 p20 delta <= 384 min emax */
    b.sq = ((uint64_t)1 << 58) + ((uint64_t)1 << 48); /* sa 2^30, sb 2^30 + 2^20 after the scaling */
    uint32_t phi_b = 1u << 22;
    uint64_t p20 = ((uint64_t)phi_b * 6588397u) >> 32;
    uint64_t p3 = (((p20 * p20) >> 20) * p20) >> 20;
    uint64_t lhs = 48u * p20 * ((uint64_t)1 << 20) + 8u * p3 * ((uint64_t)1 << 30);
    uint32_t emax = (uint32_t)((lhs + 384u * ((uint64_t)1 << 30) - 1u) / (384u * ((uint64_t)1 << 30)));
    assert_true(qs_slerp_piece_ok(&a, &b, phi_b, 4096, emax));
    assert_false(qs_slerp_piece_ok(&a, &b, phi_b, 4096, emax - 1u));
    /* budget: E = tol / (255 (kd + ks sqrt(n))) in Q20 rad */
    qs_material m;
    const uint8_t white[3] = {255, 255, 255};
    for (uint32_t n = 1; n <= 1000; n += n < 10 ? 1 : 97) {
        assert_int_equal(qs_material_set(&m, 13107, 52429, 32768, n, white), QS_OK);
        double want = QS_SLERP_MODEL_TOL_Q8 / 256.0 / (255.0 * (0.8 + 0.5 * sqrt(n))) * 1048576.0;
        double got = qs_slerp_emax_q20(&m);
        assert_true(got <= want * 1.0001 && got >= want * 0.99);
    }
    assert_int_equal(qs_material_set(&m, 0, 0, 0, 1000, white), QS_OK);
    assert_int_equal(qs_slerp_emax_q20(&m), 1u << 24);
}

/* ---- images against the double per-pixel reference -------------------------------------------- */

#define GUARD 64u
typedef struct {
    uint8_t *raw, *wc;
    uint16_t *z;
    size_t bytes;
    qs_fb fb;
} gfb;

static void gfb_new(gfb *g, int w, int h, qs_format fmt, bool zbuf)
{
    g->bytes = (size_t)w * (size_t)h * qs_fb_bytes_per_px(fmt);
    g->raw = malloc(g->bytes + 2 * GUARD);
    assert_non_null(g->raw);
    memset(g->raw, 0xA5, g->bytes + 2 * GUARD);
    g->wc = calloc((size_t)w * (size_t)h, 1);
    g->z = zbuf ? calloc((size_t)w * (size_t)h, 2) : NULL;
    assert_int_equal(qs_fb_init(&g->fb, g->raw + GUARD, g->bytes, fmt, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0),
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
    free(g->raw), free(g->wc), free(g->z);
}

static void draw_all(gfb *g, qs_method m, const qs_light *l, const qs_material *mat, const qs_nvtx (*t)[3], int n,
                     uint16_t restart)
{
    qs_shade_opts o;
    memset(&o, 0, sizeof o);
    o.slerp_restart_px = restart;
    qs_target tg = {&g->fb, g->z, &o};
    for (int i = 0; i < n; i++) {
        qs_vtx v[3];
        for (int k = 0; k < 3; k++) {
            v[k].p = t[i][k].p;
            v[k].depth_q8 = (uint32_t)(1000 + 10 * i + k) << 8;
            for (int c = 0; c < 3; c++) v[k].rgb_q16[c] = (uint32_t)mat->rgb[c] << 16, v[k].n_q29[c] = (int32_t)t[i][k].n[c] * (1 << 15);
        }
        assert_int_equal(qs_draw_vtx(&tg, m, l, mat, v), QS_OK);
    }
}

/* max |firmware - truth| over covered pixels (RGB888 of both, truth quantized like g) */
static int err_vs_truth(const gfb *g, const qs_light *l, const qs_material *mat, const qs_nvtx (*t)[3], int n,
                        double *mean)
{
    int w = g->fb.width_px, h = g->fb.height_px;
    qsim_ref_image img;
    assert_int_equal(qsim_ref_image_alloc(&img, w, h, g->fb.format, false), 0);
    assert_int_equal(qsim_ref_ptri_truth(&img, l, mat, t, n), 0);
    size_t bytes = (size_t)w * h * qs_fb_bytes_per_px(g->fb.format);
    uint8_t *buf = malloc(bytes);
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, buf, bytes, g->fb.format, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0), QS_OK);
    assert_int_equal(qsim_ref_to_fb(&img, false, &fb), 0);
    int worst = 0;
    double s = 0;
    long cnt = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            if (!g->wc[(size_t)y * w + x]) continue;
            uint8_t p[3], q[3];
            qs_fb_get_rgb888(&g->fb, (uint16_t)x, (uint16_t)y, p);
            qs_fb_get_rgb888(&fb, (uint16_t)x, (uint16_t)y, q);
            for (int c = 0; c < 3; c++) {
                int d = abs(p[c] - q[c]);
                worst = d > worst ? d : worst;
                s += d, cnt++;
            }
        }
    free(buf);
    qsim_ref_free(&img);
    if (mean) *mean = cnt ? s / (double)cnt : 0;
    return worst;
}

static void q14(const double v[3], q1_14_t n[3])
{
    double len = sqrt(dot3(v, v));
    for (int k = 0; k < 3; k++) n[k] = (q1_14_t)lround(v[k] / len * 16384);
}

static void set_light(qs_light *l, qs_material *m, uint32_t n, q16_16_t ka, q16_16_t kd, q16_16_t ks)
{
    const int32_t ld[3] = {-26214, 32768, 65536}, vd[3] = {0, 0, 65536};
    const uint8_t col[3] = {230, 190, 140};
    assert_int_equal(qs_light_set(l, ld, vd), QS_OK);
    assert_int_equal(qs_material_set(m, ka, kd, ks, n, col), QS_OK);
}

/* One case: triangles t drawn by phong-slerp (restart r) and phong into w x h frames: the
 * same pixel set, slerp within `bound` of the truth; returns slerp's max error. */
static int check_case(const char *what, const qs_light *l, const qs_material *mat, const qs_nvtx (*t)[3], int n,
                      int w, int h, uint16_t r, qs_format fmt, bool zbuf, int bound)
{
    gfb s, p;
    gfb_new(&s, w, h, fmt, zbuf), gfb_new(&p, w, h, fmt, zbuf);
    draw_all(&s, QS_METHOD_PHONG_SLERP, l, mat, t, n, r);
    draw_all(&p, QS_METHOD_PHONG, l, mat, t, n, 0);
    assert_memory_equal(s.wc, p.wc, (size_t)w * h);
    double mean;
    int e = err_vs_truth(&s, l, mat, t, n, &mean);
    int ep = err_vs_truth(&p, l, mat, t, n, NULL);
    if (e > bound) fail_msg("%s: slerp %d/255 from the truth (phong %d), bound %d", what, e, ep, bound);
    if (r == 1) /* every piece a pixel: exactly phong */
        assert_memory_equal(s.fb.pixels, p.fb.pixels, s.bytes);
    gfb_free(&s), gfb_free(&p);
    return e;
}

static void test_images_random(void **state)
{
    (void)state;
    static const uint16_t restarts[] = {0, 1, 2, 3, 7, 64, 256, 2048, 65535};
    int worst = 0;
    for (int rep = 0; rep < 36; rep++) {
        qs_light l;
        qs_material mat;
        uint32_t n = rep % 3 == 0 ? 1 : rep % 3 == 1 ? 1000 : (uint32_t)rr(2, 200);
        set_light(&l, &mat, n, 13107, 52429, 32768);
        enum { NT = 6 };
        qs_nvtx t[NT][3];
        int w = 160, h = 120;
        for (int i = 0; i < NT; i++) {
            double base[3];
            rand_unit(base);
            base[2] = fabs(base[2]) + 0.3;
            double spread = rep % 4 == 0 ? 0.05 : rep % 4 == 1 ? 0.3 : 0.9;
            for (int k = 0; k < 3; k++) {
                t[i][k].p.x_q4 = rr(-200, w * 16 + 200), t[i][k].p.y_q4 = rr(-200, h * 16 + 200);
                double v[3] = {base[0] + rd(-spread, spread), base[1] + rd(-spread, spread), base[2] + rd(-spread, spread)};
                q14(v, t[i][k].n);
            }
        }
        int e = check_case("random", &l, &mat, (const qs_nvtx(*)[3])t, NT, w, h, restarts[rep % 9], QS_FMT_RGB888,
                           rep & 1, 2);
        worst = e > worst ? e : worst;
    }
    print_message("random triangles: slerp within %d/255 of the truth\n", worst);
}

/* Spans of 1, 2, 3 px and 2048 px, highlights at a vertex, on an edge, at a span end,
 * saturation, identical, nearly opposite and zero normals. */
static void test_images_extremes(void **state)
{
    (void)state;
    qs_light l;
    qs_material mat;
    int worst = 0;
    for (int ni = 0; ni < 2; ni++) {
        uint32_t n = ni ? 1000 : 1;
        set_light(&l, &mat, n, 13107, 52429, 32768);
        const double hv[3] = {l.h.x / Q30, l.h.y / Q30, l.h.z / Q30};
        /* 2048 px spans: a band 2048 x 6, normals sweeping 1 rad across, the highlight inside */
        {
            qs_nvtx t[2][3];
            double na[3] = {hv[0] - 0.5, hv[1], hv[2]}, nb[3] = {hv[0] + 0.5, hv[1] + 0.05, hv[2]};
            qs_pt_q4 p[4] = {{0, 0}, {2048 * 16, 0}, {0, 6 * 16}, {2048 * 16, 6 * 16}};
            int idx[2][3] = {{0, 1, 2}, {1, 3, 2}};
            for (int i = 0; i < 2; i++)
                for (int k = 0; k < 3; k++) {
                    int v = idx[i][k];
                    t[i][k].p = p[v];
                    q14(v & 1 ? nb : na, t[i][k].n);
                }
            for (int r = 0; r < 4; r++) {
                uint16_t rs = r == 0 ? 0 : r == 1 ? 2048 : r == 2 ? 100 : 1;
                int e = check_case("2048 px", &l, &mat, (const qs_nvtx(*)[3])t, 2, 2048, 6, rs, QS_FMT_RGB888, r == 2, 2);
                worst = e > worst ? e : worst;
            }
        }
        /* spans of 1, 2 and 3 px: thin triangles, normals far apart (the rule's caps) */
        for (int wpx = 1; wpx <= 3; wpx++) {
            qs_nvtx t[1][3];
            t[0][0].p = (qs_pt_q4){8, 8}, t[0][1].p = (qs_pt_q4){8 + 16 * wpx, 8}, t[0][2].p = (qs_pt_q4){8, 8 + 16 * 40};
            double a[3] = {-0.9, 0, 0.4}, b[3] = {0.9, 0.1, 0.4}, c[3] = {0, 0.9, 0.4};
            q14(a, t[0][0].n), q14(b, t[0][1].n), q14(c, t[0][2].n);
            int e = check_case("short spans", &l, &mat, (const qs_nvtx(*)[3])t, 1, 8, 48, 0, QS_FMT_RGB888, false, 2);
            worst = e > worst ? e : worst;
        }
        /* highlight exactly at a vertex, on an edge (midpoint) and at the last pixel of rows */
        {
            qs_nvtx t[3][3];
            double off1[3] = {hv[0] + 0.4, hv[1] - 0.3, hv[2]}, off2[3] = {hv[0] - 0.4, hv[1] - 0.2, hv[2]};
            double e1[3] = {hv[0] + 0.3, hv[1], hv[2]}, e2[3] = {hv[0] - 0.3, hv[1], hv[2]}; /* mid = H */
            t[0][0].p = (qs_pt_q4){10 * 16, 10 * 16}, t[0][1].p = (qs_pt_q4){90 * 16, 20 * 16}, t[0][2].p = (qs_pt_q4){30 * 16, 70 * 16};
            q14(hv, t[0][0].n), q14(off1, t[0][1].n), q14(off2, t[0][2].n);
            t[1][0].p = (qs_pt_q4){100 * 16, 5 * 16}, t[1][1].p = (qs_pt_q4){100 * 16, 75 * 16}, t[1][2].p = (qs_pt_q4){150 * 16, 40 * 16};
            q14(e1, t[1][0].n), q14(e2, t[1][1].n), q14(off1, t[1][2].n);
            /* right edge vertical at x = 190 through the highlight: the rows' last pixels */
            t[2][0].p = (qs_pt_q4){155 * 16, 40 * 16}, t[2][1].p = (qs_pt_q4){190 * 16, 2 * 16}, t[2][2].p = (qs_pt_q4){190 * 16, 78 * 16};
            q14(off2, t[2][0].n), q14(e1, t[2][1].n), q14(e2, t[2][2].n);
            int e = check_case("highlights", &l, &mat, (const qs_nvtx(*)[3])t, 3, 200, 80, 0, QS_FMT_RGB888, false, 2);
            worst = e > worst ? e : worst;
            /* RGB565 + z-buffer: both quantized to 565, one level (<= 9 in 8-bit units) at most */
            (void)check_case("highlights 565", &l, &mat, (const qs_nvtx(*)[3])t, 3, 200, 80, 0, QS_FMT_RGB565_LE, true, 9);
        }
        /* identical normals (linear branch, phi = 0), nearly opposite, a zero normal */
        {
            qs_nvtx t[3][3];
            for (int k = 0; k < 3; k++) {
                double same[3] = {0.1, 0.2, 1};
                q14(same, t[0][k].n);
            }
            t[0][0].p = (qs_pt_q4){5 * 16, 5 * 16}, t[0][1].p = (qs_pt_q4){120 * 16, 9 * 16}, t[0][2].p = (qs_pt_q4){40 * 16, 60 * 16};
            t[1][0].p = (qs_pt_q4){5 * 16, 62 * 16}, t[1][1].p = (qs_pt_q4){150 * 16, 64 * 16}, t[1][2].p = (qs_pt_q4){70 * 16, 78 * 16};
            double o1[3] = {1, 1e-3, 1e-3}, o2[3] = {-1, 2e-3, -1e-3}, o3[3] = {-1, -1e-3, 2e-3};
            q14(o1, t[1][0].n), q14(o2, t[1][1].n), q14(o3, t[1][2].n);
            t[2][0].p = (qs_pt_q4){125 * 16, 5 * 16}, t[2][1].p = (qs_pt_q4){195 * 16, 8 * 16}, t[2][2].p = (qs_pt_q4){150 * 16, 55 * 16};
            double z1[3] = {0.3, 0.1, 0.9};
            q14(z1, t[2][0].n), q14(hv, t[2][1].n);
            t[2][2].n[0] = t[2][2].n[1] = t[2][2].n[2] = 0;
            int e = check_case("identical/opposite/zero", &l, &mat, (const qs_nvtx(*)[3])t, 3, 200, 80, 0, QS_FMT_RGB888,
                               false, 2);
            worst = e > worst ? e : worst;
        }
        /* saturation: ka = kd = ks = 1, white: the clamp at 255 */
        {
            qs_light ls;
            qs_material ms;
            set_light(&ls, &ms, n, 65536, 65536, 65536);
            qs_nvtx t[1][3];
            double a[3] = {hv[0] + 0.2, hv[1], hv[2]}, b[3] = {hv[0] - 0.2, hv[1] + 0.1, hv[2]}, c[3] = {hv[0], hv[1] - 0.3, hv[2]};
            t[0][0].p = (qs_pt_q4){0, 0}, t[0][1].p = (qs_pt_q4){120 * 16, 4 * 16}, t[0][2].p = (qs_pt_q4){20 * 16, 70 * 16};
            q14(a, t[0][0].n), q14(b, t[0][1].n), q14(c, t[0][2].n);
            int e = check_case("saturation", &ls, &ms, (const qs_nvtx(*)[3])t, 1, 128, 72, 0, QS_FMT_RGB888, false, 2);
            worst = e > worst ? e : worst;
        }
    }
    print_message("extremes: slerp within %d/255 of the truth\n", worst);
}

/* mat->spec (a LUT): slerp keeps the approximation's error, no more than 1/255 above phong's. */
static void test_images_spec_lut(void **state)
{
    (void)state;
    static uint16_t lut[256];
    qs_specular sp;
    for (int ni = 0; ni < 2; ni++) {
        qs_light l;
        qs_material mat;
        uint32_t n = ni ? 1000 : 32;
        set_light(&l, &mat, n, 13107, 52429, 32768);
        assert_int_equal(qs_specular_setup(&sp, QS_SPEC_LUT, n, lut, 256), QS_OK);
        mat.spec = &sp;
        qs_nvtx t[4][3];
        for (int i = 0; i < 4; i++) {
            double base[3] = {l.h.x / Q30 + rd(-.2, .2), l.h.y / Q30 + rd(-.2, .2), l.h.z / Q30};
            for (int k = 0; k < 3; k++) {
                t[i][k].p.x_q4 = rr(0, 160 * 16), t[i][k].p.y_q4 = rr(0, 120 * 16);
                double v[3] = {base[0] + rd(-.3, .3), base[1] + rd(-.3, .3), base[2]};
                q14(v, t[i][k].n);
            }
        }
        gfb s, p;
        gfb_new(&s, 160, 120, QS_FMT_RGB888, false), gfb_new(&p, 160, 120, QS_FMT_RGB888, false);
        draw_all(&s, QS_METHOD_PHONG_SLERP, &l, &mat, (const qs_nvtx(*)[3])t, 4, 0);
        draw_all(&p, QS_METHOD_PHONG, &l, &mat, (const qs_nvtx(*)[3])t, 4, 0);
        int es = err_vs_truth(&s, &l, &mat, (const qs_nvtx(*)[3])t, 4, NULL);
        int ep = err_vs_truth(&p, &l, &mat, (const qs_nvtx(*)[3])t, 4, NULL);
        assert_true(es <= ep + 1);
        gfb_free(&s), gfb_free(&p);
        /* restart 1: bit-identical to phong with the same approximation */
        gfb_new(&s, 160, 120, QS_FMT_RGB888, false), gfb_new(&p, 160, 120, QS_FMT_RGB888, false);
        draw_all(&s, QS_METHOD_PHONG_SLERP, &l, &mat, (const qs_nvtx(*)[3])t, 4, 1);
        draw_all(&p, QS_METHOD_PHONG, &l, &mat, (const qs_nvtx(*)[3])t, 4, 0);
        assert_memory_equal(s.fb.pixels, p.fb.pixels, s.bytes);
        gfb_free(&s), gfb_free(&p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kernel_error_vs_span), cmocka_unit_test(test_kernel_state_bounds),
        cmocka_unit_test(test_angle),                cmocka_unit_test(test_rule_limits),
        cmocka_unit_test(test_images_random),        cmocka_unit_test(test_images_extremes),
        cmocka_unit_test(test_images_spec_lut),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
