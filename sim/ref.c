/* SPDX-License-Identifier: MIT */
/* sim/ref.c - double-precision reference renderer (see ref.h).
 *
 * Coverage: exact int64 edge functions on the 1/16 px grid. For oriented vertices q0, q1, q2
 * (area = E_{q0 q1}(q2) > 0) edge k runs q[k+1] -> q[k+2] and
 *   E_k(p) = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x),
 * which is > 0 inside and equals area at q[k]; so E_k / area is the barycentric weight of q[k].
 * Bounds: |coord| <= 2^19 (QS_COORD_MAX_Q4 + sample offsets), differences <= 2^21, products
 * <= 2^42: exact in int64 and also exact when converted to double (< 2^53). */
#include "ref.h"
#include "ref_gouraud.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "qshade/config.h"

/* ---- coverage ---------------------------------------------------------------------------- */

typedef struct {
    int64_t x[3], y[3]; /* oriented vertices q[k] (q4 units) */
    int perm[3];        /* q[k] is input vertex perm[k] */
    int64_t area;       /* E_{q0 q1}(q2) > 0 (1/256 px^2) */
    bool tl[3];         /* edge k is a top or a left edge */
    int64_t minx, maxx, miny, maxy;
} rtri;

static bool coord_ok(const qs_pt_q4 *p)
{
    return p->x_q4 >= -QS_COORD_MAX_Q4 && p->x_q4 <= QS_COORD_MAX_Q4 &&
           p->y_q4 >= -QS_COORD_MAX_Q4 && p->y_q4 <= QS_COORD_MAX_Q4;
}

static int64_t min3(int64_t a, int64_t b, int64_t c)
{
    int64_t m = a < b ? a : b;
    return m < c ? m : c;
}

static int64_t max3(int64_t a, int64_t b, int64_t c)
{
    int64_t m = a > b ? a : b;
    return m > c ? m : c;
}

/* Returns 1 for a triangle with area, 0 for zero area, -1 for a coordinate out of range. */
static int tri_setup(const qs_pt_q4 v[3], rtri *t)
{
    for (int k = 0; k < 3; k++)
        if (!coord_ok(&v[k]))
            return -1;
    int64_t ax = v[0].x_q4, ay = v[0].y_q4, bx = v[1].x_q4, by = v[1].y_q4;
    int64_t cx = v[2].x_q4, cy = v[2].y_q4;
    int64_t area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    if (area == 0)
        return 0;
    t->perm[0] = 0;
    if (area > 0) {
        t->perm[1] = 1;
        t->perm[2] = 2;
    } else {
        t->perm[1] = 2;
        t->perm[2] = 1;
        area = -area;
    }
    t->area = area;
    for (int k = 0; k < 3; k++) {
        t->x[k] = v[t->perm[k]].x_q4;
        t->y[k] = v[t->perm[k]].y_q4;
    }
    for (int k = 0; k < 3; k++) {
        int a = (k + 1) % 3, b = (k + 2) % 3;
        int64_t dx = t->x[b] - t->x[a], dy = t->y[b] - t->y[a];
        /* Interior is where E_k > 0; dE/dx = -dy, dE/dy = dx. Top: horizontal, interior
         * below (larger y): dx > 0. Left: interior at larger x: dy < 0. */
        t->tl[k] = (dy == 0 && dx > 0) || dy < 0;
    }
    t->minx = min3(t->x[0], t->x[1], t->x[2]);
    t->maxx = max3(t->x[0], t->x[1], t->x[2]);
    t->miny = min3(t->y[0], t->y[1], t->y[2]);
    t->maxy = max3(t->y[0], t->y[1], t->y[2]);
    return 1;
}

static int64_t edge_at(const rtri *t, int k, int64_t px, int64_t py)
{
    int a = (k + 1) % 3, b = (k + 2) % 3;
    return (t->x[b] - t->x[a]) * (py - t->y[a]) - (t->y[b] - t->y[a]) * (px - t->x[a]);
}

