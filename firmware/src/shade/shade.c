/* Method registry and the draw calls (see qshade/shade.h): validate, set up the raster once,
 * hand the triangle to the method. Every draw call ends in qs_draw_vtx. */
#include "qshade/shade.h"

#include "span.h"
#if QS_NEED_PEAK
#include "highlight.h"
#endif

static const char *const method_names[QS_METHOD_COUNT] = {
    "flat", "gouraud", "gouraud-incr", "phong", "gouraud-sierpinski", "gouraud-evenodd",
    "gouraud-packed565", "gouraud-highlight", "adaptive", "phong-segments", "phong-bisect",
    "phong-slerp", "phong-pair", "quadratic", "auto"};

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
    case QS_METHOD_GOURAUD_SIERPINSKI: return QS_CFG_METHOD_GOURAUD_SIERPINSKI;
    case QS_METHOD_GOURAUD_EVENODD: return QS_CFG_METHOD_GOURAUD_EVENODD;
    case QS_METHOD_GOURAUD_PACKED565: return QS_CFG_METHOD_GOURAUD_PACKED565;
    case QS_METHOD_GOURAUD_HIGHLIGHT: return QS_CFG_METHOD_GOURAUD_HIGHLIGHT;
    case QS_METHOD_ADAPTIVE: return QS_CFG_METHOD_ADAPTIVE;
    case QS_METHOD_PHONG_SEGMENTS: return QS_CFG_METHOD_PHONG_SEGMENTS;
    case QS_METHOD_PHONG_BISECT: return QS_CFG_METHOD_PHONG_BISECT;
    case QS_METHOD_PHONG_SLERP: return QS_CFG_METHOD_PHONG_SLERP;
    case QS_METHOD_PHONG_PAIR: return QS_CFG_METHOD_PHONG_PAIR;
    case QS_METHOD_QUADRATIC: return QS_CFG_METHOD_QUADRATIC;
    case QS_METHOD_AUTO: return QS_CFG_METHOD_AUTO;
    default: return false;
    }
}

bool qs_method_is_phong_family(qs_method m)
{
    return m == QS_METHOD_PHONG || m == QS_METHOD_PHONG_SEGMENTS || m == QS_METHOD_PHONG_BISECT ||
           m == QS_METHOD_PHONG_SLERP || m == QS_METHOD_PHONG_PAIR;
}

bool qs_method_needs_normals(qs_method m)
{
    return qs_method_is_phong_family(m) || m == QS_METHOD_GOURAUD_HIGHLIGHT || m == QS_METHOD_ADAPTIVE ||
           m == QS_METHOD_QUADRATIC || m == QS_METHOD_AUTO;
}

static const qs_shade_opts default_opts; /* every field 0: the defaults */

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

/* Validate, set up the raster and hand v to the method; lit: the colours are final (a
 * qs_draw_tri colour triangle), so the lighting methods shade them as gouraud-incr. */
static qs_err draw(const qs_target *tg, qs_method m, const qs_light *light, const qs_material *mat,
                   const qs_vtx v[3], bool lit)
{
    if (!tg || !v) return QS_EINVAL;
    const qs_fb *fb = tg->fb;
    if (!fb || !fb->pixels || qs_fb_bytes_per_px(fb->format) == 0) return QS_EINVAL;
    if ((unsigned)m >= QS_METHOD_COUNT) return QS_EINVAL;
    if (!qs_method_available(m)) return QS_ENOTSUP;
    bool normals = qs_method_needs_normals(m) && !lit;
    if (normals && (!light || !mat)) return QS_EINVAL;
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
    job.opts = tg->opts ? tg->opts : &default_opts;
    if (tg->zbuf) {
        int32_t d[3] = {(int32_t)v[0].depth_q8, (int32_t)v[1].depth_q8, (int32_t)v[2].depth_q8};
        qs_plane_setup(&job.depth, &t, d);
    }
    uint32_t c[3][3];
    int32_t n[3][3]; /* the normals, for the methods that light (copied only for them) */
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++) c[i][k] = v[i].rgb_q16[k];
    if (normals)
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) n[i][k] = v[i].n_q29[k];
    (void)n;
#if QS_NEED_INCR
    if (lit && qs_method_needs_normals(m)) { /* colours without normals: nothing to light */
        qs_shade_gouraud_incr(&job, c);
        return QS_OK;
    }
#endif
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
    case QS_METHOD_PHONG: qs_shade_phong(&job, light, mat, n, c); break;
#endif
#if QS_CFG_METHOD_GOURAUD_SIERPINSKI
    case QS_METHOD_GOURAUD_SIERPINSKI: qs_shade_gouraud_sierpinski(&job, c); break;
#endif
#if QS_CFG_METHOD_GOURAUD_EVENODD
    case QS_METHOD_GOURAUD_EVENODD: qs_shade_gouraud_evenodd(&job, c); break;
#endif
#if QS_CFG_METHOD_GOURAUD_PACKED565
    case QS_METHOD_GOURAUD_PACKED565: qs_shade_gouraud_packed565(&job, c); break;
#endif
#if QS_CFG_METHOD_GOURAUD_HIGHLIGHT
    case QS_METHOD_GOURAUD_HIGHLIGHT: qs_shade_gouraud_highlight(&job, light, mat, n, c); break;
#endif
#if QS_CFG_METHOD_ADAPTIVE
    case QS_METHOD_ADAPTIVE: qs_shade_adaptive(&job, light, mat, n, c); break;
#endif
#if QS_CFG_METHOD_PHONG_SEGMENTS
    case QS_METHOD_PHONG_SEGMENTS: qs_shade_phong_segments(&job, light, mat, n, c); break;
#endif
#if QS_CFG_METHOD_PHONG_BISECT
    case QS_METHOD_PHONG_BISECT: qs_shade_phong_bisect(&job, light, mat, n, c); break;
#endif
#if QS_CFG_METHOD_PHONG_SLERP
    case QS_METHOD_PHONG_SLERP: qs_shade_phong_slerp(&job, light, mat, n, c); break;
#endif
#if QS_CFG_METHOD_PHONG_PAIR
    case QS_METHOD_PHONG_PAIR: qs_shade_phong_pair(&job, light, mat, n, c); break;
#endif
#if QS_CFG_METHOD_QUADRATIC
    case QS_METHOD_QUADRATIC: qs_shade_quadratic(&job, light, mat, n, c); break;
#endif
#if QS_CFG_METHOD_AUTO
    case QS_METHOD_AUTO: qs_shade_auto(&job, light, mat, n, c); break;
#endif
    default: return QS_ENOTSUP;
    }
    return QS_OK;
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
    } else if (!qs_method_needs_normals(m)) {
        for (int i = 0; i < 3; i++)
            qs_light_normal(light, mat, v[i].n[0], v[i].n[1], v[i].n[2], q[i].rgb_q16);
    }
    qs_target tg = {fb, 0, 0};
    return qs_draw_vtx(&tg, m, light, mat, q);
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
    qs_hl_plan_make(light, mat, p, n, c, QS_CFG_METHOD_HIGHLIGHT_SPLIT_Q16, &pl);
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
    return qs_adaptive_specular(light, mat, n);
#else
    (void)light, (void)mat, (void)v;
    return false;
#endif
}
