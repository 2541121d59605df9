/* SPDX-License-Identifier: MIT */
/* tests/firmware/fwt.c - the firmware test set (see fwt.h): scenes, renderers, output.
 *
 * Scenes:
 *  2-D (48 x 32): a command list of coloured triangles (shared edges, a sliver, a triangle far
 *    larger than the frame, a sub-pixel one, one outside, one out of range) and one of lit
 *    triangles, each drawn three ways that must agree bit for bit: directly into a full frame
 *    (qs_draw_tri / qs_draw_ptri), directly into 5-row bands, and through the command executor
 *    qs_exec in 4-row bands (no dither there: qs_exec has no dither switch).
 *  3-D (64 x 48, qs_scene_prepare / qs_scene_draw, z-buffer per band): an integer-generated
 *    UV sphere 8 x 10 (two frames), a torus 12 x 6 straddling the near plane (clipping, no
 *    culling) and a cube with front faces culled; each in 8-row and 7-row bands (must agree).
 *  sphere-bench (320 x 240 RGB565 big-endian, 16-row bands, frames 0 and 100): unless
 *    FWT_SET_SMALL or built with FWT_NO_SPHERE_BENCH; and its sphere on the convex
 *    triangulation, analysed on the target (qs_mesh_analyze), frame 0 with its z-buffer and
 *    without one (qs_scene_depth_free), which must agree.
 * Every compiled-in method, every compiled-in format (RGB565 also with dither). */
#include "fwt.h"

#include "qshade/config.h"
#include "qshade/exec.h"
#include "qshade/mesh.h"

/* ---- lines ------------------------------------------------------------------------------ */

void fwt_line_start(fwt_line *l, const char *s)
{
    l->n = 0;
    l->buf[0] = 0;
    fwt_line_str(l, s);
}

void fwt_line_str(fwt_line *l, const char *s)
{
    while (*s && l->n + 1 < sizeof l->buf) l->buf[l->n++] = *s++;
    l->buf[l->n] = 0;
}

void fwt_line_dec(fwt_line *l, uint32_t v)
{
    char t[11];
    int i = 0;
    do {
        t[i++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    while (i > 0 && l->n + 1 < sizeof l->buf) l->buf[l->n++] = t[--i];
    l->buf[l->n] = 0;
}

void fwt_line_hex(fwt_line *l, uint32_t v)
{
    static const char hx[] = "0123456789abcdef";
    for (int s = 28; s >= 0 && l->n + 1 < sizeof l->buf; s -= 4) l->buf[l->n++] = hx[(v >> s) & 15u];
    l->buf[l->n] = 0;
}

void fwt_line_emit(fwt_line *l) { fwt_out(l->buf); }


/* ---- checks of a self-checking image ------------------------------------------------------- */

static unsigned n_checks, n_check_fail;

void fwt_check(bool ok, const char *what, uint32_t a, uint32_t b)
{
    n_checks++;
    fwt_line l;
    fwt_line_start(&l, ok ? "ok   " : "FAIL ");
    fwt_line_str(&l, what);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, a);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, b);
    fwt_line_emit(&l);
    if (!ok) n_check_fail++;
}

int fwt_check_end(void)
{
    fwt_line l;
    fwt_line_start(&l, "end ");
    fwt_line_dec(&l, n_checks);
    fwt_line_str(&l, " ");
    fwt_line_dec(&l, n_check_fail);
    fwt_line_emit(&l);
    return n_check_fail ? 1 : 0;
}

/* ---- CRC-32 (qs_crc32's polynomial, streamed) ---------------------------------------------- */

uint32_t fwt_crc_begin(void) { return 0xffffffffu; }

