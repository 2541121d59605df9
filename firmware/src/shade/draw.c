/* SPDX-License-Identifier: MIT */
/* The draw calls (see qshade/shade.h): validate, set up the raster once, hand the triangle to
 * the method's entry (registry.c). Every draw call ends in qs_draw_vtx. */
#include "qshade/config.h"
#include "qshade/shade.h"
#include "qshade/vec.h"
#include "method.h"
#include "needs.h"
#if QS_NEED_PEAK
#include "gouraud/highlight.h"
#endif
#if QS_CFG_METHOD_ADAPTIVE
#include "gouraud/adaptive.h"
#endif
#if QS_NEED_INCR
#include "gouraud/gouraud_incr.h"
#endif
#if QS_NEED_FD_TABLE
#include "phong/phong_fd.h"
#endif
#if QS_CFG_METHOD_AUTO
#include "auto/auto.h"
#endif

static const qs_shade_opts default_opts; /* every field 0: the defaults */

#define QS_DEPTH_Q8_LIMIT (1u << 24)

/* The checks of a draw that do not depend on the vertices; *lights: m lights from normals. */
static qs_err check_draw(const qs_target *tg, qs_method m, const qs_light *light, const qs_material *mat,
                         bool lit, bool *lights)
{
    if (!tg) return QS_EINVAL;
    const qs_err fe = qs_fb_check(tg->fb);
    if (fe != QS_OK) return fe == QS_ENOTSUP ? QS_ENOTSUP : QS_EINVAL;
    if ((unsigned)m >= QS_METHOD_COUNT) return QS_EINVAL;
    if (!qs_method_in(QS_METHODS_ON, m)) return QS_ENOTSUP;
    /* a constant false where no method compiled in lights from normals */
    *lights = qs_method_in(QS_METHODS_ON & QS_METHODS_NORMALS, m);
    if (*lights && !lit && (!light || !mat)) return QS_EINVAL;
#if !QS_CFG_SHADE_ZBUF
    if (tg->zbuf) return QS_ENOTSUP;
#endif
    return QS_OK;
}

/* Set up the raster once and hand v (in range) to the method: lights with normals, or the
 * colours lit (a qs_draw_tri colour triangle: the lighting methods shade them as
 * gouraud-incr). Inline into both callers: the batch path keeps no copy of what it skips. */
static inline __attribute__((always_inline)) qs_err draw_in_range(const qs_target *tg, qs_method m,
                                                                  const qs_light *light,
                                                                  const qs_material *mat,
                                                                  const qs_vtx v[3], bool lights,
                                                                  bool lit, const qs_draw_batch *batch)
{
    const qs_fb *fb = tg->fb;
    const bool normals = lights && !lit;
    qs_pt_q4 p[3];
    for (int i = 0; i < 3; i++) p[i].x_q4 = v[i].p.x_q4, p[i].y_q4 = v[i].p.y_q4;
    qs_raster_tri t;
    qs_rect clip = {0, fb->band_y0, fb->width_px, (int32_t)fb->band_y0 + fb->band_rows};
    qs_err e = qs_raster_setup(&t, p, &clip);
    if (e != QS_OK || t.empty) return e;

    qs_tri_job job;
    job.fb = fb;
    job.t = &t;
    job.zbuf = tg->zbuf;
    job.opts = tg->opts ? tg->opts : &default_opts;
    qs_plane_basis_init(&job.basis, &t);
    if (tg->zbuf) {
        int32_t d[3] = {(int32_t)v[0].depth_q8, (int32_t)v[1].depth_q8, (int32_t)v[2].depth_q8};
        qs_plane_fit(&job.depth, &job.basis, d);
    }
    uint32_t c[3][3];
    int32_t n[3][3]; /* the normals, for the methods that light (copied only for them) */
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) c[i][k] = v[i].rgb_q16[k];
    if (normals)
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) n[i][k] = v[i].n_q29[k];
    qs_method_fn entry = qs_method_entry_of(m);
    if (lit && lights) { /* colours without normals: nothing to light */
#if QS_NEED_INCR
        entry = qs_shade_gouraud_incr;
#else
        return QS_ENOTSUP;
#endif
    }
    qs_tri_in in = {normals ? light : 0, normals ? mat : 0, normals ? (const int32_t(*)[3])n : 0,
                    (const uint32_t(*)[3])c, normals ? batch : 0};
    entry(&job, &in);
    return QS_OK;
}