/* Coverage of pixel (i, j); e[k] gets E_k at its centre. */
static bool tri_covers(const rtri *t, int64_t i, int64_t j, int64_t e[3])
{
    int64_t px = 16 * i + 8, py = 16 * j + 8;
    for (int k = 0; k < 3; k++) {
        e[k] = edge_at(t, k, px, py);
        if (e[k] < 0 || (e[k] == 0 && !t->tl[k]))
            return false;
    }
    return true;
}

static int64_t floor_div16(int64_t a)
{
    return a >= 0 ? a / 16 : -((-a + 15) / 16);
}

/* Pixel range [*i0, *i1) x [*j0, *j1) whose centres lie in the bounding box, clipped to
 * the w x h viewport; false if empty. */
static bool tri_bbox(const rtri *t, int w, int h, int *i0, int *i1, int *j0, int *j1)
{
    /* centre 16 i + 8 >= minx  <=>  i >= ceil((minx - 8) / 16) = floor((minx + 7) / 16) */
    int64_t a0 = floor_div16(t->minx + 7), a1 = floor_div16(t->maxx - 8) + 1;
    int64_t b0 = floor_div16(t->miny + 7), b1 = floor_div16(t->maxy - 8) + 1;
    if (a0 < 0) a0 = 0;
    if (b0 < 0) b0 = 0;
    if (a1 > w) a1 = w;
    if (b1 > h) b1 = h;
    if (a0 >= a1 || b0 >= b1)
        return false;
    *i0 = (int)a0;
    *i1 = (int)a1;
    *j0 = (int)b0;
    *j1 = (int)b1;
    return true;
}

long qsim_ref_cover_tri(const qs_pt_q4 v[3], int w, int h, uint16_t *cover)
{
    if (!v || !cover || w < 1 || h < 1 || w > QS_FB_MAX_DIM || h > QS_FB_MAX_DIM)
        return -1;
    rtri t;
    int r = tri_setup(v, &t);
    if (r <= 0)
        return r;
    int i0, i1, j0, j1;
    long n = 0;
    if (!tri_bbox(&t, w, h, &i0, &i1, &j0, &j1))
        return 0;
    for (int j = j0; j < j1; j++)
        for (int i = i0; i < i1; i++) {
            int64_t e[3];
            if (tri_covers(&t, i, j, e)) {
                uint16_t *c = &cover[(size_t)j * (size_t)w + (size_t)i];
                if (*c < UINT16_MAX)
                    (*c)++;
                n++;
            }
        }
    return n;
}

bool qsim_ref_covers(const qs_pt_q4 v[3], int32_t i, int32_t j)
{
    rtri t;
    int64_t e[3];
    if (!v || i < -65535 || i > 65535 || j < -65535 || j > 65535)
        return false;
    return tri_setup(v, &t) == 1 && tri_covers(&t, i, j, e);
}

/* ---- lighting ------------------------------------------------------------------------------ */

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out = a / |a|; false (out untouched) if |a| < eps. */
static bool norm3(const double a[3], double out[3], double eps)
{
    double len = sqrt(dot3(a, a));
    if (!(len >= eps))
        return false;
    for (int c = 0; c < 3; c++)
        out[c] = a[c] / len;
    return true;
}

/* light.h's "l opposite v" in 128-bit host integers, written apart from the firmware's:
 * l.v < 0 and 2^16 |l x v|^2 < |l|^2 |v|^2. */
static bool ref_dirs_opposite(const int32_t l[3], const int32_t v[3])
{
    __int128 dot = 0, l2 = 0, v2 = 0;
    unsigned __int128 cr = 0; /* up to 3 2^126 */
    for (int k = 0; k < 3; k++) {
        dot += (__int128)l[k] * v[k];
        l2 += (__int128)l[k] * l[k];
        v2 += (__int128)v[k] * v[k];
        __int128 c = (__int128)l[(k + 1) % 3] * v[(k + 2) % 3] - (__int128)l[(k + 2) % 3] * v[(k + 1) % 3];
        unsigned __int128 m = (unsigned __int128)(c < 0 ? -c : c);
        cr += m * m;
    }
    if (dot >= 0) return false;
    unsigned __int128 lhs = cr, rhs = (unsigned __int128)l2 * (unsigned __int128)v2;
    if (lhs >> 112) return false;
    return (lhs << 16) < rhs;
}