uint32_t fwt_crc_add(uint32_t c, const uint8_t *p, size_t n)
{
    while (n--) {
        c ^= *p++;
        for (int k = 0; k < 8; k++) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c;
}

uint32_t fwt_crc_end(uint32_t c) { return ~c; }

/* ---- shared state ------------------------------------------------------------------------- */

#define W2 48
#define H2 32
#define W3 64
#define H3 48
#define SB_BAND 16

/* One static arena, carved per phase (2-D, small 3-D, sphere-bench). */
#define ARENA_2D (W2 * H2 * 3 + W2 * 5 * 3 + 320 * 4 * 3)
#define ARENA_3D 9600
#define ARENA_SB (FWT_SB_W * SB_BAND * 2 + FWT_SB_W * SB_BAND * 2 + 1089 * QS_SCENE_VTX_BYTES)
#if defined(FWT_NO_SPHERE_BENCH)
#define ARENA_BYTES (ARENA_2D > ARENA_3D ? ARENA_2D : ARENA_3D)
#else
#define ARENA_BYTES (ARENA_SB)
#endif
static uint32_t arena[(ARENA_BYTES + 3) / 4];

static unsigned n_lines, n_fail;

typedef struct { qs_format fmt; bool dither; const char *name; } fmt_variant;
static const fmt_variant formats[] = {
    {QS_FMT_RGB888, false, "rgb888"},       {QS_FMT_RGB565_LE, false, "rgb565le"},
    {QS_FMT_RGB565_BE, false, "rgb565be"},  {QS_FMT_GRAY8, false, "gray8"},
    {QS_FMT_RGB565_LE, true, "rgb565le-dither"}, {QS_FMT_RGB565_BE, true, "rgb565be-dither"}};
#define N_FORMATS (sizeof formats / sizeof formats[0])

static bool format_available(const fmt_variant *f)
{
    uint8_t probe[4];
    qs_fb fb;
    if (qs_fb_init(&fb, probe, sizeof probe, f->fmt, 1, 1, 0, 1, 0) != QS_OK) return false;
    return !f->dither || QS_CFG_FB_DITHER;
}

static void fail_line(const char *what, const char *scene, qs_method m, const char *fmt, uint32_t a,
                      uint32_t b)
{
    fwt_line l;
    fwt_line_start(&l, "FAIL ");
    fwt_line_str(&l, what);
    fwt_line_str(&l, " ");
    fwt_line_str(&l, scene);
    fwt_line_str(&l, " ");
    fwt_line_str(&l, qs_method_name(m));
    fwt_line_str(&l, " ");
    fwt_line_str(&l, fmt);
    fwt_line_str(&l, " ");
    fwt_line_hex(&l, a);
    fwt_line_str(&l, " ");
    fwt_line_hex(&l, b);
    fwt_line_emit(&l);
    n_fail++;
}

static void result_line(const char *scene, qs_method m, const char *fmt, uint32_t crc,
                        const char *k1, uint32_t v1, const char *k2, uint32_t v2)
{
    fwt_line l;
    fwt_line_start(&l, scene);
    fwt_line_str(&l, " ");
    fwt_line_str(&l, qs_method_name(m));
    fwt_line_str(&l, " ");
    fwt_line_str(&l, fmt);
    fwt_line_str(&l, " ");
    fwt_line_hex(&l, crc);
    fwt_line_str(&l, " ");
    fwt_line_str(&l, k1);
    fwt_line_dec(&l, v1);
    fwt_line_str(&l, " ");
    fwt_line_str(&l, k2);
    fwt_line_dec(&l, v2);
    fwt_line_emit(&l);
    n_lines++;
}

/* ---- 2-D scenes: command lists ---------------------------------------------------------------- */

#define P(x, y) {(int32_t)((x) * 16), (int32_t)((y) * 16)}

static qs_cmd cmd_tri(qs_pt_q4 a, qs_pt_q4 b, qs_pt_q4 c, uint8_t r, uint8_t g, uint8_t bl)
{
    qs_cmd k;
    k.type = QS_CMD_TRI;
    k.u.tri[0].p = a, k.u.tri[1].p = b, k.u.tri[2].p = c;
    for (int i = 0; i < 3; i++) {
        k.u.tri[i].rgb[0] = (uint8_t)(r + 70 * i);
        k.u.tri[i].rgb[1] = (uint8_t)(g + 110 * i);
        k.u.tri[i].rgb[2] = (uint8_t)(bl + 30 * i);
    }
    return k;
}

static qs_cmd cmd_ptri(qs_pt_q4 a, qs_pt_q4 b, qs_pt_q4 c, const int16_t n[9])
{
    qs_cmd k;
    k.type = QS_CMD_PTRI;
    k.u.ptri[0].p = a, k.u.ptri[1].p = b, k.u.ptri[2].p = c;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) k.u.ptri[i].n[j] = n[3 * i + j];
    return k;
}

static qs_cmd cmd_dir(qs_cmd_type t, int32_t x, int32_t y, int32_t z)
{
    qs_cmd k;
    k.type = t;
    k.u.dir[0] = x, k.u.dir[1] = y, k.u.dir[2] = z;
    return k;
}

static qs_cmd cmd_rgb(qs_cmd_type t, uint8_t r, uint8_t g, uint8_t b)
{
    qs_cmd k;
    k.type = t;
    k.u.rgb[0] = r, k.u.rgb[1] = g, k.u.rgb[2] = b;
    return k;
}

static qs_cmd cmd_material(q16_16_t ka, q16_16_t kd, q16_16_t ks, uint32_t n)
{
    qs_cmd k;
    k.type = QS_CMD_MATERIAL;
    k.u.material.ka = ka, k.u.material.kd = kd, k.u.material.ks = ks, k.u.material.n = n;
    return k;
}

#define MAX_CMDS 12
typedef struct { qs_cmd c[MAX_CMDS]; unsigned n; } cmd_list;

