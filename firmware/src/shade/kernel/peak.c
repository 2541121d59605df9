/* SPDX-License-Identifier: MIT */
/* Specular peaks of interpolated normals (see peak.h). */
#include "qshade/config.h"
#include "span.h"
#include "../needs.h"
#if QS_NEED_PEAK
#include "peak.h"

bool qs_peak_edge(const qs_vec3_q30 *na, const qs_vec3_q30 *nb, const qs_vec3_q30 *h, uint32_t *t_q30,
                  int32_t *cos_q30)
{
    /* unit vectors: |dots| <= 2^30 (+1 of rounding) */
    int64_t a = qs_vec3_dot_q30(na, h), c = qs_vec3_dot_q30(nb, h), f = qs_vec3_dot_q30(na, nb);
    int64_t omf = QS_Q30_ONE - f; /* 1 - cos f in [0, 2^31] */
    if (omf < QS_PEAK_FLAT_Q30) return false;
    /* num = cos g - cos f cos b and den = (cos b + cos g)(1 - cos f), both Q60: |.| <= 2^62 */
    int64_t num = c * QS_Q30_ONE - a * f, den = (a + c) * omf;
    if (den < 0) num = -num, den = -den;
    if (num <= 0 || num >= den) return false; /* t* <= 0, >= 1, or den = 0 */
    /* t = num / den: both cut to den < 2^32 (num < den), then num << 30 < 2^62 */
    int sh = 64 - __builtin_clzll((uint64_t)den) - 32;
    if (sh < 0) sh = 0;
    uint64_t d = (uint64_t)den >> sh, nn = (uint64_t)num >> sh;
    if (d == 0 || nn == 0) return false;
    uint32_t t = (uint32_t)((nn << 30) / d); /* in (0, 2^30) */
    if (t == 0 || t >= (1u << 30)) return false;
    /* N(t*) (|.| <= 2^30: a convex combination of unit vectors), normalized, dotted with h */
    int64_t u = QS_Q30_ONE - (int64_t)t;
    int32_t n[3] = {(int32_t)((u * na->x + (int64_t)t * nb->x) >> 30),
                    (int32_t)((u * na->y + (int64_t)t * nb->y) >> 30),
                    (int32_t)((u * na->z + (int64_t)t * nb->z) >> 30)};
    qs_vec3_q30 p;
    if (qs_vec3_normalize_q30(n[0], n[1], n[2], &p) != QS_OK) return false;
    int32_t cp = qs_vec3_dot_q30(&p, h);
    if (cp <= a || cp <= c) return false; /* an interior minimum, or no better than an end */
    *t_q30 = t;
    *cos_q30 = cp;
    return true;
}

/* a . (b x c) in Q60 (the cross product rounded to Q30 first): |.| <= 2^61 */
static int64_t triple(const qs_vec3_q30 *a, const qs_vec3_q30 *b, const qs_vec3_q30 *c)
{
    int64_t x = ((int64_t)b->y * c->z - (int64_t)b->z * c->y) >> 30;
    int64_t y = ((int64_t)b->z * c->x - (int64_t)b->x * c->z) >> 30;
    int64_t z = ((int64_t)b->x * c->y - (int64_t)b->y * c->x) >> 30;
    return a->x * x + a->y * y + a->z * z;
}

int32_t qs_peak_triangle(const qs_vec3_q30 n[3], const qs_vec3_q30 *h, bool *pointed)
{
    /* pointed: every normal at more than 2^-10 from the plane normal to their mean */
    qs_vec3_q30 m;
    *pointed = qs_vec3_normalize_q30(n[0].x / 4 + n[1].x / 4 + n[2].x / 4, n[0].y / 4 + n[1].y / 4 + n[2].y / 4,
                                     n[0].z / 4 + n[1].z / 4 + n[2].z / 4, &m) == QS_OK;
    for (int k = 0; k < 3 && *pointed; k++)
        if (qs_vec3_dot_q30(&n[k], &m) <= (1 << 20)) *pointed = false;
    /* in the cone: h = sum w_k n_k, w_k = det_k / det >= 0; the rounding of the Q60 triple
     * products (< 2^33) is far below the margin 2^36 (2^-24) */
    int64_t d = triple(&n[0], &n[1], &n[2]);
    int64_t d0 = triple(h, &n[1], &n[2]), d1 = triple(&n[0], h, &n[2]), d2 = triple(&n[0], &n[1], h);
    const int64_t margin = (int64_t)1 << 36;
    if (d < 0) d0 = -d0, d1 = -d1, d2 = -d2;
    if (d != 0 && d0 >= -margin && d1 >= -margin && d2 >= -margin) return QS_Q30_ONE;
    int32_t best = INT32_MIN;
    for (int k = 0; k < 3; k++) {
        int32_t c = qs_vec3_dot_q30(&n[k], h), cp;
        uint32_t t;
        if (c > best) best = c;
        if (qs_peak_edge(&n[k], &n[(k + 1) % 3], h, &t, &cp) && cp > best) best = cp;
    }
    return best;
}
#endif
