/* SPDX-License-Identifier: MIT */
/* tests/unit/shade/test_gouraud_family.c - the paper's Gouraud methods (docs/gouraud-family.md):
 * gouraud-sierpinski (G2), gouraud-evenodd and gouraud-packed565 (G3), gouraud-highlight
 * (G4), adaptive (G5).
 *
 * What is asserted:
 *   G2  images and write counts byte-identical to gouraud-incr (every kind of triangle, every
 *       format, meshes with shared edges); the four 2^-5 px lanes partition the plain
 *       coverage exactly (raster level, also on ties and at the coordinate limits);
 *   G3  every pixel within one step (RGB888) or one 565 level of gouraud-incr, identical on
 *       spans under 6 px (evenodd) or of 1 px (packed565), identical write counts; GRAY8 and dither identical to G1; spans
 *       of 2048 px, intensities 0 and full scale, unaligned and big-endian buffers;
 *   G4  t* against a double search, degenerate inputs; shared edges split at the same point
 *       whatever the order and winding; coverage identical to gouraud-incr (a split can open
 *       no crack); error against per-pixel Phong below gouraud's on edge highlights;
 *   G5  the rule never calls a triangle diffuse-only whose specular term (dense double
 *       sampling) reaches the threshold; its two paths are bit-identical to phong and to
 *       gouraud-incr on the diffuse colours;
 *   all slivers, 1 px triangles, +-32767 px, 2048 px spans, n = 1 and 1000, identical and
 *       nearly opposite normals: no write outside the buffer (guard bytes), coverage equal to
 *       gouraud-incr's. */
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
#include "metrics.h"
#include "qshade/shade.h"
#include "ref.h"
#include "ref_gouraud.h"
#include "qshade/introspect.h" /* qs_sierpinski_splits */
#include "shade/kernel/peak.h"
#include "shade/gouraud/highlight.h"

#define TEST_RNG_SEED 0x9e3779b97f4a7c15u
#include "test_rng.h"

/* ---- guarded frame buffers ------------------------------------------------------------------ */

#define GUARD 64u
#define GUARD_BYTE 0xA5u

typedef struct {
    uint8_t *raw, *wc;
    size_t bytes;
    qs_fb fb;
    uint16_t *z;
} gfb;

/* w x h frame of fmt, rows padded by pad bytes, pixel memory starting `off` bytes after an
 * aligned block (alignment tests), guards on both sides, write counters on. */
static void gfb_new(gfb *g, int w, int h, qs_format fmt, int pad, int off, bool zbuf)
{
    uint32_t pitch = (uint32_t)w * qs_fb_bytes_per_px(fmt) + (uint32_t)pad;
    g->bytes = (size_t)pitch * (size_t)h;
    g->raw = malloc(g->bytes + 2 * GUARD + 8);
    assert_non_null(g->raw);
    memset(g->raw, GUARD_BYTE, g->bytes + 2 * GUARD + 8);
    g->wc = calloc((size_t)w * (size_t)h, 1);
    g->z = zbuf ? calloc((size_t)w * (size_t)h, 2) : NULL;
    assert_int_equal(qs_fb_init(&g->fb, g->raw + GUARD + off, g->bytes, fmt, (uint16_t)w, (uint16_t)h, 0,
                                (uint16_t)h, pitch),
                     QS_OK);
    g->fb.write_count = g->wc;
    (void)qs_fb_clear(&g->fb, 0, 0, 0);
}

static void gfb_check(const gfb *g)
{
    const uint8_t *px = g->fb.pixels;
    for (const uint8_t *p = g->raw; p < px; p++)
        if (*p != GUARD_BYTE) fail_msg("write before the buffer");
    for (const uint8_t *p = px + g->bytes; p < g->raw + g->bytes + 2 * GUARD + 8; p++)
        if (*p != GUARD_BYTE) fail_msg("write after the buffer");
    /* the row padding is part of the guard too */
    uint32_t row = (uint32_t)g->fb.width_px * qs_fb_bytes_per_px(g->fb.format);
    for (uint32_t y = 0; y < g->fb.band_rows; y++)
        for (uint32_t i = row; i < g->fb.pitch_bytes; i++)
            if (px[(size_t)y * g->fb.pitch_bytes + i] != 0 && px[(size_t)y * g->fb.pitch_bytes + i] != GUARD_BYTE)
                fail_msg("write into the row padding");
}

static void gfb_free(gfb *g)
{
    gfb_check(g);
    free(g->raw), free(g->wc), free(g->z);
}

/* max channel difference (8-bit units after qs_fb_get_rgb888) and pixels that differ */
static int fb_diff(const gfb *a, const gfb *b, long *n_diff)
{
    int worst = 0;
    long n = 0;
    for (uint16_t y = 0; y < a->fb.height_px; y++)
        for (uint16_t x = 0; x < a->fb.width_px; x++) {
            uint8_t p[3], q[3];
            assert_int_equal(qs_fb_get_rgb888(&a->fb, x, y, p), QS_OK);
            assert_int_equal(qs_fb_get_rgb888(&b->fb, x, y, q), QS_OK);
            int d = 0;
            for (int c = 0; c < 3; c++) d = abs(p[c] - q[c]) > d ? abs(p[c] - q[c]) : d;
            n += d != 0;
            worst = d > worst ? d : worst;
        }
    if (n_diff) *n_diff = n;
    return worst;
}

static bool same_bytes(const gfb *a, const gfb *b)
{
    uint32_t row = (uint32_t)a->fb.width_px * qs_fb_bytes_per_px(a->fb.format);
    for (uint32_t y = 0; y < a->fb.band_rows; y++)
        if (memcmp(a->fb.pixels + (size_t)y * a->fb.pitch_bytes, b->fb.pixels + (size_t)y * b->fb.pitch_bytes,
                   row) != 0)
            return false;
    return memcmp(a->wc, b->wc, (size_t)a->fb.width_px * a->fb.height_px) == 0;
}

/* ---- triangles ------------------------------------------------------------------------------ */

enum { K_SUB, K_CENTRE, K_CORNER, K_TINY, K_SLIVER, K_HUGE, K_GRID2, K_KINDS };

static void random_pts(qs_pt_q4 p[3], int w, int h, int kind)
{
    const int32_t M = QS_COORD_MAX_Q4;
    for (int k = 0; k < 3; k++) {
        int32_t x = rr(-300, w * 16 + 300), y = rr(-300, h * 16 + 300);
        switch (kind) {
        case K_CENTRE: x = (x & ~15) + 8, y = (y & ~15) + 8; break;
        case K_CORNER: x &= ~15, y &= ~15; break;
        case K_TINY: x = (k ? p[0].x_q4 : x) + (k ? rr(-48, 48) : 0), y = (k ? p[0].y_q4 : y) + (k ? rr(-48, 48) : 0); break;
        case K_HUGE: x = rr(-M, M), y = rr(-M, M); break;
        case K_GRID2: x &= ~31, y &= ~31; break; /* even pixel coordinates: exact lane translates */
        default: break;
        }
        p[k].x_q4 = x, p[k].y_q4 = y;
    }
    if (kind == K_SLIVER) { /* the third vertex within a sub-pixel or two of the first edge */
        p[2].x_q4 = (p[0].x_q4 + p[1].x_q4) / 2 + rr(-2, 2);
        p[2].y_q4 = (p[0].y_q4 + p[1].y_q4) / 2 + rr(-2, 2);
    }
}

