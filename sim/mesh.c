/* SPDX-License-Identifier: MIT */
/* sim/mesh.c - host-side meshes: procedural meshes, blob and C header output, mesh specs
 * (sim/mesh.h, docs/mesh-blob.md). Model import (assimp) is sim/mesh_import.c. */
#define _POSIX_C_SOURCE 200809L /* stat */
#include "mesh.h"
#include "mesh_priv.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define QSIM_PI 3.14159265358979323846
#define STEPS 16384.0      /* position and normal steps per unit (Q1.14 / scale 4 in Q16.16) */
#define SCALE_Q16 4        /* 1/16384 model units per position step, in Q16.16 */

void qsim_mesh_msg(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || !errlen)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

void qsim_mesh_free(qsim_mesh *m)
{
    if (!m)
        return;
    free(m->pos);
    free(m->nrm);
    free(m->rgb);
    free(m->idx);
    memset(m, 0, sizeof *m);
}

static void set_name(qsim_mesh *m, const char *name)
{
    snprintf(m->name, sizeof m->name, "%s", name);
}

void qsim_mesh_name_from_path(qsim_mesh *m, const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    snprintf(m->name, sizeof m->name, "%s", b);
    char *dot = strrchr(m->name, '.');
    if (dot && dot != m->name)
        *dot = 0;
}

int16_t qsim_mesh_quant(double v)
{
    long q = lround(v * STEPS);
    if (q > 32767)
        q = 32767;
    if (q < -32767)
        q = -32767;
    return (int16_t)q;
}

uint8_t qsim_mesh_quant8(double c)
{
    if (!(c > 0.0)) /* also NaN */
        return 0;
    if (c >= 1.0)
        return 255;
    return (uint8_t)lround(c * 255.0);
}

/* Allocate the owned arrays of out (zeroed) and point out->m at them. */
int qsim_mesh_alloc(qsim_mesh *out, size_t nv, size_t nt, bool rgb)
{
    memset(out, 0, sizeof *out);
    out->pos = calloc(3 * nv, sizeof *out->pos);
    out->nrm = calloc(3 * nv, sizeof *out->nrm);
    out->rgb = rgb ? calloc(3 * nv, 1) : NULL;
    out->idx = calloc(3 * nt + 1, sizeof *out->idx);
    if (!out->pos || !out->nrm || (rgb && !out->rgb) || !out->idx) {
        qsim_mesh_free(out);
        return -1;
    }
    out->m.pos = out->pos;
    out->m.nrm = out->nrm;
    out->m.rgb = out->rgb;
    out->m.idx = nt ? out->idx : NULL;
    out->m.n_vert = (uint16_t)nv;
    out->m.n_tri = (uint16_t)nt;
    out->m.scale = SCALE_Q16;
    return 0;
}

static void wr16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v, p[1] = (uint8_t)(v >> 8);
}

static void wr32(uint8_t *p, uint32_t v)
{
    for (int k = 0; k < 4; k++)
        p[k] = (uint8_t)(v >> (8 * k));
}

/* An owned copy of a decoded mesh m (arrays and scale; name and radius are the caller's). */
int qsim_mesh_own_copy(const qs_mesh *m, qsim_mesh *out)
{
    if (qsim_mesh_alloc(out, m->n_vert, m->n_tri, m->rgb != NULL) != 0)
        return -1;
    memcpy(out->pos, m->pos, 6u * m->n_vert);
    memcpy(out->nrm, m->nrm, 6u * m->n_vert);
    if (m->rgb)
        memcpy(out->rgb, m->rgb, 3u * m->n_vert);
    if (m->n_tri)
        memcpy(out->idx, m->idx, 6u * m->n_tri);
    out->m.scale = m->scale;
    out->m.flags = m->flags;
    return 0;
}

/* Store unit normal n (any nonzero length) as Q1.14. */
void qsim_mesh_put_normal(q1_14_t *dst, const double n[3])
{
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (int k = 0; k < 3; k++)
        dst[k] = qsim_mesh_quant(n[k] / l);
}

void qsim_mesh_finish_radius(qsim_mesh *out)
{
    double r2 = 0;
    for (size_t i = 0; i < out->m.n_vert; i++) {
        double s = 0;
        for (int k = 0; k < 3; k++) {
            double v = out->pos[3 * i + k] / STEPS;
            s += v * v;
        }
        if (s > r2)
            r2 = s;
    }
    out->radius = sqrt(r2);
}

/* ---- procedural ------------------------------------------------------------------------- */

static void colour_of(uint8_t *dst, const double p[3])
{
    for (int k = 0; k < 3; k++)
        dst[k] = qsim_mesh_quant8(0.6 + 0.4 * p[k]);
}

