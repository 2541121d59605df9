/* SPDX-License-Identifier: MIT */
/* Directional light and Blinn-Phong material (see qshade/light.h). */
#include "qshade/light.h"

/* ---- the exact test of light.h's "l opposite v" (no __int128 on 32-bit targets) ---------- */
typedef struct {
    uint64_t hi, lo;
} u128;

static u128 mul_u64(uint64_t a, uint64_t b) /* exact a b by 32-bit limbs */
{
    const uint64_t a0 = (uint32_t)a, a1 = a >> 32, b0 = (uint32_t)b, b1 = b >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t mid = (p00 >> 32) + (uint32_t)p01 + (uint32_t)p10; /* < 3 * 2^32 */
    u128 r = {p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32), (mid << 32) | (uint32_t)p00};
    return r;
}

static u128 add_u128(u128 a, u128 b) /* the callers' sums stay below 2^128 */
{
    u128 r = {a.hi + b.hi, a.lo + b.lo};
    r.hi += r.lo < a.lo;
    return r;
}

/* |a - b| for a, b in [-2^62, 2^62] (products of two int32): <= 2^63, exact as uint64 */
static uint64_t mag_diff(int64_t a, int64_t b)
{
    return a >= b ? (uint64_t)a - (uint64_t)b : (uint64_t)b - (uint64_t)a;
}

/* l and v point within QS_LIGHT_OPPOSITE of each other's opposite: l.v < 0 and
 * |l x v|^2 2^16 < |l|^2 |v|^2 (sin^2 of their angle below 2^-16), exact for every int32
 * input: |l|^2, |v|^2 <= 3 2^62 < 2^64, each cross component <= 2^63, so the squares' sum
 * and |l|^2 |v|^2 are below 2^128. */
static bool dirs_opposite(const int32_t l[3], const int32_t v[3])
{
    uint64_t pos = 0, neg = 0; /* the dot product's positive and negative terms, <= 3 2^62 each */
    for (int k = 0; k < 3; k++) {
        const int64_t p = (int64_t)l[k] * v[k];
        if (p >= 0) pos += (uint64_t)p;
        else neg += (uint64_t)0 - (uint64_t)p;
    }
    if (pos >= neg) return false; /* l.v >= 0 */
    u128 cross = {0, 0};
    uint64_t l2 = 0, v2 = 0;
    for (int k = 0; k < 3; k++) {
        const int a = (k + 1) % 3, b = (k + 2) % 3;
        const uint64_t m = mag_diff((int64_t)l[a] * v[b], (int64_t)l[b] * v[a]);
        cross = add_u128(cross, mul_u64(m, m));
        l2 += (uint64_t)((int64_t)l[k] * l[k]), v2 += (uint64_t)((int64_t)v[k] * v[k]);
    }
    if (cross.hi >> 48) return false; /* 2^16 |l x v|^2 >= 2^128 > |l|^2 |v|^2 */
    const u128 lhs = {(cross.hi << 16) | (cross.lo >> 48), cross.lo << 16}, rhs = mul_u64(l2, v2);
    return lhs.hi < rhs.hi || (lhs.hi == rhs.hi && lhs.lo < rhs.lo);
}

qs_err qs_light_set(qs_light *light, const int32_t l_dir[3], const int32_t v_dir[3])
{
    if (!light || !l_dir || !v_dir) return QS_EINVAL;
    if (dirs_opposite(l_dir, v_dir)) return QS_EDEGEN;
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
    q1_30_t nh = n_dot_h > 0 ? n_dot_h : 0;
    *diff_q24 = qs_light_diffuse(m, n_dot_l);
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
    int32_t diff, spec = 0; /* ks = 0: (0 * p + 2^21) >> 22 = 0 for every power p */
    if (m->ks == 0) diff = qs_light_diffuse(m, n_dot_l);
    else qs_light_terms(m, n_dot_l, n_dot_h, &diff, &spec);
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

/* qs_light_normal_terms' diffuse factor: the same normalization, N.L and rounding */
static inline int32_t normal_diffuse_q24(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                                         int32_t nz)
{
    qs_vec3_q30 n;
    if (qs_vec3_normalize_q30(nx, ny, nz, &n) != QS_OK) return qs_light_diffuse(m, 0);
    return qs_light_diffuse(m, qs_vec3_dot_q30(&n, &light->l));
}

int32_t qs_light_normal_diffuse(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                                int32_t nz)
{
    return normal_diffuse_q24(light, m, nx, ny, nz);
}

void qs_light_normal_terms_diffuse(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                                   int32_t nz, int32_t *diff_q24, int32_t *spec_q24)
{
    *diff_q24 = normal_diffuse_q24(light, m, nx, ny, nz);
    *spec_q24 = 0;
}

void qs_light_normal(const qs_light *light, const qs_material *m, int32_t nx, int32_t ny,
                     int32_t nz, uint32_t out_q16[3])
{
    int32_t diff, spec;
    /* ks = 0: the term is 0 whatever the power (qs_light_terms), neither N.H nor the power */
    (m->ks != 0 ? qs_light_normal_terms : qs_light_normal_terms_diffuse)(light, m, nx, ny, nz, &diff, &spec);
    uint32_t c[3] = {(uint32_t)m->rgb[0] << 16, (uint32_t)m->rgb[1] << 16, (uint32_t)m->rgb[2] << 16};
    qs_light_combine(c, diff, spec, out_q16);
}