int qsim_ref_dirs(const int32_t l_dir[3], const int32_t v_dir[3], double l[3], double v[3],
                  double h[3])
{
    double dl[3], dv[3], ul[3], uv[3], s[3], uh[3];
    if (!l_dir || !v_dir || !l || !v || !h)
        return -1;
    for (int c = 0; c < 3; c++) {
        dl[c] = (double)l_dir[c];
        dv[c] = (double)v_dir[c];
    }
    if (!norm3(dl, ul, 0.5) || !norm3(dv, uv, 0.5)) /* integer vectors: |d| >= 1 or 0 */
        return -1;
    if (ref_dirs_opposite(l_dir, v_dir))
        return -1;
    for (int c = 0; c < 3; c++)
        s[c] = ul[c] + uv[c];
    if (!norm3(s, uh, 1e-12))
        return -1;
    memcpy(l, ul, sizeof ul);
    memcpy(v, uv, sizeof uv);
    memcpy(h, uh, sizeof uh);
    return 0;
}

void qsim_ref_shade(const qsim_ref_material *m, const double l[3], const double h[3],
                    const double n[3], double out[3])
{
    const double base[3] = {(double)m->rgb[0], (double)m->rgb[1], (double)m->rgb[2]};
    qsim_ref_shade_rgb(m, base, l, h, n, out);
}

void qsim_ref_shade_rgb(const qsim_ref_material *m, const double base[3], const double l[3],
                        const double h[3], const double n[3], double out[3])
{
    double len = sqrt(dot3(n, n));
    double ndl = 0.0, ndh = 0.0;
    if (len >= 1e-9) {
        ndl = dot3(n, l) / len;
        ndh = dot3(n, h) / len;
    }
    if (ndl < 0.0) ndl = 0.0;
    if (ndh < 0.0) ndh = 0.0;
    if (ndh > 1.0) ndh = 1.0;
    double diff = m->ka + m->kd * ndl;
    double spec = m->ks * pow(ndh, (double)m->n);
    for (int c = 0; c < 3; c++) {
        double x = base[c] / 255.0 * diff + spec;
        if (x < 0.0) x = 0.0;
        if (x > 1.0) x = 1.0;
        out[c] = x * 255.0;
    }
}

/* ---- state ----------------------------------------------------------------------------------- */

static void set_err(char *err, size_t errlen, const char *fmt, const char *a, const char *b)
{
    if (err && errlen)
        snprintf(err, errlen, fmt, a, b);
}

static int image_alloc(qsim_ref_image *img, int w, int h, qs_format fmt)
{
    size_t n = (size_t)w * (size_t)h;
    double *rgb = calloc(n * 3, sizeof *rgb); /* calloc: all-zero bits = 0.0 (black) */
    uint16_t *cover = calloc(n, sizeof *cover);
    if (!rgb || !cover) {
        free(rgb);
        free(cover);
        return -1;
    }
    img->w = w;
    img->h = h;
    img->fmt = fmt;
    img->rgb = rgb;
    img->cover = cover;
    img->depth = NULL;
    return 0;
}

int qsim_ref_image_alloc(qsim_ref_image *img, int w, int h, qs_format fmt, bool with_depth)
{
    if (!img)
        return -1;
    memset(img, 0, sizeof *img);
    if (w < 1 || h < 1 || w > QS_FB_MAX_DIM || h > QS_FB_MAX_DIM ||
        image_alloc(img, w, h, fmt) != 0)
        return -1;
    if (with_depth) {
        img->depth = calloc((size_t)w * (size_t)h, sizeof *img->depth);
        if (!img->depth) {
            qsim_ref_free(img);
            return -1;
        }
    }
    return 0;
}