/* A (rows+1) x (cols+1) grid of vertices, vertex (i, j) at i * (cols + 1) + j; quad (i, j) =
 * a (i,j), b (i+1,j), c (i+1,j+1), d (i,j+1) -> triangles abc, acd (counter-clockwise seen from
 * outside for the parametrizations below). skip_abc_row / skip_acd_row: a row whose abc / acd
 * triangle is degenerate (sphere poles), -1 for none. */
typedef void (*grid_fn)(double u, double v, const double *par, double p[3], double n[3]);

/* d strictly in front of the plane of (a, b, c) (counter-clockwise = front), exactly in the
 * integer positions: the quad a b c d then folds outwards along a-c (concave there) */
static bool in_front(const int16_t *pos, uint16_t a, uint16_t b, uint16_t c, uint16_t d)
{
    int64_t u[3], v[3], w[3];
    for (int k = 0; k < 3; k++) {
        u[k] = pos[3 * b + k] - pos[3 * a + k];
        v[k] = pos[3 * c + k] - pos[3 * a + k];
        w[k] = pos[3 * d + k] - pos[3 * a + k];
    }
    const int64_t n0 = u[1] * v[2] - u[2] * v[1], n1 = u[2] * v[0] - u[0] * v[2];
    const int64_t n2 = u[0] * v[1] - u[1] * v[0];
    return n0 * w[0] + n1 * w[1] + n2 * w[2] > 0;
}

/* convex: a quad whose a-c diagonal folds outwards (in_front) takes the b-d diagonal, so a
 * grid on a convex surface is exactly convex in its integer positions (qs_mesh_analyze) */
static int make_grid(int rows, int cols, grid_fn fn, const double *par, int skip_abc_row,
                     int skip_acd_row, bool colour, bool convex, const char *name, qsim_mesh *out)
{
    size_t nv = (size_t)(rows + 1) * (size_t)(cols + 1);
    size_t nt = 2 * (size_t)rows * (size_t)cols - (skip_abc_row >= 0 ? (size_t)cols : 0) -
                (skip_acd_row >= 0 ? (size_t)cols : 0);
    if (nv > 65535 || nt > 65535) {
        memset(out, 0, sizeof *out);
        return -1;
    }
    if (qsim_mesh_alloc(out, nv, nt, colour) != 0)
        return -1;
    for (int i = 0; i <= rows; i++)
        for (int j = 0; j <= cols; j++) {
            size_t vi = (size_t)i * (size_t)(cols + 1) + (size_t)j;
            double p[3], n[3];
            fn((double)i / rows, (double)j / cols, par, p, n);
            for (int k = 0; k < 3; k++)
                out->pos[3 * vi + k] = qsim_mesh_quant(p[k]);
            qsim_mesh_put_normal(out->nrm + 3 * vi, n);
            if (colour)
                colour_of(out->rgb + 3 * vi, p);
        }
    size_t t = 0;
    for (int i = 0; i < rows; i++)
        for (int j = 0; j < cols; j++) {
            uint16_t a = (uint16_t)(i * (cols + 1) + j), b = (uint16_t)(a + cols + 1);
            uint16_t c = (uint16_t)(b + 1), d = (uint16_t)(a + 1);
            if (convex && i != skip_abc_row && i != skip_acd_row && in_front(out->pos, a, b, c, d)) {
                out->idx[3 * t] = a, out->idx[3 * t + 1] = b, out->idx[3 * t + 2] = d;
                t++;
                out->idx[3 * t] = b, out->idx[3 * t + 1] = c, out->idx[3 * t + 2] = d;
                t++;
                continue;
            }
            if (i != skip_abc_row) {
                out->idx[3 * t] = a, out->idx[3 * t + 1] = b, out->idx[3 * t + 2] = c;
                t++;
            }
            if (i != skip_acd_row) {
                out->idx[3 * t] = a, out->idx[3 * t + 1] = c, out->idx[3 * t + 2] = d;
                t++;
            }
        }
    set_name(out, name);
    qsim_mesh_finish_radius(out);
    return 0;
}

/* u = theta / pi (0 = +y pole), v = phi / 2pi */
static void sphere_fn(double u, double v, const double *par, double p[3], double n[3])
{
    (void)par;
    double th = QSIM_PI * u, ph = 2 * QSIM_PI * v;
    /* exact poles and seam: sin(pi) is not 0 in double */
    double st = (u == 0 || u == 1) ? 0 : sin(th), ct = u == 0 ? 1 : u == 1 ? -1 : cos(th);
    double sp = (v == 0 || v == 1) ? 0 : sin(ph), cp = (v == 0 || v == 1) ? 1 : cos(ph);
    p[0] = st * cp, p[1] = ct, p[2] = -st * sp;
    n[0] = p[0], n[1] = p[1], n[2] = p[2];
}

