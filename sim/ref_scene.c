/* SPDX-License-Identifier: MIT */
/* sim/ref_scene.c - double-precision reference of a 3-D frame (see ref_scene.h).
 *
 * Independent of firmware/src/scene: the only firmware code used is qs_edge_q8 (the culling
 * sign on the rounded grid, so both sides cull the same triangles), qs_method_is_phong_family
 * and, through ref.c, the pixel packer. Everything else is double arithmetic on the same
 * fixed-point inputs the firmware gets. */
#include "ref_scene.h"
#include "ref_gouraud.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_POLY 16 /* 3 vertices + at most one per clip plane (6) */
#define N_PLANES 6

typedef struct {
    double e[3];    /* eye-space position */
    double n[3];    /* eye-space normal (unit at mesh vertices, linear along clipped edges) */
    double base[3]; /* base colour 0..255 */
    double lit[3];  /* vertex lighting 0..255 (Gouraud family) */
} cvert;

typedef struct {
    double w2, h2, f, near, far;
    qsim_ref_material mat;
    double l[3], h[3];
    qsim_ref_model model;
    qs_method method;
    qs_cull cull;
    qsim_ref_piece_fn piece_fn; /* qsim_ref_scene_pieces: pieces go here, nothing is drawn */
    void *piece_user;
} ctx;

