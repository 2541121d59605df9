/* Method registry and the draw calls (see qshade/shade.h): validate, set up the raster once,
 * hand the triangle to the method. */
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

static qs_err begin(const qs_fb *fb, qs_method m, const qs_pt_q4 p[3], qs_raster_tri *t)
{
    if (!fb || !fb->pixels || !p || qs_fb_bytes_per_px(fb->format) == 0) return QS_EINVAL;
    if ((unsigned)m >= QS_METHOD_COUNT) return QS_EINVAL;
    if (!qs_method_available(m)) return QS_ENOTSUP;
    qs_rect clip = {0, fb->band_y0, fb->width_px, (int32_t)fb->band_y0 + fb->band_rows};
    return qs_raster_setup(t, p, &clip);
}

qs_err qs_draw_tri_q16(const qs_fb *fb, qs_method m, const qs_pt_q4 p[3],
                       const uint32_t rgb_q16[3][3])
{
    qs_raster_tri t;
    if (!rgb_q16) return QS_EINVAL;
    if (qs_method_is_phong_family(m)) return QS_EINVAL;
    qs_err e = begin(fb, m, p, &t);
    if (e != QS_OK) return e;
    for (int i = 0; i < 3; i++)
        for (int k = 0; k < 3; k++)
            if (rgb_q16[i][k] > (255u << 16)) return QS_ERANGE;
    if (t.empty) return QS_OK;
    qs_tri_job job = {fb, &t};
    switch (m) {
#if QS_CFG_METHOD_FLAT
    case QS_METHOD_FLAT: {
        /* centroid colour: sum < 2^26, one division per triangle */
        uint32_t c[3];
        for (int k = 0; k < 3; k++) c[k] = (rgb_q16[0][k] + rgb_q16[1][k] + rgb_q16[2][k] + 1u) / 3u;
        qs_shade_flat(&job, c);
        break;
    }
#endif
#if QS_CFG_METHOD_GOURAUD
    case QS_METHOD_GOURAUD: qs_shade_gouraud(&job, rgb_q16); break;
#endif
#if QS_CFG_METHOD_GOURAUD_INCR
    case QS_METHOD_GOURAUD_INCR: qs_shade_gouraud_incr(&job, rgb_q16); break;
#endif
    default: return QS_ENOTSUP;
    }
    return QS_OK;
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
    qs_pt_q4 p[3] = {v[0].p, v[1].p, v[2].p};
    qs_raster_tri t;
    qs_err e = begin(fb, m, p, &t);
    if (e != QS_OK) return e;
    if (t.empty) return QS_OK;
    if (qs_method_is_phong_family(m)) {
#if QS_CFG_METHOD_PHONG
        qs_tri_job job = {fb, &t};
        int32_t n[3][3];
        for (int i = 0; i < 3; i++)
            for (int k = 0; k < 3; k++) n[i][k] = (int32_t)v[i].n[k] * (1 << 15);
        qs_shade_phong(&job, light, mat, n);
        return QS_OK;
#else
        return QS_ENOTSUP;
#endif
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
        uint32_t c[3][3];
        qs_light_normal(light, mat, s[0], s[1], s[2], c[0]);
        for (int i = 1; i < 3; i++)
            for (int k = 0; k < 3; k++) c[i][k] = c[0][k];
        return qs_draw_tri_q16(fb, m, p, c);
    }
    uint32_t c[3][3];
    for (int i = 0; i < 3; i++) qs_light_normal(light, mat, v[i].n[0], v[i].n[1], v[i].n[2], c[i]);
    return qs_draw_tri_q16(fb, m, p, c);
}