static int sphere(int stacks, int slices, bool colour_by_pos, bool convex, qsim_mesh *out)
{
    if (!out)
        return -1;
    memset(out, 0, sizeof *out);
    if (stacks < 3 || stacks > 255 || slices < 3 || slices > 255)
        return -1;
    char name[64];
    snprintf(name, sizeof name, convex ? "sphere_convex_%d_%d" : "sphere_%d_%d", stacks, slices);
    return make_grid(stacks, slices, sphere_fn, NULL, stacks - 1, 0, colour_by_pos, convex, name, out);
}

int qsim_mesh_sphere(int stacks, int slices, bool colour_by_pos, qsim_mesh *out)
{
    return sphere(stacks, slices, colour_by_pos, false, out);
}

int qsim_mesh_sphere_convex(int stacks, int slices, bool colour_by_pos, qsim_mesh *out)
{
    return sphere(stacks, slices, colour_by_pos, true, out);
}

int qsim_mesh_facet(const qs_mesh *m, qsim_mesh *out)
{
    if (!out)
        return -1;
    memset(out, 0, sizeof *out);
    if (!m || !m->pos || !m->nrm || (m->n_tri && !m->idx) || 3u * (size_t)m->n_tri > 65535u ||
        m->n_tri == 0)
        return -1;
    if (qsim_mesh_alloc(out, 3u * (size_t)m->n_tri, m->n_tri, m->rgb != NULL) != 0)
        return -1;
    out->m.scale = m->scale;
    for (size_t t = 0; t < m->n_tri; t++) {
        const uint16_t *ix = &m->idx[3 * t];
        double e1[3], e2[3], n[3];
        for (int k = 0; k < 3; k++) {
            e1[k] = (double)m->pos[3 * ix[1] + k] - m->pos[3 * ix[0] + k];
            e2[k] = (double)m->pos[3 * ix[2] + k] - m->pos[3 * ix[0] + k];
        }
        n[0] = e1[1] * e2[2] - e1[2] * e2[1];
        n[1] = e1[2] * e2[0] - e1[0] * e2[2];
        n[2] = e1[0] * e2[1] - e1[1] * e2[0];
        bool zero = n[0] == 0 && n[1] == 0 && n[2] == 0;
        q1_14_t fn[3];
        if (!zero)
            qsim_mesh_put_normal(fn, n);
        for (int i = 0; i < 3; i++) {
            size_t v = 3 * t + (size_t)i;
            for (int k = 0; k < 3; k++) {
                out->pos[3 * v + k] = m->pos[3 * ix[i] + k];
                out->nrm[3 * v + k] = zero ? m->nrm[3 * ix[0] + k] : fn[k];
                if (m->rgb)
                    out->rgb[3 * v + k] = m->rgb[3 * ix[i] + k];
            }
            out->idx[v] = (uint16_t)v;
        }
    }
    set_name(out, "facets");
    qsim_mesh_finish_radius(out);
    return 0;
}

/* u = ring angle / 2pi, v = side angle / 2pi; par = {R, r} already scaled */
static void torus_fn(double u, double v, const double *par, double p[3], double n[3])
{
    double a = 2 * QSIM_PI * u, b = 2 * QSIM_PI * v;
    double ca = (u == 0 || u == 1) ? 1 : cos(a), sa = (u == 0 || u == 1) ? 0 : sin(a);
    double cb = (v == 0 || v == 1) ? 1 : cos(b), sb = (v == 0 || v == 1) ? 0 : sin(b);
    double w = par[0] + par[1] * cb;
    p[0] = w * ca, p[1] = par[1] * sb, p[2] = -w * sa;
    n[0] = cb * ca, n[1] = sb, n[2] = -cb * sa;
}

int qsim_mesh_torus(int rings, int sides, double minor_r, bool colour_by_pos, qsim_mesh *out)
{
    if (!out)
        return -1;
    memset(out, 0, sizeof *out);
    if (rings < 3 || rings > 255 || sides < 3 || sides > 255 || !(minor_r > 0.0) ||
        !(minor_r < 1.0))
        return -1;
    double par[2] = {1.0 / (1.0 + minor_r), minor_r / (1.0 + minor_r)};
    char name[64];
    snprintf(name, sizeof name, "torus_%d_%d", rings, sides);
    return make_grid(rings, sides, torus_fn, par, -1, -1, colour_by_pos, false, name, out);
}