static void set_err(char *err, size_t errlen, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static bool norm3(double a[3])
{
    double len = sqrt(dot3(a, a));
    if (!(len > 1e-300))
        return false;
    for (int c = 0; c < 3; c++)
        a[c] /= len;
    return true;
}

void qsim_ref_project(const qs_camera *cam, const double eye[3], double *x_px, double *y_px,
                      double *depth)
{
    double f = (double)cam->focal_px_q16 / 65536.0, near = (double)cam->near_q16 / 65536.0;
    double w = -eye[2];
    *x_px = (double)cam->width_px / 2.0 + f * eye[0] / w;
    *y_px = (double)cam->height_px / 2.0 - f * eye[1] / w;
    *depth = 65535.0 * near / w;
}

/* Signed distance of v to clip plane k (>= 0 inside). */
static double plane_dist(const ctx *c, int k, const cvert *v)
{
    double w = -v->e[2];
    switch (k) {
    case 0: return w - c->near;
    case 1: return c->far - w;
    case 2: return QSIM_REF_GUARD_PX * w - c->f * v->e[0];
    case 3: return QSIM_REF_GUARD_PX * w + c->f * v->e[0];
    case 4: return QSIM_REF_GUARD_PX * w - c->f * v->e[1];
    default: return QSIM_REF_GUARD_PX * w + c->f * v->e[1];
    }
}

static void lerp_vert(const cvert *a, const cvert *b, double t, cvert *out)
{
    for (int c = 0; c < 3; c++) {
        out->e[c] = a->e[c] + t * (b->e[c] - a->e[c]);
        out->n[c] = a->n[c] + t * (b->n[c] - a->n[c]);
        out->base[c] = a->base[c] + t * (b->base[c] - a->base[c]);
        out->lit[c] = a->lit[c] + t * (b->lit[c] - a->lit[c]);
    }
}

/* Sutherland-Hodgman against plane k; returns the new vertex count. */
static int clip_plane(const ctx *c, int k, const cvert *in, int n, cvert *out)
{
    int m = 0;
    for (int i = 0; i < n; i++) {
        const cvert *a = &in[i], *b = &in[(i + 1) % n];
        double da = plane_dist(c, k, a), db = plane_dist(c, k, b);
        if (da >= 0.0)
            out[m++] = *a;
        if ((da >= 0.0) != (db >= 0.0) && m < MAX_POLY)
            lerp_vert(a, b, da / (da - db), &out[m++]);
    }
    return m;
}

static long draw_piece(qsim_ref_image *img, const ctx *c, const cvert *cv[3],
                       const qsim_ref_vtx pv[3])
{
    qsim_ref_vtx v[3];
    qsim_ref_shader sh;
    memset(&sh, 0, sizeof sh);
    memcpy(v, pv, sizeof v);
    sh.mat = &c->mat;
    sh.l = c->l;
    sh.h = c->h;
    bool method = c->model == QSIM_REF_METHOD, adaptive = method && c->method == QS_METHOD_ADAPTIVE;
    double nn[3][3];
    for (int k = 0; k < 3; k++)
        memcpy(nn[k], cv[k]->n, sizeof nn[k]);
    bool spec = adaptive && qsim_ref_adaptive_specular(&c->mat, c->h, (const double(*)[3])nn);
    if (method && (c->method == QS_METHOD_GOURAUD_HIGHLIGHT || (spec && QS_CFG_SHADE_ADAPTIVE_HIGHLIGHT))) {
        sh.kind = QSIM_REF_SHADE_HIGHLIGHT; /* G4's model of the normals and base colours */
        sh.vertex_rgb = true;
        for (int k = 0; k < 3; k++)
            for (int ch = 0; ch < 3; ch++) {
                v[k].n[ch] = cv[k]->n[ch];
                v[k].rgb[ch] = cv[k]->base[ch];
            }
    } else if (adaptive && !spec) { /* G5 diffuse-only: vertex lighting without ks */
        qsim_ref_material d = c->mat;
        d.ks = 0.0;
        sh.kind = QSIM_REF_SHADE_COLOR;
        for (int k = 0; k < 3; k++)
            qsim_ref_shade_rgb(&d, cv[k]->base, c->l, c->h, cv[k]->n, v[k].rgb);
    } else if (c->model == QSIM_REF_TRUTH || qs_method_needs_normals(c->method)) {
        sh.kind = QSIM_REF_SHADE_NORMAL;
        sh.vertex_rgb = true;
        for (int k = 0; k < 3; k++)
            for (int ch = 0; ch < 3; ch++) {
                v[k].n[ch] = cv[k]->n[ch];
                v[k].rgb[ch] = cv[k]->base[ch];
            }
    } else if (c->method == QS_METHOD_FLAT) {
        double mean[3] = {0, 0, 0}, base[3] = {0, 0, 0};
        for (int k = 0; k < 3; k++) {
            double u[3] = {cv[k]->n[0], cv[k]->n[1], cv[k]->n[2]};
            if (norm3(u))
                for (int ch = 0; ch < 3; ch++)
                    mean[ch] += u[ch] / 3.0;
            for (int ch = 0; ch < 3; ch++)
                base[ch] += cv[k]->base[ch] / 3.0;
        }
        sh.kind = QSIM_REF_SHADE_CONST;
        qsim_ref_shade_rgb(&c->mat, base, c->l, c->h, mean, sh.k);
    } else {
        sh.kind = QSIM_REF_SHADE_COLOR;
        for (int k = 0; k < 3; k++)
            memcpy(v[k].rgb, cv[k]->lit, sizeof v[k].rgb);
    }
    return qsim_ref_draw_vtx(img, v, &sh);
}

static void draw_triangle(qsim_ref_image *img, const ctx *c, const cvert *a, const cvert *b,
                          const cvert *d, qsim_ref_scene_stats *st)
{
    cvert buf[2][MAX_POLY];
    int n = 3, cur = 0;
    buf[0][0] = *a;
    buf[0][1] = *b;
    buf[0][2] = *d;
    st->tris_in++;
    unsigned any = 0;
    for (int k = 0; k < N_PLANES; k++) {
        unsigned outs = 0;
        for (int i = 0; i < 3; i++)
            outs += plane_dist(c, k, &buf[0][i]) < 0.0;
        if (outs == 3) { /* wholly outside one plane */
            st->tris_outside++;
            return;
        }
        if (outs)
            any |= 1u << k;
    }
    if (any) {
        st->tris_clipped++;
        for (int k = 0; k < N_PLANES && n > 0; k++) {
            if (!(any & (1u << k)))
                continue;
            n = clip_plane(c, k, buf[cur], n, buf[cur ^ 1]);
            cur ^= 1;
        }
    }
    qsim_ref_vtx pv[MAX_POLY];
    memset(pv, 0, sizeof pv);
    for (int i = 0; i < n; i++) {
        double w = -buf[cur][i].e[2]; /* >= near after the near plane */
        double x = c->w2 + c->f * buf[cur][i].e[0] / w;
        double y = c->h2 - c->f * buf[cur][i].e[1] / w;
        pv[i].p.x_q4 = (int32_t)lround(x * 16.0);
        pv[i].p.y_q4 = (int32_t)lround(y * 16.0);
        pv[i].depth = 65535.0 * c->near / w;
    }
    /* fan pieces counted one by one (as qs_scene_stats): zero-area pieces are neither culled
     * nor drawn */
    for (int i = 1; i + 1 < n; i++) {
        const cvert *cv[3] = {&buf[cur][0], &buf[cur][i], &buf[cur][i + 1]};
        qsim_ref_vtx tv[3] = {pv[0], pv[i], pv[i + 1]};
        int64_t e = qs_edge_q8(&tv[0].p, &tv[1].p, &tv[2].p);
        if (e == 0)
            continue;
        if ((c->cull == QS_CULL_BACK && e > 0) || (c->cull == QS_CULL_FRONT && e < 0)) {
            st->tris_culled++;
            continue;
        }
        st->tris_drawn++;
        if (c->piece_fn) {
            qsim_ref_piece_vtx out[3];
            for (int k = 0; k < 3; k++) {
                out[k].x_px = tv[k].p.x_q4 / 16.0;
                out[k].y_px = tv[k].p.y_q4 / 16.0;
                out[k].depth = tv[k].depth;
                memcpy(out[k].n, cv[k]->n, sizeof out[k].n);
                memcpy(out[k].base, cv[k]->base, sizeof out[k].base);
                memcpy(out[k].lit, cv[k]->lit, sizeof out[k].lit);
            }
            c->piece_fn(c->piece_user, out);
            continue;
        }
        long px = draw_piece(img, c, cv, tv);
        if (px > 0)
            st->px_written += px;
    }
}

/* qsim_ref_scene_draw into img, or (fn != NULL, img NULL) qsim_ref_scene_pieces into fn */
static int scene_run(qsim_ref_image *img, const qs_scene_params *sp, const qs_mesh *m,
                     qsim_ref_model model, qsim_ref_piece_fn fn, void *user,
                     qsim_ref_scene_stats *stats, char *err, size_t errlen)
{
    qsim_ref_scene_stats local;
    if (!stats) {
        memset(&local, 0, sizeof local);
        stats = &local;
    }
    if ((!fn && (!img || !img->rgb || !img->cover)) || !sp || !sp->cam || !sp->mv ||
        !sp->light || !sp->mat || !m) {
        set_err(err, errlen, "ref_scene: NULL argument");
        return -1;
    }
    const qs_camera *cam = sp->cam;
    if (!fn && (img->w != cam->width_px || img->h != cam->height_px)) {
        set_err(err, errlen, "ref_scene: image size differs from the camera's");
        return -1;
    }
    if (!(cam->near_q16 > 0 && cam->far_q16 > cam->near_q16 && cam->focal_px_q16 > 0)) {
        set_err(err, errlen, "ref_scene: camera needs 0 < near < far and focal > 0");
        return -1;
    }
    if ((unsigned)sp->method >= (unsigned)QS_METHOD_COUNT ||
        (unsigned)sp->cull > (unsigned)QS_CULL_FRONT) {
        set_err(err, errlen, "ref_scene: unknown method or cull mode");
        return -1;
    }
    if (!m->pos || !m->nrm || (!m->idx && m->n_tri) || m->n_vert < 1 || m->scale <= 0) {
        set_err(err, errlen, "ref_scene: bad mesh (pointers, vertex count or scale)");
        return -1;
    }
    for (size_t i = 0; i < (size_t)m->n_tri * 3u; i++)
        if (m->idx[i] >= m->n_vert) {
            set_err(err, errlen, "ref_scene: mesh index out of range");
            return -1;
        }

    ctx c;
    memset(&c, 0, sizeof c);
    c.w2 = (double)cam->width_px / 2.0;
    c.h2 = (double)cam->height_px / 2.0;
    c.f = (double)cam->focal_px_q16 / 65536.0;
    c.near = (double)cam->near_q16 / 65536.0;
    c.far = (double)cam->far_q16 / 65536.0;
    c.model = model;
    c.method = sp->method;
    c.cull = sp->cull;
    c.piece_fn = fn;
    c.piece_user = user;
    c.mat.ka = (double)sp->mat->ka / 65536.0;
    c.mat.kd = (double)sp->mat->kd / 65536.0;
    c.mat.ks = (double)sp->mat->ks / 65536.0;
    c.mat.n = sp->mat->n;
    memcpy(c.mat.rgb, sp->mat->rgb, 3);
    double l[3] = {sp->light->l.x, sp->light->l.y, sp->light->l.z};
    double v[3] = {sp->light->v.x, sp->light->v.y, sp->light->v.z};
    double h[3];
    if (!norm3(l) || !norm3(v)) {
        set_err(err, errlen, "ref_scene: zero light or view direction");
        return -1;
    }
    for (int k = 0; k < 3; k++)
        h[k] = l[k] + v[k];
    if (!norm3(h)) {
        set_err(err, errlen, "ref_scene: light opposite to view");
        return -1;
    }
    memcpy(c.l, l, sizeof l);
    memcpy(c.h, h, sizeof h);

    /* vertex pass */
    cvert *vs = malloc((size_t)m->n_vert * sizeof *vs);
    if (!vs) {
        set_err(err, errlen, "ref_scene: out of memory");
        return -1;
    }
    double r[3][3], t[3], scale = (double)m->scale / 65536.0;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            r[i][j] = (double)sp->mv->r[i][j] / 1073741824.0;
        t[i] = (double)sp->mv->t[i] / 65536.0;
    }
    bool gouraud = model == QSIM_REF_METHOD && !qs_method_is_phong_family(sp->method) &&
                   sp->method != QS_METHOD_FLAT;
    for (size_t i = 0; i < m->n_vert; i++) {
        cvert *cv = &vs[i];
        double p[3], n[3];
        for (int k = 0; k < 3; k++) {
            p[k] = (double)m->pos[i * 3 + (size_t)k] * scale;
            n[k] = (double)m->nrm[i * 3 + (size_t)k] / 16384.0;
        }
        for (int k = 0; k < 3; k++) {
            cv->e[k] = r[k][0] * p[0] + r[k][1] * p[1] + r[k][2] * p[2] + t[k];
            cv->n[k] = r[k][0] * n[0] + r[k][1] * n[1] + r[k][2] * n[2];
            cv->base[k] = m->rgb ? (double)m->rgb[i * 3 + (size_t)k] : (double)c.mat.rgb[k];
        }
        (void)norm3(cv->n); /* a zero normal stays zero: ambient only */
        if (gouraud || fn)
            qsim_ref_shade_rgb(&c.mat, cv->base, c.l, c.h, cv->n, cv->lit);
        else
            cv->lit[0] = cv->lit[1] = cv->lit[2] = 0.0;
    }
    for (size_t k = 0; k < m->n_tri; k++) {
        const uint16_t *ix = &m->idx[k * 3];
        draw_triangle(img, &c, &vs[ix[0]], &vs[ix[1]], &vs[ix[2]], stats);
    }
    free(vs);
    return 0;
}

