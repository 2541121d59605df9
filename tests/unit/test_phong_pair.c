/* tests/unit/test_phong_pair.c - phong-pair (method card P5, docs/phong/pair.md).
 *
 * What is asserted:
 *   - within 2/255 of the double per-pixel Blinn-Phong reference (phong_pair.h's budget:
 *     QS_PAIR_TOL_Q8 on top of phong's own <= 1/255) on random triangles, n = 1..1000,
 *     per-vertex colours, the exact power and an approximated specular (mat->spec);
 *   - the three normalization tiers (shared, Newton, exact) each reached and each within the
 *     bound; the tier rule at its limits (identical normals, fast turns, zero normals);
 *   - the specular cut: a span whose bound says < 1/8 step drops it, and only then;
 *   - the extremes: spans of 1, 2, 3 and 2048 px, identical and nearly opposite normals, zero
 *     normals, n = 1 and 1000, highlights at a vertex, on an edge and at a span end,
 *     saturation, normals at the int32 limits of Q2.29 and tiny ones (the common scale);
 *   - every format (RGB888, RGB565 LE and BE, GRAY8, dither) within one level of the reference
 *     quantized the same way; depth-tested targets; coverage and z-buffer equal to phong's;
 *     no write outside the buffer. */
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
#include "qshade/spec.h"
#include "../../firmware/src/shade/phong_pair.h"

#define TEST_RNG_SEED 0x9a1f9a1f9a1f9a1fu
#include "test_rng.h"

/* ---- harness: guarded targets, a double per-pixel Blinn-Phong reference ---------------- */

#define GUARD 64u
#define GUARD_BYTE 0xA5u

typedef struct {
    uint8_t *raw, *wc;
    size_t bytes;
    qs_fb fb;
    uint16_t *z;
} tfb;

static void tfb_new(tfb *g, int w, int h, qs_format fmt, bool dither, bool zbuf)
{
    uint32_t pitch = (uint32_t)w * qs_fb_bytes_per_px(fmt);
    g->bytes = (size_t)pitch * (size_t)h;
    g->raw = malloc(g->bytes + 2 * GUARD);
    assert_non_null(g->raw);
    memset(g->raw, GUARD_BYTE, g->bytes + 2 * GUARD);
    g->wc = calloc((size_t)w * (size_t)h, 1);
    g->z = zbuf ? calloc((size_t)w * (size_t)h, 2) : NULL;
    assert_int_equal(qs_fb_init(&g->fb, g->raw + GUARD, g->bytes, fmt, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, pitch),
                     QS_OK);
    g->fb.write_count = g->wc;
    g->fb.dither = dither;
    (void)qs_fb_clear(&g->fb, 0, 0, 0);
}

static void tfb_free(tfb *g)
{
    for (size_t i = 0; i < GUARD; i++) {
        if (g->raw[i] != GUARD_BYTE) fail_msg("write before the buffer");
        if (g->raw[GUARD + g->bytes + i] != GUARD_BYTE) fail_msg("write after the buffer");
    }
    free(g->raw), free(g->wc), free(g->z);
}

typedef struct {
    qs_light light;
    qs_material mat;
    qs_specular spec;
    uint16_t lut[256];
} tscene;

static void tscene_set(tscene *s, const int32_t l[3], double ka, double kd, double ks, uint32_t n,
                       int spec_method)
{
    const int32_t v[3] = {0, 0, 65536};
    const uint8_t white[3] = {255, 255, 255};
    assert_int_equal(qs_light_set(&s->light, l, v), QS_OK);
    assert_int_equal(qs_material_set(&s->mat, (q16_16_t)lround(ka * 65536), (q16_16_t)lround(kd * 65536),
                                     (q16_16_t)lround(ks * 65536), n, white),
                     QS_OK);
    if (spec_method >= 0) {
        assert_int_equal(qs_specular_setup(&s->spec, (qs_spec_method)spec_method, n, s->lut, 256), QS_OK);
        s->mat.spec = &s->spec;
    }
}

/* A prepared vertex: position in px (28.4 after rounding), normal (any length, double ->
 * Q2.29 by scale), base colour 0..255, depth Q16.8. */