void qsim_ref_free(qsim_ref_image *img)
{
    if (!img)
        return;
    free(img->rgb);
    free(img->cover);
    free(img->depth);
    memset(img, 0, sizeof *img);
}

void qsim_ref_state_free(qsim_ref_state *st)
{
    if (st)
        qsim_ref_free(&st->img);
}

static bool format_available(qs_format f)
{
    switch (f) {
    case QS_FMT_RGB888: return QS_CFG_FB_RGB888 != 0;
    case QS_FMT_RGB565_LE:
    case QS_FMT_RGB565_BE: return QS_CFG_FB_RGB565 != 0;
    case QS_FMT_GRAY8: return QS_CFG_FB_GRAY8 != 0;
    default: return false;
    }
}

int qsim_ref_init(qsim_ref_state *st, qsim_ref_model model, char *err, size_t errlen)
{
    static const int32_t z[3] = {0, 0, 65536};
    if (!st) {
        set_err(err, errlen, "%s%s", "qsim_ref_init: NULL state", "");
        return -1;
    }
    memset(st, 0, sizeof *st);
    st->model = model;
    qs_format fmt = QS_FMT_RGB888; /* as qs_exec_init: the first format compiled in */
    for (int f = 0; f < (int)QS_FMT_COUNT; f++)
        if (format_available((qs_format)f)) {
            fmt = (qs_format)f;
            break;
        }
    if (image_alloc(&st->img, 320, 240, fmt) != 0) {
        set_err(err, errlen, "%s%s", "qsim_ref_init: out of memory", "");
        return -1;
    }
    /* as qs_exec_init: gouraud-incr, else the first non-Phong method compiled in, else none
     * (QS_METHOD_COUNT: every triangle is then rejected) */
    st->method = QS_METHOD_COUNT;
    for (int m = 0; m < (int)QS_METHOD_COUNT && st->method == QS_METHOD_COUNT; m++)
        if (qs_method_available((qs_method)m) && !qs_method_is_phong_family((qs_method)m))
            st->method = (qs_method)m;
    if (qs_method_available(QS_METHOD_GOURAUD_INCR))
        st->method = QS_METHOD_GOURAUD_INCR;
    memcpy(st->light_dir, z, sizeof z);
    memcpy(st->view_dir, z, sizeof z);
    (void)qsim_ref_dirs(z, z, st->l, st->v, st->h);
    st->mat.ka = 0.2;
    st->mat.kd = 0.8;
    st->mat.ks = 0.5;
    st->mat.n = 32;
    st->mat.rgb[0] = st->mat.rgb[1] = st->mat.rgb[2] = 255;
    return 0;
}

static const uint8_t zero3[3] = {0, 0, 0};

/* Fill with an 8-bit colour and reset the coverage counters (and depth). */
static void image_fill(qsim_ref_image *img, const uint8_t rgb[3])
{
    size_t n = (size_t)img->w * (size_t)img->h;
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++)
            img->rgb[i * 3 + (size_t)c] = (double)rgb[c];
    memset(img->cover, 0, n * sizeof *img->cover);
    if (img->depth)
        for (size_t i = 0; i < n; i++)
            img->depth[i] = 0.0;
}

void qsim_ref_image_clear(qsim_ref_image *img, const uint8_t rgb[3])
{
    if (img && img->rgb && img->cover && rgb)
        image_fill(img, rgb);
}

static void put_px(qsim_ref_image *img, size_t idx, const double c[3])
{
    for (int ch = 0; ch < 3; ch++) {
        double x = c[ch];
        if (!(x >= 0.0)) x = 0.0;
        if (x > 255.0) x = 255.0;
        img->rgb[idx * 3 + (size_t)ch] = x;
    }
    if (img->cover[idx] < UINT16_MAX)
        img->cover[idx]++;
}

