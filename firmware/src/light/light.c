/* Directional light and Blinn-Phong material (see qshade/light.h). */
#include "qshade/light.h"

qs_err qs_light_set(qs_light *light, const int32_t l_dir[3], const int32_t v_dir[3])
{
    if (!light || !l_dir || !v_dir) return QS_EINVAL;
    qs_vec3_q30 l, v, h;
    if (qs_vec3_normalize_q30(l_dir[0], l_dir[1], l_dir[2], &l) != QS_OK) return QS_EDEGEN;
    if (qs_vec3_normalize_q30(v_dir[0], v_dir[1], v_dir[2], &v) != QS_OK) return QS_EDEGEN;
    /* halves keep l + v inside int32 (each component <= 2^30); the scale does not matter */
    if (qs_vec3_normalize_q30((l.x >> 1) + (v.x >> 1), (l.y >> 1) + (v.y >> 1),
                              (l.z >> 1) + (v.z >> 1), &h) != QS_OK)
        return QS_EDEGEN;
    /* field by field: gcc -Os for RV32 turns these struct copies into memcpy calls */
    light->l.x = l.x, light->l.y = l.y, light->l.z = l.z;
    light->v.x = v.x, light->v.y = v.y, light->v.z = v.z;
    light->h.x = h.x, light->h.y = h.y, light->h.z = h.z;
    return QS_OK;
}

qs_err qs_material_set(qs_material *m, q16_16_t ka, q16_16_t kd, q16_16_t ks, uint32_t n,
                       const uint8_t rgb[3])
{
    if (!m || !rgb) return QS_EINVAL;
    if (ka < 0 || ka > QS_Q16_ONE || kd < 0 || kd > QS_Q16_ONE || ks < 0 || ks > QS_Q16_ONE)
        return QS_ERANGE;
    if (n < 1 || n > QS_SHININESS_MAX) return QS_ERANGE;
    m->ka = ka;
    m->kd = kd;
    m->ks = ks;
    m->n = (uint16_t)n;
    m->rgb[0] = rgb[0];
    m->rgb[1] = rgb[1];
    m->rgb[2] = rgb[2];
    m->spec = 0;
    return QS_OK;
}

void qs_light_terms(const qs_material *m, q1_30_t n_dot_l, q1_30_t n_dot_h, int32_t *diff_q24,
                    int32_t *spec_q24)
{
    int64_t nl = n_dot_l > 0 ? n_dot_l : 0;
    q1_30_t nh = n_dot_h > 0 ? n_dot_h : 0;
    /* kd (<= 2^16) * nl (<= 2^30) < 2^47; ka + kd <= 2: diffuse <= 2^25 */
    *diff_q24 = (int32_t)(((int64_t)m->ka << 8) + ((m->kd * nl + (1 << 21)) >> 22));
    q1_30_t p = m->spec ? qs_specular_eval(m->spec, nh) : qs_powi_q30(nh, m->n); /* <= 2^30 */
    *spec_q24 = (int32_t)(((int64_t)m->ks * p + (1 << 21)) >> 22);
}

void qs_light_combine(const uint32_t c_q16[3], int32_t diff_q24, int32_t spec_q24,
                      uint32_t out_q16[3])
{
    for (int c = 0; c < 3; c++) {
        /* C (<= 2^24, Q16) * diff (<= 2^25, Q24) < 2^49 -> Q16; 255 * spec < 2^33 */
        int64_t v = (((int64_t)c_q16[c] * diff_q24 + ((int64_t)1 << 23)) >> 24) +
                    ((255 * (int64_t)spec_q24 + (1 << 7)) >> 8);
        out_q16[c] = v > (255 << 16) ? (255u << 16) : (uint32_t)v;
    }
}

void qs_light_from_dots(const qs_material *m, q1_30_t n_dot_l, q1_30_t n_dot_h,
                        uint32_t out_q16[3])
{
    int32_t diff, spec;
    qs_light_terms(m, n_dot_l, n_dot_h, &diff, &spec);
    uint32_t c[3] = {(uint32_t)m->rgb[0] << 16, (uint32_t)m->rgb[1] << 16, (uint32_t)m->rgb[2] << 16};
    qs_light_combine(c, diff, spec, out_q16);
}

void qs_light_normal_terms(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                           int32_t nz, int32_t *diff_q24, int32_t *spec_q24)
{
    qs_vec3_q30 n;
    if (qs_vec3_normalize_q30(nx, ny, nz, &n) != QS_OK) {
        qs_light_terms(m, 0, 0, diff_q24, spec_q24);
        return;
    }
    qs_light_terms(m, qs_vec3_dot_q30(&n, &light->l), qs_vec3_dot_q30(&n, &light->h), diff_q24,
                   spec_q24);
}

void qs_light_normal(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                     int32_t nz, uint32_t out_q16[3])
{
    int32_t diff, spec;
    qs_light_normal_terms(light, m, nx, ny, nz, &diff, &spec);
    uint32_t c[3] = {(uint32_t)m->rgb[0] << 16, (uint32_t)m->rgb[1] << 16, (uint32_t)m->rgb[2] << 16};
    qs_light_combine(c, diff, spec, out_q16);
}