/* Validate, then draw_in_range. */
static qs_err draw(const qs_target *tg, qs_method m, const qs_light *light, const qs_material *mat,
                   const qs_vtx v[3], bool lit)
{
    bool lights;
    qs_err e = check_draw(tg, m, light, mat, lit, &lights);
    if (e != QS_OK) return e;
    if (!v) return QS_EINVAL;
    for (int i = 0; i < 3; i++) {
        if (tg->zbuf && v[i].depth_q8 >= QS_DEPTH_Q8_LIMIT) return QS_ERANGE;
        for (int k = 0; k < 3; k++)
            if (v[i].rgb_q16[k] > (255u << 16)) return QS_ERANGE;
    }
    return draw_in_range(tg, m, light, mat, v, lights, lit, 0);
}

qs_err qs_draw_batch_begin(qs_draw_batch *b, const qs_target *tg, qs_method m, const qs_light *light,
                           const qs_material *mat)
{
    if (!b) return QS_EINVAL;
    bool lights;
    qs_err e = check_draw(tg, m, light, mat, false, &lights);
    if (e != QS_OK) return e;
    b->tg = tg, b->m = m, b->light = light, b->mat = mat, b->lights = lights;
    b->base = qs_method_in(QS_METHODS_NORMALS | QS_METHODS_TRI_COLOUR, m);
    b->tri_colour = qs_method_in(QS_METHODS_TRI_COLOUR & QS_METHODS_ON, m);
#if QS_NEED_FD_TABLE
    /* auto draws with phong-fd too */
    b->fd_spec_on = (m == QS_METHOD_PHONG_FD || m == QS_METHOD_AUTO) && !mat->spec &&
                    qs_phong_fd_spec_table(&b->fd_spec, mat);
#endif
#if QS_CFG_METHOD_AUTO
    b->auto_gate_px = m == QS_METHOD_AUTO ? qs_auto_gate_px(tg->opts, tg->fb->format != QS_FMT_RGB888) : 0;
#endif
    return QS_OK;
}

bool qs_draw_batch_vtx(const qs_draw_batch *b, const qs_vtx v[3])
{
    return draw_in_range(b->tg, b->m, b->light, b->mat, v, b->lights, false, b) == QS_OK;
}

qs_err qs_draw_vtx(const qs_target *tg, qs_method m, const qs_light *light, const qs_material *mat,
                   const qs_vtx v[3])
{
    return draw(tg, m, light, mat, v, false);
}

static void vtx_at(qs_vtx *o, const qs_pt_q4 *p)
{
    o->p.x_q4 = p->x_q4;
    o->p.y_q4 = p->y_q4;
    o->depth_q8 = 0;
    for (int k = 0; k < 3; k++) o->rgb_q16[k] = 0, o->n_q29[k] = 0;
}

qs_err qs_draw_tri_q16(const qs_fb *fb, qs_method m, const qs_pt_q4 p[3],
                       const uint32_t rgb_q16[3][3])
{
    if (!p || !rgb_q16) return QS_EINVAL;
    if (qs_method_is_phong_family(m)) return QS_EINVAL;
    qs_vtx v[3];
    for (int i = 0; i < 3; i++) {
        vtx_at(&v[i], &p[i]);
        for (int k = 0; k < 3; k++) v[i].rgb_q16[k] = rgb_q16[i][k];
    }
    qs_target tg = {fb, 0, 0};
    return draw(&tg, m, 0, 0, v, true);
}

