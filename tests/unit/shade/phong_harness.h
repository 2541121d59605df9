/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/phong_harness.h - shared harness of the Phong-method tests (test_phong_pair.c,
 * test_phong_segments.c): guarded targets, a double per-pixel Blinn-Phong reference, error
 * counting against it, random lit triangles. Include after cmocka.h, <math.h> and test_rng.h. */
#ifndef QSHADE_TESTS_PHONG_HARNESS_H
#define QSHADE_TESTS_PHONG_HARNESS_H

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

/* The extreme triangles of the Phong tests for scene s (its H): spans of 1, 2 and 3 px, the
 * highlight at a vertex, along an edge and at a span end, inside 200 x 150. Returns 6. */
static __attribute__((unused)) int extreme_tris(const tscene *s, qs_vtx tri[8][3])
{
    const uint8_t w[3] = {255, 255, 255}, tint[3] = {200, 120, 60};
    double hx = s->light.h.x / 1073741824.0, hy = s->light.h.y / 1073741824.0, hz = s->light.h.z / 1073741824.0;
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
    return nt + 1;
}

/* The scene of the format and depth tests: four random triangles in 160 x 120, two depths. */
static __attribute__((unused)) void formats_scene(tscene *s, qs_vtx tris[4][3])
{
    tscene_set(s, LIGHT, 0.2, 0.7, 0.5, 60, -1);
    for (int t = 0; t < 4; t++) {
        rand_tri(tris[t], 160, 120, 0.5, true, 20);
        for (int i = 0; i < 3; i++) tris[t][i].depth_q8 = (uint32_t)(t % 2 ? 200 : 100) << 8;
    }
}

#endif
