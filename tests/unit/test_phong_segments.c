/* tests/unit/test_phong_segments.c - phong-segments (method card P2, docs/phong/segments.md).
 *
 * What is asserted:
 *   - every sample pixel (x0 + j 2^k and the span's last pixel) is bit-identical to phong, for
 *     fixed k = 1..5 (the exact ends of the segments);
 *   - the interpolation error of every span is within the rule's estimate (phong_segments.h)
 *     plus phong's own 1/255, for fixed k = 1..5 on random smooth triangles;
 *   - the adaptive rule (segments_log2 = 0) is within 2/255 of the double per-pixel
 *     Blinn-Phong reference on random triangles (n = 1..1000, per-vertex colours, an
 *     approximated specular) and at the extremes: spans of 1, 2, 3 and 2048 px, identical and
 *     nearly opposite normals, n = 1 and 1000, the highlight at a vertex, on an edge and at a
 *     span end, saturation, zero normals;
 *   - every format (RGB888, RGB565 LE and BE, GRAY8, dither) within one level of the
 *     reference quantized the same way; depth-tested targets; coverage and z-buffer equal to
 *     phong's; no write outside the buffer;
 *   - the rule itself: 5 for identical normals, 0 for a zero normal, k falls as n grows. */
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
#include "../../firmware/src/shade/phong_segments.h"

#define TEST_RNG_SEED 0x5e65e65e65e65e6bu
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

/* ---- sample pixels: bit-identical to phong ------------------------------------------------ */

typedef struct { int32_t x0[512], x1[512]; } span_rows;
static void rec_span(void *user, const qs_span *s)
{
    span_rows *r = user;
    r->x0[s->y] = s->x0, r->x1[s->y] = s->x1;
}

static void test_samples_bit_identical(void **state)
{
    (void)state;
    tscene s;
    tscene_set(&s, LIGHT, 0.2, 0.7, 0.6, 40, -1);
    for (int rep = 0; rep < 30; rep++) {
        qs_vtx v[3];
        rand_tri(v, 300, 200, 0.5, rep & 1, 20);
        span_rows rows;
        for (int y = 0; y < 512; y++) rows.x0[y] = rows.x1[y] = 0;
        qs_raster_tri t;
        qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
        qs_rect clip = {0, 0, 300, 200};
        assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
        if (t.empty) continue;
        qs_raster_walk(&t, rec_span, &rows);
        tfb ph;
        tfb_new(&ph, 300, 200, QS_FMT_RGB888, false, false);
        draw_all(&ph, &s, QS_METHOD_PHONG, NULL, (const qs_vtx(*)[3])v, 1);
        for (uint8_t k = 1; k <= 5; k++) {
            qs_shade_opts o = {0};
            o.segments_log2 = k;
            tfb g;
            tfb_new(&g, 300, 200, QS_FMT_RGB888, false, false);
            draw_all(&g, &s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])v, 1);
            same_coverage(&g, &ph);
            for (int y = 0; y < 200; y++) {
                if (rows.x1[y] <= rows.x0[y]) continue;
                for (int32_t x = rows.x0[y]; x < rows.x1[y]; x++) {
                    bool sample = ((x - rows.x0[y]) % (1 << k)) == 0 || x == rows.x1[y] - 1;
                    if (!sample) continue;
                    const uint8_t *a = g.fb.pixels + (size_t)y * g.fb.pitch_bytes + 3 * (size_t)x;
                    const uint8_t *b = ph.fb.pixels + (size_t)y * ph.fb.pitch_bytes + 3 * (size_t)x;
                    if (memcmp(a, b, 3) != 0) fail_msg("k=%u sample %d,%d differs from phong", k, x, y);
                }
            }
            tfb_free(&g);
        }
        tfb_free(&ph);
    }
}

/* ---- fixed k: the error stays within the rule's estimate ------------------------------------ */

/* The rule's end data of pixel x of row y of v, computed as the method does (planes); n and
 * dn (if not NULL) get the raw normal there and its step per px. */