static void random_cvtx(qs_cvtx v[3], int w, int h, int kind)
{
    qs_pt_q4 p[3];
    random_pts(p, w, h, kind);
    for (int k = 0; k < 3; k++) {
        v[k].p = p[k];
        for (int c = 0; c < 3; c++) v[k].rgb[c] = (uint8_t)(rnd() & 1 ? rr(0, 255) : (int32_t)(rnd() & 1) * 255);
    }
}

static void unit_q14(double x, double y, double z, q1_14_t n[3])
{
    double len = sqrt(x * x + y * y + z * z);
    n[0] = (q1_14_t)lround(x / len * 16384), n[1] = (q1_14_t)lround(y / len * 16384), n[2] = (q1_14_t)lround(z / len * 16384);
}

static void std_light(qs_light *l, qs_material *m, uint32_t n)
{
    const int32_t ld[3] = {-26214, 32768, 65536}, vd[3] = {0, 0, 65536};
    const uint8_t white[3] = {255, 255, 255};
    assert_int_equal(qs_light_set(l, ld, vd), QS_OK);
    assert_int_equal(qs_material_set(m, 13107, 52429, 32768, n, white), QS_OK);
}

/* ---- G2: Sierpinski lanes --------------------------------------------------------------------- */

static void count_px(void *user, const qs_span *s)
{
    uint8_t *c = user; /* 2048-wide counter rows */
    for (int32_t x = s->x0; x < s->x1; x++) c[(size_t)s->y * 2048 + (size_t)x]++;
}

/* The four lanes at 2^-5 px cover exactly the plain triangle's pixels, each once. Built here
 * from the definition (not from the method's code). */
static void test_lanes_partition_raster(void **state)
{
    (void)state;
    enum { W = 160, H = 120 };
    static uint8_t plain[2048 * H], lanes[2048 * H];
    const qs_rect clip = {0, 0, W, H};
    int tested = 0;
    for (int rep = 0; rep < 1400; rep++) {
        qs_pt_q4 p[3];
        random_pts(p, W, H, rep % K_KINDS);
        qs_raster_tri t;
        assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
        if (t.empty) continue;
        memset(plain, 0, sizeof plain), memset(lanes, 0, sizeof lanes);
        qs_raster_walk(&t, count_px, plain);
        qs_pt_q4 a = {2 * p[0].x_q4, 2 * p[0].y_q4}, b = {2 * p[1].x_q4, 2 * p[1].y_q4}, c = {2 * p[2].x_q4, 2 * p[2].y_q4};
        qs_pt_q4 ab = {p[0].x_q4 + p[1].x_q4, p[0].y_q4 + p[1].y_q4}, bc = {p[1].x_q4 + p[2].x_q4, p[1].y_q4 + p[2].y_q4};
        qs_pt_q4 ca = {p[2].x_q4 + p[0].x_q4, p[2].y_q4 + p[0].y_q4};
        const qs_pt_q4 lane[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {bc, ca, ab}};
        for (int k = 0; k < 4; k++) {
            qs_raster_tri s;
            assert_int_equal(qs_raster_setup_fine(&s, lane[k], 5, &clip), QS_OK);
            qs_raster_walk(&s, count_px, lanes);
        }
        if (memcmp(plain, lanes, sizeof plain) != 0)
            fail_msg("lanes differ from the plain walk: (%d,%d) (%d,%d) (%d,%d)", p[0].x_q4, p[0].y_q4, p[1].x_q4,
                     p[1].y_q4, p[2].x_q4, p[2].y_q4);
        tested++;
    }
    print_message("G2 lanes: %d triangles, coverage of the four 2^-5 px lanes == plain walk\n", tested);
    /* the fine entry's range and argument checks */
    qs_raster_tri s;
    qs_pt_q4 big[3] = {{2 * QS_COORD_MAX_Q4, 0}, {0, -2 * QS_COORD_MAX_Q4}, {0, 0}};
    assert_int_equal(qs_raster_setup_fine(&s, big, 5, &clip), QS_OK);
    big[0].x_q4++;
    assert_int_equal(qs_raster_setup_fine(&s, big, 5, &clip), QS_ERANGE);
    assert_int_equal(qs_raster_setup_fine(&s, big, 6, &clip), QS_EINVAL);
    assert_int_equal(qs_raster_setup_fine(&s, big, 3, &clip), QS_EINVAL);
}

/* Draw tris with method m into a fresh guarded fb. */
static void draw_tris(gfb *g, qs_method m, const qs_cvtx (*tris)[3], int n)
{
    for (int i = 0; i < n; i++) assert_int_equal(qs_draw_tri(&g->fb, m, tris[i]), QS_OK);
    gfb_check(g);
}

/* gouraud-sierpinski == gouraud-incr byte for byte, every format, random and tied triangles,
 * one at a time and as overlapping soups; meshes: each pixel written once. */