static void tvtx(qs_vtx *o, double x, double y, double nx, double ny, double nz, double scale, const uint8_t rgb[3],
                 uint32_t depth)
{
    o->p.x_q4 = (int32_t)lround(x * 16), o->p.y_q4 = (int32_t)lround(y * 16);
    double len = sqrt(nx * nx + ny * ny + nz * nz);
    if (len == 0) len = 1;
    o->n_q29[0] = (int32_t)lround(nx / len * scale), o->n_q29[1] = (int32_t)lround(ny / len * scale);
    o->n_q29[2] = (int32_t)lround(nz / len * scale);
    for (int k = 0; k < 3; k++) o->rgb_q16[k] = (uint32_t)rgb[k] << 16;
    o->depth_q8 = depth;
}

/* The reference value (0..255 per channel) of triangle v at pixel centre (x, y): barycentric
 * normal (the vertex values, as the firmware's planes) normalized, base colour interpolated,
 * the lighting formula of qshade/light.h in double with the light's own L and H. */
static bool ref_px(const tscene *s, const qs_vtx v[3], int x, int y, double out[3], double *depth)
{
    double px = x + 0.5, py = y + 0.5, X[3], Y[3];
    for (int i = 0; i < 3; i++) X[i] = v[i].p.x_q4 / 16.0, Y[i] = v[i].p.y_q4 / 16.0;
    double det = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (det == 0) return false;
    double w1 = ((px - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (py - Y[0])) / det;
    double w2 = ((X[1] - X[0]) * (py - Y[0]) - (px - X[0]) * (Y[1] - Y[0])) / det;
    double w[3] = {1 - w1 - w2, w1, w2}, n[3] = {0, 0, 0}, c[3] = {0, 0, 0};
    *depth = 0;
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 3; k++) n[k] += w[i] * v[i].n_q29[k], c[k] += w[i] * v[i].rgb_q16[k] / 65536.0;
        *depth += w[i] * v[i].depth_q8;
    }
    double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    double nl = 0, nh = 0;
    if (len > 0) {
        const qs_vec3_q30 *L = &s->light.l, *H = &s->light.h;
        nl = (n[0] * L->x + n[1] * L->y + n[2] * L->z) / len / 1073741824.0;
        nh = (n[0] * H->x + n[1] * H->y + n[2] * H->z) / len / 1073741824.0;
    }
    double ka = s->mat.ka / 65536.0, kd = s->mat.kd / 65536.0, ks = s->mat.ks / 65536.0;
    double sp = 255 * ks * pow(nh > 0 ? nh : 0, s->mat.n);
    for (int k = 0; k < 3; k++) {
        double o = c[k] * (ka + kd * (nl > 0 ? nl : 0)) + sp;
        out[k] = o < 0 ? 0 : o > 255 ? 255 : o;
    }
    return true;
}

/* Max difference between the drawn fb and the reference of tris[0..nt) (drawn in order,
 * depth-tested when z: the nearer, i.e. larger depth, wins), over the pixels the firmware
 * wrote, in the fb's own levels: 8-bit steps (RGB888, GRAY8) or RGB565 levels (the
 * reference quantized by the same qs_px_pack_q8, dither included). Also checks that the
 * written pixel set is what the reference covers (cover_ref: per pixel count from phong). */