long qsim_ref_draw_vtx(qsim_ref_image *img, const qsim_ref_vtx v[3], const qsim_ref_shader *sh)
{
    rtri t;
    int i0, i1, j0, j1;
    qs_pt_q4 p[3];
    if (!img || !img->rgb || !img->cover || !v || !sh ||
        ((sh->kind == QSIM_REF_SHADE_NORMAL || sh->kind == QSIM_REF_SHADE_HIGHLIGHT) &&
         (!sh->mat || !sh->l || !sh->h)))
        return -1;
    for (int k = 0; k < 3; k++)
        p[k] = v[k].p;
    int r = tri_setup(p, &t);
    if (r < 0)
        return -1;
    if (r == 0 || !tri_bbox(&t, img->w, img->h, &i0, &i1, &j0, &j1))
        return 0;
    double area = (double)t.area;
    long n = 0;
    qsim_hl_model hm;
    if (sh->kind == QSIM_REF_SHADE_HIGHLIGHT) {
        double nn[3][3], base[3][3];
        for (int k = 0; k < 3; k++)
            for (int c = 0; c < 3; c++)
                nn[k][c] = v[k].n[c], base[k][c] = sh->vertex_rgb ? v[k].rgb[c] : (double)sh->mat->rgb[c];
        qsim_hl_model_make(&hm, sh->mat, sh->l, sh->h, p, nn, base);
    }
    for (int j = j0; j < j1; j++)
        for (int i = i0; i < i1; i++) {
            int64_t e[3];
            if (!tri_covers(&t, i, j, e))
                continue;
            double b[3], out[3], acc[3], base[3];
            for (int k = 0; k < 3; k++)
                b[t.perm[k]] = (double)e[k] / area; /* weight of input vertex perm[k] */
            size_t idx = (size_t)j * (size_t)img->w + (size_t)i;
            if (img->depth) {
                double d = b[0] * v[0].depth + b[1] * v[1].depth + b[2] * v[2].depth;
                if (!(d > img->depth[idx]))
                    continue;
                img->depth[idx] = d;
            }
            switch (sh->kind) {
            case QSIM_REF_SHADE_CONST:
                put_px(img, idx, sh->k);
                break;
            case QSIM_REF_SHADE_COLOR:
                for (int c = 0; c < 3; c++)
                    acc[c] = b[0] * v[0].rgb[c] + b[1] * v[1].rgb[c] + b[2] * v[2].rgb[c];
                put_px(img, idx, acc);
                break;
            case QSIM_REF_SHADE_HIGHLIGHT:
                qsim_hl_model_at(&hm, (double)(16 * i + 8), (double)(16 * j + 8), out);
                put_px(img, idx, out);
                break;
            case QSIM_REF_SHADE_NORMAL:
            default:
                for (int c = 0; c < 3; c++)
                    acc[c] = b[0] * v[0].n[c] + b[1] * v[1].n[c] + b[2] * v[2].n[c];
                if (sh->vertex_rgb) {
                    for (int c = 0; c < 3; c++)
                        base[c] = b[0] * v[0].rgb[c] + b[1] * v[1].rgb[c] + b[2] * v[2].rgb[c];
                    qsim_ref_shade_rgb(sh->mat, base, sh->l, sh->h, acc, out);
                } else {
                    qsim_ref_shade(sh->mat, sh->l, sh->h, acc, out);
                }
                put_px(img, idx, out);
                break;
            }
            n++;
        }
    return n;
}

/* A 2-D command triangle: positions p, per-vertex values a (colours or normals). */
typedef struct {
    qsim_ref_shading kind;
    double k[3];      /* CONST: the colour */
    double a[3][3];   /* COLOR: colours, NORMAL: normals, per input vertex */
} tri_shader;

static void draw(qsim_ref_state *st, const qs_pt_q4 p[3], const tri_shader *ts)
{
    qsim_ref_vtx v[3];
    qsim_ref_shader sh;
    memset(v, 0, sizeof v);
    memset(&sh, 0, sizeof sh);
    sh.kind = ts->kind;
    memcpy(sh.k, ts->k, sizeof sh.k);
    sh.mat = &st->mat;
    sh.l = st->l;
    sh.h = st->h;
    for (int k = 0; k < 3; k++) {
        v[k].p = p[k];
        bool normals = ts->kind == QSIM_REF_SHADE_NORMAL || ts->kind == QSIM_REF_SHADE_HIGHLIGHT;
        memcpy(normals ? v[k].n : v[k].rgb, ts->a[k], sizeof v[k].n);
    }
    (void)qsim_ref_draw_vtx(&st->img, v, &sh);
}