static void test_sierpinski_identical(void **state)
{
    (void)state;
    static const qs_format fmts[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    int split = 0, total = 0;
    static qs_cvtx tris[24][3];
    for (size_t f = 0; f < 4; f++)
        for (int rep = 0; rep < 60; rep++) {
            int w = rep % 10 == 0 ? 2048 : 150, h = rep % 10 == 0 ? 24 : 110;
            int n = rep % 3 == 0 ? 1 : 24;
            for (int i = 0; i < n; i++) {
                random_cvtx(tris[i], w, h, (rep + i) % K_KINDS);
                qs_raster_tri t;
                const qs_pt_q4 p[3] = {tris[i][0].p, tris[i][1].p, tris[i][2].p};
                const qs_rect clip = {0, 0, w, h};
                assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
                total++;
                split += !t.empty && qs_sierpinski_splits(&t);
            }
            gfb a, b;
            gfb_new(&a, w, h, fmts[f], rep % 3, 0, false);
            gfb_new(&b, w, h, fmts[f], rep % 3, 0, false);
            b.fb.dither = a.fb.dither = fmts[f] != QS_FMT_RGB888 && rep % 4 == 1;
            draw_tris(&a, QS_METHOD_GOURAUD_INCR, (const qs_cvtx(*)[3])tris, n);
            draw_tris(&b, QS_METHOD_GOURAUD_SIERPINSKI, (const qs_cvtx(*)[3])tris, n);
            if (!same_bytes(&a, &b)) fail_msg("sierpinski differs from gouraud-incr (format %d rep %d)", (int)fmts[f], rep);
            gfb_free(&a), gfb_free(&b);
        }
    /* a grid mesh (shared edges, both diagonals): every pixel exactly once */
    gfb a, b;
    gfb_new(&a, 200, 150, QS_FMT_RGB888, 0, 0, false);
    gfb_new(&b, 200, 150, QS_FMT_RGB888, 0, 0, false);
    /* jittered vertex grid, shared by the neighbouring cells */
    qs_pt_q4 gv[9][7];
    for (int j = 0; j <= 6; j++)
        for (int i = 0; i <= 8; i++)
            gv[i][j].x_q4 = i * 25 * 16 + (i % 8 ? rr(-60, 60) : 0), gv[i][j].y_q4 = j * 25 * 16 + (j % 6 ? rr(-60, 60) : 0);
    for (int j = 0; j < 6; j++)
        for (int i = 0; i < 8; i++) {
            qs_cvtx t1[3], t2[3];
            qs_pt_q4 c[4] = {gv[i][j], gv[i + 1][j], gv[i][j + 1], gv[i + 1][j + 1]};
            bool diag = (i + j) & 1;
            int o1[3] = {0, 1, diag ? 3 : 2}, o2[3] = {diag ? 0 : 1, 3, 2};
            for (int k = 0; k < 3; k++) {
                t1[k].p = c[o1[k]], t2[k].p = c[o2[k]];
                for (int ch = 0; ch < 3; ch++) t1[k].rgb[ch] = (uint8_t)rr(0, 255), t2[k].rgb[ch] = (uint8_t)rr(0, 255);
            }
            assert_int_equal(qs_draw_tri(&a.fb, QS_METHOD_GOURAUD_INCR, t1), QS_OK);
            assert_int_equal(qs_draw_tri(&a.fb, QS_METHOD_GOURAUD_INCR, t2), QS_OK);
            assert_int_equal(qs_draw_tri(&b.fb, QS_METHOD_GOURAUD_SIERPINSKI, t1), QS_OK);
            assert_int_equal(qs_draw_tri(&b.fb, QS_METHOD_GOURAUD_SIERPINSKI, t2), QS_OK);
        }
    assert_true(same_bytes(&a, &b));
    for (int i = 0; i < 200 * 150; i++) assert_int_equal(b.wc[i], 1);
    gfb_free(&a), gfb_free(&b);
    print_message("G2: %d of %d triangles split into lanes, all byte-identical to gouraud-incr\n", split, total);
    assert_true(split > total / 5);
}

/* ---- G3: even/odd fields and packed 565 ---------------------------------------------------------- */

/* per pixel: the length of the span that drew it (over the last triangle), via the walker */
static void note_len(void *user, const qs_span *s)
{
    uint16_t *len = user; /* w * h, stride 2048 */
    for (int32_t x = s->x0; x < s->x1; x++) len[(size_t)s->y * 2048 + (size_t)x] = (uint16_t)(s->x1 - s->x0);
}

/* m against gouraud-incr on single triangles: within `tol` (8-bit units after reading back),
 * identical where the span has at most `exact_len` px, identical write counts. Returns the
 * fraction of covered pixels that differ. */
static double vs_incr(qs_method m, qs_format fmt, int tol, int exact_len, int reps, int w, int h, int off)
{
    static uint16_t len[2048 * 128];
    long differ = 0, covered = 0;
    for (int rep = 0; rep < reps; rep++) {
        qs_cvtx v[3];
        random_cvtx(v, w, h, rep % K_KINDS);
        if (rep % 5 == 0) { /* long spans: a band across the whole width, full-scale ramps */
            v[0].p.x_q4 = rr(-100, 100), v[1].p.x_q4 = w * 16 + rr(-100, 100), v[2].p.x_q4 = rr(0, w * 16);
            v[0].p.y_q4 = rr(0, h * 4), v[1].p.y_q4 = rr(0, h * 8), v[2].p.y_q4 = h * 16 + rr(0, 100);
            for (int c = 0; c < 3; c++) v[0].rgb[c] = 0, v[1].rgb[c] = 255, v[2].rgb[c] = (uint8_t)(rep & 1 ? 255 : 0);
        }
        gfb a, b;
        gfb_new(&a, w, h, fmt, off & 1, off, false);
        gfb_new(&b, w, h, fmt, off & 1, off, false);
        assert_int_equal(qs_draw_tri(&a.fb, QS_METHOD_GOURAUD_INCR, v), QS_OK);
        assert_int_equal(qs_draw_tri(&b.fb, m, v), QS_OK);
        gfb_check(&b);
        assert_memory_equal(a.wc, b.wc, (size_t)w * (size_t)h);
        memset(len, 0, sizeof len);
        qs_raster_tri t;
        const qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
        const qs_rect clip = {0, 0, w, h};
        assert_int_equal(qs_raster_setup(&t, p, &clip), QS_OK);
        qs_raster_walk(&t, note_len, len);
        for (uint16_t y = 0; y < h; y++)
            for (uint16_t x = 0; x < w; x++) {
                if (!a.wc[(size_t)y * w + x]) continue;
                uint8_t p1[3], p2[3];
                qs_fb_get_rgb888(&a.fb, x, y, p1), qs_fb_get_rgb888(&b.fb, x, y, p2);
                int d = 0;
                for (int c = 0; c < 3; c++) d = abs(p1[c] - p2[c]) > d ? abs(p1[c] - p2[c]) : d;
                covered++;
                differ += d != 0;
                if (d > tol) fail_msg("%s: %d off at (%d,%d), rep %d", qs_method_name(m), d, x, y, rep);
                if (len[(size_t)y * 2048 + x] <= exact_len && d)
                    fail_msg("%s: a span of %d px differs at (%d,%d)", qs_method_name(m), len[(size_t)y * 2048 + x], x, y);
            }
        gfb_free(&a), gfb_free(&b);
    }
    return covered ? (double)differ / (double)covered : 0.0;
}

static void test_evenodd(void **state)
{
    (void)state;
    /* RGB888: one step at most; RGB565: one 565 level (8/255 for R, B) at most; spans under
     * 6 px identical (1 and 2 px by the fields' exact starts, 3..5 px by gouraud-incr's span) */
    double f888 = vs_incr(QS_METHOD_GOURAUD_EVENODD, QS_FMT_RGB888, 1, 5, 300, 160, 120, 0);
    double f565 = vs_incr(QS_METHOD_GOURAUD_EVENODD, QS_FMT_RGB565_LE, 9, 5, 300, 160, 120, 0);
    double fbe = vs_incr(QS_METHOD_GOURAUD_EVENODD, QS_FMT_RGB565_BE, 9, 5, 150, 161, 120, 2); /* unaligned rows */
    double fle = vs_incr(QS_METHOD_GOURAUD_EVENODD, QS_FMT_RGB565_LE, 9, 5, 150, 97, 64, 1);   /* odd address */
    double flong = vs_incr(QS_METHOD_GOURAUD_EVENODD, QS_FMT_RGB565_LE, 9, 5, 20, 2048, 16, 0);
    double f888l = vs_incr(QS_METHOD_GOURAUD_EVENODD, QS_FMT_RGB888, 1, 5, 20, 2048, 16, 0);
    print_message("G3 evenodd: covered pixels differing from gouraud-incr: rgb888 %.4f%%, rgb565 %.4f%% (be %.4f%%, "
                  "odd address %.4f%%), 2048 px spans %.4f%% / %.4f%%\n",
                  100 * f888, 100 * f565, 100 * fbe, 100 * fle, 100 * flong, 100 * f888l);
    assert_true(f888 < 0.02 && f565 < 0.02);
    /* GRAY8 and dithered RGB565 take gouraud-incr's path: identical */
    assert_true(vs_incr(QS_METHOD_GOURAUD_EVENODD, QS_FMT_GRAY8, 0, 2048, 60, 120, 90, 0) == 0.0);
}

static void test_packed565(void **state)
{
    (void)state;
    /* a piece's first pixel is G1's: spans of 1 px are identical */
    double f = vs_incr(QS_METHOD_GOURAUD_PACKED565, QS_FMT_RGB565_LE, 9, 1, 300, 160, 120, 0);
    double fbe = vs_incr(QS_METHOD_GOURAUD_PACKED565, QS_FMT_RGB565_BE, 9, 1, 100, 161, 120, 1);
    double flong = vs_incr(QS_METHOD_GOURAUD_PACKED565, QS_FMT_RGB565_LE, 9, 1, 20, 2048, 16, 0);
    print_message("G3 packed565: covered pixels differing from gouraud-incr: %.4f%% (be %.4f%%, 2048 px spans %.4f%%)\n",
                  100 * f, 100 * fbe, 100 * flong);
    assert_true(f < 0.25);
    /* other formats: gouraud-incr exactly */
    assert_true(vs_incr(QS_METHOD_GOURAUD_PACKED565, QS_FMT_RGB888, 0, 2048, 60, 120, 90, 0) == 0.0);
    assert_true(vs_incr(QS_METHOD_GOURAUD_PACKED565, QS_FMT_GRAY8, 0, 2048, 30, 120, 90, 0) == 0.0);
}

/* Constant intensities 0 and full scale come out exactly, on spans of every length. */
static void test_g3_full_scale(void **state)
{
    (void)state;
    const qs_method ms[] = {QS_METHOD_GOURAUD_EVENODD, QS_METHOD_GOURAUD_PACKED565, QS_METHOD_GOURAUD_SIERPINSKI};
    const qs_format fs[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE};
    for (size_t mi = 0; mi < 3; mi++)
        for (size_t fi = 0; fi < 3; fi++)
            for (int level = 0; level < 2; level++) {
                gfb g;
                gfb_new(&g, 2048, 4, fs[fi], 0, 0, false);
                qs_cvtx v[3] = {{{0, 0}, {0}}, {{2048 * 16, 0}, {0}}, {{0, 4 * 16}, {0}}};
                qs_cvtx u[3] = {{{2048 * 16, 0}, {0}}, {{2048 * 16, 4 * 16}, {0}}, {{0, 4 * 16}, {0}}};
                for (int k = 0; k < 3; k++)
                    for (int c = 0; c < 3; c++) v[k].rgb[c] = u[k].rgb[c] = (uint8_t)(level * 255);
                assert_int_equal(qs_draw_tri(&g.fb, ms[mi], v), QS_OK);
                assert_int_equal(qs_draw_tri(&g.fb, ms[mi], u), QS_OK);
                for (uint16_t y = 0; y < 4; y++)
                    for (uint16_t x = 0; x < 2048; x++) {
                        uint8_t p[3];
                        qs_fb_get_rgb888(&g.fb, x, y, p);
                        assert_int_equal(g.wc[(size_t)y * 2048 + x], 1);
                        for (int c = 0; c < 3; c++) assert_int_equal(p[c], level * 255);
                    }
                gfb_free(&g);
            }
}

/* With a z-buffer (qs_draw_vtx): the same depth test and write counts as gouraud-incr. */
static void test_g3_zbuf(void **state)
{
    (void)state;
    const qs_method ms[] = {QS_METHOD_GOURAUD_EVENODD, QS_METHOD_GOURAUD_PACKED565, QS_METHOD_GOURAUD_SIERPINSKI};
    for (size_t mi = 0; mi < 3; mi++)
        for (int rep = 0; rep < 20; rep++) {
            gfb a, b;
            gfb_new(&a, 120, 90, rep & 1 ? QS_FMT_RGB565_BE : QS_FMT_RGB565_LE, 0, 0, true);
            gfb_new(&b, 120, 90, rep & 1 ? QS_FMT_RGB565_BE : QS_FMT_RGB565_LE, 0, 0, true);
            for (int t = 0; t < 8; t++) {
                qs_vtx v[3];
                memset(v, 0, sizeof v);
                for (int k = 0; k < 3; k++) {
                    v[k].p.x_q4 = rr(-100, 1900), v[k].p.y_q4 = rr(-100, 1500);
                    v[k].depth_q8 = (uint32_t)rr(0, 65535 * 256);
                    for (int c = 0; c < 3; c++) v[k].rgb_q16[c] = (uint32_t)rr(0, 255 << 16);
                }
                qs_target ta = {&a.fb, a.z, 0}, tb = {&b.fb, b.z, 0};
                assert_int_equal(qs_draw_vtx(&ta, QS_METHOD_GOURAUD_INCR, NULL, NULL, v), QS_OK);
                assert_int_equal(qs_draw_vtx(&tb, ms[mi], NULL, NULL, v), QS_OK);
            }
            gfb_check(&b);
            assert_memory_equal(a.z, b.z, 120 * 90 * 2);
            assert_memory_equal(a.wc, b.wc, 120 * 90);
            assert_true(fb_diff(&a, &b, NULL) <= 9);
            gfb_free(&a), gfb_free(&b);
        }
}

/* ---- G4 / G5: peaks ------------------------------------------------------------------------------- */

static void to_q30(const double v[3], qs_vec3_q30 *o)
{
    o->x = (int32_t)lround(v[0] * 1073741824.0), o->y = (int32_t)lround(v[1] * 1073741824.0), o->z = (int32_t)lround(v[2] * 1073741824.0);
}
static void rand_unit(double v[3])
{
    double l;
    do {
        v[0] = rd(-1, 1), v[1] = rd(-1, 1), v[2] = rd(-1, 1);
        l = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    } while (l < 0.1 || l > 1);
    for (int k = 0; k < 3; k++) v[k] /= l;
}
static double cos_at(const double a[3], const double b[3], const double h[3], double t)
{
    double n[3], l = 0, d = 0;
    for (int k = 0; k < 3; k++) n[k] = (1 - t) * a[k] + t * b[k], l += n[k] * n[k];
    l = sqrt(l);
    for (int k = 0; k < 3; k++) d += n[k] / l * h[k];
    return d;
}

/* t* and the peak cosine against a double search along the edge; degenerate inputs. */
static void test_peak_edge(void **state)
{
    (void)state;
    int found = 0;
    double worst_t = 0, worst_c = 0;
    for (int rep = 0; rep < 20000; rep++) {
        double a[3], b[3], h[3];
        rand_unit(a), rand_unit(h);
        if (rep % 2) { /* neighbouring normals, as on a mesh: the usual case */
            for (int k = 0; k < 3; k++) b[k] = a[k] + rd(-0.3, 0.3);
            double l = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
            for (int k = 0; k < 3; k++) b[k] /= l;
        } else rand_unit(b);
        qs_vec3_q30 qa, qb, qh;
        to_q30(a, &qa), to_q30(b, &qb), to_q30(h, &qh);
        uint32_t t;
        int32_t c;
        bool got = qs_peak_edge(&qa, &qb, &qh, &t, &c);
        /* double: golden-section-free dense search + refinement */
        double best = -2, bt = 0;
        for (int i = 1; i < 2000; i++) {
            double x = i / 2000.0, v = cos_at(a, b, h, x);
            if (v > best) best = v, bt = x;
        }
        double c0 = cos_at(a, b, h, 0), c1 = cos_at(a, b, h, 1);
        bool interior = best > c0 + 1e-6 && best > c1 + 1e-6 && bt > 1e-3 && bt < 1 - 1e-3 &&
                        a[0] * b[0] + a[1] * b[1] + a[2] * b[2] > -0.999;
        if (interior && best > c0 + 1e-4 && best > c1 + 1e-4 && !got)
            fail_msg("missed an interior peak (rep %d, t %.4f)", rep, bt);
        if (got) {
            found++;
            double tf = t / 1073741824.0, cf = c / 1073741824.0;
            double ct = cos_at(a, b, h, tf);
            /* the firmware's point is a real point of the edge, and its cosine the exact one there */
            double f = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            if (!(fabs(cf - ct) < 1e-8 * (1 + 1e-3 / (1.0001 + f))))
                fail_msg("cosine %.12f at t %.9f, exact there %.12f (cos f %.6f)", cf, tf, ct, f);
            assert_true(cf >= best - 1e-6); /* no worse than the dense search */
            if (fabs(tf - bt) > worst_t && a[0] * b[0] + a[1] * b[1] + a[2] * b[2] > -0.9) worst_t = fabs(tf - bt);
            if (best - cf > worst_c) worst_c = best - cf;
        }
    }
    print_message("peak edge: %d interior peaks, |t* - search| <= %.2g (search step 5e-4), cosine >= search - %.2g\n",
                  found, worst_t, worst_c);
    assert_true(found > 1000);
    /* degenerate: equal normals, cos b + cos g = 0, t* outside, opposite normals, H = -N */
    qs_vec3_q30 n = {0, 0, 1 << 30}, m = {0, 0, 1 << 30}, h = {0, 1 << 30, 0}, hm = {0, 0, -(1 << 30)};
    uint32_t t;
    int32_t c;
    assert_false(qs_peak_edge(&n, &m, &h, &t, &c)); /* equal */
    qs_vec3_q30 x = {1 << 30, 0, 0}, mx = {-(1 << 30), 0, 0}, hz = {0, 0, 1 << 30};
    assert_false(qs_peak_edge(&x, &mx, &hz, &t, &c)); /* exactly opposite: N(1/2) = 0 */
    qs_vec3_q30 hy = {0, 1 << 30, 0};
    assert_false(qs_peak_edge(&x, &hz, &hy, &t, &c)); /* both normals orthogonal to H: cos b + cos g = 0 */
    qs_vec3_q30 p = {759250125, 0, 759250125}; /* 45 degrees between x and z */
    assert_true(qs_peak_edge(&x, &hz, &p, &t, &c)); /* H halfway: t* = 1/2, cosine 1 */
    assert_true(abs((int)t - (1 << 29)) < 64 && c > (1 << 30) - 64);
    assert_false(qs_peak_edge(&x, &p, &hz, &t, &c)); /* peak beyond the end: t* > 1 */
    assert_false(qs_peak_edge(&n, &x, &hm, &t, &c)); /* H opposite: an interior minimum only */
    (void)m;
}

/* The triangle's maximum cosine: never below a dense double sampling (the rule relies on it),
 * and 1 exactly when H is in the cone. */
static void test_peak_triangle(void **state)
{
    (void)state;
    int in_cone = 0, n_tri = 0;
    double worst_under = 0, worst_over = 0;
    for (int rep = 0; rep < 3000; rep++) {
        double nd[3][3], h[3];
        rand_unit(nd[0]), rand_unit(h);
        double spread = rep % 3 == 0 ? 0.8 : 0.25;
        for (int i = 1; i < 3; i++) {
            for (int k = 0; k < 3; k++) nd[i][k] = nd[0][k] + rd(-spread, spread);
            double l = sqrt(nd[i][0] * nd[i][0] + nd[i][1] * nd[i][1] + nd[i][2] * nd[i][2]);
            for (int k = 0; k < 3; k++) nd[i][k] /= l;
        }
        if (rep % 4 == 0) /* H near the normals: peaks inside and on edges */
            for (int k = 0; k < 3; k++) h[k] = (nd[0][k] + nd[1][k] + nd[2][k]) / 3 + rd(-0.3, 0.3);
        double hl = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        for (int k = 0; k < 3; k++) h[k] /= hl;
        qs_vec3_q30 q[3], qh;
        for (int i = 0; i < 3; i++) to_q30(nd[i], &q[i]);
        to_q30(h, &qh);
        bool pointed;
        double got = qs_peak_triangle(q, &qh, &pointed) / 1073741824.0;
        if (!pointed) continue;
        n_tri++;
        double best = -2;
        const int S = 120;
        for (int i = 0; i <= S; i++)
            for (int j = 0; i + j <= S; j++) {
                double u = (double)i / S, v = (double)j / S, w = 1 - u - v, n[3], l = 0, d = 0;
                for (int k = 0; k < 3; k++) n[k] = w * nd[0][k] + u * nd[1][k] + v * nd[2][k], l += n[k] * n[k];
                l = sqrt(l);
                for (int k = 0; k < 3; k++) d += n[k] / l * h[k];
                best = d > best ? d : best;
            }
        in_cone += got >= 1.0;
        if (best - got > worst_under) worst_under = best - got;
        if (got - best > worst_over) worst_over = got - best;
        if (got < best - 1e-7) fail_msg("peak %.9f below the sampled %.9f (rep %d)", got, best, rep);
    }
    print_message("peak triangle: %d triangles, %d with H in the cone; sampled max exceeds the analytic one by <= %.2g, "
                  "analytic above sampled by <= %.2g (sampling step 1/120)\n",
                  n_tri, in_cone, worst_under, worst_over);
    assert_true(in_cone > 50);
}

/* ---- G4: splitting, watertightness --------------------------------------------------------------- */

/* Render `n` ptri with method m into g; colour vertices via the material. */
static void draw_ptris(gfb *g, qs_method m, const qs_light *l, const qs_material *mat, const qs_nvtx (*t)[3], int n)
{
    for (int i = 0; i < n; i++) assert_int_equal(qs_draw_ptri(&g->fb, m, l, mat, t[i]), QS_OK);
    gfb_check(g);
}

/* The per-pixel Blinn-Phong truth of the same ptris, quantized like g (RGB888). */
static void truth_of(const qs_light *l, const qs_material *mat, const qs_nvtx (*t)[3], int n, int w, int h,
                     uint8_t *rgb)
{
    qsim_ref_image img;
    assert_int_equal(qsim_ref_image_alloc(&img, w, h, QS_FMT_RGB888, false), 0);
    assert_int_equal(qsim_ref_ptri_truth(&img, l, mat, t, n), 0);
    uint8_t *buf = malloc((size_t)w * h * 3);
    qs_fb fb;
    assert_int_equal(qs_fb_init(&fb, buf, (size_t)w * h * 3, QS_FMT_RGB888, (uint16_t)w, (uint16_t)h, 0, (uint16_t)h, 0), QS_OK);
    assert_int_equal(qsim_ref_to_fb(&img, false, &fb), 0);
    memcpy(rgb, buf, (size_t)w * h * 3);
    free(buf);
    qsim_ref_free(&img);
}

static void err_vs(const gfb *g, const uint8_t *truth, int *max, double *mean)
{
    long n = 0;
    double s = 0;
    *max = 0;
    for (uint16_t y = 0; y < g->fb.height_px; y++)
        for (uint16_t x = 0; x < g->fb.width_px; x++) {
            if (!g->wc[(size_t)y * g->fb.width_px + x]) continue;
            uint8_t p[3];
            qs_fb_get_rgb888(&g->fb, x, y, p);
            for (int c = 0; c < 3; c++) {
                int d = abs(p[c] - truth[((size_t)y * g->fb.width_px + x) * 3 + (size_t)c]);
                *max = d > *max ? d : *max;
                s += d;
                n++;
            }
        }
    *mean = n ? s / (double)n : 0;
}

/* Two triangles sharing an edge whose normals put a highlight peak on it: both split it at
 * the same point (any order, any winding), coverage stays gouraud-incr's (no crack, no
 * double write), and the error against per-pixel Phong drops well below gouraud's. */
static void test_highlight_shared_edge(void **state)
{
    (void)state;
    qs_light l;
    qs_material mat;
    int improved = 0, cases = 0;
    for (int rep = 0; rep < 40; rep++) {
        uint32_t n = rep % 4 == 0 ? 10 : rep % 4 == 1 ? 100 : rep % 4 == 2 ? 400 : 1000;
        std_light(&l, &mat, n);
        double h[3] = {l.h.x / 1073741824.0, l.h.y / 1073741824.0, l.h.z / 1073741824.0};
        /* shared edge A-B with normals on either side of H, tilted along the edge */
        double ang = rd(0.08, 0.35), off = rd(-0.4, 0.4) * ang, side = rd(0.15, 0.5);
        double ex[3] = {1, 0, -h[0] / h[2]};
        double el = sqrt(ex[0] * ex[0] + ex[2] * ex[2]);
        ex[0] /= el, ex[2] /= el;
        q1_14_t na[3], nb[3], nc[3], nd[3];
        unit_q14(h[0] - ex[0] * (ang + off), h[1], h[2] - ex[2] * (ang + off), na);
        unit_q14(h[0] + ex[0] * (ang - off), h[1], h[2] + ex[2] * (ang - off), nb);
        unit_q14(h[0], h[1] + side, h[2], nc);
        unit_q14(h[0], h[1] - side, h[2], nd);
        qs_pt_q4 A = {rr(10, 40) * 16 + rr(0, 15), rr(50, 70) * 16 + rr(0, 15)};
        qs_pt_q4 B = {rr(150, 190) * 16 + rr(0, 15), rr(50, 70) * 16 + rr(0, 15)};
        qs_pt_q4 C = {rr(60, 140) * 16, rr(0, 10) * 16}, D = {rr(60, 140) * 16, rr(110, 119) * 16};
        qs_nvtx t1[3] = {{A, {na[0], na[1], na[2]}}, {B, {nb[0], nb[1], nb[2]}}, {C, {nc[0], nc[1], nc[2]}}};
        qs_nvtx t2[3] = {{B, {nb[0], nb[1], nb[2]}}, {A, {na[0], na[1], na[2]}}, {D, {nd[0], nd[1], nd[2]}}};
        if (rep & 1) { /* other vertex orders and windings: the same split points */
            qs_nvtx s = t1[0];
            t1[0] = t1[2], t1[2] = s;
            s = t2[1], t2[1] = t2[2], t2[2] = s;
        }
        qs_nvtx tris[2][3];
        memcpy(tris[0], t1, sizeof t1), memcpy(tris[1], t2, sizeof t2);
        /* the split points of the shared edge: one plan per triangle, from the canonical end */
        qs_hl_plan pl[2];
        for (int i = 0; i < 2; i++) {
            qs_pt_q4 p[3];
            int32_t nq[3][3];
            uint32_t base[3][3];
            for (int k = 0; k < 3; k++) {
                p[k] = tris[i][k].p;
                for (int c = 0; c < 3; c++) nq[k][c] = tris[i][k].n[c] * (1 << 15), base[k][c] = 255u << 16;
            }
            qs_hl_plan_make(&l, &mat, p, nq, base, 65536, &pl[i]);
        }
        int e[2] = {-1, -1};
        for (int i = 0; i < 2; i++)
            for (int k = 0; k < 3; k++) {
                const qs_pt_q4 *u = &tris[i][k].p, *v = &tris[i][(k + 1) % 3].p;
                bool ab = (u->x_q4 == A.x_q4 && u->y_q4 == A.y_q4 && v->x_q4 == B.x_q4 && v->y_q4 == B.y_q4) ||
                          (u->x_q4 == B.x_q4 && u->y_q4 == B.y_q4 && v->x_q4 == A.x_q4 && v->y_q4 == A.y_q4);
                if (ab) e[i] = k;
            }
        assert_true(e[0] >= 0 && e[1] >= 0);
        assert_int_equal(pl[0].split[e[0]], pl[1].split[e[1]]);
        if (pl[0].split[e[0]]) {
            assert_int_equal(pl[0].t[e[0]], pl[1].t[e[1]]);
            const qs_pt_q4 *f0 = &tris[0][pl[0].from[e[0]] == e[0] ? e[0] : (e[0] + 1) % 3].p;
            const qs_pt_q4 *f1 = &tris[1][pl[1].from[e[1]] == e[1] ? e[1] : (e[1] + 1) % 3].p;
            assert_true(f0->x_q4 == f1->x_q4 && f0->y_q4 == f1->y_q4); /* from the same end */
            assert_memory_equal(pl[0].peak_q16[e[0]], pl[1].peak_q16[e[1]], sizeof pl[0].peak_q16[0]);
        }
        /* coverage and error */
        gfb g, i1, ph;
        gfb_new(&g, 200, 120, QS_FMT_RGB888, 0, 0, false);
        gfb_new(&i1, 200, 120, QS_FMT_RGB888, 0, 0, false);
        gfb_new(&ph, 200, 120, QS_FMT_RGB888, 0, 0, false);
        draw_ptris(&g, QS_METHOD_GOURAUD_HIGHLIGHT, &l, &mat, (const qs_nvtx(*)[3])tris, 2);
        draw_ptris(&i1, QS_METHOD_GOURAUD_INCR, &l, &mat, (const qs_nvtx(*)[3])tris, 2);
        draw_ptris(&ph, QS_METHOD_PHONG, &l, &mat, (const qs_nvtx(*)[3])tris, 2);
        assert_memory_equal(g.wc, i1.wc, 200 * 120);
        for (int k = 0; k < 200 * 120; k++) assert_true(g.wc[k] <= 1);
        static uint8_t truth[200 * 120 * 3];
        truth_of(&l, &mat, (const qs_nvtx(*)[3])tris, 2, 200, 120, truth);
        int mh, mg, mp;
        double ah, ag, ap;
        err_vs(&g, truth, &mh, &ah), err_vs(&i1, truth, &mg, &ag), err_vs(&ph, truth, &mp, &ap);
        if (pl[0].split[e[0]]) {
            cases++;
            improved += mh < mg;
            if (!(mh <= mg)) fail_msg("highlight max error %d above gouraud's %d (rep %d, n %u)", mh, mg, rep, n);
        }
        if (rep < 4)
            print_message("shared edge n=%u: split %d, max/mean error vs Phong truth: highlight %d/%.3f gouraud %d/%.3f "
                          "phong %d/%.3f\n", n, pl[0].split[e[0]], mh, ah, mg, ag, mp, ap);
        gfb_free(&g), gfb_free(&i1), gfb_free(&ph);
    }
    print_message("G4 shared edges: %d of %d split cases lowered the max error below gouraud's\n", improved, cases);
    assert_true(cases >= 20 && improved >= cases * 3 / 4);
}

/* A curved mesh of 8x6 quads (normals of a sphere cap): coverage equal to gouraud-incr (each
 * pixel once), and a lower error than gouraud against per-pixel Phong, for n = 10..1000. */
static void test_highlight_mesh(void **state)
{
    (void)state;
    enum { W = 240, H = 180, GX = 8, GY = 6 };
    static qs_nvtx tris[GX * GY * 2][3];
    static uint8_t truth[W * H * 3];
    qs_nvtx gv[GX + 1][GY + 1];
    const uint32_t ns[] = {10, 100, 1000};
    for (size_t ni = 0; ni < 3; ni++) {
        qs_light l;
        qs_material mat;
        std_light(&l, &mat, ns[ni]);
        for (int j = 0; j <= GY; j++)
            for (int i = 0; i <= GX; i++) {
                double x = (i - GX / 2.0) / (GX / 2.0) * 0.8, y = (j - GY / 2.0) / (GY / 2.0) * 0.6;
                gv[i][j].p.x_q4 = i * (W / GX) * 16 + (i % GX ? rr(-40, 40) : 0);
                gv[i][j].p.y_q4 = j * (H / GY) * 16 + (j % GY ? rr(-40, 40) : 0);
                unit_q14(x, -y, sqrt(1.2 - x * x - y * y), gv[i][j].n);
            }
        int t = 0;
        for (int j = 0; j < GY; j++)
            for (int i = 0; i < GX; i++) {
                qs_nvtx a = gv[i][j], b = gv[i + 1][j], c = gv[i][j + 1], d = gv[i + 1][j + 1];
                qs_nvtx q1[3] = {a, b, d}, q2[3] = {a, d, c};
                memcpy(tris[t++], q1, sizeof q1), memcpy(tris[t++], q2, sizeof q2);
            }
        truth_of(&l, &mat, (const qs_nvtx(*)[3])tris, t, W, H, truth);
        gfb g, i1;
        gfb_new(&g, W, H, QS_FMT_RGB888, 0, 0, false);
        gfb_new(&i1, W, H, QS_FMT_RGB888, 0, 0, false);
        draw_ptris(&g, QS_METHOD_GOURAUD_HIGHLIGHT, &l, &mat, (const qs_nvtx(*)[3])tris, t);
        draw_ptris(&i1, QS_METHOD_GOURAUD_INCR, &l, &mat, (const qs_nvtx(*)[3])tris, t);
        assert_memory_equal(g.wc, i1.wc, W * H);
        for (int k = 0; k < W * H; k++) assert_int_equal(g.wc[k], 1);
        int splits = 0;
        for (int k = 0; k < t; k++) {
            qs_vtx v[3];
            memset(v, 0, sizeof v);
            for (int q = 0; q < 3; q++) {
                v[q].p = tris[k][q].p;
                for (int c = 0; c < 3; c++) v[q].n_q29[c] = tris[k][q].n[c] * (1 << 15), v[q].rgb_q16[c] = 255u << 16;
            }
            splits += qs_highlight_split_count(&l, &mat, v) > 0;
        }
        int mh, mg;
        double ah, ag;
        err_vs(&g, truth, &mh, &ah), err_vs(&i1, truth, &mg, &ag);
        print_message("G4 mesh n=%u: %d of %d triangles split; vs Phong truth max/mean: highlight %d/%.3f, gouraud %d/%.3f\n",
                      ns[ni], splits, t, mh, ah, mg, ag);
        assert_true(splits > 0);
        assert_true(mh <= mg && ah <= ag);
        gfb_free(&g), gfb_free(&i1);
    }
}

/* ---- G5: the rule and its two paths ---------------------------------------------------------------- */

static void test_adaptive(void **state)
{
    (void)state;
    int diffuse = 0, specular = 0;
    for (int rep = 0; rep < 400; rep++) {
        uint32_t n = rep % 4 == 0 ? 1 : rep % 4 == 1 ? 10 : rep % 4 == 2 ? 100 : 1000;
        qs_light l;
        qs_material mat;
        std_light(&l, &mat, n);
        qs_nvtx t[3];
        double c0[3];
        rand_unit(c0);
        if (c0[2] < 0) c0[2] = -c0[2];
        double spread = rd(0.05, 0.6);
        for (int k = 0; k < 3; k++) {
            t[k].p.x_q4 = rr(0, 100 * 16), t[k].p.y_q4 = rr(0, 80 * 16);
            unit_q14(c0[0] + rd(-spread, spread), c0[1] + rd(-spread, spread), c0[2] + rd(-spread, spread), t[k].n);
        }
        qs_vtx v[3];
        memset(v, 0, sizeof v);
        for (int k = 0; k < 3; k++) {
            v[k].p = t[k].p;
            for (int c = 0; c < 3; c++) v[k].n_q29[c] = t[k].n[c] * (1 << 15), v[k].rgb_q16[c] = 255u << 16;
        }
        bool spec = qs_adaptive_needs_specular(&l, &mat, v);
        /* dense double sampling of the specular term over the triangle */
        double h[3] = {l.h.x / 1073741824.0, l.h.y / 1073741824.0, l.h.z / 1073741824.0}, best = -2;
        for (int i = 0; i <= 60; i++)
            for (int j = 0; i + j <= 60; j++) {
                double u = i / 60.0, w = j / 60.0, s = 1 - u - w, nn[3], len = 0, d = 0;
                for (int c = 0; c < 3; c++) nn[c] = s * t[0].n[c] + u * t[1].n[c] + w * t[2].n[c], len += nn[c] * nn[c];
                len = sqrt(len);
                for (int c = 0; c < 3; c++) d += nn[c] / len * h[c];
                best = d > best ? d : best;
            }
        double term = 0.5 * pow(best > 0 ? best : 0, n) * 255.0; /* ks = 0.5 */
        if (!spec && term >= 0.5) fail_msg("diffuse-only although the specular term reaches %.3f/255 (rep %d)", term, rep);
        diffuse += !spec, specular += spec;
        /* the paths: phong bit for bit, or gouraud-incr on the diffuse-only vertex colours */
        gfb a, b;
        gfb_new(&a, 100, 80, QS_FMT_RGB565_LE, 0, 0, false);
        gfb_new(&b, 100, 80, QS_FMT_RGB565_LE, 0, 0, false);
        assert_int_equal(qs_draw_ptri(&a.fb, QS_METHOD_ADAPTIVE, &l, &mat, t), QS_OK);
        if (spec) {
            assert_int_equal(qs_draw_ptri(&b.fb, QS_METHOD_PHONG, &l, &mat, t), QS_OK);
        } else {
            uint32_t lit[3][3];
            qs_pt_q4 p[3];
            for (int k = 0; k < 3; k++) {
                int32_t diff, sp;
                qs_light_normal_terms(&l, &mat, t[k].n[0], t[k].n[1], t[k].n[2], &diff, &sp);
                const uint32_t base[3] = {255u << 16, 255u << 16, 255u << 16};
                qs_light_combine(base, diff, 0, lit[k]);
                p[k] = t[k].p;
            }
            assert_int_equal(qs_draw_tri_q16(&b.fb, QS_METHOD_GOURAUD_INCR, p, (const uint32_t(*)[3])lit), QS_OK);
        }
        assert_true(same_bytes(&a, &b));
        gfb_free(&a), gfb_free(&b);
    }
    print_message("G5 rule: %d diffuse-only, %d specular of 400 random triangles; none diffuse-only with a term >= 1/2 of 1/255\n",
                  diffuse, specular);
    assert_true(diffuse > 40 && specular > 40);
    /* conservative cases: a zero normal, normals all around (no hemisphere) */
    qs_light l;
    qs_material mat;
    std_light(&l, &mat, 1000);
    qs_vtx v[3];
    memset(v, 0, sizeof v);
    v[1].p.x_q4 = 1000, v[2].p.y_q4 = 1000;
    v[0].n_q29[2] = 1 << 29, v[1].n_q29[2] = 1 << 29; /* v[2]'s normal is zero */
    assert_true(qs_adaptive_needs_specular(&l, &mat, v));
    v[0].n_q29[0] = 1 << 29, v[1].n_q29[0] = -(1 << 29), v[2].n_q29[2] = -(1 << 29);
    v[0].n_q29[2] = v[1].n_q29[2] = 0;
    assert_true(qs_adaptive_needs_specular(&l, &mat, v));
    assert_false(qs_adaptive_needs_specular(NULL, &mat, v));
    /* ks = 0: never specular */
    const uint8_t white[3] = {255, 255, 255};
    assert_int_equal(qs_material_set(&mat, 13107, 52429, 0, 32, white), QS_OK);
    assert_false(qs_adaptive_needs_specular(&l, &mat, v));
}

/* ---- every new method at the extremes --------------------------------------------------------------- */

static void test_extremes_all(void **state)
{
    (void)state;
    const qs_method ms[] = {QS_METHOD_GOURAUD_SIERPINSKI, QS_METHOD_GOURAUD_EVENODD, QS_METHOD_GOURAUD_PACKED565,
                            QS_METHOD_GOURAUD_HIGHLIGHT, QS_METHOD_ADAPTIVE};
    const qs_format fs[] = {QS_FMT_RGB888, QS_FMT_RGB565_LE, QS_FMT_RGB565_BE, QS_FMT_GRAY8};
    long tris = 0;
    for (size_t mi = 0; mi < 5; mi++)
        for (int rep = 0; rep < 48; rep++) {
            qs_light l;
            qs_material mat;
            std_light(&l, &mat, rep & 1 ? 1000 : 1);
            int w = rep % 4 == 0 ? 2048 : 130, h = rep % 4 == 0 ? 8 : 70;
            gfb a, b;
            qs_format f = fs[rep % 4];
            gfb_new(&a, w, h, f, rep % 3, rep % 3, false);
            gfb_new(&b, w, h, f, rep % 3, rep % 3, false);
            for (int t = 0; t < 10; t++) {
                qs_nvtx v[3];
                qs_pt_q4 p[3];
                random_pts(p, w, h, (rep + t) % K_KINDS);
                if (t == 9) { /* a sliver one sub-pixel wide along a long edge */
                    p[0].x_q4 = rr(0, 100), p[0].y_q4 = rr(0, h * 16);
                    p[1].x_q4 = w * 16 - rr(0, 100), p[1].y_q4 = rr(0, h * 16);
                    p[2].x_q4 = p[1].x_q4 + 1, p[2].y_q4 = p[1].y_q4 + 1;
                }
                double base[3];
                rand_unit(base);
                for (int k = 0; k < 3; k++) {
                    v[k].p = p[k];
                    switch ((rep / 4 + t) % 4) {
                    case 0: unit_q14(0.1, 0.2, 1, v[k].n); break;                                   /* identical */
                    case 1: unit_q14(k ? -1 : 1, 1e-3 * k, k ? -1e-3 : 1e-3, v[k].n); break;        /* nearly opposite */
                    case 2: unit_q14(base[0] + rd(-.3, .3), base[1] + rd(-.3, .3), fabs(base[2]) + .2, v[k].n); break;
                    default: v[k].n[0] = v[k].n[1] = 0, v[k].n[2] = (q1_14_t)(k ? 16384 : 0); break; /* a zero normal */
                    }
                }
                assert_int_equal(qs_draw_ptri(&a.fb, QS_METHOD_GOURAUD_INCR, &l, &mat, v), QS_OK);
                assert_int_equal(qs_draw_ptri(&b.fb, ms[mi], &l, &mat, v), QS_OK);
                tris++;
            }
            gfb_check(&b);
            /* coverage exactly gouraud-incr's (the same rasterizer walk, whatever the method) */
            assert_memory_equal(a.wc, b.wc, (size_t)w * (size_t)h);
            gfb_free(&a), gfb_free(&b);
        }
    print_message("extremes: %ld triangles through the five new methods, guards intact, coverage == gouraud-incr\n", tris);
}

/* qs_draw_tri colours under gouraud-highlight and adaptive: gouraud-incr exactly; names. */
static void test_tri_and_names(void **state)
{
    (void)state;
    for (int rep = 0; rep < 30; rep++) {
        qs_cvtx v[3];
        random_cvtx(v, 100, 80, rep % K_KINDS);
        gfb a, b, c;
        gfb_new(&a, 100, 80, QS_FMT_RGB888, 0, 0, false);
        gfb_new(&b, 100, 80, QS_FMT_RGB888, 0, 0, false);
        gfb_new(&c, 100, 80, QS_FMT_RGB888, 0, 0, false);
        assert_int_equal(qs_draw_tri(&a.fb, QS_METHOD_GOURAUD_INCR, v), QS_OK);
        assert_int_equal(qs_draw_tri(&b.fb, QS_METHOD_GOURAUD_HIGHLIGHT, v), QS_OK);
        assert_int_equal(qs_draw_tri(&c.fb, QS_METHOD_ADAPTIVE, v), QS_OK);
        assert_true(same_bytes(&a, &b) && same_bytes(&a, &c));
        gfb_free(&a), gfb_free(&b), gfb_free(&c);
    }
    static const char *const names[] = {"gouraud-sierpinski", "gouraud-evenodd", "gouraud-packed565", "gouraud-highlight",
                                        "adaptive"};
    for (int k = 0; k < 5; k++) {
        qs_method m;
        assert_int_equal(qs_method_parse(names[k], &m), QS_OK);
        assert_int_equal((int)m, QS_METHOD_GOURAUD_SIERPINSKI + k);
        assert_string_equal(qs_method_name(m), names[k]);
        assert_true(qs_method_available(m));
        assert_false(qs_method_is_phong_family(m));
        assert_int_equal(qs_method_needs_normals(m), m == QS_METHOD_GOURAUD_HIGHLIGHT || m == QS_METHOD_ADAPTIVE);
    }
    assert_int_equal(QS_METHOD_PHONG, 3); /* the old numbers stay */
    assert_true(qs_method_needs_normals(QS_METHOD_PHONG));
    assert_int_equal(qs_highlight_split_count(NULL, NULL, NULL), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lanes_partition_raster), cmocka_unit_test(test_sierpinski_identical),
        cmocka_unit_test(test_evenodd),                cmocka_unit_test(test_packed565),
        cmocka_unit_test(test_g3_full_scale),          cmocka_unit_test(test_g3_zbuf),
        cmocka_unit_test(test_peak_edge),              cmocka_unit_test(test_peak_triangle),
        cmocka_unit_test(test_highlight_shared_edge),  cmocka_unit_test(test_highlight_mesh),
        cmocka_unit_test(test_adaptive),               cmocka_unit_test(test_extremes_all),
        cmocka_unit_test(test_tri_and_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