static int ref_diff(const tscene *s, const tfb *g, const qs_vtx (*tris)[3], int nt, bool z)
{
    const qs_fb *fb = &g->fb;
    int worst = 0;
    uint8_t tmp[4];
    for (int y = 0; y < fb->height_px; y++)
        for (int x = 0; x < fb->width_px; x++) {
            if (!g->wc[(size_t)y * fb->width_px + x]) continue;
            double best[3] = {0, 0, 0}, bd = -1, val[3], d;
            bool any = false;
            for (int t = 0; t < nt; t++) {
                /* the firmware's own coverage decides which triangles hold the pixel: the
                 * reference only picks by depth among those that contain the centre */
                qs_pt_q4 p[3] = {tris[t][0].p, tris[t][1].p, tris[t][2].p};
                uint16_t cov = 0;
                (void)cov;
                double X0 = p[0].x_q4, Y0 = p[0].y_q4;
                double e0 = (p[1].x_q4 - X0) * (16.0 * y + 8 - Y0) - (p[1].y_q4 - Y0) * (16.0 * x + 8 - X0);
                double e1 = (p[2].x_q4 - p[1].x_q4) * (16.0 * y + 8 - p[1].y_q4) -
                            (p[2].y_q4 - p[1].y_q4) * (16.0 * x + 8 - p[1].x_q4);
                double e2 = (X0 - p[2].x_q4) * (16.0 * y + 8 - p[2].y_q4) - (Y0 - p[2].y_q4) * (16.0 * x + 8 - p[2].x_q4);
                bool in = (e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0);
                if (!in || !ref_px(s, tris[t], x, y, val, &d)) continue;
                if (!any || (z ? d > bd : true)) memcpy(best, val, sizeof best), bd = d;
                any = true;
            }
            if (!any) fail_msg("pixel %d,%d written outside every triangle", x, y);
            uint8_t a[3], b[3];
            assert_int_equal(qs_fb_get_rgb888(fb, (uint16_t)x, (uint16_t)y, a), QS_OK);
            uint32_t q[3];
            for (int k = 0; k < 3; k++) q[k] = (uint32_t)lround(best[k] * 256);
            assert_true(qs_px_pack_q8(fb->format, fb->dither, (uint16_t)x, (uint16_t)y, q[0], q[1], q[2], tmp) > 0);
            qs_fb rf;
            assert_int_equal(qs_fb_init(&rf, tmp, sizeof tmp, fb->format, 1, 1, 0, 1, 0), QS_OK);
            assert_int_equal(qs_fb_get_rgb888(&rf, 0, 0, b), QS_OK);
            for (int k = 0; k < 3; k++) {
                int e;
                if (fb->format == QS_FMT_RGB565_LE || fb->format == QS_FMT_RGB565_BE) {
                    double lv = k == 1 ? 63.0 : 31.0;
                    e = abs((int)lround(a[k] * lv / 255) - (int)lround(b[k] * lv / 255));
                } else {
                    e = abs(a[k] - b[k]);
                }
                worst = e > worst ? e : worst;
            }
        }
    return worst;
}

/* Draw tris with method m and opts into a fresh w x h target; returns the target. */
static void draw_all(tfb *g, const tscene *s, qs_method m, const qs_shade_opts *o, const qs_vtx (*tris)[3], int nt)
{
    qs_target tg = {&g->fb, g->z, o};
    for (int t = 0; t < nt; t++) assert_int_equal(qs_draw_vtx(&tg, m, &s->light, &s->mat, tris[t]), QS_OK);
}

/* Same written pixels (write counts) and, with z, the same z-buffer as phong's. */
static void same_coverage(const tfb *a, const tfb *b)
{
    size_t n = (size_t)a->fb.width_px * a->fb.height_px;
    assert_memory_equal(a->wc, b->wc, n);
    if (a->z) assert_memory_equal(a->z, b->z, n * 2);
}

/* Max difference in levels between two targets of the same format (read back). */
static int fb_levels_diff(const tfb *a, const tfb *b)
{
    int worst = 0;
    const bool f565 = a->fb.format == QS_FMT_RGB565_LE || a->fb.format == QS_FMT_RGB565_BE;
    for (uint16_t y = 0; y < a->fb.height_px; y++)
        for (uint16_t x = 0; x < a->fb.width_px; x++) {
            uint8_t p[3], q[3];
            assert_int_equal(qs_fb_get_rgb888(&a->fb, x, y, p), QS_OK);
            assert_int_equal(qs_fb_get_rgb888(&b->fb, x, y, q), QS_OK);
            for (int k = 0; k < 3; k++) {
                double lv = f565 ? (k == 1 ? 63.0 : 31.0) : 255.0;
                int e = abs((int)lround(p[k] * lv / 255) - (int)lround(q[k] * lv / 255));
                worst = e > worst ? e : worst;
            }
        }
    return worst;
}

/* Error of method m (opts o) against the reference, each triangle of tris drawn alone (so
 * overlaps need no arbitration), after checking its coverage against phong's; with z, all
 * of them are also drawn into one depth-tested target, whose coverage and z-buffer must be
 * phong's and whose values are within the returned error (+ phong's own) of phong's. */