static void do_tri(qsim_ref_state *st, const qs_cvtx v[3])
{
    tri_shader sh;
    qs_pt_q4 p[3];
    memset(&sh, 0, sizeof sh);
    for (int k = 0; k < 3; k++) {
        p[k] = v[k].p;
        for (int c = 0; c < 3; c++)
            sh.a[k][c] = (double)v[k].rgb[c];
    }
    if (st->model == QSIM_REF_METHOD && st->method == QS_METHOD_FLAT) {
        sh.kind = QSIM_REF_SHADE_CONST;
        for (int c = 0; c < 3; c++)
            sh.k[c] = (sh.a[0][c] + sh.a[1][c] + sh.a[2][c]) / 3.0;
    } else {
        sh.kind = QSIM_REF_SHADE_COLOR;
    }
    draw(st, p, &sh);
}

static void do_ptri(qsim_ref_state *st, const qs_nvtx v[3])
{
    tri_shader sh;
    qs_pt_q4 p[3];
    double n[3][3];
    memset(&sh, 0, sizeof sh);
    for (int k = 0; k < 3; k++) {
        p[k] = v[k].p;
        for (int c = 0; c < 3; c++)
            n[k][c] = (double)v[k].n[c] / 16384.0;
    }
    bool adaptive = st->model == QSIM_REF_METHOD && st->method == QS_METHOD_ADAPTIVE;
    bool spec = adaptive && qsim_ref_adaptive_specular(&st->mat, st->h, (const double(*)[3])n);
    if (st->model == QSIM_REF_METHOD && (st->method == QS_METHOD_GOURAUD_HIGHLIGHT ||
                                         (spec && QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT))) {
        sh.kind = QSIM_REF_SHADE_HIGHLIGHT;
        memcpy(sh.a, n, sizeof n);
    } else if (adaptive && !spec) { /* diffuse-only vertex lighting interpolated */
        qsim_ref_material d = st->mat;
        d.ks = 0.0;
        sh.kind = QSIM_REF_SHADE_COLOR;
        for (int k = 0; k < 3; k++)
            qsim_ref_shade(&d, st->l, st->h, n[k], sh.a[k]);
    } else if (st->model == QSIM_REF_TRUTH || qs_method_needs_normals(st->method)) {
        sh.kind = QSIM_REF_SHADE_NORMAL; /* raw normals interpolated, normalized per pixel */
        memcpy(sh.a, n, sizeof n);
    } else if (st->method == QS_METHOD_FLAT) {
        double mean[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++) {
            double u[3];
            if (norm3(n[k], u, 1e-9))
                for (int c = 0; c < 3; c++)
                    mean[c] += u[c] / 3.0;
        }
        sh.kind = QSIM_REF_SHADE_CONST;
        qsim_ref_shade(&st->mat, st->l, st->h, mean, sh.k);
    } else {
        sh.kind = QSIM_REF_SHADE_COLOR; /* Gouraud family: exact (clamped) vertex colours interpolated */
        for (int k = 0; k < 3; k++)
            qsim_ref_shade(&st->mat, st->l, st->h, n[k], sh.a[k]);
    }
    draw(st, p, &sh);
}

static const char *cmd_name(qs_cmd_type t)
{
    static const char *const names[QS_CMD_COUNT] = {
        "VIEWPORT", "FORMAT", "CLEAR", "METHOD", "LIGHT", "VIEW", "MATERIAL", "COLOR",
        "TRI", "PTRI"};
    return (unsigned)t < (unsigned)QS_CMD_COUNT ? names[t] : "?";
}