int qsim_mesh_cube(bool colour_by_pos, qsim_mesh *out)
{
    /* face normal n, tangents u, v with u x v = n: corners n + (-u-v), (u-v), (u+v), (-u+v) */
    static const int F[6][3][3] = {
        {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
    static const int SU[4] = {-1, 1, 1, -1}, SV[4] = {-1, -1, 1, 1};
    if (!out)
        return -1;
    if (qsim_mesh_alloc(out, 24, 12, colour_by_pos) != 0)
        return -1;
    const double s = 1.0 / sqrt(3.0);
    for (int f = 0; f < 6; f++) {
        for (int c = 0; c < 4; c++) {
            size_t vi = (size_t)(4 * f + c);
            double p[3], n[3];
            for (int k = 0; k < 3; k++) {
                p[k] = s * (F[f][0][k] + SU[c] * F[f][1][k] + SV[c] * F[f][2][k]);
                n[k] = F[f][0][k];
            }
            for (int k = 0; k < 3; k++)
                out->pos[3 * vi + k] = qsim_mesh_quant(p[k]);
            qsim_mesh_put_normal(out->nrm + 3 * vi, n);
            if (colour_by_pos)
                colour_of(out->rgb + 3 * vi, p);
        }
        uint16_t b = (uint16_t)(4 * f);
        uint16_t *t = out->idx + 6 * f;
        t[0] = b, t[1] = (uint16_t)(b + 1), t[2] = (uint16_t)(b + 2);
        t[3] = b, t[4] = (uint16_t)(b + 2), t[5] = (uint16_t)(b + 3);
    }
    set_name(out, "cube");
    qsim_mesh_finish_radius(out);
    return 0;
}

/* ---- blob ------------------------------------------------------------------------------- */

int qsim_mesh_encode_blob(const qs_mesh *m, uint8_t **blob, size_t *len, char *err,
                          size_t errlen)
{
    if (!m || !blob || !len) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        return -1;
    }
    *blob = NULL, *len = 0;
    qs_err e = qs_mesh_check(m);
    if (e != QS_OK) {
        qsim_mesh_msg(err, errlen, "mesh: invalid mesh: %s", qs_err_name(e));
        return -1;
    }
    bool rgb = m->rgb != NULL;
    size_t n = qs_mesh_blob_bytes(m->n_vert, m->n_tri, rgb);
    uint8_t *b = calloc(n, 1); /* malloc alignment >= 2: qs_mesh_from_blob can use it */
    if (!b) {
        qsim_mesh_msg(err, errlen, "mesh: out of memory");
        return -1;
    }
    memcpy(b, "QSM1", 4);
    wr16(b + 4, QS_MESH_BLOB_VERSION);
    /* version 2: bit 0 rgb, bits 1..5 the analysis flags (qs_mesh_check kept them valid) */
    wr16(b + 6, (uint16_t)((rgb ? QS_MESH_BLOB_F_RGB : 0u) |
                           ((unsigned)m->flags << QS_MESH_BLOB_F_SHIFT)));
    wr16(b + 8, m->n_vert);
    wr16(b + 10, m->n_tri);
    wr32(b + 12, (uint32_t)m->scale);
    uint8_t *p = b + QS_MESH_BLOB_HEADER_BYTES;
    for (size_t i = 0; i < 3u * m->n_vert; i++, p += 2)
        wr16(p, (uint16_t)m->pos[i]);
    for (size_t i = 0; i < 3u * m->n_vert; i++, p += 2)
        wr16(p, (uint16_t)m->nrm[i]);
    if (rgb) {
        for (size_t i = 0; i < 3u * m->n_vert; i++)
            *p++ = m->rgb[i];
        if (m->n_vert & 1u)
            *p++ = 0; /* padding: idx on an even offset */
    }
    for (size_t i = 0; i < 3u * m->n_tri; i++, p += 2)
        wr16(p, m->idx[i]);
    wr32(p, qs_crc32(b, (size_t)(p - b)));
    *blob = b;
    *len = n;
    return 0;
}

int qsim_mesh_write_blob(const qsim_mesh *m, const char *path, char *err, size_t errlen)
{
    if (!m || !path) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        return -1;
    }
    uint8_t *b;
    size_t n;
    if (qsim_mesh_encode_blob(&m->m, &b, &n, err, errlen) != 0)
        return -1;
    FILE *f = fopen(path, "wb");
    if (!f) {
        qsim_mesh_msg(err, errlen, "%s: cannot open for writing: %s", path, strerror(errno));
        free(b);
        return -1;
    }
    bool ok = fwrite(b, 1, n, f) == n;
    ok = (fclose(f) == 0) && ok;
    free(b);
    if (!ok) {
        qsim_mesh_msg(err, errlen, "%s: write error: %s", path, strerror(errno));
        remove(path);
        return -1;
    }
    return 0;
}