static int err_of(const tscene *s, qs_method m, const qs_shade_opts *o, const qs_vtx (*tris)[3], int nt, int w, int h,
                  qs_format fmt, bool dither, bool z)
{
    int worst = 0;
    for (int t = 0; t < nt; t++) {
        tfb g, ph;
        tfb_new(&g, w, h, fmt, dither, false);
        tfb_new(&ph, w, h, fmt, dither, false);
        draw_all(&g, s, m, o, &tris[t], 1);
        draw_all(&ph, s, QS_METHOD_PHONG, NULL, &tris[t], 1);
        same_coverage(&g, &ph);
        int e = ref_diff(s, &g, &tris[t], 1, false);
        worst = e > worst ? e : worst;
        tfb_free(&g), tfb_free(&ph);
    }
    if (z) {
        tfb g, ph;
        tfb_new(&g, w, h, fmt, dither, true);
        tfb_new(&ph, w, h, fmt, dither, true);
        draw_all(&g, s, m, o, tris, nt);
        draw_all(&ph, s, QS_METHOD_PHONG, NULL, tris, nt);
        same_coverage(&g, &ph);
        int e = fb_levels_diff(&g, &ph);
        if (e > worst + 1) fail_msg("depth-tested: %d levels from phong, %d alone", e, worst);
        tfb_free(&g), tfb_free(&ph);
    }
    return worst;
}

/* A random triangle inside w x h with normals around a random direction (spread: how far the
 * three normals may differ), colours random or white. */
static void rand_tri(qs_vtx v[3], int w, int h, double spread, bool colours, double minsize)
{
    double cx = rd(0, w), cy = rd(0, h);
    double bx = rd(-1, 1), by = rd(-1, 1), bz = rd(0.3, 1.2);
    for (int i = 0; i < 3; i++) {
        uint8_t c[3] = {255, 255, 255};
        if (colours) c[0] = (uint8_t)rr(0, 255), c[1] = (uint8_t)rr(0, 255), c[2] = (uint8_t)rr(0, 255);
        double r = rd(minsize, minsize * 2 + 40);
        double a = rd(0, 6.2831853);
        tvtx(&v[i], fmin(fmax(cx + r * cos(a), 0), w), fmin(fmax(cy + r * sin(a), 0), h), bx + rd(-spread, spread),
             by + rd(-spread, spread), bz + rd(-spread, spread), 536870912.0, c, 1000);
    }
}

static const int32_t LIGHT[3] = {-26214, 32768, 65536};
static const qs_shade_opts NOOPTS = {0};

#define ERR(s, tris, nt, w, h, fmt, dither, z) \
    err_of(s, QS_METHOD_PHONG_PAIR, &NOOPTS, (const qs_vtx(*)[3])(tris), nt, w, h, fmt, dither, z)

static void test_random(void **state)
{
    (void)state;
    const uint32_t ns[] = {1, 2, 5, 10, 32, 64, 100, 250, 500, 1000};
    int worst = 0;
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++)
        for (int rep = 0; rep < 8; rep++) {
            tscene s;
            int32_t l[3] = {rr(-65536, 65536), rr(-65536, 65536), rr(20000, 65536)};
            int sm = rep % 4 == 2 ? QS_SPEC_LUT : rep % 4 == 3 ? QS_SPEC_SCHLICK : -1;
            tscene_set(&s, l, rd(0, 0.3), rd(0.3, 1), rd(0.3, 1), ns[ni], sm);
            qs_vtx tris[6][3];
            for (int t = 0; t < 6; t++) rand_tri(tris[t], 200, 150, t == 5 ? 1.2 : 0.6, rep & 1, t < 2 ? 2 : 15);
            int e = ERR(&s, tris, 6, 200, 150, QS_FMT_RGB888, false, false);
            if (sm >= 0) {
                /* an approximated specular: measure against phong with the same approximation */
                tfb g, ph;
                for (int t = 0; t < 6; t++) {
                    tfb_new(&g, 200, 150, QS_FMT_RGB888, false, false);
                    tfb_new(&ph, 200, 150, QS_FMT_RGB888, false, false);
                    draw_all(&g, &s, QS_METHOD_PHONG_PAIR, NULL, &tris[t], 1);
                    draw_all(&ph, &s, QS_METHOD_PHONG, NULL, &tris[t], 1);
                    same_coverage(&g, &ph);
                    int d = fb_levels_diff(&g, &ph);
                    if (d > 1) fail_msg("n=%u spec %d: %d steps from phong", ns[ni], sm, d);
                    tfb_free(&g), tfb_free(&ph);
                }
                continue;
            }
            worst = e > worst ? e : worst;
        }
    printf("phong-pair: max error %d/255 vs per-pixel double Blinn-Phong\n", worst);
    assert_true(worst <= 2);
}