static void scene_tri2d(cmd_list *l)
{
    unsigned n = 0;
    l->c[n++] = cmd_rgb(QS_CMD_CLEAR, 20, 30, 40);
    l->c[n++] = cmd_tri((qs_pt_q4)P(2.25, 1.5), (qs_pt_q4)P(45.5, 4.75), (qs_pt_q4)P(10.0625, 30.5), 250, 10, 40);
    l->c[n++] = cmd_tri((qs_pt_q4)P(45.5, 4.75), (qs_pt_q4)P(40.3125, 31.75), (qs_pt_q4)P(10.0625, 30.5), 30, 200, 90);
    l->c[n++] = cmd_tri((qs_pt_q4)P(0, 16), (qs_pt_q4)P(47.9375, 17.125), (qs_pt_q4)P(0.5, 16.4375), 255, 255, 0);
    l->c[n++] = cmd_tri((qs_pt_q4)P(-3000, -2000), (qs_pt_q4)P(5000, 100), (qs_pt_q4)P(20, 9000), 5, 60, 120);
    l->c[n++] = cmd_tri((qs_pt_q4)P(20.1875, 20.1875), (qs_pt_q4)P(21.0, 20.5), (qs_pt_q4)P(20.5, 21.3125), 200, 0, 200);
    l->c[n++] = cmd_tri((qs_pt_q4)P(-100, -60), (qs_pt_q4)P(-50, -60), (qs_pt_q4)P(-70, -10), 1, 2, 3);
    l->c[n++] = cmd_tri((qs_pt_q4)P(2, 2), (qs_pt_q4)P(40000, 3), (qs_pt_q4)P(5, 30), 9, 9, 9); /* ERANGE */
    l->c[n++] = cmd_tri((qs_pt_q4)P(30, 2), (qs_pt_q4)P(46, 2), (qs_pt_q4)P(46, 14), 128, 128, 128);
    l->n = n;
}

static void scene_ptri2d(cmd_list *l)
{
    static const int16_t n1[9] = {-8000, 8000, 12000, 9000, 3000, 13000, 0, -9000, 13000};
    static const int16_t n2[9] = {0, 0, 16384, 2000, 1000, 16000, -3000, 500, 16100};
    static const int16_t n3[9] = {16000, 0, 3000, -16000, 0, 3000, 0, 100, 16384}; /* near-opposite */
    static const int16_t n4[9] = {-16384, 0, 0, 0, 16384, 0, 0, 0, -16384};
    unsigned n = 0;
    l->c[n++] = cmd_rgb(QS_CMD_CLEAR, 0, 0, 16);
    l->c[n++] = cmd_dir(QS_CMD_LIGHT, -26214, 32768, 65536);
    l->c[n++] = cmd_dir(QS_CMD_VIEW, 0, 0, 65536);
    l->c[n++] = cmd_material(6554, 45875, 39322, 20);
    l->c[n++] = cmd_rgb(QS_CMD_COLOR, 200, 150, 100);
    l->c[n++] = cmd_ptri((qs_pt_q4)P(1.5, 1.25), (qs_pt_q4)P(46.75, 6.5), (qs_pt_q4)P(24.0625, 31.5), n1);
    l->c[n++] = cmd_ptri((qs_pt_q4)P(46.75, 6.5), (qs_pt_q4)P(47.5, 31.0), (qs_pt_q4)P(24.0625, 31.5), n2);
    l->c[n++] = cmd_material(13107, 52429, 32768, 1000);
    l->c[n++] = cmd_ptri((qs_pt_q4)P(3, 20), (qs_pt_q4)P(30, 24), (qs_pt_q4)P(8, 31.9375), n3);
    l->c[n++] = cmd_dir(QS_CMD_LIGHT, 65536, 0, 1);
    l->c[n++] = cmd_ptri((qs_pt_q4)P(-20, -20), (qs_pt_q4)P(60, 10), (qs_pt_q4)P(10, 50), n4);
    l->n = n;
}

/* Replays l with the draw calls into one fb (a band or the full frame), as qs_exec does.
 * Returns the number of failed commands. */
static uint32_t draw_direct(const cmd_list *l, const qs_fb *fb, qs_method m, uint32_t *drawn)
{
    qs_light light;
    qs_material mat;
    int32_t ld[3] = {0, 0, 65536}, vd[3] = {0, 0, 65536};
    static const uint8_t white[3] = {255, 255, 255};
    uint32_t failed = 0;
    (void)qs_light_set(&light, ld, vd);
    (void)qs_material_set(&mat, 13107, 52429, 32768, 32, white);
    for (unsigned i = 0; i < l->n; i++) {
        const qs_cmd *c = &l->c[i];
        qs_err e = QS_OK;
        switch (c->type) {
        case QS_CMD_CLEAR: e = qs_fb_clear(fb, c->u.rgb[0], c->u.rgb[1], c->u.rgb[2]); break;
        case QS_CMD_LIGHT:
        case QS_CMD_VIEW: {
            int32_t *d = c->type == QS_CMD_LIGHT ? ld : vd;
            int32_t keep[3] = {d[0], d[1], d[2]};
            for (int k = 0; k < 3; k++) d[k] = c->u.dir[k];
            e = qs_light_set(&light, ld, vd);
            if (e != QS_OK)
                for (int k = 0; k < 3; k++) d[k] = keep[k];
            break;
        }
        case QS_CMD_MATERIAL:
            e = qs_material_set(&mat, c->u.material.ka, c->u.material.kd, c->u.material.ks,
                                c->u.material.n, mat.rgb);
            break;
        case QS_CMD_COLOR:
            for (int k = 0; k < 3; k++) mat.rgb[k] = c->u.rgb[k];
            break;
        case QS_CMD_TRI:
            e = qs_draw_tri(fb, m, c->u.tri);
            if (e == QS_OK) (*drawn)++;
            break;
        case QS_CMD_PTRI:
            e = qs_draw_ptri(fb, m, &light, &mat, c->u.ptri);
            if (e == QS_OK) (*drawn)++;
            break;
        default: e = QS_EINVAL; break;
        }
        if (e != QS_OK) failed++;
    }
    return failed;
}