int qsim_mesh_read_blob(const char *path, qsim_mesh *out, char *err, size_t errlen)
{
    if (!out || !path) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        if (out)
            memset(out, 0, sizeof *out);
        return -1;
    }
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "rb");
    if (!f) {
        qsim_mesh_msg(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = qs_mesh_blob_bytes(65535, 65535, true) + 1, n = 0;
    uint8_t *b = malloc(cap);
    if (!b) {
        fclose(f);
        qsim_mesh_msg(err, errlen, "%s: out of memory", path);
        return -1;
    }
    n = fread(b, 1, cap, f);
    bool rerr = ferror(f) != 0;
    fclose(f);
    qs_mesh m;
    qs_err e = rerr ? QS_EIO : qs_mesh_from_blob(&m, b, n);
    if (e != QS_OK) {
        qsim_mesh_msg(err, errlen, "%s: not a valid mesh blob (%s)", path, rerr ? "read error" : qs_err_name(e));
        free(b);
        return -1;
    }
    if (qsim_mesh_own_copy(&m, out) != 0) {
        free(b);
        qsim_mesh_msg(err, errlen, "%s: out of memory", path);
        return -1;
    }
    free(b);
    qsim_mesh_name_from_path(out, path);
    double r2 = 0, sc = m.scale / 65536.0;
    for (size_t i = 0; i < m.n_vert; i++) {
        double s2 = 0;
        for (int k = 0; k < 3; k++)
            s2 += (out->pos[3 * i + k] * sc) * (out->pos[3 * i + k] * sc);
        if (s2 > r2)
            r2 = s2;
    }
    out->radius = sqrt(r2);
    return 0;
}

/* ---- analysis --------------------------------------------------------------------------- */

int qsim_mesh_analyze(qsim_mesh *m, qs_mesh_info *info, char *err, size_t errlen)
{
    if (!m || !info) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        return -1;
    }
    size_t n = QS_MESH_ANALYZE_SCRATCH_BYTES(m->m.n_vert, m->m.n_tri);
    void *scratch = malloc(n); /* malloc alignment >= 4 */
    if (!scratch) {
        qsim_mesh_msg(err, errlen, "mesh: out of memory");
        return -1;
    }
    qs_err e = qs_mesh_analyze(&m->m, scratch, n, info);
    free(scratch);
    if (e != QS_OK) {
        qsim_mesh_msg(err, errlen, "mesh: cannot be analysed: %s", qs_err_name(e));
        return -1;
    }
    m->m.flags = info->flags;
    return 0;
}

const char *qsim_mesh_flags_c(uint16_t flags, char *buf, size_t cap)
{
    static const char *const NAME[5] = {"QS_MESH_F_ANALYSED", "QS_MESH_F_CLOSED",
                                        "QS_MESH_F_CONVEX", "QS_MESH_F_FACETED",
                                        "QS_MESH_F_UNIFORM_RGB"};
    char s[160]; /* every name joined: 104 characters, then hex for bits above */
    size_t o = 0;
    s[0] = 0;
    for (unsigned k = 0; k < 5u; k++)
        if (flags & (1u << k))
            o += (size_t)snprintf(s + o, sizeof s - o, "%s%s", o ? " | " : "", NAME[k]);
    if (flags & ~QS_MESH_F_ALL)
        snprintf(s + o, sizeof s - o, "%s0x%04x", o ? " | " : "", (unsigned)(flags & ~QS_MESH_F_ALL));
    else if (flags == 0u)
        snprintf(s, sizeof s, "0");
    if (cap)
        snprintf(buf, cap, "%s", s);
    return buf;
}

/* ---- C header --------------------------------------------------------------------------- */

#define SYMBOL_MAX 48 /* + "_pos" etc. and the QSM_..._H guard stay well inside 64 */