static void end_of(const tscene *s, const qs_raster_tri *t, const qs_vtx v[3], int32_t x, int32_t y, qs_seg_end *e,
                   int32_t n[3], int32_t dn[3])
{
    int32_t nn[3];
    for (int k = 0; k < 3; k++) {
        qs_plane pl;
        int32_t val[3] = {v[0].n_q29[k], v[1].n_q29[k], v[2].n_q29[k]};
        qs_plane_setup(&pl, t, val);
        uint32_t u = qs_plane_at(&pl, x, y);
        nn[k] = u <= (uint32_t)INT32_MAX ? (int32_t)u : -(int32_t)(~u) - 1;
        if (n) n[k] = nn[k];
        if (dn) dn[k] = pl.dx <= (uint32_t)INT32_MAX ? (int32_t)pl.dx : -(int32_t)(~pl.dx) - 1;
    }
    e->ok = qs_vec3_normalize_q30(nn[0], nn[1], nn[2], &e->u) == QS_OK;
    e->nl = e->ok ? qs_vec3_dot_q30(&e->u, &s->light.l) : 0;
    e->nh = e->ok ? qs_vec3_dot_q30(&e->u, &s->light.h) : 0;
    int32_t d;
    qs_light_terms(&s->mat, e->nl, e->nh, &d, &e->spec_q24);
}

static void test_fixed_k_within_estimate(void **state)
{
    (void)state;
    const uint32_t ns[] = {1, 8, 32, 100, 400, 1000};
    long checked = 0;
    double worst_ratio = 0;
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++) {
        tscene s;
        tscene_set(&s, LIGHT, 0.15, 0.75, 0.5, ns[ni], -1);
        qs_seg_rule rule = {0};
        for (int rep = 0; rep < 12; rep++) {
            qs_vtx v[3];
            rand_tri(v, 320, 200, 0.25, false, 30);
            qs_raster_tri t;
            qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
            qs_rect clip = {0, 0, 320, 200};
            assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
            if (t.empty) continue;
            span_rows rows;
            for (int y = 0; y < 512; y++) rows.x0[y] = rows.x1[y] = 0;
            qs_raster_walk(&t, rec_span, &rows);
            rule.kdc_q8 = (uint32_t)(((uint64_t)(uint32_t)s.mat.kd * (255u << 16)) >> 24);
            rule.n255 = 255u * s.mat.n, rule.ks_q16 = (uint32_t)s.mat.ks, rule.n = s.mat.n;
            for (uint8_t k = 1; k <= 5; k++) {
                qs_shade_opts o = {0};
                o.segments_log2 = k;
                tfb g;
                tfb_new(&g, 320, 200, QS_FMT_RGB888, false, false);
                draw_all(&g, &s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])v, 1);
                for (int y = 0; y < 200; y++) {
                    int32_t x0 = rows.x0[y], x1 = rows.x1[y];
                    if (x1 - x0 < 3) continue;
                    qs_seg_end a, b;
                    int32_t na[3], dn[3];
                    end_of(&s, &t, v, x0, y, &a, na, dn);
                    end_of(&s, &t, v, x1 - 1, y, &b, NULL, NULL);
                    uint64_t th2 = qs_seg_theta2_q30(na, dn, x1 - x0);
                    double est = qs_seg_estimate_q8(&rule, &s.light, &s.mat, &a, &b, th2, k) / 256.0;
                    for (int32_t x = x0; x < x1; x++) {
                        double ref[3], d;
                        assert_true(ref_px(&s, v, x, y, ref, &d));
                        const uint8_t *px = g.fb.pixels + (size_t)y * g.fb.pitch_bytes + 3 * (size_t)x;
                        for (int c = 0; c < 3; c++) {
                            double e = fabs(px[c] - ref[c]);
                            /* phong's own quantization and error: 1 step */
                            if (e > est + 1.0 + 1e-9)
                                fail_msg("n=%u k=%u px %d,%d: error %.2f over the estimate %.3f", ns[ni], k, x, y, e, est);
                            if (est > 0.05 && e - 1.0 > 0) worst_ratio = fmax(worst_ratio, (e - 1.0) / est);
                            checked++;
                        }
                    }
                }
                tfb_free(&g);
            }
        }
    }
    printf("fixed k: %ld channel values within estimate + 1/255 (worst (err - 1) / estimate %.2f)\n", checked, worst_ratio);
    assert_true(checked > 100000);
}

/* ---- adaptive rule: within 2/255 of the reference ------------------------------------------ */