static void run_2d(const char *name, const cmd_list *l)
{
    uint8_t *full = (uint8_t *)arena;
    uint8_t *band = full + W2 * H2 * 3;
    uint8_t *xbuf = band + W2 * 5 * 3;
    static qs_exec ex;
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
        qs_method m = (qs_method)mi;
        if (!qs_method_available(m)) continue;
        for (unsigned fi = 0; fi < N_FORMATS; fi++) {
            const fmt_variant *f = &formats[fi];
            if (!format_available(f)) continue;
            /* (a) full frame */
            qs_fb fb;
            uint32_t drawn = 0, failed;
            if (qs_fb_init(&fb, full, W2 * H2 * 3, f->fmt, W2, H2, 0, H2, 0) != QS_OK) {
                fail_line("fb_init", name, m, f->name, 0, 0);
                continue;
            }
            fb.dither = f->dither;
            failed = draw_direct(l, &fb, m, &drawn);
            size_t bytes = (size_t)fb.pitch_bytes * H2;
            uint32_t crc = qs_crc32(full, bytes);
            uint32_t crc_s = fwt_crc_end(fwt_crc_add(fwt_crc_begin(), full, bytes));
            if (crc_s != crc) fail_line("crc-stream", name, m, f->name, crc, crc_s);
            /* (b) 5-row bands (the last one 2 rows) */
            uint32_t c = fwt_crc_begin(), f2 = 0;
            for (uint16_t y0 = 0; y0 < H2; y0 = (uint16_t)(y0 + 5)) {
                uint16_t rows = (uint16_t)(H2 - y0 < 5 ? H2 - y0 : 5);
                qs_fb bf;
                (void)qs_fb_init(&bf, band, W2 * 5 * 3, f->fmt, W2, H2, y0, rows, 0);
                bf.dither = f->dither;
                uint32_t dd = 0;
                f2 += draw_direct(l, &bf, m, &dd);
                c = fwt_crc_add(c, band, (size_t)bf.pitch_bytes * rows);
            }
            c = fwt_crc_end(c);
            if (c != crc || f2 != failed * ((H2 + 4) / 5))
                fail_line("bands-5", name, m, f->name, crc, c);
            /* (c) qs_exec in 4-row bands */
            if (!f->dither) {
                uint32_t ce = fwt_crc_begin(), fe = 0;
                for (uint16_t y0 = 0; y0 < H2; y0 = (uint16_t)(y0 + 4)) {
                    qs_err e = qs_exec_init(&ex, xbuf, 320 * 4 * 3, y0, 4);
                    qs_cmd k;
                    k.type = QS_CMD_VIEWPORT, k.u.viewport.w = W2, k.u.viewport.h = H2;
                    if (e == QS_OK) e = qs_exec_apply(&ex, &k);
                    k.type = QS_CMD_FORMAT, k.u.format = f->fmt;
                    if (e == QS_OK) e = qs_exec_apply(&ex, &k);
                    k.type = QS_CMD_METHOD, k.u.method = m;
                    if (e == QS_OK) e = qs_exec_apply(&ex, &k);
                    if (e != QS_OK) {
                        fail_line("exec-setup", name, m, f->name, (uint32_t)e, y0);
                        break;
                    }
                    for (unsigned i = 0; i < l->n; i++) (void)qs_exec_apply(&ex, &l->c[i]);
                    fe += ex.cmds_failed;
                    ce = fwt_crc_add(ce, xbuf, (size_t)ex.fb.pitch_bytes * ex.fb.band_rows);
                }
                ce = fwt_crc_end(ce);
                if (ce != crc || fe != failed * (H2 / 4)) fail_line("exec-bands-4", name, m, f->name, crc, ce);
            }
            result_line(name, m, f->name, crc, "drawn=", drawn, "failed=", failed);
        }
    }
}

/* ---- integer procedural meshes ------------------------------------------------------------- */