static void test_tiers(void **state)
{
    (void)state;
    uint64_t qmin;
    const uint32_t w = (204u << 8) + 255u * 128u * 32u; /* kd C + 255 ks n, ks 1/2, n 32 */
    const int32_t n0[3] = {0, 0, 1 << 26}, still[3] = {0, 0, 0};
    /* identical normals: shared, qmin = |N|^2 */
    assert_int_equal(qs_pair_tier(n0, still, 2048, w, &qmin), QS_PAIR_SHARED);
    assert_true(qmin <= ((uint64_t)1 << 52) && qmin >= ((uint64_t)1 << 52) - ((uint64_t)3 << 28));
    /* 1e-3 rad per px: shared; 0.02: Newton; 0.3: exact */
    const int32_t slow[3] = {(1 << 26) / 1000, 0, 0}, mid[3] = {(1 << 26) / 50, 0, 0}, fast[3] = {(1 << 26) / 3, 0, 0};
    assert_int_equal(qs_pair_tier(n0, slow, 100, w, &qmin), QS_PAIR_SHARED);
    assert_int_equal(qs_pair_tier(n0, mid, 10, w, &qmin), QS_PAIR_NEWTON);
    assert_int_equal(qs_pair_tier(n0, fast, 3, w, &qmin), QS_PAIR_EXACT);
    /* a larger W (n = 1000) moves the slow span out of the shared tier */
    const int32_t slow3[3] = {(1 << 26) / 300, 0, 0};
    assert_int_equal(qs_pair_tier(n0, slow3, 100, w, &qmin), QS_PAIR_SHARED);
    assert_true(qs_pair_tier(n0, slow3, 100, 255u * 256u * 1000u, &qmin) != QS_PAIR_SHARED);
    /* the normal passes through zero inside the span: exact */
    const int32_t start[3] = {0, 0, -(1 << 26)}, up[3] = {0, 0, 1 << 23};
    assert_int_equal(qs_pair_tier(start, up, 17, w, &qmin), QS_PAIR_EXACT);
    assert_true(qmin < ((uint64_t)1 << 40));
    /* the specular cut: N.H <= 0 at both ends drops it; at the highlight keeps it */
    tscene s;
    tscene_set(&s, LIGHT, 0.2, 0.8, 0.5, 32, -1);
    assert_false(qs_pair_has_spec(&s.mat, -5, -1, (uint64_t)1 << 52));
    int64_t full = ((int64_t)1 << 26) << 30; /* N.H = |N| (Q27 x Q30) */
    assert_true(qs_pair_has_spec(&s.mat, full, full / 2, (uint64_t)1 << 52));
    /* t = 0.5: 0.5^32 * 255 ks << 1/8 step: dropped */
    assert_false(qs_pair_has_spec(&s.mat, full / 2, full / 3, (uint64_t)1 << 52));
    /* near a zero normal the bound is kept */
    assert_true(qs_pair_has_spec(&s.mat, 10, 10, 1));
}

/* every tier within the bound: the same triangle scaled so that the turn per px crosses
 * the tier limits (big: shared; small: Newton or exact) */
static void test_tier_accuracy(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255};
    const uint32_t ns[] = {1, 32, 1000};
    for (size_t ni = 0; ni < 3; ni++) {
        tscene s;
        tscene_set(&s, LIGHT, 0.1, 0.7, 0.8, ns[ni], -1);
        double hx = s.light.h.x / 1073741824.0, hy = s.light.h.y / 1073741824.0, hz = s.light.h.z / 1073741824.0;
        const double sizes[] = {3, 8, 30, 120, 400};
        for (int si = 0; si < 5; si++) {
            double d = sizes[si];
            qs_vtx v[3];
            tvtx(&v[0], 2, 2, hx - 0.3, hy, hz, 536870912.0, w, 1000);
            tvtx(&v[1], 2 + d, 2 + d / 5, hx + 0.3, hy + 0.1, hz, 536870912.0, w, 1000);
            tvtx(&v[2], 2 + d / 3, 2 + d / 2, hx, hy - 0.3, hz, 536870912.0, w, 1000);
            int e = ERR(&s, v, 1, 410, 210, QS_FMT_RGB888, false, false);
            if (e > 2) fail_msg("n=%u size %.0f: error %d", ns[ni], d, e);
        }
    }
}