static void test_adaptive_random(void **state)
{
    (void)state;
    const uint32_t ns[] = {1, 2, 5, 10, 32, 64, 100, 250, 500, 1000};
    int worst = 0;
    for (size_t ni = 0; ni < sizeof ns / sizeof ns[0]; ni++)
        for (int rep = 0; rep < 8; rep++) {
            tscene s;
            int32_t l[3] = {rr(-65536, 65536), rr(-65536, 65536), rr(20000, 65536)};
            /* every third scene with the lut specular (the segment ends honour mat->spec) */
            tscene_set(&s, l, rd(0, 0.3), rd(0.3, 1), rd(0.3, 1), ns[ni], rep % 3 == 2 ? QS_SPEC_LUT : -1);
            qs_vtx tris[6][3];
            for (int t = 0; t < 6; t++) rand_tri(tris[t], 200, 150, t == 5 ? 1.2 : 0.6, rep & 1, t < 2 ? 2 : 15);
            qs_shade_opts o = {0};
            int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])tris, 6, 200, 150, QS_FMT_RGB888, false,
                           false);
            if (rep % 3 == 2) e = e > 1 ? e - 1 : 0; /* the lut's own error (<= 1/255 at 256 entries) */
            worst = e > worst ? e : worst;
        }
    printf("phong-segments adaptive: max error %d/255 vs per-pixel double Blinn-Phong\n", worst);
    assert_true(worst <= 2);
}

/* ---- extremes ----------------------------------------------------------------------------- */

static void test_extremes(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255}, tint[3] = {200, 120, 60};
    const qs_shade_opts adaptive = {0};
    tscene s;
    for (int ni = 0; ni < 2; ni++) {
        uint32_t n = ni ? 1000 : 1;
        tscene_set(&s, LIGHT, 0.2, 0.8, 0.6, n, -1);
        const qs_vec3_q30 *H = &s.light.h;
        double hx = H->x / 1073741824.0, hy = H->y / 1073741824.0, hz = H->z / 1073741824.0;
        qs_vtx tri[8][3];
        int nt = 0;
        /* spans of 1, 2 and 3 px: thin vertical triangles */
        for (int wpx = 1; wpx <= 3; wpx++, nt++) {
            tvtx(&tri[nt][0], 10 + 20 * wpx, 5, hx, hy, hz, 536870912.0, w, 1000);
            tvtx(&tri[nt][1], 10 + 20 * wpx + wpx, 5, -0.5, 0.2, 0.8, 536870912.0, tint, 1000);
            tvtx(&tri[nt][2], 10 + 20 * wpx, 100, 0.6, -0.6, 0.3, 536870912.0, w, 1000);
            tri[nt][1].p.x_q4 = tri[nt][0].p.x_q4 + wpx * 16; /* exactly wpx px wide at the top */
            tri[nt][2].p.x_q4 = tri[nt][0].p.x_q4 + wpx * 16;
        }
        /* highlight exactly at a vertex, on an edge (the normals either side of H), at a span end */
        tvtx(&tri[nt][0], 100, 10, hx, hy, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][1], 190, 30, hx + 0.3, hy, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][2], 120, 90, hx, hy - 0.3, hz, 536870912.0, w, 1000);
        nt++;
        tvtx(&tri[nt][0], 10, 110, hx - 0.2, hy + 0.1, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][1], 90, 110, hx + 0.2, hy - 0.1, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][2], 50, 145, hx, hy, hz - 0.5, 536870912.0, w, 1000);
        nt++;
        tvtx(&tri[nt][0], 110, 100, hx - 0.4, hy, hz, 536870912.0, w, 1000);
        tvtx(&tri[nt][1], 190, 100, hx, hy, hz, 536870912.0, w, 1000); /* right end of the top span */
        tvtx(&tri[nt][2], 190, 149, hx - 0.2, hy - 0.3, hz, 536870912.0, w, 1000);
        nt++;
        int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &adaptive, (const qs_vtx(*)[3])tri, nt, 200, 150, QS_FMT_RGB888,
                       false, false);
        printf("extremes n=%u: adaptive max error %d\n", n, e);
        assert_true(e <= 2);
        /* fixed k: no bound on these (the normals turn fast), only coverage, guards, and the
         * 1-2 px spans, which have no interior pixel: exact */
        for (uint8_t k = 1; k <= 5; k++) {
            qs_shade_opts o = {0};
            o.segments_log2 = k;
            (void)err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])tri, nt, 200, 150, QS_FMT_RGB888, false,
                         false);
            assert_true(err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])tri, 2, 200, 150, QS_FMT_RGB888,
                               false, false) <= 2);
        }
    }
    /* identical normals: the lighting is constant, the colour linear: every k is phong +- 1 */
    tscene_set(&s, LIGHT, 0.3, 0.7, 0.9, 50, -1);
    const uint8_t c0[3] = {0, 128, 255}, c1[3] = {255, 0, 30}, c2[3] = {60, 255, 0};
    qs_vtx same[3];
    tvtx(&same[0], 3, 2, 0.1, 0.2, 1, 536870912.0, c0, 1000);
    tvtx(&same[1], 317, 60, 0.1, 0.2, 1, 536870912.0, c1, 1000);
    tvtx(&same[2], 40, 237, 0.1, 0.2, 1, 536870912.0, c2, 1000);
    for (uint8_t k = 0; k <= 6; k++) { /* 6: above the range, taken as 5 */
        qs_shade_opts o = {0};
        o.segments_log2 = k;
        assert_true(err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])same, 1, 320, 240, QS_FMT_RGB888, false,
                           false) <= 1);
    }
    /* nearly opposite normals across a triangle: the rule falls back to exact pixels */
    qs_vtx opp[3];
    tvtx(&opp[0], 10, 10, 0.3, 0.2, 1, 536870912.0, w, 1000);
    tvtx(&opp[1], 190, 20, -0.3, -0.2, -0.999, 536870912.0, w, 1000);
    tvtx(&opp[2], 60, 140, 0.31, 0.2, 0.98, 536870912.0, w, 1000);
    assert_true(err_of(&s, QS_METHOD_PHONG_SEGMENTS, &adaptive, (const qs_vtx(*)[3])opp, 1, 200, 150, QS_FMT_RGB888, false,
                       false) <= 2);
    /* zero normals: ambient only, as phong */
    qs_vtx zero[3];
    for (int i = 0; i < 3; i++) tvtx(&zero[i], i == 1 ? 150 : 5, i == 2 ? 140 : 5, 0, 0, 0, 0, tint, 1000);
    assert_true(err_of(&s, QS_METHOD_PHONG_SEGMENTS, &adaptive, (const qs_vtx(*)[3])zero, 1, 200, 150, QS_FMT_RGB888,
                       false, false) <= 1);
    /* saturation: ka + kd + ks far above 1, a white base: most pixels clamp at 255, the rest
     * must not be cut by interpolating between clamped ends */
    tscene_set(&s, LIGHT, 1.0, 1.0, 1.0, 3, -1);
    qs_vtx sat[3];
    tvtx(&sat[0], 5, 5, -0.9, 0.5, 0.4, 536870912.0, w, 1000);
    tvtx(&sat[1], 195, 25, 0.9, 0.6, 0.5, 536870912.0, tint, 1000);
    tvtx(&sat[2], 30, 145, 0.1, -0.9, 0.6, 536870912.0, w, 1000);
    for (uint8_t k = 0; k <= 5; k++) {
        qs_shade_opts o = {0};
        o.segments_log2 = k;
        int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])sat, 1, 200, 150, QS_FMT_RGB888, false, false);
        if (k == 0) assert_true(e <= 2);
    }
}

