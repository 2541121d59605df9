/* Method registry and the draw calls (see qshade/shade.h): validate, set up the raster once,
 * hand the triangle to the method. Every draw call ends in qs_draw_vtx. */
#include "qshade/shade.h"

#include "span.h"

static const char *const method_names[QS_METHOD_COUNT] = {"flat", "gouraud", "gouraud-incr", "phong"};

const char *qs_method_name(qs_method m)
{
    return (unsigned)m < QS_METHOD_COUNT ? method_names[m] : "?";
}

bool qs_method_available(qs_method m)
{
    switch (m) {
    case QS_METHOD_FLAT: return QS_CFG_METHOD_FLAT;
    case QS_METHOD_GOURAUD: return QS_CFG_METHOD_GOURAUD;
    case QS_METHOD_GOURAUD_INCR: return QS_CFG_METHOD_GOURAUD_INCR;
    case QS_METHOD_PHONG: return QS_CFG_METHOD_PHONG;
    default: return false;
    }
}

bool qs_method_is_phong_family(qs_method m) { return m == QS_METHOD_PHONG; }

static bool str_eq(const char *a, const char *b)
{
    while (*a && *a == *b) a++, b++;
    return *a == *b;
}

qs_err qs_method_parse(const char *name, qs_method *out)
{
    if (!name || !out) return QS_EINVAL;
    for (int m = 0; m < QS_METHOD_COUNT; m++) {
        if (str_eq(name, method_names[m])) {
            if (!qs_method_available((qs_method)m)) return QS_ENOTSUP;
            *out = (qs_method)m;
            return QS_OK;
        }
    }
    return QS_EINVAL;
}

#define QS_DEPTH_Q8_LIMIT (1u << 24)

qs_err qs_draw_vtx(const qs_target *tg, qs_method m, const qs_light *light, const qs_material *mat,
                   const qs_vtx v[3])
{
    if (!tg || !v) return QS_EINVAL;
    const qs_fb *fb = tg->fb;
    if (!fb || !fb->pixels || qs_fb_bytes_per_px(fb->format) == 0) return QS_EINVAL;
    if ((unsigned)m >= QS_METHOD_COUNT) return QS_EINVAL;
    if (!qs_method_available(m)) return QS_ENOTSUP;
    bool phong = qs_method_is_phong_family(m);
    if (phong && (!light || !mat)) return QS_EINVAL;
#if !QS_CFG_ZBUF
    if (tg->zbuf) return QS_ENOTSUP;
#endif
    qs_pt_q4 p[3];
    for (int i = 0; i < 3; i++) {
        p[i].x_q4 = v[i].p.x_q4;
        p[i].y_q4 = v[i].p.y_q4;
        if (tg->zbuf && v[i].depth_q8 >= QS_DEPTH_Q8_LIMIT) return QS_ERANGE;
        for (int k = 0; k < 3; k++)
            if (v[i].rgb_q16[k] > (255u << 16)) return QS_ERANGE;
    }
    qs_raster_tri t;
    qs_rect clip = {0, fb->band_y0, fb->width_px, (int32_t)fb->band_y0 + fb->band_rows};
    qs_err e = qs_raster_setup(&t, p, &clip);
    if (e != QS_OK || t.empty) return e;

    qs_tri_job job;
    job.fb = fb;
    job.t = &t;
    job.zbuf = tg->zbuf;
    if (tg->zbuf) {
        int32_t d[3] = {(int32_t)v[0].depth_q8, (int32_t)v[1].depth_q8, (int32_t)v[2].depth_q8};
        qs_plane_setup(&job.depth, &t, d);
    }
    uint32_t c[3][3];
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) c[i][k] = v[i].rgb_q16[k];
    switch (m) {
#if QS_CFG_METHOD_FLAT
    case QS_METHOD_FLAT: {
        /* centroid colour: sum < 2^26, one division per triangle */
        uint32_t f[3];
        for (int k = 0; k < 3; k++) f[k] = (c[0][k] + c[1][k] + c[2][k] + 1u) / 3u;
        qs_shade_flat(&job, f);
        break;
    }
#endif
#if QS_CFG_METHOD_GOURAUD
    case QS_METHOD_GOURAUD: qs_shade_gouraud(&job, c); break;
#endif
#if QS_CFG_METHOD_GOURAUD_INCR
    case QS_METHOD_GOURAUD_INCR: qs_shade_gouraud_incr(&job, c); break;
#endif
#if QS_CFG_METHOD_PHONG
    case QS_METHOD_PHONG: {
        int32_t n[3][3];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) n[i][k] = v[i].n_q29[k];
        qs_shade_phong(&job, light, mat, n, c);
        break;
    }
#endif
    default: return QS_ENOTSUP;
    }
    return QS_OK;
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
    qs_target tg = {fb, 0};
    return qs_draw_vtx(&tg, m, 0, 0, v);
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
    return qs_draw_tri_q16(fb, m, p, c);
}

qs_err qs_draw_ptri(const qs_fb *fb, qs_method m, const qs_light *light, const qs_material *mat,
                    const qs_nvtx v[3])
{
    if (!v || !light || !mat) return QS_EINVAL;
    qs_vtx q[3];
    for (int i = 0; i < 3; i++) {
        vtx_at(&q[i], &v[i].p);
        for (int k = 0; k < 3; k++) {
            q[i].n_q29[k] = (int32_t)v[i].n[k] * (1 << 15);
            q[i].rgb_q16[k] = (uint32_t)mat->rgb[k] << 16; /* Phong family: the base colour */
        }
    }
    if (m == QS_METHOD_FLAT) {
        /* light the normalized mean of the normalized vertex normals; quarters keep the sum
         * of three Q1.30 components inside int32 */
        int32_t s[3] = {0, 0, 0};
        for (int i = 0; i < 3; i++) {
            qs_vec3_q30 u;
            if (qs_vec3_normalize_q30(v[i].n[0], v[i].n[1], v[i].n[2], &u) != QS_OK) continue;
            s[0] += u.x / 4;
            s[1] += u.y / 4;
            s[2] += u.z / 4;
        }
        qs_light_normal(light, mat, s[0], s[1], s[2], q[0].rgb_q16);
        for (int i = 1; i < 3; i++)
            for (int k = 0; k < 3; k++) q[i].rgb_q16[k] = q[0].rgb_q16[k];
    } else if (!qs_method_is_phong_family(m)) {
        for (int i = 0; i < 3; i++)
            qs_light_normal(light, mat, v[i].n[0], v[i].n[1], v[i].n[2], q[i].rgb_q16);
    }
    qs_target tg = {fb, 0};
    return qs_draw_vtx(&tg, m, light, mat, q);
}