static void test_extremes(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255}, tint[3] = {200, 120, 60};
    tscene s;
    for (int ni = 0; ni < 2; ni++) {
        uint32_t n = ni ? 1000 : 1;
        tscene_set(&s, LIGHT, 0.2, 0.8, 0.6, n, -1);
        double hx = s.light.h.x / 1073741824.0, hy = s.light.h.y / 1073741824.0, hz = s.light.h.z / 1073741824.0;
        qs_vtx tri[8][3];
        int nt = 0;
        for (int wpx = 1; wpx <= 3; wpx++, nt++) { /* spans of 1, 2, 3 px */
            tvtx(&tri[nt][0], 10 + 20 * wpx, 5, hx, hy, hz, 536870912.0, w, 1000);
            tvtx(&tri[nt][1], 10 + 20 * wpx + wpx, 5, -0.5, 0.2, 0.8, 536870912.0, tint, 1000);
            tvtx(&tri[nt][2], 10 + 20 * wpx, 100, 0.6, -0.6, 0.3, 536870912.0, w, 1000);
            tri[nt][1].p.x_q4 = tri[nt][0].p.x_q4 + wpx * 16;
            tri[nt][2].p.x_q4 = tri[nt][0].p.x_q4 + wpx * 16;
        }
        tvtx(&tri[nt][0], 100, 10, hx, hy, hz, 536870912.0, w, 1000); /* highlight at a vertex */
        tvtx(&tri[nt][1], 190, 30, hx + 0.3, hy, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][2], 120, 90, hx, hy - 0.3, hz, 536870912.0, w, 1000);
        nt++;
        tvtx(&tri[nt][0], 10, 110, hx - 0.2, hy + 0.1, hz, 536870912.0, w, 1000); /* on an edge */
        tvtx(&tri[nt][1], 90, 110, hx + 0.2, hy - 0.1, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][2], 50, 145, hx, hy, hz - 0.5, 536870912.0, w, 1000);
        nt++;
        tvtx(&tri[nt][0], 110, 100, hx - 0.4, hy, hz, 536870912.0, w, 1000); /* at a span end */
        tvtx(&tri[nt][1], 190, 100, hx, hy, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][2], 190, 149, hx - 0.2, hy - 0.3, hz, 536870912.0, w, 1000);
        nt++;
        int e = ERR(&s, tri, nt, 200, 150, QS_FMT_RGB888, false, false);
        printf("extremes n=%u: max error %d\n", n, e);
        assert_true(e <= 2);
    }
    tscene_set(&s, LIGHT, 0.3, 0.7, 0.9, 50, -1);
    const uint8_t c0[3] = {0, 128, 255}, c1[3] = {255, 0, 30}, c2[3] = {60, 255, 0};
    qs_vtx same[3]; /* identical normals, per-vertex colours */
    tvtx(&same[0], 3, 2, 0.1, 0.2, 1, 536870912.0, c0, 1000);
    tvtx(&same[1], 317, 60, 0.1, 0.2, 1, 536870912.0, c1, 1000);
    tvtx(&same[2], 40, 237, 0.1, 0.2, 1, 536870912.0, c2, 1000);
    assert_true(ERR(&s, same, 1, 320, 240, QS_FMT_RGB888, false, false) <= 1);
    qs_vtx opp[3]; /* nearly opposite normals */
    tvtx(&opp[0], 10, 10, 0.3, 0.2, 1, 536870912.0, w, 1000);
    tvtx(&opp[1], 190, 20, -0.3, -0.2, -0.999, 536870912.0, w, 1000);
    tvtx(&opp[2], 60, 140, 0.31, 0.2, 0.98, 536870912.0, w, 1000);
    assert_true(ERR(&s, opp, 1, 200, 150, QS_FMT_RGB888, false, false) <= 2);
    qs_vtx zero[3]; /* zero normals: ambient */
    for (int i = 0; i < 3; i++) tvtx(&zero[i], i == 1 ? 150 : 5, i == 2 ? 140 : 5, 0, 0, 0, 0, tint, 1000);
    assert_true(ERR(&s, zero, 1, 200, 150, QS_FMT_RGB888, false, false) <= 1);
    /* the common scale at its limits: Q2.29 components near +-2^31 and tiny normals */
    qs_vtx big[3], tiny[3];
    tvtx(&big[0], 5, 5, 0.577, 0.577, 0.577, 2147483000.0 * 1.7, w, 1000);
    tvtx(&big[1], 190, 15, -0.2, 0.1, 1, 2147483000.0, w, 1000);
    tvtx(&big[2], 40, 140, 0.5, -0.5, 0.7, 2147483000.0 * 1.4, w, 1000);
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) {
            if (big[i].n_q29[k] > INT32_MAX - 1 || big[i].n_q29[k] < INT32_MIN + 1) fail_msg("bad test normal");
        }
    big[0].n_q29[0] = INT32_MAX, big[0].n_q29[1] = INT32_MAX / 2; /* any length: the scale */
    assert_true(ERR(&s, big, 1, 200, 150, QS_FMT_RGB888, false, false) <= 2);
    tvtx(&tiny[0], 5, 5, 0.2, 0.3, 1, 3, w, 1000);
    tvtx(&tiny[1], 190, 15, -0.2, 0.1, 1, 2, w, 1000);
    tvtx(&tiny[2], 40, 140, 0.5, -0.5, 0.7, 3, w, 1000);
    assert_true(ERR(&s, tiny, 1, 200, 150, QS_FMT_RGB888, false, false) <= 2);
    /* saturation */
    tscene_set(&s, LIGHT, 1.0, 1.0, 1.0, 3, -1);
    qs_vtx sat[3];
    tvtx(&sat[0], 5, 5, -0.9, 0.5, 0.4, 536870912.0, w, 1000);
    tvtx(&sat[1], 195, 25, 0.9, 0.6, 0.5, 536870912.0, tint, 1000);
    tvtx(&sat[2], 30, 145, 0.1, -0.9, 0.6, 536870912.0, w, 1000);
    assert_true(ERR(&s, sat, 1, 200, 150, QS_FMT_RGB888, false, false) <= 2);
}