qs_err qs_draw_tri(const qs_fb *fb, qs_method m, const qs_cvtx v[3])
{
    if (!v) return QS_EINVAL;
    qs_pt_q4 p[3];
    uint32_t c[3][3];
    for (int i = 0; i < 3; i++) {
        p[i] = v[i].p;
        for (int k = 0; k < 3; k++) c[i][k] = (uint32_t)v[i].rgb[k] << 16;
    }
    return qs_draw_tri_q16(fb, m, p, (const uint32_t(*)[3])c); /* C11 converts T(*)[3] to const only by a cast */
}

qs_err qs_draw_ptri_target(const qs_target *tg, qs_method m, const qs_light *light,
                           const qs_material *mat, const qs_nvtx v[3])
{
    if (!tg || !v || !light || !mat) return QS_EINVAL;
    qs_vtx q[3];
    for (int i = 0; i < 3; i++) {
        vtx_at(&q[i], &v[i].p);
        for (int k = 0; k < 3; k++) {
            q[i].n_q29[k] = (int32_t)v[i].n[k] * (1 << 15); /* Q1.14 -> Q2.29 */
            q[i].rgb_q16[k] = (uint32_t)mat->rgb[k] << 16; /* the base colour */
        }
    }
    if (qs_method_in(QS_METHODS_TRI_COLOUR, m)) {
        qs_method_tri_colour(m, light, mat, q);
    } else if (!qs_method_in(QS_METHODS_NORMALS, m)) {
        for (int i = 0; i < 3; i++)
            qs_light_normal(light, mat, v[i].n[0], v[i].n[1], v[i].n[2], q[i].rgb_q16);
    }
    return qs_draw_vtx(tg, m, light, mat, q);
}

qs_err qs_draw_ptri(const qs_fb *fb, qs_method m, const qs_light *light, const qs_material *mat,
                    const qs_nvtx v[3])
{
    qs_target tg = {fb, 0, 0};
    return qs_draw_ptri_target(&tg, m, light, mat, v);
}

#if QS_NEED_PEAK
/* Positions, normals and base colours of v, or false for a triangle the methods never see
 * (NULLs, coordinates beyond the raster's range, zero area). */
static bool vtx_split(const qs_vtx v[3], qs_pt_q4 p[3], int32_t n[3][3], uint32_t c[3][3])
{
    if (!v) return false;
    for (int i = 0; i < 3; i++) {
        p[i].x_q4 = v[i].p.x_q4, p[i].y_q4 = v[i].p.y_q4;
        if (p[i].x_q4 < -QS_COORD_MAX_Q4 || p[i].x_q4 > QS_COORD_MAX_Q4 || p[i].y_q4 < -QS_COORD_MAX_Q4 ||
            p[i].y_q4 > QS_COORD_MAX_Q4)
            return false;
        for (int k = 0; k < 3; k++) {
            n[i][k] = v[i].n_q29[k], c[i][k] = v[i].rgb_q16[k];
            if (c[i][k] > (255u << 16)) return false;
        }
    }
    return qs_edge_q8(&p[0], &p[1], &p[2]) != 0;
}
#endif

int qs_highlight_split_count(const qs_light *light, const qs_material *mat, const qs_vtx v[3])
{
#if QS_NEED_PEAK
    qs_pt_q4 p[3];
    int32_t n[3][3];
    uint32_t c[3][3];
    if (!light || !mat || !vtx_split(v, p, n, c)) return 0;
    qs_hl_plan pl;
    qs_hl_plan_make(light, mat, p, (const int32_t(*)[3])n, (const uint32_t(*)[3])c, QS_CFG_SHADE_HIGHLIGHT_SPLIT_Q16, &pl);
    return pl.n_split;
#else
    (void)light, (void)mat, (void)v;
    return 0;
#endif
}

bool qs_adaptive_needs_specular(const qs_light *light, const qs_material *mat, const qs_vtx v[3])
{
#if QS_CFG_METHOD_ADAPTIVE
    qs_pt_q4 p[3];
    int32_t n[3][3];
    uint32_t c[3][3];
    if (!light || !mat || !vtx_split(v, p, n, c)) return false;
    return qs_adaptive_specular(light, mat, (const int32_t(*)[3])n);
#else
    (void)light, (void)mat, (void)v;
    return false;
#endif
}