static int32_t mul30(int32_t a, int32_t b)
{
    return (int32_t)(((int64_t)a * b + ((int64_t)1 << 29)) >> 30);
}

/* Q1.30 to int16 steps of 1/16384 (rounded), clamped to +-16384 */
static int16_t q30_to_q14(int32_t v)
{
    int32_t r = (int32_t)(((int64_t)v + (1 << 15)) >> 16);
    return (int16_t)(r > 16384 ? 16384 : r < -16384 ? -16384 : r);
}

/* (0.6 + 0.4 p) * 255 for p in steps of 1/16384: 51 + rn(102 (p + 1)) */
static uint8_t colour_of(int16_t p)
{
    return (uint8_t)(51 + ((102 * ((int32_t)p + 16384) + 8192) >> 14));
}

typedef struct {
    int16_t *pos, *nrm;
    uint8_t *rgb;
    uint16_t *idx;
    qs_mesh m;
} gen_mesh;

enum { GRID_SPHERE, GRID_TORUS };

/* as sim/mesh.c make_grid: vertex (i, j) at i * (cols + 1) + j, quads split a-b-c, a-c-d */
static void gen_grid(gen_mesh *g, int kind, uint32_t rows, uint32_t cols)
{
    const int32_t R = 766958446, r = 306783378; /* torus: 1 / 1.4 and 0.4 / 1.4 in Q1.30 */
    uint32_t nv = 0, nt = 0;
    for (uint32_t i = 0; i <= rows; i++)
        for (uint32_t j = 0; j <= cols; j++, nv++) {
            int32_t p[3], n[3];
            if (kind == GRID_SPHERE) {
                qs_bangle_t th = (qs_bangle_t)(((uint64_t)i << 31) / rows);
                qs_bangle_t ph = (qs_bangle_t)(((uint64_t)j << 32) / cols);
                int32_t st = qs_sin_q30(th), ct = qs_cos_q30(th);
                int32_t sp = qs_sin_q30(ph), cp = qs_cos_q30(ph);
                p[0] = mul30(st, cp), p[1] = ct, p[2] = -mul30(st, sp);
                n[0] = p[0], n[1] = p[1], n[2] = p[2];
            } else {
                qs_bangle_t a = (qs_bangle_t)(((uint64_t)i << 32) / rows);
                qs_bangle_t b = (qs_bangle_t)(((uint64_t)j << 32) / cols);
                int32_t ca = qs_cos_q30(a), sa = qs_sin_q30(a), cb = qs_cos_q30(b), sb = qs_sin_q30(b);
                int32_t w = R + mul30(r, cb);
                p[0] = mul30(w, ca), p[1] = mul30(r, sb), p[2] = -mul30(w, sa);
                n[0] = mul30(cb, ca), n[1] = sb, n[2] = -mul30(cb, sa);
            }
            for (int k = 0; k < 3; k++) {
                g->pos[3 * nv + k] = q30_to_q14(p[k]);
                g->nrm[3 * nv + k] = q30_to_q14(n[k]);
                g->rgb[3 * nv + k] = colour_of(g->pos[3 * nv + k]);
            }
        }
    for (uint32_t i = 0; i < rows; i++)
        for (uint32_t j = 0; j < cols; j++) {
            uint16_t a = (uint16_t)(i * (cols + 1) + j), b = (uint16_t)(a + cols + 1);
            uint16_t c = (uint16_t)(b + 1), d = (uint16_t)(a + 1);
            bool abc = kind != GRID_SPHERE || i != rows - 1, acd = kind != GRID_SPHERE || i != 0;
            if (abc) g->idx[3 * nt] = a, g->idx[3 * nt + 1] = b, g->idx[3 * nt + 2] = c, nt++;
            if (acd) g->idx[3 * nt] = a, g->idx[3 * nt + 1] = c, g->idx[3 * nt + 2] = d, nt++;
        }
    g->m.pos = g->pos, g->m.nrm = g->nrm, g->m.rgb = g->rgb, g->m.idx = g->idx;
    g->m.n_vert = (uint16_t)nv, g->m.n_tri = (uint16_t)nt, g->m.scale = 4, g->m.flags = 0;
}