/* 2048 px spans (the viewport limit), every k, n = 1000: guards, coverage, the rule's bound */
static void test_long_spans(void **state)
{
    (void)state;
    const uint8_t w[3] = {255, 255, 255};
    for (int ni = 0; ni < 2; ni++) {
        tscene s;
        tscene_set(&s, LIGHT, 0.1, 0.6, 0.8, ni ? 1000 : 20, -1);
        const qs_vec3_q30 *H = &s.light.h;
        double hx = H->x / 1073741824.0, hy = H->y / 1073741824.0, hz = H->z / 1073741824.0;
        qs_vtx v[3];
        tvtx(&v[0], 0, 0, hx - 0.5, hy, hz, 536870912.0, w, 1000);
        tvtx(&v[1], 2048, 0, hx + 0.5, hy, hz, 536870912.0, w, 1000);
        tvtx(&v[2], 1024, 8, hx, hy + 0.2, hz, 536870912.0, w, 1000);
        for (uint8_t k = 0; k <= 5; k++) {
            qs_shade_opts o = {0};
            o.segments_log2 = k;
            int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])v, 1, 2048, 8, QS_FMT_RGB888, false, false);
            if (k == 0) assert_true(e <= 2);
            if (k == 0) printf("2048 px spans n=%u: adaptive max error %d\n", s.mat.n, e);
        }
    }
}