int qsim_ref_scene_draw(qsim_ref_image *img, const qs_scene_params *sp, const qs_mesh *m,
                        qsim_ref_model model, qsim_ref_scene_stats *stats, char *err,
                        size_t errlen)
{
    return scene_run(img, sp, m, model, NULL, NULL, stats, err, errlen);
}

int qsim_ref_scene_pieces(const qs_scene_params *sp, const qs_mesh *m, qsim_ref_piece_fn fn,
                          void *user, qsim_ref_scene_stats *stats, char *err, size_t errlen)
{
    if (!fn) {
        set_err(err, errlen, "ref_scene: NULL argument");
        return -1;
    }
    return scene_run(NULL, sp, m, QSIM_REF_TRUTH, fn, user, stats, err, errlen);
}

int qsim_ref_scene_render(qsim_ref_image *img, const qs_scene_params *sp, const qs_mesh *m,
                          bool zbuf, qs_format fmt, qsim_ref_model model,
                          qsim_ref_scene_stats *stats, char *err, size_t errlen)
{
    static const uint8_t black[3] = {0, 0, 0};
    if (!img || !sp || !sp->cam) {
        set_err(err, errlen, "ref_scene: NULL argument");
        return -1;
    }
    if (qsim_ref_image_alloc(img, sp->cam->width_px, sp->cam->height_px, fmt, zbuf) != 0) {
        set_err(err, errlen, "ref_scene: bad size or out of memory");
        return -1;
    }
    qsim_ref_image_clear(img, black);
    if (qsim_ref_scene_draw(img, sp, m, model, stats, err, errlen) != 0) {
        qsim_ref_free(img);
        return -1;
    }
    return 0;
}