static bool ascii_alpha(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

static bool ascii_digit(char c)
{
    return c >= '0' && c <= '9';
}

static bool starts_with(const char *s, const char *p)
{
    return strncmp(s, p, strlen(p)) == 0;
}

static bool ends_with(const char *s, const char *p)
{
    size_t a = strlen(s), b = strlen(p);
    return a >= b && strcmp(s + a - b, p) == 0;
}

int qsim_mesh_check_symbol(const char *symbol, char *err, size_t errlen)
{
    static const char *const KEYWORDS[] = {
        "auto", "break", "case", "char", "const", "continue", "default", "do", "double",
        "else", "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long",
        "register", "restrict", "return", "short", "signed", "sizeof", "static", "struct",
        "switch", "typedef", "union", "unsigned", "void", "volatile", "while", "_Alignas",
        "_Alignof", "_Atomic", "_Bool", "_Complex", "_Generic", "_Imaginary", "_Noreturn",
        "_Static_assert", "_Thread_local"};
    /* the library's name spaces, and the generated header's own guard and QSM_DECLARE_ONLY */
    static const char *const PREFIXES[] = {"qs_", "QS_", "qsim_", "QSIM_", "QSM_", "QSHADE_"};
    /* declared by what the header includes: <stddef.h>, <stdbool.h>, <stdint.h> (macros not
     * of the INT..._MAX/_MIN/_C form) */
    static const char *const DECLARED[] = {
        "NULL", "offsetof", "ptrdiff_t", "size_t", "max_align_t", "wchar_t", "bool", "true",
        "false", "PTRDIFF_MIN", "PTRDIFF_MAX", "SIG_ATOMIC_MIN", "SIG_ATOMIC_MAX", "SIZE_MAX",
        "WCHAR_MIN", "WCHAR_MAX", "WINT_MIN", "WINT_MAX"};
    if (!symbol || !*symbol) {
        qsim_mesh_msg(err, errlen, "mesh: empty symbol (a C identifier is needed)");
        return -1;
    }
    size_t n = 0;
    for (const char *c = symbol; *c; c++, n++)
        if (!(ascii_alpha(*c) || *c == '_' || (n > 0 && ascii_digit(*c)))) {
            qsim_mesh_msg(err, errlen, "mesh: symbol '%.64s' is not a C identifier (ASCII letters, digits "
                "and '_', not starting with a digit)", symbol);
            return -1;
        }
    if (n > SYMBOL_MAX) {
        qsim_mesh_msg(err, errlen, "mesh: symbol '%.48s...' is longer than %d characters", symbol,
            SYMBOL_MAX);
        return -1;
    }
    for (size_t i = 0; i < sizeof KEYWORDS / sizeof *KEYWORDS; i++)
        if (strcmp(symbol, KEYWORDS[i]) == 0) {
            qsim_mesh_msg(err, errlen, "mesh: symbol '%s' is a C11 keyword", symbol);
            return -1;
        }
    if (symbol[0] == '_' && (symbol[1] == '_' || (symbol[1] >= 'A' && symbol[1] <= 'Z'))) {
        qsim_mesh_msg(err, errlen, "mesh: symbol '%s' is reserved (C11 7.1.3: an underscore followed by "
            "an uppercase letter or another underscore)", symbol);
        return -1;
    }
    if (symbol[0] == '_') {
        qsim_mesh_msg(err, errlen, "mesh: symbol '%s' is reserved at file scope, where the header "
            "defines it (C11 7.1.3: a leading underscore)", symbol);
        return -1;
    }
    for (size_t i = 0; i < sizeof PREFIXES / sizeof *PREFIXES; i++)
        if (starts_with(symbol, PREFIXES[i])) {
            qsim_mesh_msg(err, errlen, "mesh: symbol '%s' uses the prefix '%s' of qshade's own names",
                symbol, PREFIXES[i]);
            return -1;
        }
    for (size_t i = 0; i < sizeof DECLARED / sizeof *DECLARED; i++)
        if (strcmp(symbol, DECLARED[i]) == 0) {
            qsim_mesh_msg(err, errlen, "mesh: symbol '%s' is declared by a standard header the generated "
                "header includes (stddef.h, stdbool.h, stdint.h)", symbol);
            return -1;
        }
    if (((starts_with(symbol, "int") || starts_with(symbol, "uint")) && ends_with(symbol, "_t")) ||
        ((starts_with(symbol, "INT") || starts_with(symbol, "UINT")) &&
         (ends_with(symbol, "_MAX") || ends_with(symbol, "_MIN") || ends_with(symbol, "_C")))) {
        qsim_mesh_msg(err, errlen, "mesh: symbol '%s' is reserved by <stdint.h>, which the header includes "
            "(C11 7.31.10: int..._t, uint..._t, INT.../UINT..._MAX, _MIN, _C)", symbol);
        return -1;
    }
    /* q<digits>_<digits>_t: the fixed-point types of qshade/fixed.h (q1_14_t, q16_16_t, ...) */
    if (symbol[0] == 'q' && ascii_digit(symbol[1])) {
        const char *c = symbol + 1;
        while (ascii_digit(*c))
            c++;
        if (*c == '_' && ascii_digit(c[1])) {
            c++;
            while (ascii_digit(*c))
                c++;
            if (strcmp(c, "_t") == 0) {
                qsim_mesh_msg(err, errlen, "mesh: symbol '%s' has the form of qshade's fixed-point types "
                    "(q1_14_t, q16_16_t, ...: qshade/fixed.h, which the header includes)", symbol);
                return -1;
            }
        }
    }
    if (strcmp(symbol, "main") == 0) {
        qsim_mesh_msg(err, errlen, "mesh: symbol 'main' is the program's entry point, not an object");
        return -1;
    }
    return 0;
}

static void write_i16s(FILE *f, const int16_t *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        fprintf(f, "%s%d,%s", i % 12 == 0 ? "    " : "", v[i], i % 12 == 11 || i + 1 == n ? "\n" : " ");
}

int qsim_mesh_write_header(const qsim_mesh *m, const char *path, const char *symbol, char *err,
                           size_t errlen)
{
    if (!m || !path || !symbol) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        return -1;
    }
    if (qsim_mesh_check_symbol(symbol, err, errlen) != 0)
        return -1;
    qs_err e = qs_mesh_check(&m->m);
    if (e != QS_OK) {
        qsim_mesh_msg(err, errlen, "mesh: invalid mesh: %s", qs_err_name(e));
        return -1;
    }
    const qs_mesh *q = &m->m;
    FILE *f = fopen(path, "w");
    if (!f) {
        qsim_mesh_msg(err, errlen, "%s: cannot open for writing: %s", path, strerror(errno));
        return -1;
    }
    char safe[64], fname[64]; /* for the comment: no "*" + "/" from file names */
    snprintf(safe, sizeof safe, "%s", m->name);
    const char *bn = strrchr(path, '/');
    snprintf(fname, sizeof fname, "%s", bn ? bn + 1 : path);
    for (char *c = safe; *c; c++)
        if (*c == '*' || !isprint((unsigned char)*c))
            *c = '_';
    for (char *c = fname; *c; c++)
        if (*c == '*' || !isprint((unsigned char)*c))
            *c = '_';
    char guard[64];
    size_t gi = 0;
    for (const char *s = symbol; *s && gi + 1 < sizeof guard - 6; s++)
        guard[gi++] = (char)toupper((unsigned char)*s);
    guard[gi] = 0;
    fprintf(f,
            "/* %s - mesh \"%s\" for qshade, generated by qshade-mesh: %u vertices, %u "
            "triangles.\n"
            " * Positions int16 * scale %ld/65536 model units, normals Q1.14, %s, counter-"
            "clockwise front.\n"
            " * Defines static arrays and `const qs_mesh %s`: include it in one .c file; elsewhere\n"
            " * define QSM_DECLARE_ONLY before including it to get just the declaration. */\n"
            "#ifndef QSM_%s_H\n#define QSM_%s_H\n\n#include <stddef.h>\n#include <stdint.h>\n"
            "#include \"qshade/mesh.h\"\n\nextern const qs_mesh %s;\n\n#ifndef QSM_DECLARE_ONLY\n",
            fname, safe, q->n_vert, q->n_tri, (long)q->scale,
            q->rgb ? "per-vertex rgb" : "no colours", symbol, guard, guard, symbol);
    fprintf(f, "static const int16_t %s_pos[%u] = {\n", symbol, 3u * q->n_vert);
    write_i16s(f, q->pos, 3u * q->n_vert);
    fprintf(f, "};\nstatic const q1_14_t %s_nrm[%u] = {\n", symbol, 3u * q->n_vert);
    write_i16s(f, q->nrm, 3u * q->n_vert);
    fprintf(f, "};\n");
    if (q->rgb) {
        fprintf(f, "static const uint8_t %s_rgb[%u] = {\n", symbol, 3u * q->n_vert);
        for (size_t i = 0; i < 3u * q->n_vert; i++)
            fprintf(f, "%s%u,%s", i % 16 == 0 ? "    " : "", q->rgb[i],
                    i % 16 == 15 || i + 1 == 3u * q->n_vert ? "\n" : " ");
        fprintf(f, "};\n");
    }
    if (q->n_tri) {
        fprintf(f, "static const uint16_t %s_idx[%u] = {\n", symbol, 3u * q->n_tri);
        for (size_t i = 0; i < 3u * q->n_tri; i++)
            fprintf(f, "%s%u,%s", i % 12 == 0 ? "    " : "", q->idx[i],
                    i % 12 == 11 || i + 1 == 3u * q->n_tri ? "\n" : " ");
        fprintf(f, "};\n");
    }
    fprintf(f,
            "const qs_mesh %s = {\n    .pos = %s_pos,\n    .nrm = %s_nrm,\n",
            symbol, symbol, symbol);
    if (q->rgb)
        fprintf(f, "    .rgb = %s_rgb,\n", symbol);
    else
        fprintf(f, "    .rgb = NULL,\n");
    if (q->n_tri)
        fprintf(f, "    .idx = %s_idx,\n", symbol);
    else
        fprintf(f, "    .idx = NULL,\n");
    char flags[160];
    qsim_mesh_flags_c(q->flags, flags, sizeof flags);
    fprintf(f, "    .n_vert = %u,\n    .n_tri = %u,\n    .scale = %ld,\n    .flags = %s,\n};\n#endif\n\n#endif\n",
            q->n_vert, q->n_tri, (long)q->scale, flags);
    bool ok = !ferror(f);
    ok = (fclose(f) == 0) && ok;
    if (!ok) {
        qsim_mesh_msg(err, errlen, "%s: write error: %s", path, strerror(errno));
        remove(path);
        return -1;
    }
    return 0;
}