/* cube: 24 vertices (flat normals), corners at radius 1 */
static void gen_cube(gen_mesh *g)
{
    static const int8_t F[6][3][3] = {
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
    static const int8_t SU[4] = {-1, 1, 1, -1}, SV[4] = {-1, -1, 1, 1};
    const int32_t s = 9459; /* 16384 / sqrt(3) */
    for (int f = 0; f < 6; f++) {
        for (int c = 0; c < 4; c++) {
            int v = 4 * f + c;
            for (int k = 0; k < 3; k++) {
                g->pos[3 * v + k] = (int16_t)(s * (F[f][0][k] + SU[c] * F[f][1][k] + SV[c] * F[f][2][k]));
                g->nrm[3 * v + k] = (int16_t)(16384 * F[f][0][k]);
                g->rgb[3 * v + k] = colour_of(g->pos[3 * v + k]);
            }
        }
        uint16_t b = (uint16_t)(4 * f);
        uint16_t *t = g->idx + 6 * f;
        t[0] = b, t[1] = (uint16_t)(b + 1), t[2] = (uint16_t)(b + 2);
        t[3] = b, t[4] = (uint16_t)(b + 2), t[5] = (uint16_t)(b + 3);
    }
    g->m.pos = g->pos, g->m.nrm = g->nrm, g->m.rgb = g->rgb, g->m.idx = g->idx;
    g->m.n_vert = 24, g->m.n_tri = 12, g->m.scale = 4, g->m.flags = 0;
}

/* ---- 3-D scenes --------------------------------------------------------------------------- */

static qs_err scene_setup(fwt_scene3d *s, uint16_t w, uint16_t h, q16_16_t eye, qs_bangle_t tilt,
                          qs_bangle_t yaw, qs_method m, qs_cull cull)
{
    static const int32_t l_dir[3] = {-26214, 32768, 65536}, v_dir[3] = {0, 0, 65536};
    static const uint8_t white[3] = {255, 255, 255};
    qs_err e = qs_camera_perspective(&s->cam, FWT_SB_FOVY, FWT_SB_NEAR, FWT_SB_FAR, w, h);
    if (e == QS_OK) e = qs_light_set(&s->light, l_dir, v_dir);
    if (e == QS_OK) e = qs_material_set(&s->mat, 13107, 52429, 32768, 32, white);
    const q16_16_t d[3] = {0, 0, -eye};
    qs_xform_identity(&s->mv);
    if (e == QS_OK) e = qs_xform_rotate(&s->mv, 1, yaw);
    if (e == QS_OK) e = qs_xform_rotate(&s->mv, 0, tilt);
    if (e == QS_OK) e = qs_xform_translate(&s->mv, d);
    s->sp.cam = &s->cam;
    s->sp.mv = &s->mv;
    s->sp.light = &s->light;
    s->sp.mat = &s->mat;
    s->sp.method = m;
    s->sp.cull = cull;
    return e;
}

qs_err fwt_sb_setup(fwt_scene3d *s, uint16_t w, uint16_t h, uint32_t frame, qs_method m)
{
    return scene_setup(s, w, h, FWT_SB_EYE, FWT_SB_TILT, (qs_bangle_t)(frame * FWT_SB_SPIN), m,
                       QS_CULL_BACK);
}

qs_err fwt_render_banded(const fwt_scene3d *s, const qs_mesh *m, qs_format fmt, bool dither,
                         uint16_t band_rows, uint8_t *band, size_t band_bytes, uint16_t *zbuf,
                         void *scratch, size_t scratch_bytes, const fwt_hooks *hooks,
                         uint32_t *crc, uint32_t *px, uint32_t *tris)
{
    const uint16_t w = s->cam.width_px, h = s->cam.height_px;
    if (hooks) hooks->begin();
    qs_err e = qs_scene_prepare(&s->sp, m, scratch, scratch_bytes);
    if (hooks) hooks->end(), hooks->note(0, 0, 0, 0);
    if (e != QS_OK) return e;
    uint32_t c = fwt_crc_begin(), npx = 0, ntri = 0, bi = 0;
    for (uint16_t y0 = 0; y0 < h; y0 = (uint16_t)(y0 + band_rows), bi++) {
        uint16_t rows = (uint16_t)(h - y0 < band_rows ? h - y0 : band_rows);
        qs_fb fb;
        e = qs_fb_init(&fb, band, band_bytes, fmt, w, h, y0, rows, 0);
        if (e != QS_OK) return e;
        fb.dither = dither;
        size_t n_px = (size_t)w * rows;
        if (hooks) hooks->begin();
        e = qs_fb_clear(&fb, 0, 0, 0);
        if (zbuf) qs_zbuf_clear(zbuf, n_px);
        if (hooks) hooks->end(), hooks->note(1, bi, 0, 0);
        if (e != QS_OK) return e;
        qs_target tg = {&fb, zbuf, 0};
        qs_scene_stats st = {0, 0, 0, 0, 0};
        if (hooks) hooks->begin();
        e = qs_scene_draw(&tg, &s->sp, m, scratch, scratch_bytes, &st);
        if (hooks) hooks->end();
        uint32_t bpx = 0; /* covered pixels, counted on the z-buffer (0 without one) */
        for (size_t i = 0; zbuf && i < n_px; i++) bpx += zbuf[i] != 0;
        if (hooks) hooks->note(2, bi, bpx, st.tris_drawn);
        if (e != QS_OK) return e;
        npx += bpx;
        ntri += st.tris_drawn;
        c = fwt_crc_add(c, band, (size_t)fb.pitch_bytes * rows);
    }
    *crc = fwt_crc_end(c);
    *px = npx;
    *tris = ntri;
    return QS_OK;
}

static void run_3d(const char *name, const qs_mesh *m, q16_16_t eye, qs_bangle_t tilt,
                   qs_bangle_t yaw, qs_cull cull, uint8_t *mem, size_t mem_bytes)
{
    uint8_t *band = mem;
    uint16_t *zbuf = (uint16_t *)(void *)(band + W3 * 8 * 3);
    uint8_t *scratch = (uint8_t *)(zbuf + W3 * 8);
    size_t scratch_bytes = mem_bytes - (size_t)(scratch - mem);
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
        qs_method me = (qs_method)mi;
        if (!qs_method_available(me)) continue;
        fwt_scene3d s;
        if (scene_setup(&s, W3, H3, eye, tilt, yaw, me, cull) != QS_OK) {
            fail_line("setup", name, me, "-", 0, 0);
            continue;
        }
        for (unsigned fi = 0; fi < N_FORMATS; fi++) {
            const fmt_variant *f = &formats[fi];
            if (!format_available(f)) continue;
            uint32_t crc8, px8, t8, crc7, px7, t7;
            qs_err e = fwt_render_banded(&s, m, f->fmt, f->dither, 8, band, W3 * 8 * 3, zbuf,
                                         scratch, scratch_bytes, 0, &crc8, &px8, &t8);
            if (e != QS_OK) {
                fail_line("render", name, me, f->name, (uint32_t)e, 8);
                continue;
            }
            e = fwt_render_banded(&s, m, f->fmt, f->dither, 7, band, W3 * 8 * 3, zbuf, scratch,
                                  scratch_bytes, 0, &crc7, &px7, &t7);
            if (e != QS_OK || crc7 != crc8 || px7 != px8)
                fail_line("bands-7", name, me, f->name, crc8, crc7);
            result_line(name, me, f->name, crc8, "px=", px8, "tris=", t8);
        }
    }
}