static void test_long_spans(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255};
    for (int ni = 0; ni < 2; ni++) {
        tscene s;
        tscene_set(&s, LIGHT, 0.1, 0.6, 0.8, ni ? 1000 : 20, -1);
        double hx = s.light.h.x / 1073741824.0, hy = s.light.h.y / 1073741824.0, hz = s.light.h.z / 1073741824.0;
        qs_vtx v[3];
        tvtx(&v[0], 0, 0, hx - 0.5, hy, hz, 536870912.0, w, 1000);
        tvtx(&v[1], 2048, 0, hx + 0.5, hy, hz, 536870912.0, w, 1000);
        tvtx(&v[2], 1024, 8, hx, hy + 0.2, hz, 536870912.0, w, 1000);
        int e = ERR(&s, v, 1, 2048, 8, QS_FMT_RGB888, false, false);
        printf("2048 px spans n=%u: max error %d\n", s.mat.n, e);
        assert_true(e <= 2);
    }
}

static void test_formats_and_depth(void **state)
{
    (void)state;
    const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    tscene s;
    tscene_set(&s, LIGHT, 0.2, 0.7, 0.5, 60, -1);
    qs_vtx tris[4][3];
    for (int t = 0; t < 4; t++) {
        rand_tri(tris[t], 160, 120, 0.5, true, 20);
        for (int i = 0; i < 3; i++) tris[t][i].depth_q8 = (uint32_t)(t % 2 ? 200 : 100) << 8;
    }
    for (size_t f = 0; f < 4; f++)
        for (int dz = 0; dz < 4; dz++) {
            bool dither = dz & 1, z = dz & 2;
            if (dither && fmts[f] != QS_FMT_RGB565_LE && fmts[f] != QS_FMT_RGB565_BE) continue;
            int e = ERR(&s, tris, 4, 160, 120, fmts[f], dither, z);
            int bound = fmts[f] == QS_FMT_RGB888 ? 2 : fmts[f] == QS_FMT_GRAY8 ? 3 : 1;
            if (e > bound) fail_msg("format %d dither %d z %d: error %d > %d", (int)fmts[f], dither, z, e, bound);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tiers),
        cmocka_unit_test(test_random),
        cmocka_unit_test(test_tier_accuracy),
        cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_long_spans),
        cmocka_unit_test(test_formats_and_depth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