/* ---- spec ------------------------------------------------------------------------------- */

/* Parse ":a:b" style integer fields; returns the number of fields parsed, -1 on junk. */
static int parse_ints(const char *s, long *v, int max, bool *rgb, double *r)
{
    int n = 0;
    *rgb = false;
    while (*s) {
        if (*s != ':')
            return -1;
        s++;
        if (strncmp(s, "rgb", 3) == 0 && (s[3] == 0 || s[3] == ':')) {
            *rgb = true;
            s += 3;
            continue;
        }
        char *end;
        errno = 0;
        if (n < max) {
            v[n] = strtol(s, &end, 10);
            if (end == s || errno)
                return -1;
            n++;
        } else if (r && n == max) {
            *r = strtod(s, &end);
            if (end == s || errno)
                return -1;
            n++;
        } else {
            return -1;
        }
        s = end;
    }
    return n;
}

int qsim_mesh_from_spec(const char *spec, qsim_mesh *out, char *err, size_t errlen)
{
    if (!out || !spec) {
        qsim_mesh_msg(err, errlen, "mesh: NULL argument");
        if (out)
            memset(out, 0, sizeof *out);
        return -1;
    }
    memset(out, 0, sizeof *out);
    struct stat st;
    bool exists = stat(spec, &st) == 0;
    long v[2];
    bool rgb;
    double r = 0.4;
    const bool cvx = strncmp(spec, "csphere", 7) == 0;
    const size_t sl = cvx ? 7 : 6;
    if (!exists && (cvx || strncmp(spec, "sphere", 6) == 0) && (spec[sl] == 0 || spec[sl] == ':')) {
        int n = parse_ints(spec + sl, v, 2, &rgb, NULL);
        if (n == 0)
            v[0] = v[1] = 32;
        if ((n != 0 && n != 2) || v[0] < 3 || v[0] > 255 || v[1] < 3 || v[1] > 255 ||
            sphere((int)v[0], (int)v[1], rgb, cvx, out) != 0) {
            qsim_mesh_msg(err, errlen, "%s: bad sphere spec (%s[:STACKS:SLICES][:rgb], 3..255, at "
                "most 65535 vertices/triangles)", spec, cvx ? "csphere" : "sphere");
            return -1;
        }
        return 0;
    }
    if (!exists && strncmp(spec, "torus", 5) == 0 && (spec[5] == 0 || spec[5] == ':')) {
        int n = parse_ints(spec + 5, v, 2, &rgb, &r);
        if (n == 0)
            v[0] = 48, v[1] = 24;
        if ((n != 0 && n != 2 && n != 3) || v[0] < 3 || v[0] > 255 || v[1] < 3 || v[1] > 255 ||
            qsim_mesh_torus((int)v[0], (int)v[1], r, rgb, out) != 0) {
            qsim_mesh_msg(err, errlen, "%s: bad torus spec (torus[:RINGS:SIDES[:MINOR]][:rgb], 3..255, "
                "0 < MINOR < 1, at most 65535 vertices/triangles)", spec);
            return -1;
        }
        return 0;
    }
    if (!exists && strncmp(spec, "cube", 4) == 0 && (spec[4] == 0 || spec[4] == ':')) {
        if (parse_ints(spec + 4, v, 0, &rgb, NULL) != 0 || qsim_mesh_cube(rgb, out) != 0) {
            qsim_mesh_msg(err, errlen, "%s: bad cube spec (cube[:rgb])", spec);
            return -1;
        }
        return 0;
    }
    size_t l = strlen(spec);
    if (l > 4 && strcmp(spec + l - 4, ".qsm") == 0)
        return qsim_mesh_read_blob(spec, out, err, errlen);
    return qsim_mesh_load(spec, out, err, errlen);
}