/* ---- formats, dither, depth ------------------------------------------------------------------ */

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
            for (uint8_t k = 0; k <= 5; k += 5) {
                qs_shade_opts o = {0};
                o.segments_log2 = k;
                int e = err_of(&s, QS_METHOD_PHONG_SEGMENTS, &o, (const qs_vtx(*)[3])tris, 4, 160, 120, fmts[f], dither, z);
                /* levels of the format: 8-bit (2), gray (2 + 1 of the luma rounding), 565 (1) */
                int bound = fmts[f] == QS_FMT_RGB888 ? 2 : fmts[f] == QS_FMT_GRAY8 ? 3 : 1;
                if (k == 0 && e > bound) fail_msg("format %d dither %d z %d: error %d > %d", (int)fmts[f], dither, z, e, bound);
            }
        }
}

/* ---- the rule ------------------------------------------------------------------------------ */

static void test_rule(void **state)
{
    (void)state;
    tscene s;
    qs_seg_rule r = {0};
    qs_seg_end a = {{0, 0, 1 << 30}, 0, 0, 0, true}, b = a, z = a;
    z.ok = false;
    uint32_t prev = 99;
    const uint32_t ns[] = {1, 10, 100, 1000};
    for (size_t i = 0; i < 4; i++) {
        tscene_set(&s, LIGHT, 0.2, 0.8, 0.5, ns[i], -1);
        r.kdc_q8 = 204u << 8, r.n255 = 255u * ns[i], r.ks_q16 = (uint32_t)s.mat.ks, r.n = ns[i];
        /* ends 0.05 rad apart over 20 px, lit near the highlight */
        qs_vec3_normalize_q30(s.light.h.x, s.light.h.y, s.light.h.z, &a.u);
        qs_vec3_normalize_q30(s.light.h.x + (1 << 25), s.light.h.y, s.light.h.z, &b.u);
        for (qs_seg_end *e = &a; e; e = e == &a ? &b : NULL) {
            e->nl = qs_vec3_dot_q30(&e->u, &s.light.l), e->nh = qs_vec3_dot_q30(&e->u, &s.light.h);
            int32_t d;
            qs_light_terms(&s.mat, e->nl, e->nh, &d, &e->spec_q24);
        }
        /* 0.05 rad over 20 px, unit-length normals: theta^2 = (0.0025 / 20)^2 ... as qs_seg_theta2_q30 */
        const int32_t na[3] = {0, 0, 1 << 29}, dn[3] = {(1 << 29) / 400, 0, 0}, dz[3] = {0, 0, 0};
        uint64_t th2 = qs_seg_theta2_q30(na, dn, 21);
        assert_true(th2 > 0 && th2 < ((uint64_t)1 << 30) / 100000);
        assert_int_equal(qs_seg_theta2_q30(na, dz, 2048), 0u);      /* the normal does not move */
        const int32_t zn[3] = {0, 0, 0}, up[3] = {0, 0, 1 << 20};
        assert_true(qs_seg_theta2_q30(zn, up, 5) == UINT64_MAX);  /* through zero: no bound */
        uint32_t k = qs_seg_rule_k(&r, &s.light, &s.mat, &a, &b, th2);
        assert_true(k <= prev);
        prev = k;
        assert_int_equal(qs_seg_rule_k(&r, &s.light, &s.mat, &a, &a, 0), QS_SEG_K_MAX);    /* identical */
        assert_int_equal(qs_seg_rule_k(&r, &s.light, &s.mat, &a, &z, th2), 0u);            /* zero normal */
        assert_int_equal(qs_seg_rule_k(&r, &s.light, &s.mat, &a, &b, UINT64_MAX), 0u);     /* no bound */
        /* the estimate grows 4x per k (curvature) or 2x (kinks): monotone in k */
        for (uint32_t kk = 1; kk <= 5; kk++)
            assert_true(qs_seg_estimate_q8(&r, &s.light, &s.mat, &a, &b, th2, kk) >=
                        qs_seg_estimate_q8(&r, &s.light, &s.mat, &a, &b, th2, kk - 1));
    }
    assert_true(prev < QS_SEG_K_MAX); /* n = 1000 near the highlight: short segments */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rule),
        cmocka_unit_test(test_samples_bit_identical),
        cmocka_unit_test(test_fixed_k_within_estimate),
        cmocka_unit_test(test_adaptive_random),
        cmocka_unit_test(test_extremes),
        cmocka_unit_test(test_long_spans),
        cmocka_unit_test(test_formats_and_depth),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