static void run_3d_all(void)
{
    uint8_t *mem = (uint8_t *)arena;
    size_t render_bytes = W3 * 8 * 3 + W3 * 8 * 2 + 99 * QS_SCENE_VTX_BYTES; /* largest mesh */
    gen_mesh g;
    uint8_t *p = mem + render_bytes;
    /* mesh arrays after the render memory, for at most 99 vertices (sphere 8 x 10) and 144
     * triangles (torus 12 x 6) */
    g.pos = (int16_t *)(void *)p;
    g.nrm = g.pos + 3 * 99;
    g.idx = (uint16_t *)(g.nrm + 3 * 99);
    g.rgb = (uint8_t *)(g.idx + 3 * 144);
    typedef char arena_fits[W3 * 8 * 3 + W3 * 8 * 2 + 99 * QS_SCENE_VTX_BYTES + 99 * 12 + 144 * 6 +
                                    99 * 3 <=
                                ARENA_BYTES
                            ? 1
                            : -1];
    (void)sizeof(arena_fits);
    gen_grid(&g, GRID_SPHERE, 8, 10);
    if (qs_mesh_check(&g.m) != QS_OK) fail_line("mesh", "sphere8x10", QS_METHOD_COUNT, "-", 0, 0);
    run_3d("sphere8x10-f0", &g.m, FWT_SB_EYE, FWT_SB_TILT, 0, QS_CULL_BACK, mem, render_bytes);
    run_3d("sphere8x10-f1", &g.m, FWT_SB_EYE, FWT_SB_TILT, 0x06666666u, QS_CULL_BACK, mem, render_bytes);
    gen_grid(&g, GRID_TORUS, 12, 6); /* 91 vertices, 144 triangles */
    if (qs_mesh_check(&g.m) != QS_OK) fail_line("mesh", "torus12x6", QS_METHOD_COUNT, "-", 0, 0);
    run_3d("torus12x6-clip", &g.m, 58982 /* 0.9 */, 0x0e38e38eu /* 20 deg */, 0x0aaaaaabu,
           QS_CULL_NONE, mem, render_bytes);
    gen_cube(&g);
    if (qs_mesh_check(&g.m) != QS_OK) fail_line("mesh", "cube", QS_METHOD_COUNT, "-", 0, 0);
    run_3d("cube-cullfront", &g.m, FWT_SB_EYE, 0x1c71c71cu, 0x15555555u, QS_CULL_FRONT, mem,
           render_bytes);
}

/* ---- sphere-bench -------------------------------------------------------------------------- */