static qs_err fail(qsim_ref_state *st, const qs_cmd *cmd, qs_err e, const char *why, char *err,
                   size_t errlen)
{
    char pre[64];
    st->cmds_failed++;
    snprintf(pre, sizeof pre, "%s %s", cmd ? cmd_name(cmd->type) : "NULL", qs_err_name(e));
    set_err(err, errlen, "%s: %s", pre, why);
    return e;
}

qs_err qsim_ref_apply(qsim_ref_state *st, const qs_cmd *cmd, char *err, size_t errlen)
{
    if (!st)
        return QS_EINVAL;
    if (!cmd)
        return fail(st, cmd, QS_EINVAL, "NULL command", err, errlen);
    switch (cmd->type) {
    case QS_CMD_VIEWPORT: {
        uint16_t w = cmd->u.viewport.w, h = cmd->u.viewport.h;
        qsim_ref_image img;
        if (w < 1 || h < 1 || w > QS_FB_MAX_DIM || h > QS_FB_MAX_DIM)
            return fail(st, cmd, QS_ERANGE, "size outside 1..2048", err, errlen);
        if (image_alloc(&img, w, h, st->img.fmt) != 0)
            return fail(st, cmd, QS_ENOSPC, "out of memory", err, errlen);
        qsim_ref_free(&st->img);
        st->img = img;
        return QS_OK;
    }
    case QS_CMD_FORMAT: /* as the executor: re-describes the buffer and clears it black */
        if ((unsigned)cmd->u.format >= (unsigned)QS_FMT_COUNT)
            return fail(st, cmd, QS_EINVAL, "unknown format", err, errlen);
        if (!format_available(cmd->u.format))
            return fail(st, cmd, QS_ENOTSUP, "format compiled out", err, errlen);
        st->img.fmt = cmd->u.format;
        image_fill(&st->img, zero3);
        return QS_OK;
    case QS_CMD_CLEAR:
        image_fill(&st->img, cmd->u.rgb);
        return QS_OK;
    case QS_CMD_METHOD:
        if ((unsigned)cmd->u.method >= (unsigned)QS_METHOD_COUNT)
            return fail(st, cmd, QS_EINVAL, "unknown method", err, errlen);
        if (!qs_method_available(cmd->u.method))
            return fail(st, cmd, QS_ENOTSUP, "method compiled out", err, errlen);
        st->method = cmd->u.method;
        return QS_OK;
    case QS_CMD_LIGHT:
    case QS_CMD_VIEW: {
        bool is_l = cmd->type == QS_CMD_LIGHT;
        double l[3], v[3], h[3];
        if (qsim_ref_dirs(is_l ? cmd->u.dir : st->light_dir, is_l ? st->view_dir : cmd->u.dir,
                          l, v, h) != 0)
            return fail(st, cmd, QS_EDEGEN, "zero direction or light = -view", err, errlen);
        memcpy(is_l ? st->light_dir : st->view_dir, cmd->u.dir, sizeof st->light_dir);
        memcpy(st->l, l, sizeof l);
        memcpy(st->v, v, sizeof v);
        memcpy(st->h, h, sizeof h);
        return QS_OK;
    }
    case QS_CMD_MATERIAL: {
        q16_16_t ka = cmd->u.material.ka, kd = cmd->u.material.kd, ks = cmd->u.material.ks;
        uint32_t n = cmd->u.material.n;
        if (ka < 0 || ka > QS_Q16_ONE || kd < 0 || kd > QS_Q16_ONE || ks < 0 ||
            ks > QS_Q16_ONE)
            return fail(st, cmd, QS_ERANGE, "coefficient outside [0, 65536]", err, errlen);
        if (n < 1 || n > QS_SHININESS_MAX)
            return fail(st, cmd, QS_ERANGE, "shininess outside 1..1000", err, errlen);
        st->mat.ka = (double)ka / 65536.0;
        st->mat.kd = (double)kd / 65536.0;
        st->mat.ks = (double)ks / 65536.0;
        st->mat.n = (unsigned)n;
        return QS_OK;
    }
    case QS_CMD_COLOR:
        memcpy(st->mat.rgb, cmd->u.rgb, 3);
        return QS_OK;
    case QS_CMD_TRI:
        if ((unsigned)st->method >= (unsigned)QS_METHOD_COUNT)
            return fail(st, cmd, QS_EINVAL, "no method", err, errlen);
        if (qs_method_is_phong_family(st->method))
            return fail(st, cmd, QS_EINVAL, "colour triangle under a Phong-family method", err,
                        errlen);
        for (int k = 0; k < 3; k++)
            if (!coord_ok(&cmd->u.tri[k].p))
                return fail(st, cmd, QS_ERANGE, "coordinate beyond 32767 px", err, errlen);
        do_tri(st, cmd->u.tri);
        st->tris_drawn++;
        return QS_OK;
    case QS_CMD_PTRI:
        if ((unsigned)st->method >= (unsigned)QS_METHOD_COUNT)
            return fail(st, cmd, QS_EINVAL, "no method", err, errlen);
        for (int k = 0; k < 3; k++)
            if (!coord_ok(&cmd->u.ptri[k].p))
                return fail(st, cmd, QS_ERANGE, "coordinate beyond 32767 px", err, errlen);
        do_ptri(st, cmd->u.ptri);
        st->tris_drawn++;
        return QS_OK;
    case QS_CMD_COUNT:
    default:
        return fail(st, cmd, QS_EINVAL, "unknown command type", err, errlen);
    }
}

int qsim_ref_render(const qs_cmd *cmds, size_t n, qsim_ref_model model, qsim_ref_image *img,
                    char *err, size_t errlen)
{
    qsim_ref_state st;
    char tmp[160];
    if (err && errlen)
        err[0] = '\0';
    if (!img || (!cmds && n)) {
        set_err(err, errlen, "%s%s", "qsim_ref_render: NULL argument", "");
        return -1;
    }
    if (qsim_ref_init(&st, model, err, errlen) != 0)
        return -1;
    for (size_t i = 0; i < n; i++) {
        if (qsim_ref_apply(&st, &cmds[i], tmp, sizeof tmp) != QS_OK && st.cmds_failed == 1 &&
            err && errlen)
            snprintf(err, errlen, "cmd %zu: %s", i, tmp);
    }
    *img = st.img;
    return st.cmds_failed > (uint32_t)INT32_MAX ? INT32_MAX : (int)st.cmds_failed;
}

int qsim_ref_to_fb(const qsim_ref_image *img, bool dither, qs_fb *fb)
{
    if (!img || !img->rgb || !fb || !fb->pixels || fb->width_px != img->w ||
        fb->height_px != img->h || fb->format != img->fmt || fb->band_rows < 1 ||
        (int)fb->band_y0 + (int)fb->band_rows > img->h)
        return -1;
    uint32_t bpp = qs_fb_bytes_per_px(img->fmt);
    if (bpp == 0 || fb->pitch_bytes < bpp * (uint32_t)img->w)
        return -1;
    for (int y = fb->band_y0; y < (int)fb->band_y0 + (int)fb->band_rows; y++) {
        uint8_t *row = fb->pixels + (size_t)(y - fb->band_y0) * fb->pitch_bytes;
        for (int x = 0; x < img->w; x++) {
            const double *c = &img->rgb[((size_t)y * (size_t)img->w + (size_t)x) * 3];
            uint32_t q[3];
            for (int ch = 0; ch < 3; ch++) {
                long r = lround(c[ch] * 256.0);
                q[ch] = r < 0 ? 0u : r > 65535 ? 65535u : (uint32_t)r;
            }
            bool dth = dither && img->cover[(size_t)y * (size_t)img->w + (size_t)x] != 0;
            (void)qs_px_pack_q8(img->fmt, dth, (uint16_t)x, (uint16_t)y, q[0], q[1], q[2],
                                row + (size_t)x * bpp);
        }
    }
    return 0;
}