#if !defined(FWT_NO_SPHERE_BENCH)
static void run_sphere_bench(void)
{
    const qs_mesh *m = fwt_sb_mesh();
    if (!m) return;
    uint8_t *band = (uint8_t *)arena;
    uint16_t *zbuf = (uint16_t *)(void *)(band + FWT_SB_W * SB_BAND * 2);
    uint8_t *scratch = (uint8_t *)(zbuf + FWT_SB_W * SB_BAND);
    size_t scratch_bytes = (size_t)m->n_vert * QS_SCENE_VTX_BYTES;
    typedef char arena_fits[FWT_SB_W * SB_BAND * 4 + 1089 * QS_SCENE_VTX_BYTES <= sizeof arena ? 1 : -1];
    (void)sizeof(arena_fits);
    static const uint32_t frames[2] = {0, 100};
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
        qs_method me = (qs_method)mi;
        if (!qs_method_available(me)) continue;
        for (int k = 0; k < 2; k++) {
            fwt_scene3d s;
            uint32_t crc, px, tris;
            char name[24] = "sphere-bench-f";
            name[14] = (char)('0' + frames[k] / 100), name[15] = (char)('0' + frames[k] / 10 % 10);
            name[16] = (char)('0' + frames[k] % 10), name[17] = 0;
            qs_err e = fwt_sb_setup(&s, FWT_SB_W, FWT_SB_H, frames[k], me);
            if (e == QS_OK)
                e = fwt_render_banded(&s, m, QS_FMT_RGB565_BE, false, SB_BAND, band,
                                      FWT_SB_W * SB_BAND * 2, zbuf, scratch, scratch_bytes, 0, &crc,
                                      &px, &tris);
            if (e != QS_OK) {
                fail_line("render", name, me, "rgb565be", (uint32_t)e, 0);
                continue;
            }
            result_line(name, me, "rgb565be", crc, "px=", px, "tris=", tris);
        }
    }
    /* the sphere on its convex triangulation: analysed here, then frame 0 drawn with its
     * z-buffer and without one (qs_scene_depth_free accepts it): the two must be equal */
    qs_mesh cv;
    if (!fwt_sb_mesh_convex(&cv)) return;
    qs_mesh_info info;
    typedef char an_fits[QS_MESH_ANALYZE_SCRATCH_BYTES(1089, 1984) <= sizeof arena ? 1 : -1];
    (void)sizeof(an_fits);
    qs_err e = qs_mesh_analyze(&cv, arena, QS_MESH_ANALYZE_SCRATCH_BYTES(1089, 1984), &info);
    {
        fwt_line l;
        fwt_line_start(&l, "sphere-bench-convex analysis ");
        fwt_line_hex(&l, e == QS_OK ? info.flags : 0xEEEEu);
        fwt_line_emit(&l);
        n_lines++;
    }
    if (e != QS_OK) {
        fail_line("analyse", "sphere-bench-convex", QS_METHOD_FLAT, "-", (uint32_t)e, 0);
        return;
    }
    cv.flags = info.flags;
    for (int mi = 0; mi < QS_METHOD_COUNT; mi++) {
        qs_method me = (qs_method)mi;
        if (!qs_method_available(me)) continue;
        fwt_scene3d s;
        uint32_t crc, px, tris, crc_nz, px_nz, tris_nz;
        e = fwt_sb_setup(&s, FWT_SB_W, FWT_SB_H, 0, me);
        if (e == QS_OK && qs_scene_depth_free(&s.sp, &cv) != QS_OK) e = QS_ENOTSUP;
        if (e == QS_OK)
            e = fwt_render_banded(&s, &cv, QS_FMT_RGB565_BE, false, SB_BAND, band, FWT_SB_W * SB_BAND * 2, zbuf,
                                  scratch, scratch_bytes, 0, &crc, &px, &tris);
        if (e == QS_OK)
            e = fwt_render_banded(&s, &cv, QS_FMT_RGB565_BE, false, SB_BAND, band, FWT_SB_W * SB_BAND * 2, 0,
                                  scratch, scratch_bytes, 0, &crc_nz, &px_nz, &tris_nz);
        if (e != QS_OK) {
            fail_line("render", "sphere-bench-convex-f000", me, "rgb565be", (uint32_t)e, 0);
            continue;
        }
        if (crc_nz != crc || tris_nz != tris) fail_line("no-zbuf", "sphere-bench-convex-f000", me, "rgb565be", crc, crc_nz);
        result_line("sphere-bench-convex-f000", me, "rgb565be", crc_nz, "px=", px, "tris=", tris_nz);
    }
}
#else
static void run_sphere_bench(void) {}
#endif

/* ---- the set ------------------------------------------------------------------------------- */

unsigned fwt_run(unsigned flags)
{
    cmd_list l;
    n_lines = n_fail = 0;
    scene_tri2d(&l);
    run_2d("tri2d", &l);
    scene_ptri2d(&l);
    run_2d("ptri2d", &l);
    run_3d_all();
    if (!(flags & FWT_SET_SMALL)) run_sphere_bench();
    fwt_line e;
    fwt_line_start(&e, "end ");
    fwt_line_dec(&e, n_lines);
    fwt_line_str(&e, " ");
    fwt_line_dec(&e, n_fail);
    fwt_line_emit(&e);
    return n_fail;
}
